// `selp eval` (run a dataset through the planners, in-process or against
// selpd) and `selp eval merge` (combine shard reports); docs/eval.md.
#pragma once

#include <CLI/CLI.hpp>

namespace selp::cli {

void AddEvalCommand(CLI::App& app, int& exit_code);

}  // namespace selp::cli
