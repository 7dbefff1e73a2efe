/// @file
/// Infinite-trace LTL (Spot's semantics: infinite words over 2^AP, `X` and
/// `N` both mean "at the next step"): translation to transition-based
/// generalised Büchi automata (TGBA), emptiness checks with accepting lassos
/// as witnesses, satisfiability, equivalence, and HOA v1 export.
///
/// The translation is a tableau in the style of Couvreur's (FM'99): a state
/// is a set of obligations (subformulas of the negation normal form), its
/// successors are the terms of the expansion of their conjunction (a cube of
/// literals, the obligations for the next step, the eventualities it
/// postpones), and there is one acceptance mark per eventuality (`F`, `U`,
/// `M`), carried by every transition that does not postpone it. Labels are
/// cubes over the formula's propositions, so the size does not depend on
/// 2^AP. Emptiness is Couvreur's on-the-fly SCC algorithm, run while the
/// automaton is built, so satisfiable formulas usually stop early.
///
/// Every construction obeys a Budget: more states than `max_states` fails
/// with automata.budget_exceeded, the stop token's deadline or cancellation
/// with automata.deadline_exceeded / automata.cancelled. No algorithm
/// recurses on the formula: any nesting depth is safe.
/// Depends on automata/dfa.h (Budget), automata/equivalence.h (Trace), ltl/.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "selp/automata/dfa.h"
#include "selp/automata/equivalence.h"
#include "selp/ltl/formula.h"

namespace selp::automata {

/// An ultimately periodic infinite word `prefix` · `cycle`^ω. Each step lists
/// the propositions true there (all others are false).
struct Lasso {
  Trace prefix;
  /// Non-empty.
  Trace cycle;
  friend bool operator==(const Lasso&, const Lasso&) = default;
};

/// Does `lasso` satisfy `f` (LTL semantics)? Evaluates the definition
/// directly (ltl::HoldsLtlOnLasso); shares nothing with the automata.
/// @throws std::exception if the cycle is empty.
bool EvaluateLasso(ltl::Formula f, const Lasso& lasso);

/// Spot-like text: `{a}; {}; cycle{{a, b}; {c}}`.
std::string LassoToString(const Lasso& lasso);

/// A conjunction of literals over an automaton's propositions: bit i of
/// `pos` (`neg`) means proposition i must be true (false). Never both.
struct Cube {
  std::uint64_t pos{0};
  std::uint64_t neg{0};
  friend bool operator==(const Cube&, const Cube&) = default;
};

/// A transition-based generalised Büchi automaton over 2^props. A run is
/// accepting iff it takes, infinitely often, a transition carrying each
/// mark 0..num_marks()-1 (with no marks, every infinite run accepts).
/// Thread safety: immutable after construction; safe to share.
class BuchiAutomaton {
 public:
  struct Edge {
    State dst{0};
    Cube label;
    /// Sorted mark numbers.
    std::vector<std::uint32_t> marks;
  };

  BuchiAutomaton() = default;
  BuchiAutomaton(std::vector<std::string> props, std::size_t num_marks,
                 std::vector<std::vector<Edge>> edges,
                 std::vector<std::string> state_names);

  /// At most 64, sorted; bit i of a Cube is props()[i].
  [[nodiscard]] const std::vector<std::string>& props() const { return props_; }
  [[nodiscard]] std::size_t num_states() const { return edges_.size(); }
  [[nodiscard]] State initial() const { return 0; }
  [[nodiscard]] std::size_t num_marks() const { return num_marks_; }
  [[nodiscard]] std::size_t num_edges() const;
  [[nodiscard]] const std::vector<Edge>& edges(State s) const {
    return edges_[s];
  }
  /// The obligations of state `s`, in Spot syntax ("1" when none).
  [[nodiscard]] const std::string& state_name(State s) const {
    return state_names_[s];
  }

 private:
  std::vector<std::string> props_;
  std::size_t num_marks_{0};
  std::vector<std::vector<Edge>> edges_;
  std::vector<std::string> state_names_;
};

/// The TGBA of `f` (all states reachable from the initial one). Marks are
/// numbered by the eventualities that some transition postpones; the other
/// eventualities would carry a mark on every transition and are dropped.
/// Fails with automata.budget_exceeded for more than 64 propositions.
[[nodiscard]] Result<BuchiAutomaton> LtlToBuchi(ltl::Formula f,
                                                const Budget& budget = {});

/// HOA v1 (readable by Spot's autfilt): transition-based acceptance
/// `Inf(0)&Inf(1)&...` (`generalized-Buchi n`; `Buchi` for one mark, `t` /
/// `all` for none), labels as Boolean expressions over AP indices, state
/// names = obligations. `name` goes on the `name:` line when non-empty.
std::string BuchiToHoa(const BuchiAutomaton& automaton,
                       const std::string& name = "");

/// Does the automaton accept the word `lasso`? (Emptiness of its product
/// with the lasso; for tests against EvaluateLasso.)
[[nodiscard]] Result<bool> BuchiAcceptsLasso(const BuchiAutomaton& automaton,
                                             const Lasso& lasso,
                                             const Budget& budget = {});

/// An accepting lasso of `automaton`, or nothing if its language is empty.
/// The prefix is a shortest path to the first accepting SCC found; the
/// cycle is built by breadth-first searches inside that SCC.
[[nodiscard]] Result<std::optional<Lasso>> FindAcceptingLasso(
    const BuchiAutomaton& automaton, const Budget& budget = {});

/// A word satisfying `f` (LTL semantics), or nothing if `f` is
/// unsatisfiable. The automaton is explored on the fly and only as far as
/// needed.
[[nodiscard]] Result<std::optional<Lasso>> LtlSatisfiable(
    ltl::Formula f, const Budget& budget = {});

struct LtlEquivalenceResult {
  bool equivalent{false};
  /// When not equivalent: a lasso satisfying exactly one of the formulas
  /// (checked with EvaluateLasso before it is returned).
  std::optional<Lasso> witness;
};

/// Same language of infinite words (what Spot's `are_equivalent` decides):
/// `a & !b` and then `!a & b` are checked for emptiness on the fly, sharing
/// one tableau (the budget's state limit applies to that tableau).
[[nodiscard]] Result<LtlEquivalenceResult> CheckLtlEquivalence(
    ltl::Formula a, ltl::Formula b, const Budget& budget = {});

}  // namespace selp::automata
