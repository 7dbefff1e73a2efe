/// @file
/// The embedded translator's learned scorer: a log-linear model that ranks
/// the candidate formulas of a command (the union of the pattern grammar's
/// and the compositional reader's readings) from named features of the
/// command and the formula together (cue words x operator structure,
/// clause count vs conjunct count, placeholder order, the readers' own
/// scores and pattern ids). Trained by `selp train translator` on
/// {lifted command, lifted ground truth} pairs; the shipped weights
/// (data/translator_weights.json) are compiled in.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "selp/common/error.h"

namespace selp::translate {

/// Sparse named features of one candidate.
using Features = std::vector<std::pair<std::string, double>>;

struct TranslatorWeights {
  /// Feature name -> weight; features without a weight count 0.
  std::map<std::string, double, std::less<>> weights;
  std::string description;

  [[nodiscard]] double Score(const Features& f) const;
  /// Before training: the readers' own scores, the grammar preferred.
  static TranslatorWeights Untrained();
};

/// The weights shipped in data/translator_weights.json (compiled in).
const TranslatorWeights& ShippedTranslatorWeights();

/// The weights file: {"description": "...", "features": [names],
/// "weights": [numbers]} (names sorted).
[[nodiscard]] Result<TranslatorWeights> ParseTranslatorWeights(
    std::string_view json);
std::string TranslatorWeightsToJson(const TranslatorWeights& weights);

/// One candidate before scoring.
struct PooledCandidate {
  std::string formula;
  std::string pattern;
  Features features;
};

/// Every reading of a lifted command from both readers, deduplicated by
/// formula text, with features. Fails with translate.no_translation when
/// the command names no placeholder or neither reader reads it.
[[nodiscard]] Result<std::vector<PooledCandidate>> PoolCandidates(
    std::string_view lifted_text, std::span<const std::string> placeholders);

/// A training pair: a lifted command and its lifted ground truth.
struct TranslatorExample {
  std::string lifted_text;
  std::vector<std::string> placeholders;
  std::string truth;
  /// How much the example counts: a small written set covering what the
  /// large corpora lack is weighted up.
  double weight{1};
};

struct TranslatorTrainingOptions {
  /// Seeds the order of the examples in each pass.
  std::uint64_t seed{1};
  int epochs{60};
  double learning_rate{0.05};
  double l2{1e-3};
};

struct TranslatorTrainingReport {
  TranslatorWeights weights;
  int examples{0};
  /// Examples with at least one correct candidate (the others teach
  /// nothing to a ranker).
  int reachable{0};
  /// Top-ranked candidate correct, untrained and trained weights.
  int top1_untrained{0};
  int top1_trained{0};
};

/// Labels each example's candidates by LTLf equivalence with the truth and
/// fits the weights by stochastic gradient ascent on the likelihood of the
/// correct candidates (softmax over the pool) with an L2 penalty.
/// Deterministic: the same examples and options give bit-identical weights.
[[nodiscard]] Result<TranslatorTrainingReport> TrainTranslatorScorer(
    std::span<const TranslatorExample> examples,
    const TranslatorTrainingOptions& options);

}  // namespace selp::translate
