# A project outside the selp tree that uses the installed client, as an
# application would: find_package(selp-client) and link selp::client.
# Built by tests/client/install_test.sh against a temporary install prefix.
cmake_minimum_required(VERSION 3.25)
project(selp_client_consumer LANGUAGES CXX)

find_package(selp-client 0.1 REQUIRED)

add_executable(consumer main.cc)
target_compile_features(consumer PRIVATE cxx_std_20)
target_link_libraries(consumer PRIVATE selp::client)
