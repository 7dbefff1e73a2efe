# Tests of the client library (selp::client) and of the CLI's remote mode.
# All of them are named client.* (ctest -R '^client\.').

selp_add_test(selp_client_tests
  PREFIX client.
  SOURCES client_test.cc
  LIBS selp::client selp::server_lib selp::sim)

# Install the client, build a consumer with find_package(selp-client), run it
# against a real selpd.
add_test(NAME client.install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
          ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:selpd> ${CMAKE_CURRENT_BINARY_DIR}/install_test
          ${CMAKE_CXX_COMPILER} "${SELP_SANITIZE}")
set_tests_properties(client.install PROPERTIES TIMEOUT 600)

# `selp … --server URL` prints what local mode prints.
add_test(NAME client.cli_remote
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_remote_test.sh
          $<TARGET_FILE:selp> $<TARGET_FILE:selpd> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/cli_remote_test)
set_tests_properties(client.cli_remote PROPERTIES TIMEOUT 600)
