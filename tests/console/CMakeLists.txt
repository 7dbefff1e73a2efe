find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)

# The web console in headless Chromium (Debian's chromium; skipped with a
# message when it is absent). Screenshots go to this build directory.
add_test(NAME console.browser
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/console_browser_test.py
          --selpd $<TARGET_FILE:selpd> --out-dir ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(console.browser PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)

# The Python client (clients/python) against a real selpd and a stub.
add_test(NAME clients.python
  COMMAND ${CMAKE_COMMAND} -E env SELPD=$<TARGET_FILE:selpd>
          ${Python3_EXECUTABLE} -m unittest discover -v
          -s ${PROJECT_SOURCE_DIR}/clients/python/tests)
set_tests_properties(clients.python PROPERTIES TIMEOUT 300)

# Automaton pictures (core/src/draw) through `selp ltl dfa --format svg`:
# well-formed SVG with one node per state and one edge per state pair.
add_test(NAME console.automaton_svg
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/automaton_svg_test.py
          --selp $<TARGET_FILE:selp>)
set_tests_properties(console.automaton_svg PROPERTIES TIMEOUT 120)
