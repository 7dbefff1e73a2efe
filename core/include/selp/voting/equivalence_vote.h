/// @file
/// Equivalence voting (SELP's first idea): group candidate formulas by
/// logical equivalence and elect the largest group. Candidates are grouped
/// by canonical automaton keys, so n candidates cost at most one automaton
/// build per distinct formula, not n^2 equivalence checks.
/// Depends on ltl/ and automata/.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "selp/automata/dfa.h"
#include "selp/common/error.h"
#include "selp/ltl/formula.h"
#include "selp/ltl/parser.h"

namespace selp::voting {

enum class Semantics { kLtlf, kLtl };

/// "ltlf" / "ltl" -> Semantics; an error with reason voting.unknown_semantics
/// otherwise.
[[nodiscard]] Result<Semantics> ParseSemantics(std::string_view name);

struct VoteOptions {
  Semantics semantics{Semantics::kLtlf};
  ltl::ParseOptions parse{};
  automata::Budget budget{};
};

/// One equivalence class of candidates.
struct VoteGroup {
  /// The group's formula: its earliest member, printed in Spot syntax.
  std::string formula;
  ltl::Formula representative;
  /// How many candidates fell into the group.
  std::size_t count{0};
  /// The distinct formulas of the group, printed, in order of appearance.
  std::vector<std::string> members;
  /// Indices of the group's candidates in the input.
  std::vector<std::size_t> indices;
};

/// A candidate that could not take part (syntax error, automaton budget).
struct RejectedCandidate {
  std::size_t index{0};
  std::string candidate;
  Error error;
};

struct VoteResult {
  /// Groups, largest first; ties go to the group whose first member came
  /// first in the input (so the order of equal-sized groups is stable).
  std::vector<VoteGroup> votes;
  /// votes[0].count / number of candidates that parsed.
  double confidence{0};
  std::vector<RejectedCandidate> syntax_errors;
  /// Distinct formulas translated to automata.
  std::size_t automaton_builds{0};
};

/// Votes over `candidates`. Fails with voting.no_candidates when the list is
/// empty and voting.no_valid_candidates when none of them is usable (the
/// error lists each candidate's problem).
/// Thread safety: uses `factory` (thread-safe); otherwise no shared state.
[[nodiscard]] Result<VoteResult> EquivalenceVote(
    ltl::FormulaFactory& factory, std::span<const std::string> candidates,
    const VoteOptions& options = {});

}  // namespace selp::voting
