// The LTL tableau behind buchi.h: states are sets of obligations (NNF
// subformulas), successors come from expanding their conjunction into terms
// (cube, next obligations, postponed eventualities). Built on the fly and
// shared by the emptiness checks. Private to automata/.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "selp/automata/buchi.h"
#include "selp/ltl/formula.h"

#include "gba_emptiness.h"

namespace selp::automata::internal {

/// Thread safety: not thread-safe (grows as it is queried); one per
/// computation, so there is no shared mutable state between requests.
class Tableau {
 public:
  /// A tableau able to translate each of `formulas` and their negations.
  /// Fails with automata.budget_exceeded beyond 64 propositions.
  static Result<std::unique_ptr<Tableau>> Create(
      const std::vector<ltl::Formula>& formulas, const Budget& budget);

  Tableau(const Tableau&) = delete;
  Tableau& operator=(const Tableau&) = delete;

  /// The state whose obligations are the conjunction of formulas[i] (or its
  /// negation when the flag is set) over the given pairs.
  Result<std::uint32_t> Conjunction(
      const std::vector<std::pair<std::size_t, bool>>& conjuncts);

  /// The transitions of `s`, computed on first call. The span stays valid
  /// for the tableau's lifetime.
  Result<std::span<const GbaEdge>> Successors(std::uint32_t s);
  /// The transitions of `s` if already computed, else empty.
  std::span<const GbaEdge> Known(std::uint32_t s) const;

  const MarkSets& marks() const { return marks_; }
  const std::vector<std::string>& props() const { return props_; }
  std::size_t num_states() const { return states_.size(); }
  /// The obligations of `s` in Spot syntax ("1" when none).
  std::string StateName(std::uint32_t s);

 private:
  struct Term {
    Cube cube;
    std::vector<std::uint32_t> next;      // sorted obligation ids
    std::vector<std::uint32_t> promises;  // sorted mark numbers
  };
  using Terms = std::vector<Term>;
  struct VecHash {
    std::size_t operator()(const std::vector<std::uint32_t>& v) const;
  };

  explicit Tableau(const Budget& budget);

  // The expansion of obligation `f` (memoised; iterative over f's DAG).
  Result<const Terms*> Expand(ltl::Formula f);
  Result<Terms> ExpandNode(ltl::Formula f);
  Result<Terms> Product(const Terms& a, const Terms& b);
  Result<void> Simplify(Terms& terms);
  // Adds f (its conjuncts, if an `&`) to the sorted obligation set `next`.
  void AddObligation(ltl::Formula f, std::vector<std::uint32_t>& next) const;
  // Drops obligations implied by others of the same set (G x implies x;
  // x implies F x, y U x and y W x): same conjunction, fewer states.
  void Reduce(std::vector<std::uint32_t>& obligations) const;
  Result<std::uint32_t> Intern(std::vector<std::uint32_t> obligations);
  Result<void> Charge(const Terms& terms);

  Budget budget_;
  StopPoller poller_;
  ltl::FormulaFactory factory_;
  std::vector<std::string> props_;
  std::vector<ltl::Formula> pos_,
      neg_;                          // NNF of each input formula / its negation
  std::vector<ltl::Formula> by_id_;  // NNF nodes by Formula::id()
  std::vector<std::int32_t> bit_;    // atom id -> proposition bit
  std::vector<std::int32_t> mark_;   // eventuality id -> mark number
  std::vector<Terms> expansion_;     // by id, valid where expanded_
  std::vector<bool> expanded_;
  std::size_t stored_terms_{0};
  MarkSets marks_;
  std::vector<std::vector<std::uint32_t>> states_;
  std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, VecHash>
      state_of_;
  std::vector<std::vector<GbaEdge>> edges_;
  std::vector<bool> done_;
};

}  // namespace selp::automata::internal
