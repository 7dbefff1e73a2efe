# The dataset evaluation harness behind `selp dataset` and `selp eval`:
# dataset generation and reading, the concurrent runner over the HTTP API's
# JSON endpoints, metrics and report writing (docs/eval.md).
add_library(selp_eval STATIC
  dataset.cc
  runner.cc
  metrics.cc
  report.cc
  translation_eval.cc
)
add_library(selp::eval ALIAS selp_eval)
target_include_directories(selp_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(selp_eval PUBLIC selp::plan selp::service nlohmann_json::nlohmann_json
                                PRIVATE Threads::Threads)
