# Benchmarks (Google Benchmark). Performance targets live here, never in
# unit tests. The MONA comparison needs the test support library (the
# oracle's MONA encoding), so benchmarks are built with the tests.
find_package(benchmark REQUIRED)

if(TARGET selp_test_support)
  add_executable(selp_bench_ltl ltl_bench.cc bench_tasks.cc)
  target_include_directories(selp_bench_ltl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(selp_bench_ltl PRIVATE selp::core selp_test_support
                                               benchmark::benchmark)
endif()

add_executable(selp_bench_draw draw_bench.cc bench_tasks.cc)
target_include_directories(selp_bench_draw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(selp_bench_draw PRIVATE selp::core selp::draw
                                              benchmark::benchmark)

add_executable(selp_bench_plan plan_bench.cc bench_tasks.cc)
target_link_libraries(selp_bench_plan PRIVATE selp::core benchmark::benchmark)

# Simulation benchmarks: real-time factors and ET distributions.
if(TARGET selp_sim)
  add_executable(selp_bench_sim sim_bench.cc)
  target_link_libraries(selp_bench_sim PRIVATE selp::sim benchmark::benchmark)
endif()

# Natural language -> LTL: the embedded translator with voting.
add_executable(selp_bench_translate translate_bench.cc)
target_link_libraries(selp_bench_translate PRIVATE selp::service
                                                   benchmark::benchmark)
