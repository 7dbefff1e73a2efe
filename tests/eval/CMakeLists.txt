# The dataset generator and the evaluation harness (eval.*).
selp_add_test(selp_eval_tests
  PREFIX eval.
  SOURCES eval_test.cc
  LIBS selp::eval selp::service selp::sim)

# `selp dataset generate` and `selp eval` end to end, in-process.
add_test(NAME eval.cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval_cli_test.sh
          $<TARGET_FILE:selp> ${CMAKE_CURRENT_BINARY_DIR}/eval_cli_test)
set_tests_properties(eval.cli PROPERTIES TIMEOUT 300)

# `selp eval translate` / `selp train translator` on the shipped samples.
add_test(NAME eval.translate_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval_translate_test.sh
          $<TARGET_FILE:selp> ${PROJECT_SOURCE_DIR}/tests/data/nl2ltl
          ${CMAKE_CURRENT_BINARY_DIR}/eval_translate_test)
set_tests_properties(eval.translate_cli PROPERTIES TIMEOUT 300)
