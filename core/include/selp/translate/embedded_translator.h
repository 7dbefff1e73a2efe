/// @file
/// The embedded translator: a hand-written pattern grammar of
/// robot-mission English over LIFTED commands (landmarks already replaced by
/// placeholders, see lifting.h). It recognises the Lang2LTL mission patterns
/// (visit, sequenced / ordered / strictly ordered visit, patrolling, global /
/// past / future avoidance, upper / lower / exact restricted avoidance,
/// delayed / prompt reaction, bound delay, wait) from their cue words and
/// the order of the placeholders, and returns a scored n-best list of
/// candidate formulas in Spot syntax. Sampling from the list is seeded and
/// deterministic. Depends on common/ only (formulas are produced as text).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "selp/common/error.h"

namespace selp::translate {

/// One reading of a command.
struct Candidate {
  /// Spot infix syntax over the placeholders.
  std::string formula;
  /// Unnormalised log-score; higher is better. The list is sorted by it.
  double score{0};
  /// The mission pattern the reading instantiates, e.g. "ordered_visit".
  std::string pattern;
};

/// Parses a lifted command. `placeholders` are the words of `lifted_text`
/// that stand for landmarks. Fails with translate.no_translation (code
/// kInvalidArgument) when the command names no placeholder or matches no
/// pattern; it never falls back to a default formula.
/// Thread safety: a pure function.
[[nodiscard]] Result<std::vector<Candidate>> TranslateLifted(
    std::string_view lifted_text, std::span<const std::string> placeholders);

/// Draws `n` indices from `candidates` with probabilities proportional to
/// exp(score / temperature) (temperature 0: always the best), using a
/// SplitMix64 stream seeded by `seed`, so the same inputs give the same
/// draws on every platform. @pre `candidates` is not empty.
std::vector<std::size_t> SampleCandidates(std::span<const Candidate> candidates,
                                          std::size_t n, double temperature,
                                          std::uint64_t seed);

}  // namespace selp::translate
