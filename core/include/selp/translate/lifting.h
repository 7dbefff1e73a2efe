/// @file
/// Lifting and grounding: the landmarks of an environment (or a
/// plain list of propositions) are found in a natural-language command and
/// replaced by placeholders a, b, c, ...; a formula over the placeholders is
/// grounded back to the landmarks' ids. Depends on common/, ltl/ and
/// domain/ only.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "selp/common/error.h"
#include "selp/domain/environment.h"
#include "selp/ltl/formula.h"

namespace selp::translate {

/// One landmark: its proposition id and the phrases that name it.
struct Landmark {
  std::string id;
  /// Lower-case phrases, words separated by single spaces.
  std::vector<std::string> phrases;
};

/// The landmarks of `env`: each id with `_` read as a space, its aliases,
/// and for tabletop blocks "<colour> block" when that colour is unique.
std::vector<Landmark> LandmarksFromEnvironment(const domain::Environment& env);

/// Landmarks from bare proposition ids (the request's `props`).
std::vector<Landmark> LandmarksFromProps(std::span<const std::string> props);

struct LiftedCommand {
  /// The normalised command with every landmark replaced by a placeholder.
  std::string text;
  /// Placeholders in order of first appearance, paired with landmark ids.
  std::vector<std::pair<std::string, std::string>> mapping;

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

/// Replaces landmark mentions in `text` by placeholders: case-insensitive,
/// ignoring punctuation, with a leading article ("the", "a", "an") dropped
/// and a plural "s"/"es" on a phrase's last word accepted (for words of three
/// letters or more). At each position the longest matching phrase wins; the
/// same landmark always gets the same placeholder. Thread safety: a pure
/// function.
LiftedCommand Lift(std::string_view text, std::span<const Landmark> landmarks);

/// Renames the placeholders of `lifted` to their landmark ids (atoms not in
/// `mapping` are kept).
ltl::Formula Ground(
    ltl::FormulaFactory& factory, ltl::Formula lifted,
    std::span<const std::pair<std::string, std::string>> mapping);

}  // namespace selp::translate
