# selpd, the REST daemon, and selp_server_lib, everything but main() so that
# tests can link it. Only src/http_*.cc include <httplib.h>; httplib's
# compile definitions (OpenSSL/zlib/brotli) come from its pkg-config file.

find_package(OpenSSL 3 REQUIRED)

add_library(selp_server_lib STATIC
  src/api_routes.cc
  src/config.cc
  src/http_server.cc
  src/metrics.cc
)
add_library(selp::server_lib ALIAS selp_server_lib)
target_include_directories(selp_server_lib
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(selp_server_lib PRIVATE
  SELP_VERSION="${PROJECT_VERSION}")
target_link_libraries(selp_server_lib
  PUBLIC selp::common selp::service nlohmann_json::nlohmann_json
  PRIVATE selp::sim PkgConfig::HTTPLIB OpenSSL::SSL OpenSSL::Crypto
          Threads::Threads)

add_executable(selpd src/main.cc)
target_include_directories(selpd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(selpd PRIVATE selp_server_lib CLI11::CLI11)
