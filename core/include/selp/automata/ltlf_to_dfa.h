/// @file
/// LTLf (finite, non-empty traces; `X` strong next, `N` weak next) to
/// minimal complete DFA, over any Alphabet. States of the on-the-fly
/// construction are formulas modulo propositional equivalence (BDDs over
/// the temporal subformulas); top-level conjunctions are translated per
/// conjunct and combined by minimised products. Every construction obeys a
/// Budget and fails with automata.budget_exceeded or the stop token's error.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "selp/automata/dfa.h"
#include "selp/ltl/formula.h"

namespace selp::automata {

/// The minimal complete DFA of `f` over `alphabet`. Propositions of `f`
/// missing from the alphabet are false at every step.
[[nodiscard]] Result<Dfa> LtlfToDfa(ltl::Formula f, const Alphabet& alphabet,
                                    const Budget& budget = {});

/// On-the-fly view: successors are computed on demand, so a planner never
/// builds more than it visits. States are numbered in discovery order.
/// Thread safety: not thread-safe (it grows as it is queried).
class LazyDfa {
 public:
  [[nodiscard]] static Result<std::unique_ptr<LazyDfa>> Create(
      ltl::Formula f, Alphabet alphabet, Budget budget = {});
  ~LazyDfa();

  [[nodiscard]] const Alphabet& alphabet() const;
  [[nodiscard]] State initial() const { return 0; }
  [[nodiscard]] bool IsAccepting(State s) const;
  /// The successor of `s` on letter index `letter`.
  [[nodiscard]] Result<State> Step(State s, std::size_t letter);
  /// True if an accepting state is reachable from `s` (memoised).
  [[nodiscard]] Result<bool> IsLive(State s);
  [[nodiscard]] std::size_t num_states() const;

 private:
  struct Impl;
  explicit LazyDfa(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace selp::automata
