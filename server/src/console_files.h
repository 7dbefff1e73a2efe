// The web console's files, compiled in by cmake/SelpEmbedConsole.cmake.
#pragma once

#include <string_view>
#include <vector>

namespace selp::server::internal {

struct ConsoleFile {
  std::string_view path;        // URL path, e.g. "/console/console.js"
  std::string_view media_type;  // e.g. "text/javascript"; all UTF-8
  std::string_view body;
};

const std::vector<ConsoleFile>& ConsoleFiles();

}  // namespace selp::server::internal
