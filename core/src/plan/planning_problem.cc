#include "selp/plan/planning_problem.h"

#include <algorithm>
#include <queue>

#include "selp/automata/ltlf_to_dfa.h"

namespace selp::plan {
namespace {

constexpr int kMaxTabletopBlocks = 56;  // the mask shares 64 bits with `last`
constexpr int kLastShift = 56;
constexpr DomainState kMaskBits = (DomainState{1} << kLastShift) - 1;

}  // namespace

Result<std::unique_ptr<PlanningProblem>> PlanningProblem::Create(
    const domain::Environment& env, ltl::Formula formula,
    const automata::Budget& budget, automata::DfaCache* cache) {
  const std::vector<std::string> actions = env.ActionIds();
  if (env.kind == domain::DomainKind::kTabletop &&
      actions.size() > kMaxTabletopBlocks) {
    return MakeError(ErrorCode::kInvalidArgument, "planning.too_many_actions",
                     "a tabletop environment may have at most 56 blocks");
  }
  for (const std::string& p : ltl::Propositions(formula)) {
    if (std::find(actions.begin(), actions.end(), p) == actions.end()) {
      return MakeError(
          ErrorCode::kInvalidArgument, "planning.unknown_proposition",
          "the specification mentions '" + p +
              "', which is not an action of the environment (its " +
              (env.kind == domain::DomainKind::kDrone ? "rooms" : "blocks") +
              ")",
          {Violation{"/formula", "unknown proposition '" + p + "'",
                     std::nullopt}});
    }
  }
  auto alphabet = automata::Alphabet::OneHot(actions);
  if (!alphabet) return Unexpected(alphabet.error());
  auto dfa = automata::BuildDfa(cache, formula, *alphabet, budget);
  if (!dfa) return Unexpected(dfa.error());
  return std::unique_ptr<PlanningProblem>(
      new PlanningProblem(env, formula, std::move(*dfa), budget, cache));
}

PlanningProblem::PlanningProblem(const domain::Environment& env,
                                 ltl::Formula formula,
                                 std::shared_ptr<const automata::Dfa> dfa,
                                 automata::Budget budget,
                                 automata::DfaCache* cache)
    : env_(env),
      formula_(formula),
      dfa_ptr_(std::move(dfa)),
      dfa_(*dfa_ptr_),
      actions_(env.ActionIds()),
      budget_(std::move(budget)),
      cache_(cache) {}

int PlanningProblem::LastAction(DomainState d) const {
  if (env_.kind == domain::DomainKind::kDrone) return static_cast<int>(d) - 1;
  return static_cast<int>(d >> kLastShift) - 1;
}

bool PlanningProblem::Feasible(DomainState d, int action) const {
  if (env_.kind == domain::DomainKind::kDrone) {
    return action != LastAction(d);  // no room twice in a row
  }
  return ((d >> action) & 1) == 0;  // each block moves at most once
}

DomainState PlanningProblem::Next(DomainState d, int action) const {
  if (env_.kind == domain::DomainKind::kDrone) {
    return static_cast<DomainState>(action + 1);
  }
  return ((d & kMaskBits) | (DomainState{1} << action)) |
         (static_cast<DomainState>(action + 1) << kLastShift);
}

std::vector<int> PlanningProblem::FeasibleActions(DomainState d) const {
  std::vector<int> out;
  for (int a = 0; a < static_cast<int>(actions_.size()); ++a) {
    if (Feasible(d, a)) out.push_back(a);
  }
  return out;
}

namespace {

// Atoms of `f` that occur under an even number of negations (positively),
// or under both polarities.
void PositiveAtoms(ltl::Formula f, bool positive,
                   std::vector<std::string>& out) {
  using ltl::Op;
  switch (f.op()) {
    case Op::kAtom:
      if (positive) out.push_back(f.name());
      return;
    case Op::kNot:
      PositiveAtoms(f.child(0), !positive, out);
      return;
    case Op::kImplies:
      PositiveAtoms(f.child(0), !positive, out);
      PositiveAtoms(f.child(1), positive, out);
      return;
    case Op::kXor:
    case Op::kEquiv:
      for (ltl::Formula c : f.children()) {
        PositiveAtoms(c, true, out);
        PositiveAtoms(c, false, out);
      }
      return;
    default:
      for (ltl::Formula c : f.children()) PositiveAtoms(c, positive, out);
  }
}

// The order a conjunct asks for among its goals, read from its shape:
// `!b U a` (a before b) and `F(a & F b)` (a, then b); -1s otherwise.
std::pair<std::string, std::string> OrderOf(ltl::Formula c) {
  using ltl::Op;
  if (c.op() == Op::kUntil && c.child(0).op() == Op::kNot &&
      c.child(0).child(0).op() == Op::kAtom && c.child(1).op() == Op::kAtom) {
    return {c.child(1).name(), c.child(0).child(0).name()};
  }
  if (c.op() == Op::kFinally && c.child(0).op() == Op::kAnd &&
      c.child(0).children().size() == 2) {
    ltl::Formula x = c.child(0).child(0), y = c.child(0).child(1);
    if (x.op() == Op::kFinally) std::swap(x, y);
    if (x.op() == Op::kAtom && y.op() == Op::kFinally &&
        y.child(0).op() == Op::kAtom) {
      return {x.name(), y.child(0).name()};
    }
  }
  return {};
}

}  // namespace

Result<void> PlanningProblem::BuildConjuncts() {
  if (conjuncts_built_) return {};
  for (ltl::Formula c : ltl::TopLevelConjuncts(formula_)) {
    auto dfa = automata::BuildDfa(cache_, c, dfa_.alphabet(), budget_);
    if (!dfa) return Unexpected(dfa.error());
    Conjunct conjunct{std::move(*dfa), {}, {-1, -1}};
    std::vector<std::string> names;
    PositiveAtoms(c, true, names);
    for (const std::string& n : names) {
      const int a = env_.ActionIndex(n);
      if (a >= 0 && std::find(conjunct.goals.begin(), conjunct.goals.end(),
                              a) == conjunct.goals.end()) {
        conjunct.goals.push_back(a);
      }
    }
    const auto [before, after] = OrderOf(c);
    if (!before.empty()) {
      conjunct.order = {env_.ActionIndex(before), env_.ActionIndex(after)};
    }
    conjuncts_.push_back(std::move(conjunct));
  }
  conjuncts_built_ = true;
  return {};
}

Result<std::vector<bool>> PlanningProblem::UnsatisfiedConjuncts(
    const std::vector<int>& plan) {
  if (auto built = BuildConjuncts(); !built) return Unexpected(built.error());
  std::vector<bool> open;
  for (const Conjunct& c : conjuncts_) {
    automata::State s = c.dfa->initial();
    for (int a : plan) s = c.dfa->Step(s, a);
    open.push_back(!c.dfa->IsAccepting(s));
  }
  return open;
}

Result<std::vector<std::pair<int, int>>> PlanningProblem::PendingOrder(
    const std::vector<int>& plan) {
  auto open = UnsatisfiedConjuncts(plan);
  if (!open) return Unexpected(open.error());
  std::vector<std::pair<int, int>> order;
  for (std::size_t i = 0; i < conjuncts_.size(); ++i) {
    const auto [before, after] = conjuncts_[i].order;
    if ((*open)[i] && before >= 0 && after >= 0 && before != after &&
        std::find(plan.begin(), plan.end(), before) == plan.end()) {
      order.emplace_back(before, after);
    }
  }
  return order;
}

Result<std::vector<int>> PlanningProblem::PendingGoals(
    const std::vector<int>& plan) {
  auto open = UnsatisfiedConjuncts(plan);
  if (!open) return Unexpected(open.error());
  std::vector<int> goals;
  for (std::size_t i = 0; i < conjuncts_.size(); ++i) {
    if (!(*open)[i]) continue;
    for (int a : conjuncts_[i].goals) {
      if (std::find(goals.begin(), goals.end(), a) == goals.end()) {
        goals.push_back(a);
      }
    }
  }
  std::sort(goals.begin(), goals.end());
  return goals;
}

std::size_t PlanningProblem::PairHash::operator()(const Pair& p) const {
  std::uint64_t h = p.second * 0x9e3779b97f4a7c15ULL + p.first;
  h ^= h >> 31;
  return h * 0xbf58476d1ce4e5b9ULL;
}

PlanningProblem::Pair PlanningProblem::Key(automata::State q,
                                           DomainState d) const {
  return {q, env_.kind == domain::DomainKind::kDrone ? d : (d & kMaskBits)};
}

Result<bool> PlanningProblem::LiveGivenDomain(automata::State q,
                                              DomainState d) {
  if (dfa_.IsAccepting(q)) return true;
  if (!dfa_.IsLive(q)) return false;
  const Pair start = Key(q, d);
  if (auto it = live_.find(start); it != live_.end()) return it->second;

  // Best-first search, nearest-to-acceptance first (plain automaton
  // distance), until an accepting state: usually straight down the
  // distance gradient. Exhausting the queue proves every explored pair dead.
  struct Entry {
    int priority;
    std::size_t index;
    bool operator<(const Entry& o) const {
      return priority != o.priority ? priority > o.priority : index > o.index;
    }
  };
  std::vector<Pair> nodes{{q, d}};  // full domain states (for Next)
  std::vector<std::size_t> parent{0};
  std::unordered_map<Pair, std::size_t, PairHash> seen{{start, 0}};
  std::priority_queue<Entry> queue;
  queue.push({dfa_.DistanceToAccepting(q), 0});
  StopPoller poller(budget_.stop, 256);
  auto mark_path = [&](std::size_t i) {
    for (;; i = parent[i]) {
      live_[Key(nodes[i].first, nodes[i].second)] = true;
      if (i == 0) break;
    }
  };
  while (!queue.empty()) {
    if (nodes.size() > budget_.max_states) {
      return MakeError(ErrorCode::kInvalidArgument, "planning.budget_exceeded",
                       "deciding whether the specification can still be "
                       "satisfied in this environment needs more than " +
                           std::to_string(budget_.max_states) + " states");
    }
    if (poller.Tick()) return Unexpected(budget_.stop.StopError("planning"));
    const std::size_t i = queue.top().index;
    queue.pop();
    const auto [s, x] = nodes[i];
    for (int a = 0; a < static_cast<int>(actions_.size()); ++a) {
      if (!Feasible(x, a)) continue;
      const automata::State t = dfa_.Step(s, a);
      if (!dfa_.IsLive(t)) continue;
      const DomainState y = Next(x, a);
      const Pair k = Key(t, y);
      if (seen.count(k) != 0) continue;
      if (auto known = live_.find(k); known != live_.end()) {
        if (!known->second) continue;
        mark_path(i);
        return true;
      }
      seen.emplace(k, nodes.size());
      nodes.push_back({t, y});
      parent.push_back(i);
      if (dfa_.IsAccepting(t)) {
        mark_path(nodes.size() - 1);
        return true;
      }
      queue.push({dfa_.DistanceToAccepting(t), nodes.size() - 1});
    }
  }
  for (const Pair& n : nodes) live_[Key(n.first, n.second)] = false;
  return false;
}

}  // namespace selp::plan
