# The dataset evaluation harness behind `selp dataset` and `selp eval`:
# dataset generation and reading, the concurrent runner over the HTTP API's
# JSON endpoints, metrics and report writing (docs/eval.md).
add_library(selp_eval STATIC
  src/dataset.cc
  src/runner.cc
  src/metrics.cc
  src/report.cc
  src/translation_eval.cc
)
add_library(selp::eval ALIAS selp_eval)
target_include_directories(selp_eval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(selp_eval PUBLIC selp::plan selp::service nlohmann_json::nlohmann_json
                                PRIVATE Threads::Threads)
