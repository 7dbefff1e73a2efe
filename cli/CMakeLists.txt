# The `selp` command-line tool: every operation in-process, one request per
# invocation or one JSON body per stdin line with --jsonl.
add_executable(selp
  main.cc
  jsonl.cc
  ltl_commands.cc
  simulate_command.cc
  plan_commands.cc
)
target_include_directories(selp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(selp PRIVATE selp::service selp::sim CLI11::CLI11)
