# selpd, the REST daemon, and selp_server_lib, everything but main() so that
# tests can link it. The connection layer (src/http_transport.cc) is our
# own epoll loop over OpenSSL; cpp-httplib is only the client's.

find_package(OpenSSL 3 REQUIRED)

add_library(selp_server_lib STATIC
  src/api_routes.cc
  src/config.cc
  src/http_framing.cc
  src/http_server.cc
  src/http_transport.cc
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
  PRIVATE selp::sim OpenSSL::SSL OpenSSL::Crypto
          Threads::Threads)

add_executable(selpd src/main.cc)
target_include_directories(selpd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(selpd PRIVATE selp_server_lib selp::backends CLI11::CLI11)

# GET /openapi.json: schemas/openapi.json with every schema and example
# inlined, bundled at build time (cmake/SelpBundleOpenApi.cmake) and embedded
# in openapi_document.cc. The inputs are listed for dependency tracking only;
# the bundle takes the schema files that openapi.json's components name.
set(selp_openapi_inputs
  schemas/openapi.json
  schemas/environment.schema.json schemas/problem.schema.json
  schemas/plan.request.schema.json schemas/plan.response.schema.json
  schemas/check.request.schema.json schemas/check.response.schema.json
  schemas/simulate.request.schema.json schemas/simulate.response.schema.json
  schemas/equivalent.request.schema.json
  schemas/equivalent.response.schema.json
  schemas/automaton.request.schema.json
  schemas/automaton.response.schema.json
  schemas/vote.request.schema.json schemas/vote.response.schema.json
  schemas/translate.request.schema.json
  schemas/translate.response.schema.json
  schemas/backends.response.schema.json schemas/healthz.response.schema.json
  schemas/readyz.response.schema.json
  data/examples/plan_drone.json data/examples/plan_tabletop.json
  data/examples/plan_env_data.json data/examples/check_drone.json
  data/examples/check_props.json data/examples/simulate_drone.json
  data/examples/simulate_tabletop.json data/examples/equivalent_until.json
  data/examples/automaton_onehot.json data/examples/vote_candidates.json
  data/examples/translate_drone.json
  cmake/SelpBundleOpenApi.cmake)
list(TRANSFORM selp_openapi_inputs PREPEND ${PROJECT_SOURCE_DIR}/)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc
         ${CMAKE_CURRENT_BINARY_DIR}/openapi.json
  COMMAND ${CMAKE_COMMAND} -DSCHEMA_DIR=${PROJECT_SOURCE_DIR}/schemas
          -DVERSION=${PROJECT_VERSION}
          -DOUTPUT_JSON=${CMAKE_CURRENT_BINARY_DIR}/openapi.json
          -DOUTPUT_CC=${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc
          -P ${PROJECT_SOURCE_DIR}/cmake/SelpBundleOpenApi.cmake
  DEPENDS ${selp_openapi_inputs}
  COMMENT "Bundling schemas/openapi.json"
  VERBATIM)
target_sources(selp_server_lib PRIVATE
  src/openapi.cc ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc)

# GET /: the web console (server/console/ and some data/examples/ requests),
# compiled into console_files.cc by cmake/SelpEmbedConsole.cmake.
set(selp_console_examples plan_drone_language plan_drone plan_tabletop
    plan_env_data check_drone check_props)
set(selp_console_inputs
  server/console/index.html server/console/console.css
  server/console/console.js cmake/SelpEmbedConsole.cmake)
foreach(name IN LISTS selp_console_examples)
  list(APPEND selp_console_inputs data/examples/${name}.json)
endforeach()
list(TRANSFORM selp_console_inputs PREPEND ${PROJECT_SOURCE_DIR}/)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/console_files.cc
  COMMAND ${CMAKE_COMMAND} -DCONSOLE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/console
          -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/data/examples
          "-DEXAMPLES=${selp_console_examples}"
          -DOUTPUT_CC=${CMAKE_CURRENT_BINARY_DIR}/console_files.cc
          -P ${PROJECT_SOURCE_DIR}/cmake/SelpEmbedConsole.cmake
  DEPENDS ${selp_console_inputs}
  COMMENT "Embedding the web console"
  VERBATIM)
target_sources(selp_server_lib PRIVATE
  src/console.cc ${CMAKE_CURRENT_BINARY_DIR}/console_files.cc)
