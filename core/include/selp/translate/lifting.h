/// @file
/// Lifting: the landmarks of an environment (or of a list of propositions)
/// are found in a natural-language command by the grounder (grounding.h)
/// and replaced by placeholders a, b, c, ...; a formula over the
/// placeholders is grounded back to the landmarks' ids. Depends on common/,
/// ltl/ and domain/ only.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "selp/common/error.h"
#include "selp/domain/environment.h"
#include "selp/ltl/formula.h"
#include "selp/translate/grounding.h"

namespace selp::translate {

/// The landmark `id` named by its words (`_` read as a space) and by
/// `names` (any case and punctuation).
Landmark MakeLandmark(const std::string& id,
                      std::span<const std::string> names = {});

/// The landmarks of `env` (rooms, blocks, boxes and plug-in domains'
/// entities): each id, its aliases and names, and for tabletop blocks
/// "<colour> block" when that colour is unique.
std::vector<Landmark> LandmarksFromEnvironment(const domain::Environment& env);

/// Landmarks from bare proposition ids (the request's `props`).
std::vector<Landmark> LandmarksFromProps(std::span<const std::string> props);

struct LiftedCommand {
  /// The normalised command with every landmark replaced by a placeholder.
  std::string text;
  /// Placeholders in order of first appearance, paired with landmark ids.
  std::vector<std::pair<std::string, std::string>> mapping;
  /// The mentions, in command order.
  std::vector<Grounding> groundings;

  /// The placeholders alone, in the same order.
  [[nodiscard]] std::vector<std::string> placeholders() const;
};

/// The i-th placeholder: a, b, c, d, h, j, k, ... (e, f, g and i are skipped,
/// as in Lang2LTL, because they read as operators in prefix notation); past
/// the alphabet, p26, p27, ...
std::string PlaceholderName(std::size_t i);

/// Lower-cases `text`, drops apostrophes, turns other punctuation and `_`
/// into spaces and splits it into words.
std::vector<std::string> NormalizeWords(std::string_view text);

/// Replaces the landmark mentions of `text` (GroundMentions) by
/// placeholders, dropping an article right before a mention; the same
/// landmark always gets the same placeholder. Fails with the grounder's
/// translate.ambiguous_landmark / translate.unmatched_landmark. Thread
/// safety: safe to call concurrently.
[[nodiscard]] Result<LiftedCommand> LiftGrounded(
    std::string_view text, std::span<const Landmark> landmarks);

/// LiftGrounded without the errors: an ambiguous mention takes its best
/// landmark and an unmatched one stays as words (for tools that want a
/// best effort; the services use LiftGrounded).
LiftedCommand Lift(std::string_view text, std::span<const Landmark> landmarks);

/// Renames the placeholders of `lifted` to their landmark ids (atoms not in
/// `mapping` are kept).
ltl::Formula Ground(
    ltl::FormulaFactory& factory, ltl::Formula lifted,
    std::span<const std::pair<std::string, std::string>> mapping);

}  // namespace selp::translate
