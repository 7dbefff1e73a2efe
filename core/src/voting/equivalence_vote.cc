#include "selp/voting/equivalence_vote.h"

#include <algorithm>
#include <unordered_map>

#include "selp/automata/buchi.h"
#include "selp/automata/equivalence.h"
#include "selp/ltl/printer.h"

namespace selp::voting {

Result<Semantics> ParseSemantics(std::string_view name) {
  if (name == "ltlf") return Semantics::kLtlf;
  if (name == "ltl") return Semantics::kLtl;
  return MakeError(ErrorCode::kInvalidArgument, "voting.unknown_semantics",
                   "unknown semantics '" + std::string(name) +
                       "' (expected \"ltlf\" or \"ltl\")");
}

namespace {

// Under LTL semantics: the key of the first group whose representative is
// equivalent to `f` (groups are keyed by their index), or a fresh key.
Result<std::string> LtlGroupKey(ltl::Formula f,
                                const std::vector<VoteGroup>& groups,
                                const automata::Budget& budget) {
  for (std::size_t g = 0; g < groups.size(); ++g) {
    auto same =
        automata::CheckLtlEquivalence(f, groups[g].representative, budget);
    if (!same) return Unexpected(same.error());
    if (same->equivalent) return std::to_string(g);
  }
  return std::to_string(groups.size());
}

}  // namespace

Result<VoteResult> EquivalenceVote(ltl::FormulaFactory& factory,
                                   std::span<const std::string> candidates,
                                   const VoteOptions& options) {
  if (candidates.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "voting.no_candidates",
                     "there are no candidates to vote over");
  }
  VoteResult result;
  const bool ltl = options.semantics == Semantics::kLtl;
  // The group of each interned formula, so duplicates cost nothing. LTLf
  // groups by canonical key (one automaton build per distinct formula);
  // infinite-trace LTL has no canonical automaton, so a new formula is
  // compared with each group's representative (Büchi equivalence).
  std::unordered_map<ltl::Formula, std::string> key_of;
  std::unordered_map<std::string, std::size_t> group_of;
  std::size_t parsed = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    auto formula = ltl::ParseFormula(factory, candidates[i], options.parse);
    if (!formula) {
      result.syntax_errors.push_back({i, candidates[i], formula.error()});
      continue;
    }
    auto cached = key_of.find(*formula);
    if (cached == key_of.end()) {
      auto key = ltl ? LtlGroupKey(*formula, result.votes, options.budget)
                     : automata::CanonicalKey(*formula, options.budget);
      if (!key) {
        if (key.error().code == ErrorCode::kDeadlineExceeded ||
            key.error().code == ErrorCode::kCancelled) {
          return Unexpected(key.error());
        }
        result.syntax_errors.push_back({i, candidates[i], key.error()});
        continue;
      }
      ++result.automaton_builds;
      cached = key_of.emplace(*formula, std::move(*key)).first;
    }
    ++parsed;
    auto [slot, inserted] =
        group_of.try_emplace(cached->second, result.votes.size());
    if (inserted) {
      result.votes.push_back({ltl::ToString(*formula), *formula, 0, {}, {}});
    }
    VoteGroup& group = result.votes[slot->second];
    ++group.count;
    group.indices.push_back(i);
    const std::string printed = ltl::ToString(*formula);
    if (std::find(group.members.begin(), group.members.end(), printed) ==
        group.members.end()) {
      group.members.push_back(printed);
    }
  }
  if (parsed == 0) {
    std::vector<Violation> violations;
    for (const RejectedCandidate& r : result.syntax_errors) {
      violations.push_back(
          {"/candidates/" + std::to_string(r.index), r.error.message,
           r.error.violations.empty() ? std::nullopt
                                      : r.error.violations.front().span});
    }
    return MakeError(ErrorCode::kInvalidArgument, "voting.no_valid_candidates",
                     "none of the " + std::to_string(candidates.size()) +
                         " candidates is a usable formula",
                     std::move(violations));
  }
  // Largest first; groups were made in order of their first member, so a
  // stable sort keeps the earliest first among equals.
  std::stable_sort(
      result.votes.begin(), result.votes.end(),
      [](const VoteGroup& a, const VoteGroup& b) { return a.count > b.count; });
  result.confidence = static_cast<double>(result.votes.front().count) /
                      static_cast<double>(parsed);
  return result;
}

}  // namespace selp::voting
