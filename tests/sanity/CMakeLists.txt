# Repository sanity checks: include rules, documented environment variables,
# no machine paths (see check_includes.sh); no references to documents
# outside the repository (see check_references.sh); the include graph
# follows the layers, nothing uses bench/ (see check_layers.sh).
add_test(NAME sanity.check_includes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(sanity.check_includes PROPERTIES TIMEOUT 120)
add_test(NAME sanity.check_references
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_references.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(sanity.check_references PROPERTIES TIMEOUT 120)
add_test(NAME sanity.check_layers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(sanity.check_layers PROPERTIES TIMEOUT 120)
