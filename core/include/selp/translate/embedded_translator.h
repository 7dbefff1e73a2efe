/// @file
/// The embedded translator over LIFTED commands (landmarks already replaced
/// by placeholders, see lifting.h). Two readers propose formulas: a pattern
/// grammar of the Lang2LTL mission patterns (visit, sequenced / ordered /
/// strictly ordered visit, patrolling, global / past / future avoidance,
/// upper / lower / exact restricted avoidance, delayed / prompt reaction,
/// bound delay, wait) and a compositional reader that splits the command
/// into clauses, gives each a meaning and composes them by their
/// connectives (docs/translate.md). The learned scorer
/// (translator_scorer.h) ranks their union into a scored n-best list in
/// Spot syntax. Sampling from the list is seeded and deterministic.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "selp/common/error.h"
#include "selp/translate/translator_scorer.h"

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

/// Reads a lifted command. `placeholders` are the words of `lifted_text`
/// that stand for landmarks or propositions; every formula names only
/// those. Scores are the scorer's log-linear scores with `weights` (the
/// shipped ones by default). Fails with translate.no_translation (code
/// kInvalidArgument) when the command names no placeholder or neither
/// reader reads it; it never falls back to a default formula.
/// Thread safety: a pure function.
[[nodiscard]] Result<std::vector<Candidate>> TranslateLifted(
    std::string_view lifted_text, std::span<const std::string> placeholders);
[[nodiscard]] Result<std::vector<Candidate>> TranslateLifted(
    std::string_view lifted_text, std::span<const std::string> placeholders,
    const TranslatorWeights& weights);

/// Draws `n` indices from `candidates` with probabilities proportional to
/// exp(score / temperature) (temperature 0: always the best), using a
/// SplitMix64 stream seeded by `seed`, so the same inputs give the same
/// draws on every platform. @pre `candidates` is not empty.
std::vector<std::size_t> SampleCandidates(std::span<const Candidate> candidates,
                                          std::size_t n, double temperature,
                                          std::uint64_t seed);

}  // namespace selp::translate
