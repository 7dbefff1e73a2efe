# libselp_client (selp::client): the typed C++ client of the selpd HTTP API.
# It depends only on selp::common (the Error type) and, privately, on
# cpp-httplib, whose compile definitions (OpenSSL/zlib/brotli) come from its
# pkg-config file. It is the one installed library: `find_package(selp-client)`
# gives selp::client (and selp::common, which it needs).

add_library(selp_client STATIC src/client.cc)
add_library(selp::client ALIAS selp_client)
set_target_properties(selp_client PROPERTIES EXPORT_NAME client)
target_include_directories(selp_client PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(selp_client
  PUBLIC selp_common nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB $<BUILD_INTERFACE:selp_options>)

# Install: the client, the selp_common library it links, their headers and a
# package config (cmake/selp-client-config.cmake.in) that re-finds the
# dependencies. `cmake --install <build> --component selp_client` installs
# only this.
include(CMakePackageConfigHelpers)
set(SELP_CLIENT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/selp-client)
install(TARGETS selp_client selp_common
  EXPORT selp-client-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT selp_client)
install(DIRECTORY include/selp/client
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/selp COMPONENT selp_client)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/include/selp/common
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/selp COMPONENT selp_client)
install(EXPORT selp-client-targets
  NAMESPACE selp::
  FILE selp-client-targets.cmake
  DESTINATION ${SELP_CLIENT_CMAKE_DIR} COMPONENT selp_client)
configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/selp-client-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/selp-client-config.cmake
  INSTALL_DESTINATION ${SELP_CLIENT_CMAKE_DIR})
# 0.x: a minor version may break the API.
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/selp-client-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/selp-client-config.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/selp-client-config-version.cmake
  DESTINATION ${SELP_CLIENT_CMAKE_DIR} COMPONENT selp_client)
