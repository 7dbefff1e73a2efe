# Repository sanity checks: include rules, documented environment variables,
# no machine paths (see check_includes.sh).
add_test(NAME sanity.check_includes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(sanity.check_includes PROPERTIES TIMEOUT 120)
