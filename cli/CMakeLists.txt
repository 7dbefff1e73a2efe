# The `selp` command-line tool: every operation in-process, one request per
# invocation or one JSON body per stdin line with --jsonl; with --server URL
# the same bodies go to selpd through selp::client.
add_executable(selp
  main.cc
  jsonl.cc
  ltl_commands.cc
  simulate_command.cc
  plan_commands.cc
  translate_command.cc
  backends_option.cc
  remote.cc
  dataset_command.cc
  eval_command.cc
  translator_commands.cc
)
target_include_directories(selp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(selp PRIVATE selp::service selp::sim selp::client selp::eval
                           selp::backends
                           CLI11::CLI11)
