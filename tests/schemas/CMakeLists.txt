# The HTTP contract (contract_test.py): schemas/ against data/examples/ and a
# real selpd on 127.0.0.1. Needs python3 with python3-jsonschema
# (scripts/packages.txt).
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)
add_test(NAME schemas.contract
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/contract_test.py
          --selpd $<TARGET_FILE:selpd> --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(schemas.contract PROPERTIES TIMEOUT 300)
