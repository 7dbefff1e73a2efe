/// @file
/// A planning problem: an environment's actions as a one-hot alphabet, the
/// domain's rules (domain::Domain; drone: rooms may be revisited but not twice
/// in a row; tabletop: each block moves at most once), the specification's
/// automaton, and liveness *given the domain*: from automaton state q and
/// domain state d, can some domain-feasible continuation still reach
/// acceptance?
///
/// The automaton is a ProductAutomaton: either one component, the whole
/// minimal DFA ("full"), or one minimal DFA per top-level conjunct stepped
/// together ("on_the_fly"), chosen when the full DFA could be large (its
/// size is at most the product of the conjuncts' sizes, which doubles with
/// each `F room`). Liveness is the same exact question either way: a
/// goal-directed depth-first search over (automaton state, domain state)
/// with memoised live and dead pairs, bounded by the budget and its stop
/// token. Depends on automata/ and domain/.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "selp/automata/dfa.h"
#include "selp/automata/dfa_cache.h"
#include "selp/domain/domain.h"
#include "selp/domain/environment.h"
#include "selp/ltl/formula.h"
#include "selp/plan/product_automaton.h"

namespace selp::plan {

/// Packed by the environment's domain (domain::Domain): drone, the last
/// action + 1 (0 before the first step); tabletop, the bit mask of blocks
/// already moved, and the last block in the top byte.
using DomainState = domain::DomainState;

/// Estimated execution cost of `action` right after `previous` (-1 for the
/// first step), in 48 Hz control steps.
using StepCostFn = std::function<double(int previous, int action)>;

/// How the automaton is built: kAuto picks kFull when the product of the
/// conjuncts' sizes is at most kFullProductBound, else kOnTheFly.
enum class Construction { kAuto, kFull, kOnTheFly };
inline constexpr std::size_t kFullProductBound = 4096;

/// Thread safety: not thread-safe (liveness memo grows as it is queried).
class PlanningProblem {
 public:
  /// Builds the one-hot DFAs of `formula`'s top-level conjuncts over
  /// `env`'s actions (and the whole formula's, for kFull). Fails with
  /// planning.unknown_proposition if the formula mentions a proposition
  /// that is no action of the environment, or with the automaton's error.
  /// Automata come from `cache` when one is given (it must outlive the
  /// problem).
  [[nodiscard]] static Result<std::unique_ptr<PlanningProblem>> Create(
      const domain::Environment& env, ltl::Formula formula,
      const automata::Budget& budget, automata::DfaCache* cache = nullptr,
      Construction construction = Construction::kAuto);

  [[nodiscard]] const domain::Environment& env() const { return env_; }
  /// The environment's domain: its rules are the ones planned with.
  [[nodiscard]] const domain::Domain& domain() const { return domain_; }
  /// The automaton planners step (states grow as they are visited).
  [[nodiscard]] ProductAutomaton& automaton() { return *automaton_; }
  [[nodiscard]] const ProductAutomaton& automaton() const {
    return *automaton_;
  }
  /// kFull or kOnTheFly (never kAuto).
  [[nodiscard]] Construction construction() const { return construction_; }
  /// The whole minimal DFA (kFull), or null.
  [[nodiscard]] const automata::Dfa* full_dfa() const {
    return construction_ == Construction::kFull ? &automaton_->component(0)
                                                : nullptr;
  }
  [[nodiscard]] const std::vector<std::string>& actions() const {
    return actions_;
  }
  [[nodiscard]] std::size_t num_actions() const { return actions_.size(); }

  [[nodiscard]] DomainState InitialDomainState() const { return 0; }
  /// The last action taken in `d`, or -1.
  [[nodiscard]] int LastAction(DomainState d) const;
  /// Is `action` allowed by the domain's rules in state `d`?
  [[nodiscard]] bool Feasible(DomainState d, int action) const;
  [[nodiscard]] DomainState Next(DomainState d, int action) const;
  /// Feasible actions in `d`, in action order.
  [[nodiscard]] std::vector<int> FeasibleActions(DomainState d) const;

  /// False when (q, d) is dead by what is exact without a search: a dead
  /// component, or one that needs an action the domain rules out after `d`
  /// (Domain::RemainingActions). True says nothing.
  [[nodiscard]] bool MayFinish(automata::State q, DomainState d);
  /// Can an accepting state be reached from (q, d) by feasible actions
  /// (accepting q itself counts)? Memoised; bounded by the budget given at
  /// creation (planning.budget_exceeded).
  [[nodiscard]] Result<bool> LiveGivenDomain(automata::State q, DomainState d);
  /// Can an accepting state be reached from q by any letters, the domain's
  /// rules aside (the full DFA's IsLive)? Memoised and budgeted likewise.
  [[nodiscard]] Result<bool> Live(automata::State q);
  /// Some feasible continuation from (q, d) to acceptance, found by the
  /// goal-directed search (not the shortest), or nullopt when (q, d) is
  /// dead.
  [[nodiscard]] Result<std::optional<std::vector<int>>> Completion(
      automata::State q, DomainState d);

  /// The task's goals as read from the formula: the actions that occur
  /// positively in the top-level conjuncts that the plan so far does not
  /// satisfy yet (`F kitchen` until the kitchen is visited, `b` in
  /// `G(a -> F b)` while an `a` awaits its `b`). What a model is told to
  /// work towards; the mask, not this, keeps plans safe.
  [[nodiscard]] Result<std::vector<int>> PendingGoals(
      const std::vector<int>& plan);

  /// The order among pending goals that the formula asks for, as read from
  /// the shapes of its unsatisfied top-level conjuncts: (a, b) for
  /// `!b U a` and `F(a & F b)` while a has not been visited.
  [[nodiscard]] Result<std::vector<std::pair<int, int>>> PendingOrder(
      const std::vector<int>& plan);

  /// Number of (state, domain state) pairs the liveness search has met.
  [[nodiscard]] std::size_t liveness_pairs() const { return live_.size(); }

 private:
  PlanningProblem(const domain::Environment& env, const domain::Domain& domain,
                  ltl::Formula formula, automata::Budget budget,
                  automata::DfaCache* cache);

  using Pair = std::pair<automata::State, DomainState>;
  struct PairHash {
    std::size_t operator()(const Pair& p) const;
  };
  /// The part of a domain state that constrains the future
  /// (Domain::FutureKey): the last room (drone), the set of moved blocks
  /// (tabletop).
  [[nodiscard]] Pair Key(automata::State q, DomainState d) const;

  // The depth-first search behind LiveGivenDomain, Live and Completion
  // (`with_domain` false: every letter feasible, one domain state).
  [[nodiscard]] Result<bool> Search(automata::State q, DomainState d,
                                    bool with_domain, std::vector<int>* path);

  const domain::Environment& env_;
  const domain::Domain& domain_;
  ltl::Formula formula_;
  std::unique_ptr<ProductAutomaton> automaton_;
  Construction construction_{Construction::kFull};
  // A top-level conjunct: its DFA, the actions it names (at all, and
  // positively) and the order it asks for (before, after), or (-1, -1).
  struct Conjunct {
    std::shared_ptr<const automata::Dfa> dfa;
    std::vector<int> mentioned;
    std::vector<int> goals;
    std::pair<int, int> order;
  };
  [[nodiscard]] Result<void> BuildConjuncts(const automata::Alphabet& letters);
  [[nodiscard]] Result<std::vector<bool>> UnsatisfiedConjuncts(
      const std::vector<int>& plan);
  std::vector<Conjunct> conjuncts_;
  std::vector<std::string> actions_;
  automata::Budget budget_;
  automata::DfaCache* cache_;
  // Liveness memo: kLive, kDead, or the discovery stamp (> 1) of a pair a
  // search has met and not settled yet: above the search's first stamp it is
  // on that search's open stack, below it was left by an interrupted search
  // (a budget or a stop) and is new to later ones. Open addressing: the
  // searches look a pair up at every step.
  using Stamp = std::uint64_t;
  static constexpr Stamp kDead = 0, kLive = 1;
  class Memo {
   public:
    /// The value of `k`, inserted as `value` if absent; second: inserted.
    std::pair<Stamp*, bool> TryEmplace(const Pair& k, Stamp value);
    [[nodiscard]] std::size_t size() const { return size_; }

   private:
    struct Slot {
      Pair key;
      Stamp value;
      bool used{false};
    };
    std::vector<Slot> slots_ = std::vector<Slot>(1024);
    std::size_t size_{0};
  };
  Memo live_, live_free_;
  Stamp stamps_{kLive};
};

}  // namespace selp::plan
