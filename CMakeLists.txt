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
add_subdirectory(server)
add_subdirectory(client)
# The evaluation harness library (bench/eval) is part of the `selp` tool, so
# it is built whether or not the benchmarks are.
add_subdirectory(bench/eval)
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
