// `selp ltl ...`: parse, equiv, dfa, vote.
#pragma once

#include <CLI/CLI.hpp>

namespace selp::cli {

/// Adds the `ltl` subcommand tree to `app`; `exit_code` receives the result
/// of whichever command runs.
void AddLtlCommands(CLI::App& app, int& exit_code);

}  // namespace selp::cli
