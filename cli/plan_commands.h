// `selp plan`, `selp check` and `selp train planner`.
#pragma once

#include <CLI/CLI.hpp>

namespace selp::cli {

void AddPlanCommands(CLI::App& app, int& exit_code);

}  // namespace selp::cli
