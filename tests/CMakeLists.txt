find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

# selp_add_test(<name> [PREFIX <p>] SOURCES <files...> LIBS <targets...>):
# one GoogleTest binary, discovered by ctest (test names prefixed with <p>).
# Tests run with the source tree's tests/ (third-party samples in
# tests/data); the optional full corpora come through SELP_SHARED_DATA.
function(selp_add_test name)
  cmake_parse_arguments(ARG "" "PREFIX" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} selp_test_support
                                        GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name}
    TEST_PREFIX "${ARG_PREFIX}"
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 ENVIRONMENT "SELP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

add_library(selp_test_support STATIC
  support/test_data.cc
  support/random_formula.cc
  support/mona_oracle.cc
  support/ltl_oracles.cc
)
target_include_directories(selp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(selp_test_support PUBLIC selp::core nlohmann_json::nlohmann_json
                                               GTest::gtest GTest::gmock)

selp_add_test(selp_common_tests
  SOURCES common/error_test.cc common/stop_token_test.cc
  LIBS selp::common)

selp_add_test(selp_ltl_tests
  SOURCES ltl/formula_test.cc ltl/parser_test.cc ltl/printer_test.cc
          ltl/trace_eval_test.cc
  LIBS selp::ltl)

selp_add_test(selp_automata_tests
  SOURCES automata/ltlf_to_dfa_test.cc automata/equivalence_test.cc
          automata/export_test.cc automata/oracle_test.cc
          automata/dfa_cache_test.cc automata/buchi_test.cc
          automata/buchi_oracle_test.cc
  LIBS selp::automata)

selp_add_test(selp_voting_tests
  SOURCES voting/equivalence_vote_test.cc
  LIBS selp::voting)

add_subdirectory(sanity)

selp_add_test(selp_server_tests
  SOURCES server/server_test.cc server/api_test.cc
          server/http_framing_test.cc
  LIBS selp::server_lib)
# The framing test reaches the connection layer's private header.
target_include_directories(selp_server_tests
  PRIVATE ${PROJECT_SOURCE_DIR}/server/src)

selp_add_test(selp_sim_tests
  SOURCES sim/drone_test.cc sim/kinematics_test.cc
          sim/simulate_test.cc sim/tabletop_test.cc
  LIBS selp::sim)

# service/: the endpoints' JSON handlers.
selp_add_test(selp_service_tests
  SOURCES service/simulate_service_test.cc
  LIBS selp::service selp::sim)

# core/domain: the cost model (calibrated against the simulator) and a third
# domain plugged in through the public interface.
selp_add_test(selp_domain_tests
  SOURCES domain/cost_model_test.cc domain/third_domain_test.cc
  LIBS selp::plan selp::sim selp::translate)

selp_add_test(selp_plan_tests
  SOURCES plan/planner_test.cc plan/product_test.cc
          plan/planner_registry_test.cc
  LIBS selp::plan)

# The shipped planner weights are what `selp train planner` produces. Run in
# the optimised build only (the sanitizer build excludes '^repro\.').
add_test(NAME repro.planner_weights
  COMMAND sh -c "\"$1\" train planner --seed 1 --tasks 300 --out planner_weights.json && cmp planner_weights.json \"$2\""
          sh $<TARGET_FILE:selp> ${PROJECT_SOURCE_DIR}/data/planner_weights.json
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(repro.planner_weights PROPERTIES TIMEOUT 300)

# The client library and the CLI's remote mode (client.*).
add_subdirectory(client)

# The batch-evaluation topology (docker/): selpd replicas behind nginx, a
# sharded evaluation through it equal to a single-process run.
add_test(NAME deploy.lb_eval
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/lb_eval_test.sh
          $<TARGET_FILE:selpd> $<TARGET_FILE:selp> ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.lb_eval PROPERTIES TIMEOUT 300)
# The container files' structure: Kubernetes' restricted level, images,
# probes, shards; the compose shape Docker Compose and podman-compose accept.
add_test(NAME deploy.manifests
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/manifests_test.py
          ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.manifests PROPERTIES TIMEOUT 60)

# The HTTP contract: schemas/ against the examples and a real selpd.
add_subdirectory(schemas)

selp_add_test(selp_translate_tests
  SOURCES translate/translate_test.cc translate/model_translator_test.cc
          translate/grounding_test.cc
          translate/reader_test.cc
  LIBS selp::service selp::translate)

selp_add_test(selp_backends_tests
  SOURCES backends/backends_test.cc support/fake_model_server.cc
  LIBS selp::backends selp::server_lib)

# Both backend kinds against a real llama-server; skipped unless
# SELP_LLAMA_SERVER and SELP_LLAMA_MODELS are set (.ci/run sets them).
selp_add_test(selp_llama_server_tests
  SOURCES backends/llama_server_test.cc
  LIBS selp::backends selp::service)

# Datasets and the evaluation harness (eval/, selp dataset|eval).
add_subdirectory(eval)

# The web console in a browser, and the Python client (console.*, clients.*).
add_subdirectory(console)
# tests/fuzz/regressions/<kind>/: inputs that once failed a fuzz target and
# hard cases written by hand, each run once through its target in the
# ordinary build (tests/fuzz/replay_main.cc stands in for libFuzzer, which
# tests/fuzz/run_fuzzers.sh uses; it seeds its corpus with them too).
function(selp_add_fuzz_replay kind fuzzer)
  cmake_parse_arguments(ARG "" "" "LIBS;INCLUDES" ${ARGN})
  add_executable(${fuzzer}_replay fuzz/replay_main.cc fuzz/${fuzzer}.cc)
  target_link_libraries(${fuzzer}_replay PRIVATE selp_options ${ARG_LIBS})
  target_include_directories(${fuzzer}_replay PRIVATE ${ARG_INCLUDES})
  add_test(NAME fuzz.replay.${kind}
    COMMAND ${fuzzer}_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${kind})
  set_tests_properties(fuzz.replay.${kind} PROPERTIES TIMEOUT 120)
endfunction()
selp_add_fuzz_replay(json json_request_fuzzer
  LIBS selp::common nlohmann_json::nlohmann_json)
selp_add_fuzz_replay(ltl ltl_parser_fuzzer LIBS selp::ltl)
selp_add_fuzz_replay(http http_head_fuzzer
  LIBS selp::server_lib INCLUDES ${PROJECT_SOURCE_DIR}/server/src)

# Hostile clients against a real selpd (slow clients, framing, budgets,
# overload, shutdown): tests/server/hostile_test.py, about a minute.
add_test(NAME server.hostile
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/server/hostile_test.py
          $<TARGET_FILE:selpd>)
set_tests_properties(server.hostile PROPERTIES TIMEOUT 240)
