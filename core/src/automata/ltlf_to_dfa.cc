#include "selp/automata/ltlf_to_dfa.h"

#include <algorithm>
#include <deque>
#include <numeric>
#include <optional>
#include <span>
#include <unordered_map>

#include "selp/common/check.h"

#include "bdd.h"
#include "dfa_table.h"

namespace selp::automata {
namespace {

using internal::BddManager;
using internal::BddRef;
using internal::DfaTable;
using internal::IgnoresForeignLetters;
using internal::IndependentProductStates;
using internal::kBddFalse;
using internal::kBddTrue;
using internal::MinimizeTable;
using internal::ProductStaysMinimal;
using internal::ProductTable;
using ltl::Formula;
using ltl::Op;

constexpr State kUnknown = ~State{0};

// One step of an obligation on one letter. `next` must hold on the rest of
// the trace if there is a rest; `ends` says whether the obligation holds if
// the trace ends with this letter.
struct StepResult {
  BddRef next;
  bool ends;
};

// The progression machinery. A state is a pair (A, E): A is a Boolean
// function (BDD) over obligation variables (atoms and temporal subformulas,
// each meaning "holds from the current step on"), E says whether the trace
// read so far is accepted. The successor of (A, ·) on a letter replaces every
// variable of A by its one-step expansion (X f: the rest satisfies f; F f:
// f now, or the rest satisfies F f; ...).
class Progression {
 public:
  explicit Progression(const Alphabet& alphabet) : alphabet_(alphabet) {}

  BddManager& bdd() { return bdd_; }

  // The Boolean structure of `f` over obligation variables.
  BddRef Encode(Formula f) {
    if (auto it = encoded_.find(f); it != encoded_.end()) return it->second;
    BddRef r;
    switch (f.op()) {
      case Op::kTrue:
        r = kBddTrue;
        break;
      case Op::kFalse:
        r = kBddFalse;
        break;
      case Op::kNot:
        r = bdd_.Not(Encode(f.child(0)));
        break;
      case Op::kAnd:
        r = kBddTrue;
        for (Formula c : f.children()) r = bdd_.And(r, Encode(c));
        break;
      case Op::kOr:
        r = kBddFalse;
        for (Formula c : f.children()) r = bdd_.Or(r, Encode(c));
        break;
      case Op::kXor:
        r = bdd_.Xor(Encode(f.child(0)), Encode(f.child(1)));
        break;
      case Op::kEquiv:
        r = bdd_.Equiv(Encode(f.child(0)), Encode(f.child(1)));
        break;
      case Op::kImplies:
        r = bdd_.Or(bdd_.Not(Encode(f.child(0))), Encode(f.child(1)));
        break;
      default:
        r = bdd_.Var(VarOf(f));
        break;  // atoms and temporal nodes
    }
    encoded_.emplace(f, r);
    return r;
  }

  // Successor of state formula `a` on letter index `letter`.
  std::pair<BddRef, bool> Successor(BddRef a, std::size_t letter) {
    ++epoch_;
    if (memo_stamp_.size() < bdd_.num_nodes()) {
      memo_stamp_.resize(bdd_.num_nodes() * 2, 0);
      memo_value_.resize(bdd_.num_nodes() * 2, 0);
    }
    const BddRef next = Compose(a, letter);
    // E: evaluate `a` with every variable replaced by its `ends` value.
    BddRef node = a;
    while (!bdd_.IsTerminal(node)) {
      node = StepVar(bdd_.var(node), letter).ends ? bdd_.high(node)
                                                  : bdd_.low(node);
    }
    return {next, node == kBddTrue};
  }

 private:
  std::uint32_t VarOf(Formula f) {
    auto [it, inserted] =
        var_of_.try_emplace(f, static_cast<std::uint32_t>(vars_.size()));
    if (inserted) {
      vars_.push_back(f);
      prop_bit_.push_back(f.op() == Op::kAtom ? alphabet_.PropIndex(f.name())
                                              : -1);
    }
    return it->second;
  }

  bool Holds(std::uint32_t var, std::size_t letter) const {
    const int bit = prop_bit_[var];
    return bit >= 0 && ((alphabet_.letters()[letter] >> bit) & 1) != 0;
  }

  StepResult StepVar(std::uint32_t var, std::size_t letter) {
    const std::uint64_t key = (std::uint64_t{var} << 32) | letter;
    if (auto it = steps_.find(key); it != steps_.end()) return it->second;
    const StepResult r = ComputeStep(var, letter);
    steps_.emplace(key, r);
    return r;
  }

  StepResult ComputeStep(std::uint32_t var, std::size_t letter) {
    const Formula f = vars_[var];
    auto self = [&] { return bdd_.Var(var); };
    switch (f.op()) {
      case Op::kAtom: {
        const bool holds = Holds(var, letter);
        return {holds ? kBddTrue : kBddFalse, holds};
      }
      case Op::kNext:
        return {Encode(f.child(0)), false};
      case Op::kWeakNext:
        return {Encode(f.child(0)), true};
      case Op::kFinally: {
        const StepResult s = StepFormula(f.child(0), letter);
        return {bdd_.Or(s.next, self()), s.ends};
      }
      case Op::kGlobally: {
        const StepResult s = StepFormula(f.child(0), letter);
        return {bdd_.And(s.next, self()), s.ends};
      }
      case Op::kUntil:
      case Op::kWeakUntil: {
        // f U g = g | (f & X(f U g));  f W g = g | (f & N(f W g)).
        const StepResult l = StepFormula(f.child(0), letter);
        const StepResult r = StepFormula(f.child(1), letter);
        const bool weak = f.op() == Op::kWeakUntil;
        return {bdd_.Or(r.next, bdd_.And(l.next, self())),
                r.ends || (weak && l.ends)};
      }
      case Op::kRelease:
      case Op::kStrongRelease: {
        // f R g = g & (f | N(f R g));  f M g = g & (f | X(f M g)).
        const StepResult l = StepFormula(f.child(0), letter);
        const StepResult r = StepFormula(f.child(1), letter);
        const bool strong = f.op() == Op::kStrongRelease;
        return {bdd_.And(r.next, bdd_.Or(l.next, self())),
                r.ends && (!strong || l.ends)};
      }
      default:
        SELP_THROW_UNLESS(false, "not an obligation variable", OpName(f.op()));
    }
    return {kBddFalse, false};
  }

  // Steps the Boolean structure of `f`, componentwise on (next, ends).
  StepResult StepFormula(Formula f, std::size_t letter) {
    switch (f.op()) {
      case Op::kTrue:
        return {kBddTrue, true};
      case Op::kFalse:
        return {kBddFalse, false};
      case Op::kNot: {
        const StepResult s = StepFormula(f.child(0), letter);
        return {bdd_.Not(s.next), !s.ends};
      }
      case Op::kAnd:
      case Op::kOr: {
        const bool conj = f.op() == Op::kAnd;
        StepResult acc{conj ? kBddTrue : kBddFalse, conj};
        for (Formula c : f.children()) {
          const StepResult s = StepFormula(c, letter);
          acc.next =
              conj ? bdd_.And(acc.next, s.next) : bdd_.Or(acc.next, s.next);
          acc.ends = conj ? (acc.ends && s.ends) : (acc.ends || s.ends);
        }
        return acc;
      }
      case Op::kXor:
      case Op::kEquiv:
      case Op::kImplies: {
        const StepResult l = StepFormula(f.child(0), letter);
        const StepResult r = StepFormula(f.child(1), letter);
        if (f.op() == Op::kXor)
          return {bdd_.Xor(l.next, r.next), l.ends != r.ends};
        if (f.op() == Op::kEquiv) {
          return {bdd_.Equiv(l.next, r.next), l.ends == r.ends};
        }
        return {bdd_.Or(bdd_.Not(l.next), r.next), !l.ends || r.ends};
      }
      default:
        return StepVar(VarOf(f), letter);
    }
  }

  BddRef Compose(BddRef a, std::size_t letter) {
    if (bdd_.IsTerminal(a)) return a;
    if (a < memo_stamp_.size() && memo_stamp_[a] == epoch_) {
      return memo_value_[a];
    }
    const std::uint32_t var = bdd_.var(a);
    const BddRef high_in = bdd_.high(a), low_in = bdd_.low(a);
    const BddRef high = Compose(high_in, letter);
    const BddRef low = Compose(low_in, letter);
    const BddRef r = bdd_.Ite(StepVar(var, letter).next, high, low);
    if (a < memo_stamp_.size()) {
      memo_stamp_[a] = epoch_;
      memo_value_[a] = r;
    }
    return r;
  }

  const Alphabet& alphabet_;
  BddManager bdd_;
  std::vector<Formula> vars_;
  std::vector<int> prop_bit_;
  std::unordered_map<Formula, std::uint32_t> var_of_;
  std::unordered_map<Formula, BddRef> encoded_;
  std::unordered_map<std::uint64_t, StepResult> steps_;
  std::uint32_t epoch_{0};
  std::vector<std::uint32_t> memo_stamp_;
  std::vector<BddRef> memo_value_;
};

// The on-the-fly automaton: states discovered so far and their successors.
class OnTheFly {
 public:
  OnTheFly(Alphabet a, Budget b)
      : alphabet(std::move(a)),
        budget(std::move(b)),
        state_limit(budget.StateLimit(alphabet.size())),
        progression(alphabet) {}

  State Intern(BddRef next, bool ends) {
    const std::uint64_t key = (std::uint64_t{next} << 1) | (ends ? 1 : 0);
    auto [it, inserted] =
        index.try_emplace(key, static_cast<State>(formulas.size()));
    if (inserted) {
      formulas.push_back(next);
      accepting.push_back(ends);
      successors.resize(successors.size() + alphabet.size(), kUnknown);
      live.push_back(ends || next == kBddTrue ? 1 : next == kBddFalse ? 0 : -1);
    }
    return it->second;
  }

  Result<State> Step(State s, std::size_t letter) {
    State& slot = successors[s * alphabet.size() + letter];
    if (slot != kUnknown) return slot;
    if (formulas.size() >= state_limit) {
      return Unexpected(BudgetError(budget, alphabet.size()));
    }
    if (poller.Tick()) return Unexpected(budget.stop.StopError("automata"));
    const auto [next, ends] = progression.Successor(formulas[s], letter);
    const State t = Intern(next, ends);
    successors[s * alphabet.size() + letter] = t;  // `slot` may have moved
    return t;
  }

  // Breadth-first search for an accepting state; marks the path live on
  // success, and everything explored dead when none is reachable.
  Result<bool> IsLive(State s) {
    if (live[s] >= 0) return live[s] == 1;
    std::unordered_map<State, State> parent{{s, s}};
    std::deque<State> queue{s};
    std::vector<State> explored{s};
    while (!queue.empty()) {
      const State u = queue.front();
      queue.pop_front();
      for (std::size_t l = 0; l < alphabet.size(); ++l) {
        auto t = Step(u, l);
        if (!t) return Unexpected(t.error());
        if (live[*t] == 0 || parent.count(*t) != 0) continue;
        parent.emplace(*t, u);
        if (live[*t] == 1) {
          for (State v = *t; v != s; v = parent.at(v)) live[v] = 1;
          live[s] = 1;
          return true;
        }
        explored.push_back(*t);
        queue.push_back(*t);
      }
    }
    for (State v : explored) live[v] = 0;
    return false;
  }

  Alphabet alphabet;
  Budget budget;
  std::size_t state_limit;  // by states and by table bytes
  Progression progression;
  StopPoller poller{budget.stop, 64};
  std::unordered_map<std::uint64_t, State> index;
  std::vector<BddRef> formulas;
  std::vector<bool> accepting;
  std::vector<State> successors;
  std::vector<signed char> live;  // 1 live, 0 dead, -1 unknown
};

}  // namespace

struct LazyDfa::Impl : OnTheFly {
  using OnTheFly::OnTheFly;
};

LazyDfa::LazyDfa(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LazyDfa::~LazyDfa() = default;

Result<std::unique_ptr<LazyDfa>> LazyDfa::Create(Formula f, Alphabet alphabet,
                                                 Budget budget) {
  SELP_THROW_UNLESS(f, "null formula");
  auto impl = std::make_unique<Impl>(std::move(alphabet), std::move(budget));
  // The initial state: the whole formula, and the empty trace rejected.
  impl->Intern(impl->progression.Encode(f), false);
  impl->live[0] = impl->formulas[0] == kBddFalse ? 0 : -1;
  return std::unique_ptr<LazyDfa>(new LazyDfa(std::move(impl)));
}

const Alphabet& LazyDfa::alphabet() const { return impl_->alphabet; }
bool LazyDfa::IsAccepting(State s) const { return impl_->accepting[s]; }
Result<State> LazyDfa::Step(State s, std::size_t letter) {
  return impl_->Step(s, letter);
}
Result<bool> LazyDfa::IsLive(State s) { return impl_->IsLive(s); }
std::size_t LazyDfa::num_states() const { return impl_->formulas.size(); }

namespace {

// Explores the whole on-the-fly automaton of the conjunction (or
// disjunction) of `operands` and minimises it.
Result<DfaTable> TranslateDirect(std::span<const Formula> operands,
                                 bool conjunction, const Alphabet& alphabet,
                                 const Budget& budget) {
  OnTheFly dfa(alphabet, budget);
  BddRef initial = conjunction ? kBddTrue : kBddFalse;
  for (Formula f : operands) {
    const BddRef e = dfa.progression.Encode(f);
    initial = conjunction ? dfa.progression.bdd().And(initial, e)
                          : dfa.progression.bdd().Or(initial, e);
  }
  dfa.Intern(initial, false);
  DfaTable table;
  table.letters = alphabet.size();
  for (State s = 0; s < dfa.formulas.size(); ++s) {
    for (std::size_t l = 0; l < table.letters; ++l) {
      auto t = dfa.Step(s, l);
      if (!t) return Unexpected(t.error());
      table.delta.push_back(*t);
    }
  }
  table.accepting = dfa.accepting;
  table.canonical = true;  // discovered breadth-first, letters in order
  return MinimizeTable(std::move(table), budget);
}

Result<DfaTable> Translate(Formula f, const Alphabet& alphabet,
                           const Budget& budget);

// The letters of an alphabet as a formula over fewer propositions sees
// them: each letter projected onto the formula's propositions.
struct Projection {
  Alphabet alphabet;            // the distinct projections, first seen first
  std::vector<std::size_t> of;  // letter index -> index of its projection
};

// The projection of `alphabet` onto the propositions of `f`, or nothing when
// it would not merge letters. Letters with the same projection act alike on
// every automaton of `f`, so the minimal DFA over the projection, read
// through `of`, is the minimal DFA over `alphabet`: a construction over 2^16
// letters for a conjunct over two propositions steps 4 letters instead.
std::optional<Projection> ProjectOnto(Formula f, const Alphabet& alphabet) {
  std::vector<bool> used(alphabet.props().size(), false);
  for (const std::string& p : ltl::Propositions(f)) {
    const int bit = alphabet.PropIndex(p);
    if (bit >= 0) used[bit] = true;
  }
  // Distinct letters stay distinct when no proposition is dropped.
  if (std::find(used.begin(), used.end(), false) == used.end()) {
    return std::nullopt;
  }
  std::vector<std::string> props;
  std::vector<int> new_bit(used.size(), -1);
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (!used[i]) continue;
    new_bit[i] = static_cast<int>(props.size());
    props.push_back(alphabet.props()[i]);
  }
  Projection projection;
  std::vector<Letter> letters;
  std::unordered_map<Letter, std::size_t> index;
  projection.of.reserve(alphabet.size());
  for (Letter l : alphabet.letters()) {
    Letter projected = 0;
    for (std::size_t i = 0; i < used.size(); ++i) {
      if (used[i] && ((l >> i) & 1) != 0) projected |= Letter{1} << new_bit[i];
    }
    auto [it, fresh] = index.try_emplace(projected, letters.size());
    if (fresh) letters.push_back(projected);
    projection.of.push_back(it->second);
  }
  if (letters.size() == alphabet.size()) return std::nullopt;
  auto projected = Alphabet::Explicit(std::move(props), std::move(letters));
  SELP_THROW_UNLESS(projected, projected.error().ToString());
  projection.alphabet = std::move(*projected);
  return projection;
}

// Translates `f` over its projection of `alphabet` and reads the minimal
// DFA back over `alphabet`.
Result<DfaTable> TranslateProjected(Formula f, const Alphabet& alphabet,
                                    const Projection& projection,
                                    const Budget& budget) {
  // The lifted table has this alphabet's rows: bound the states by them.
  Budget narrow = budget;
  narrow.max_states = budget.StateLimit(alphabet.size());
  auto small = Translate(f, projection.alphabet, narrow);
  if (!small && small.error().reason == "automata.budget_exceeded") {
    return Unexpected(BudgetError(budget, alphabet.size()));
  }
  if (!small) return small;
  if (budget.stop.ShouldStop()) {
    return Unexpected(budget.stop.StopError("automata"));
  }
  return internal::ExpandLetters(std::move(*small), projection.of);
}

// Translates conjunctions and disjunctions operand by operand (the Boolean
// operands together) and combines the minimal DFAs by products: far cheaper
// than progressing the whole formula when the operands are independent, as
// planning constraints usually are. Operands that share propositions are
// combined (and minimised) first, so the final product has few components.
// Each operand is translated over the letters as its propositions see them
// (ProjectOnto).
Result<DfaTable> Translate(Formula f, const Alphabet& alphabet,
                           const Budget& budget) {
  if (auto projection = ProjectOnto(f, alphabet)) {
    return TranslateProjected(f, alphabet, *projection, budget);
  }
  const bool conjunction = f.op() == Op::kAnd;
  if ((!conjunction && f.op() != Op::kOr) || f.is_boolean()) {
    return TranslateDirect(std::span(&f, 1), true, alphabet, budget);
  }
  std::vector<Formula> boolean, temporal;
  for (Formula c : f.children()) {
    (c.is_boolean() ? boolean : temporal).push_back(c);
  }
  // Clusters of operands linked by shared propositions (union-find).
  std::vector<std::size_t> cluster(temporal.size());
  std::iota(cluster.begin(), cluster.end(), 0);
  auto root = [&](std::size_t i) {
    while (cluster[i] != i) i = cluster[i] = cluster[cluster[i]];
    return i;
  };
  std::unordered_map<std::string, std::size_t> owner;
  for (std::size_t i = 0; i < temporal.size(); ++i) {
    for (const std::string& p : ltl::Propositions(temporal[i])) {
      auto [it, fresh] = owner.try_emplace(p, i);
      if (!fresh) cluster[root(i)] = root(it->second);
    }
  }
  std::vector<std::vector<DfaTable>> groups(temporal.size());
  for (std::size_t i = 0; i < temporal.size(); ++i) {
    auto part = Translate(temporal[i], alphabet, budget);
    if (!part) return part;
    groups[root(i)].push_back(std::move(*part));
  }
  std::vector<Letter> cluster_props(temporal.size(), 0);
  for (const auto& [prop, i] : owner) {
    const int bit = alphabet.PropIndex(prop);
    if (bit >= 0) cluster_props[root(i)] |= Letter{1} << bit;
  }
  // Clusters that ignore foreign letters multiply into a minimal product
  // (IgnoresForeignLetters); the others are combined (and minimised) first,
  // and ProductStaysMinimal says whether the product with them still is.
  std::vector<DfaTable> parts, reactive;
  std::vector<Letter> parts_props;
  Letter ignoring_props = 0, reactive_props = 0;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (groups[i].empty()) continue;
    auto part = ProductTable(std::move(groups[i]), conjunction,
                             /*independent=*/false, budget);
    if (!part) return part;
    if (IgnoresForeignLetters(*part, alphabet.letters(), cluster_props[i])) {
      ignoring_props |= cluster_props[i];
      parts.push_back(std::move(*part));
      parts_props.push_back(cluster_props[i]);
    } else {
      reactive_props |= cluster_props[i];
      reactive.push_back(std::move(*part));
    }
  }
  bool independent = conjunction;
  if (independent && reactive.empty() && boolean.empty()) {
    // The size of the product is known before it is built: refuse it now,
    // not after filling the table up to the budget.
    const std::optional<std::size_t> states =
        IndependentProductStates(parts, parts_props, alphabet.letters());
    if (states && *states > budget.StateLimit(alphabet.size())) {
      return Unexpected(BudgetError(budget, alphabet.size()));
    }
  }
  if (!reactive.empty()) {
    auto other = ProductTable(std::move(reactive), conjunction,
                              /*independent=*/false, budget);
    if (!other) return other;
    independent =
        independent && ProductStaysMinimal(*other, reactive_props, parts,
                                           ignoring_props, alphabet.letters());
    parts.push_back(std::move(*other));
  }
  if (!boolean.empty()) {
    auto part = TranslateDirect(boolean, conjunction, alphabet, budget);
    if (!part) return part;
    independent = false;
    parts.push_back(std::move(*part));
  }
  return ProductTable(std::move(parts), conjunction, independent, budget);
}

}  // namespace

Result<Dfa> LtlfToDfa(Formula f, const Alphabet& alphabet,
                      const Budget& budget) {
  SELP_THROW_UNLESS(f, "null formula");
  auto table = Translate(f, alphabet, budget);
  if (!table) return Unexpected(table.error());
  return Dfa(alphabet, table->initial, std::move(table->accepting),
             std::move(table->delta));
}

}  // namespace selp::automata
