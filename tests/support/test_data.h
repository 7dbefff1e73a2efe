// Helpers for tests: locating the source tree and the shared development
// data, reading JSONL files, running external tools with a time bound.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace selp::testing {

/// The project's source directory (SELP_SOURCE_DIR, set by ctest).
std::filesystem::path SourceDir();

/// The third-party data shipped with the tests (tests/data, README there).
std::filesystem::path DataDir();

/// The larger optional development corpora: the folder $SELP_SHARED_DATA
/// names, if it is set and exists. Tests that need them skip without it and
/// say so.
std::optional<std::filesystem::path> SharedDataDir();

/// Reads every non-empty line of a JSONL file.
std::vector<nlohmann::json> ReadJsonl(const std::filesystem::path& path);

struct CommandResult {
  int exit_code{-1};   // -1: could not run; 124: timed out
  std::string output;  // stdout
};

/// Runs `argv` with `input` on stdin, killing it after `timeout_s` seconds.
CommandResult RunCommand(const std::vector<std::string>& argv,
                         const std::string& input, double timeout_s);

/// True if `program` is found on PATH.
bool HaveProgram(const std::string& program);

}  // namespace selp::testing
