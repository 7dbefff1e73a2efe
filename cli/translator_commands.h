// `selp train translator` (fit the translator scorer on {utterance, ltl,
// props} corpora) and `selp eval translate` (accuracy with and without
// voting, by pattern and failure class, with cross-corpus splits);
// docs/translate.md.
#pragma once

#include <CLI/CLI.hpp>

namespace selp::cli {

/// Adds the two commands under the existing `train` and `eval` commands.
void AddTranslatorCommands(CLI::App& train, CLI::App& eval, int& exit_code);

}  // namespace selp::cli
