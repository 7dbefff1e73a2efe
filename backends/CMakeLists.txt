# libselp_backends (selp::backends): ModelBackend implementations that talk
# HTTP to model servers (llama.cpp's native API, OpenAI-compatible servers).
# Only backends/src/*.cc include <httplib.h>; httplib's compile definitions
# (OpenSSL/zlib/brotli) come from its pkg-config file, so https works through
# OpenSSL.

find_package(OpenSSL 3 REQUIRED)

add_library(selp_backends STATIC
  src/backend_config.cc
  src/http_transport.cc
  src/llamacpp_backend.cc
  src/openai_backend.cc
)
add_library(selp::backends ALIAS selp_backends)
target_include_directories(selp_backends
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(selp_backends
  PUBLIC selp::plan
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::HTTPLIB OpenSSL::SSL
          OpenSSL::Crypto Threads::Threads $<BUILD_INTERFACE:selp_options>)
