cmake_minimum_required(VERSION 3.25)
project(selp VERSION 0.1.0 LANGUAGES CXX)

include(CMakeDependentOption)
include(GNUInstallDirs)

option(SELP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(SELP_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
cmake_dependent_option(SELP_BUILD_TESTS "Build the test suite" ON
                       "PROJECT_IS_TOP_LEVEL" OFF)
option(SELP_BUILD_BENCH "Build the benchmarks" ON)
option(SELP_BUILD_FUZZERS "Build the libFuzzer targets (clang; tests/fuzz)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Threads REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(tl-expected 1.0 REQUIRED)
find_package(spdlog 1.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
# Automaton pictures (core/src/draw): Graphviz's library with its dot layout
# and core (SVG) plugins linked in, rather than loaded through the
# installation's plugin config (no font lookups, no config file needed).
pkg_check_modules(GRAPHVIZ REQUIRED IMPORTED_TARGET libgvc libcgraph)
pkg_get_variable(GRAPHVIZ_LIBDIR libgvc libdir)
find_library(GRAPHVIZ_PLUGIN_DOT gvplugin_dot_layout REQUIRED
             PATHS ${GRAPHVIZ_LIBDIR}/graphviz NO_DEFAULT_PATH)
find_library(GRAPHVIZ_PLUGIN_CORE gvplugin_core REQUIRED
             PATHS ${GRAPHVIZ_LIBDIR}/graphviz NO_DEFAULT_PATH)
# WordNet (Debian's wordnet-dev; the data is wordnet-base) for grounding.
find_path(WORDNET_INCLUDE_DIR wn.h REQUIRED)
find_library(WORDNET_LIBRARY NAMES wordnet REQUIRED)
add_library(WordNet::WordNet UNKNOWN IMPORTED)
set_target_properties(WordNet::WordNet PROPERTIES
  IMPORTED_LOCATION "${WORDNET_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${WORDNET_INCLUDE_DIR}")

# Compile options shared by every target of the project.
add_library(selp_options INTERFACE)
target_compile_features(selp_options INTERFACE cxx_std_20)
target_compile_options(selp_options INTERFACE -Wall -Wextra -Wpedantic)
if(SELP_WARNINGS_AS_ERRORS)
  target_compile_options(selp_options INTERFACE -Werror)
endif()
if(SELP_SANITIZE)
  target_compile_options(selp_options INTERFACE -fsanitize=${SELP_SANITIZE}
                                                -fno-omit-frame-pointer
                                                -fno-sanitize-recover=all)
  target_link_options(selp_options INTERFACE -fsanitize=${SELP_SANITIZE})
endif()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(backends)
add_subdirectory(service)
add_subdirectory(eval)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(cli)

if(SELP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SELP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SELP_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
