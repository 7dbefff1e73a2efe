// `selp dataset generate`: evaluation datasets as JSONL (docs/eval.md).
#pragma once

#include <CLI/CLI.hpp>

namespace selp::cli {

void AddDatasetCommand(CLI::App& app, int& exit_code);

}  // namespace selp::cli
