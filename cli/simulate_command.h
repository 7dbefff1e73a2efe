// `selp simulate`: runs /simulate bodies in-process (physics simulation of
// a plan, docs/simulation.md).
#pragma once

#include <CLI/CLI.hpp>

namespace selp::cli {

/// Adds `simulate` to `app`; `exit_code` receives its result.
void AddSimulateCommand(CLI::App& app, int& exit_code);

}  // namespace selp::cli
