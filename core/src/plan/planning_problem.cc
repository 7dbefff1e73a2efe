#include "selp/plan/planning_problem.h"

#include <algorithm>

#include "selp/automata/ltlf_to_dfa.h"

namespace selp::plan {

Result<std::unique_ptr<PlanningProblem>> PlanningProblem::Create(
    const domain::Environment& env, ltl::Formula formula,
    const automata::Budget& budget, automata::DfaCache* cache,
    Construction construction) {
  auto domain = domain::DomainNamed(env.kind.name());
  if (!domain) return Unexpected(domain.error());
  const std::vector<std::string> actions = (*domain)->ActionIds(env);
  if (actions.size() > static_cast<std::size_t>((*domain)->max_actions())) {
    return MakeError(ErrorCode::kInvalidArgument, "planning.too_many_actions",
                     "a " + std::string((*domain)->name()) +
                         " environment may have at most " +
                         std::to_string((*domain)->max_actions()) + " " +
                         std::string((*domain)->action_noun_plural()));
  }
  for (const std::string& p : ltl::Propositions(formula)) {
    if (std::find(actions.begin(), actions.end(), p) == actions.end()) {
      return MakeError(
          ErrorCode::kInvalidArgument, "planning.unknown_proposition",
          "the specification mentions '" + p +
              "', which is not an action of the environment (its " +
              std::string((*domain)->action_noun_plural()) + ")",
          {Violation{"/formula", "unknown proposition '" + p + "'",
                     std::nullopt}});
    }
  }
  auto alphabet = automata::Alphabet::OneHot(actions);
  if (!alphabet) return Unexpected(alphabet.error());
  std::unique_ptr<PlanningProblem> problem(
      new PlanningProblem(env, **domain, formula, budget, cache));
  if (auto built = problem->BuildConjuncts(*alphabet); !built) {
    return Unexpected(built.error());
  }
  // The full DFA has at most the product of the conjuncts' sizes.
  std::size_t bound = 1;
  for (const Conjunct& c : problem->conjuncts_) {
    bound = c.dfa->num_states() > kFullProductBound / bound
                ? kFullProductBound + 1
                : bound * c.dfa->num_states();
  }
  if (construction == Construction::kAuto) {
    construction = bound <= kFullProductBound ? Construction::kFull
                                              : Construction::kOnTheFly;
  }
  std::vector<ProductAutomaton::Component> components;
  std::vector<std::vector<int>> mentioned;
  if (construction == Construction::kFull) {
    auto dfa = automata::BuildDfa(cache, formula, *alphabet, budget);
    if (!dfa) return Unexpected(dfa.error());
    components.push_back(std::move(*dfa));
    mentioned.emplace_back();  // all letters
  } else {
    for (const Conjunct& c : problem->conjuncts_) {
      components.push_back(c.dfa);
      mentioned.push_back(c.mentioned);  // none named: all letters, still right
    }
  }
  problem->construction_ = construction;
  problem->automaton_ = std::make_unique<ProductAutomaton>(
      std::move(components), std::move(mentioned));
  return problem;
}

PlanningProblem::PlanningProblem(const domain::Environment& env,
                                 const domain::Domain& domain,
                                 ltl::Formula formula, automata::Budget budget,
                                 automata::DfaCache* cache)
    : env_(env),
      domain_(domain),
      formula_(formula),
      actions_(domain.ActionIds(env)),
      budget_(std::move(budget)),
      cache_(cache) {}

int PlanningProblem::LastAction(DomainState d) const {
  return domain_.LastAction(d);
}

bool PlanningProblem::Feasible(DomainState d, int action) const {
  return domain_.Feasible(d, action);
}

DomainState PlanningProblem::Next(DomainState d, int action) const {
  return domain_.Next(d, action);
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

Result<void> PlanningProblem::BuildConjuncts(
    const automata::Alphabet& letters) {
  for (ltl::Formula c : ltl::TopLevelConjuncts(formula_)) {
    auto dfa = automata::BuildDfa(cache_, c, letters, budget_);
    if (!dfa) return Unexpected(dfa.error());
    Conjunct conjunct{std::move(*dfa), {}, {}, {-1, -1}};
    for (const std::string& p : ltl::Propositions(c)) {
      conjunct.mentioned.push_back(env_.ActionIndex(p));
    }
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
  return {};
}

Result<std::vector<bool>> PlanningProblem::UnsatisfiedConjuncts(
    const std::vector<int>& plan) {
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

std::pair<PlanningProblem::Stamp*, bool> PlanningProblem::Memo::TryEmplace(
    const Pair& k, Stamp value) {
  if (2 * (size_ + 1) > slots_.size()) {  // grow, re-place every pair
    std::vector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    for (const Slot& slot : old) {
      if (!slot.used) continue;
      std::size_t at = PairHash{}(slot.key) & (slots_.size() - 1);
      while (slots_[at].used) at = (at + 1) & (slots_.size() - 1);
      slots_[at] = slot;
    }
  }
  std::size_t at = PairHash{}(k) & (slots_.size() - 1);
  for (; slots_[at].used; at = (at + 1) & (slots_.size() - 1)) {
    if (slots_[at].key == k) return {&slots_[at].value, false};
  }
  slots_[at] = {k, value, true};
  ++size_;
  return {&slots_[at].value, true};
}

PlanningProblem::Pair PlanningProblem::Key(automata::State q,
                                           DomainState d) const {
  return {q, domain_.FutureKey(d)};
}

bool PlanningProblem::MayFinish(automata::State q, DomainState d) {
  return automaton_->MaybeLive(q) &&
         automaton_->CanFinishWith(q, domain_.RemainingActions(d));
}

Result<bool> PlanningProblem::LiveGivenDomain(automata::State q,
                                              DomainState d) {
  return Search(q, d, true, nullptr);
}

Result<bool> PlanningProblem::Live(automata::State q) {
  return Search(q, 0, false, nullptr);
}

Result<std::optional<std::vector<int>>> PlanningProblem::Completion(
    automata::State q, DomainState d) {
  std::vector<int> path;
  auto live = Search(q, d, true, &path);
  if (!live) return Unexpected(live.error());
  if (!*live) return std::nullopt;
  return path;
}

Result<bool> PlanningProblem::Search(automata::State q, DomainState d,
                                     bool with_domain, std::vector<int>* path) {
  ProductAutomaton& p = *automaton_;
  auto& memo = with_domain ? live_ : live_free_;
  auto key = [&](automata::State s, DomainState x) {
    return with_domain ? Key(s, x) : Pair{s, 0};
  };
  if (p.IsAccepting(q)) return true;
  if (with_domain ? !MayFinish(q, d) : !p.MaybeLive(q)) return false;
  const Stamp first = stamps_ + 1;  // stamps from `first` on: met here
  auto [start, added] = memo.TryEmplace(key(q, d), first);
  if (!added) {
    if (*start == kDead) return false;
    if (*start == kLive && path == nullptr) return true;
    *start = first;  // (a completion goes on to acceptance)
  }
  stamps_ = first;

  // Depth first, the most promising letter first (least total distance of
  // the components to acceptance): usually straight down to an accepting
  // state. Tarjan's strongly connected components settle every pair met:
  // a component finished without reaching acceptance is dead; on reaching
  // it, every pair still open reaches the pair being expanded, so is live.
  // No pair is expanded by two searches (completions aside).
  struct Frame {
    automata::State q;
    DomainState d;
    std::vector<int> scores;  // per letter; -1: dead or tried
    int letter;               // the letter being tried
    Stamp stamp, low;         // discovery stamp, least stamp it reaches open
  };
  std::vector<Frame> stack(1);  // frames above `depth` keep their storage
  std::size_t depth = 1;
  stack[0].q = q;
  stack[0].d = d;
  stack[0].stamp = stack[0].low = first;
  p.LetterScores(q, stack[0].scores);
  std::vector<Pair> open{key(q, d)};  // met, their component not finished
  StopPoller poller(budget_.stop, 256);
  while (depth > 0) {
    if (stamps_ - first >= budget_.max_states ||
        p.num_states() > budget_.max_states) {
      return MakeError(ErrorCode::kInvalidArgument, "planning.budget_exceeded",
                       "deciding whether the specification can still be "
                       "satisfied in this environment needs more than " +
                           std::to_string(budget_.max_states) + " states");
    }
    if (poller.Tick()) return Unexpected(budget_.stop.StopError("planning"));
    Frame& f = stack[depth - 1];
    int a = -1;  // the best untried letter
    for (int l = 0; l < static_cast<int>(f.scores.size()); ++l) {
      if (f.scores[l] >= 0 && (a < 0 || f.scores[l] < f.scores[a])) a = l;
    }
    if (a < 0) {  // expanded: a finished component's root settles it dead
      if (f.low == f.stamp) {
        const Pair root = key(f.q, f.d);
        Pair k;
        do {
          k = open.back();
          open.pop_back();
          *memo.TryEmplace(k, kDead).first = kDead;
        } while (k != root);
      }
      if (--depth > 0) {
        stack[depth - 1].low = std::min(stack[depth - 1].low, f.low);
      }
      continue;
    }
    f.scores[a] = -1;
    f.letter = a;
    if (with_domain && !Feasible(f.d, a)) continue;
    const automata::State t = p.Step(f.q, a);
    if (!p.MaybeLive(t)) continue;
    const DomainState y = with_domain ? Next(f.d, a) : 0;
    if (with_domain && !MayFinish(t, y)) continue;
    const Pair k = key(t, y);
    bool live = p.IsAccepting(t);
    if (!live) {
      auto [value, inserted] = memo.TryEmplace(k, stamps_ + 1);
      if (!inserted) {
        if (*value == kDead) continue;
        if (*value >= first) {  // open in this search
          f.low = std::min(f.low, *value);
          continue;
        }
        if (*value == kLive && path == nullptr) {
          live = true;
        } else {
          *value = stamps_ + 1;  // unsettled earlier, or live: new here
        }
      }
    }
    if (live) {
      for (const Pair& o : open) *memo.TryEmplace(o, kLive).first = kLive;
      if (path != nullptr) {
        path->clear();
        for (std::size_t i = 0; i < depth; ++i) {
          path->push_back(stack[i].letter);
        }
      }
      return true;
    }
    open.push_back(k);
    if (depth == stack.size()) stack.emplace_back();
    Frame& g = stack[depth++];
    g.q = t;
    g.d = y;
    g.stamp = g.low = ++stamps_;
    p.LetterScores(t, g.scores);
  }
  return false;  // the root's component finished: every pair met is dead
}

}  // namespace selp::plan
