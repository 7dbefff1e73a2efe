# libFuzzer targets (SELP_BUILD_FUZZERS, clang only). Configure the whole
# tree with -DSELP_SANITIZE=address,undefined,fuzzer-no-link so that the
# libraries under test are instrumented; tests/fuzz/run_fuzzers.sh builds
# and runs them (.ci/run does, for a bounded time each).
function(selp_add_fuzzer name)
  cmake_parse_arguments(FUZZ "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
  add_executable(${name} ${FUZZ_SOURCES})
  target_link_libraries(${name} PRIVATE selp_options ${FUZZ_LIBS})
  target_include_directories(${name} PRIVATE ${FUZZ_INCLUDES})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

selp_add_fuzzer(json_request_fuzzer
  SOURCES json_request_fuzzer.cc
  LIBS selp::common nlohmann_json::nlohmann_json)
selp_add_fuzzer(ltl_parser_fuzzer
  SOURCES ltl_parser_fuzzer.cc
  LIBS selp::ltl)
selp_add_fuzzer(http_head_fuzzer
  SOURCES http_head_fuzzer.cc ${PROJECT_SOURCE_DIR}/server/src/http_framing.cc
  LIBS selp::common
  INCLUDES ${PROJECT_SOURCE_DIR}/server/src)
