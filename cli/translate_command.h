// `selp translate`: natural language -> LTL (the /translate body).
#pragma once

#include <CLI/CLI.hpp>

namespace selp::cli {

/// Adds the `translate` subcommand to `app`; `exit_code` receives its result.
void AddTranslateCommand(CLI::App& app, int& exit_code);

}  // namespace selp::cli
