/// @file
/// Grounding: finds the referring expressions of a command that name
/// landmarks and matches each to one landmark by its names (the id's words,
/// aliases and names given by the user). Words are compared after
/// normalisation (case, punctuation, possessives, plurals and other
/// morphology, British / American spelling, number words and ordinals as
/// digits, "&" as "and"), as WordNet synonyms, as compounds written apart or
/// together ("Gold Leaf" / goldleaf), as initials ("CPCC") and as a category
/// word ("the bakery"). A mention's score is the rarity-weighted (IDF over
/// the landmarks' names) share of a name it covers, lowered by extra words.
/// Non-overlapping mentions are chosen greedily, best score (then longest)
/// first. Depends on common/ only; WordNet (Debian's libwordnet) is used
/// through a private, mutex-guarded lexicon.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "selp/common/error.h"

namespace selp::translate {

/// One landmark: its proposition id and the phrases that name it.
struct Landmark {
  std::string id;
  /// Lower-case phrases, words separated by single spaces.
  std::vector<std::string> phrases;
};

/// One word of a command as the grounder reads it.
struct Token {
  /// Lower case, apostrophes dropped; "&" is read as "and".
  std::string word;
  /// Byte range in the command.
  Span span;
  /// Written with an upper-case first letter / in capitals ("CPCC").
  bool capitalised{false};
  bool all_caps{false};
  /// Written with "'s" or "s'" ("Marlow's").
  bool possessive{false};
  /// First word of the command or of a sentence in it.
  bool sentence_start{false};
  /// A comma, semicolon, colon, double quote or sentence end stands between
  /// this word and the previous one: no mention spans it (names keep "-",
  /// "/", "@", "(...)" and an abbreviation's ".").
  bool break_before{false};
  /// The break is a colon (what follows may restate what came before).
  bool colon_before{false};
};

/// The words of `text`, split like NormalizeWords (lifting.h) but with
/// positions and the spelling facts the grounder uses.
std::vector<Token> Tokenize(std::string_view text);

/// One landmark mention found in a command.
struct Grounding {
  /// The mention as written in the command.
  std::string text;
  /// The landmark's id.
  std::string prop;
  /// How well the mention matches the landmark's best name, in [0, 1].
  double score{0};
  /// Token range [first, end) of the mention (see Tokenize).
  std::size_t first{0};
  std::size_t end{0};
  /// A collective mention ("both kitchens", "all three rooms", "any
  /// kitchen") names every landmark it matches about equally: one grounding
  /// per landmark, all with the mention's span. `any` when it names one of
  /// them, whichever ("any kitchen", "either kitchen").
  bool any{false};
};

struct GroundingOptions {
  /// Strict: ambiguous and unmatched mentions are errors. Otherwise an
  /// ambiguous mention takes its best landmark and an unmatched one is left
  /// as words.
  bool strict{true};
};

/// Lowest score a mention needs to be grounded.
inline constexpr double kMinGroundingScore = 0.3;
/// A runner-up landmark scoring at least this fraction of the best makes a
/// mention ambiguous.
inline constexpr double kAmbiguityRatio = 0.9;

/// The mentions of the command `text` (tokens from Tokenize(text)), in
/// command order. Errors (kInvalidArgument, violations at /text with the
/// mention's byte span):
/// - translate.ambiguous_landmark: a mention matches two landmarks about
///   equally; the detail and one violation per candidate give each
///   candidate's id and score.
/// - translate.unmatched_landmark: a landmark-like referring expression (a
///   capitalised name, "the X" or a motion verb's or preposition's object
///   where X is a place noun or a word WordNet does not know) that no
///   landmark matches well enough.
/// Thread safety: safe to call concurrently.
[[nodiscard]] Result<std::vector<Grounding>> GroundMentions(
    std::string_view text, std::span<const Token> tokens,
    std::span<const Landmark> landmarks, const GroundingOptions& options = {});

}  // namespace selp::translate
