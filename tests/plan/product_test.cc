// The on-the-fly product against the full minimal DFA: the same masks at
// every step of every plan of every planner, the same answers, and large
// environments (64 rooms, 32 blocks) planned safe and complete.
#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"
#include "selp/plan/embedded_planner.h"
#include "selp/plan/plan_checker.h"
#include "selp/plan/planner.h"
#include "selp/plan/task_generator.h"

#include "support/random_formula.h"

namespace selp::plan {
namespace {

using domain::DomainKind;
using domain::Environment;

Environment Rooms(int n) {
  Environment env;
  env.kind = DomainKind::kDrone;
  for (int i = 0; i < n; ++i) {
    env.rooms.push_back({"r" + std::to_string(i),
                         0,
                         {0.3 * (i % 8), 0.3 * (i / 8), 0.25 + 0.5 * (i % 3)},
                         domain::kDefaultRoomSize,
                         {},
                         {}});
  }
  return env;
}

Environment Blocks(int n) {
  Environment env;
  env.kind = DomainKind::kTabletop;
  env.boxes.push_back(
      {"box_a", {0.3, 0.3, 0}, domain::kDefaultBoxSize, {}, {}});
  env.boxes.push_back(
      {"box_b", {-0.3, 0.3, 0}, domain::kDefaultBoxSize, {}, {}});
  for (int i = 0; i < n; ++i) {
    env.blocks.push_back({"r" + std::to_string(i),
                          {0.05 * (i % 8) - 0.2, 0.2 + 0.05 * (i / 8), 0.12},
                          "red",
                          "rack_1",
                          i % 2 ? "box_a" : "box_b",
                          {},
                          {}});
  }
  return env;
}

// "Visit (move) r0 ... r(n-2), never r(n-1), r1 only after r0."
std::string Mission(int n) {
  std::string f;
  for (int i = 0; i + 1 < n; ++i) f += "F r" + std::to_string(i) + " & ";
  return f + "G !r" + std::to_string(n - 1) + " & (!r1 U r0)";
}

std::vector<std::string> Names(const PlanningProblem& p,
                               const std::vector<int>& plan) {
  std::vector<std::string> out;
  for (int a : plan) out.push_back(p.actions()[a]);
  return out;
}

// Walks `plan` in both problems; at every step, every candidate's mask
// (live given the domain, live by the constraints alone, DONE) agrees.
void ExpectSameMasks(PlanningProblem& full, PlanningProblem& otf,
                     const std::vector<int>& plan, const std::string& what) {
  automata::State q = full.automaton().initial();
  automata::State r = otf.automaton().initial();
  DomainState d = full.InitialDomainState();
  for (std::size_t step = 0; step <= plan.size(); ++step) {
    ASSERT_EQ(full.automaton().IsAccepting(q), otf.automaton().IsAccepting(r))
        << what << " step " << step;
    for (int c : full.FeasibleActions(d)) {
      const automata::State qc = full.automaton().Step(q, c);
      const automata::State rc = otf.automaton().Step(r, c);
      const DomainState dc = full.Next(d, c);
      auto a = full.LiveGivenDomain(qc, dc);
      auto b = otf.LiveGivenDomain(rc, dc);
      ASSERT_TRUE(a && b) << what;
      ASSERT_EQ(*a, *b) << what << " step " << step << " action " << c;
      auto x = full.Live(qc);
      auto y = otf.Live(rc);
      ASSERT_TRUE(x && y) << what;
      ASSERT_EQ(*x, *y) << what << " step " << step << " action " << c;
      ASSERT_EQ(
          *x, full.full_dfa()->IsLive(full.automaton().ComponentState(qc, 0)));
    }
    if (step == plan.size()) break;
    q = full.automaton().Step(q, plan[step]);
    r = otf.automaton().Step(r, plan[step]);
    d = full.Next(d, plan[step]);
  }
}

double Cost(const StepCostFn& cost, const std::vector<int>& plan) {
  double total = 0;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    total += cost(i ? plan[i - 1] : -1, plan[i]);
  }
  return total;
}

// Every planner on both constructions: the same plans (model planners), the
// same lengths (bfs) and costs (optimal), the same masks along each plan,
// and plans the independent checker accepts as safe.
void CompareConstructions(const Environment& env, ltl::Formula f, int seed) {
  const std::string what = ltl::ToString(f);
  auto full = PlanningProblem::Create(env, f, {}, nullptr, Construction::kFull);
  auto otf =
      PlanningProblem::Create(env, f, {}, nullptr, Construction::kOnTheFly);
  ASSERT_TRUE(full && otf) << what;
  ASSERT_EQ((*otf)->construction(), Construction::kOnTheFly);
  const StepCostFn cost = MakeStepCost(env);
  for (PlannerKind kind :
       {PlannerKind::kSelp, PlannerKind::kUnconstrained, PlannerKind::kReprompt,
        PlannerKind::kBfs, PlannerKind::kOptimal}) {
    PlanOptions options;
    options.planner = kind;
    options.seed = seed;
    options.temperature = kind == PlannerKind::kReprompt ? 0.5 : 0.0;
    EmbeddedPlanner m1(ShippedPlannerWeights()), m2(ShippedPlannerWeights());
    auto a = RunPlanner(**full, &m1, cost, options);
    auto b = RunPlanner(**otf, &m2, cost, options);
    const std::string label = what + " / " + std::string(PlannerName(kind));
    ASSERT_EQ(a.has_value(), b.has_value()) << label;
    if (!a) {
      ASSERT_EQ(a.error().reason, b.error().reason) << label;
      continue;
    }
    ASSERT_EQ(a->stop_reason, b->stop_reason) << label;
    if (kind == PlannerKind::kBfs) {
      ASSERT_EQ(a->plan.size(), b->plan.size()) << label;
    } else if (kind == PlannerKind::kOptimal) {
      ASSERT_NEAR(Cost(cost, a->plan), Cost(cost, b->plan), 1e-6) << label;
    } else {
      ASSERT_EQ(a->plan, b->plan) << label;
    }
    ExpectSameMasks(**full, **otf, a->plan, label);
    ExpectSameMasks(**full, **otf, b->plan, label);
    if (kind == PlannerKind::kSelp || kind == PlannerKind::kBfs ||
        kind == PlannerKind::kOptimal) {
      auto checked = CheckPlan(f, Names(**otf, b->plan), &env, {});
      ASSERT_TRUE(checked) << label;
      EXPECT_TRUE(checked->accepted) << label;
    }
  }
}

// Even iterations fly a drone over `rooms` rooms, odd ones stack `blocks`
// blocks.
Environment RoomsOrBlocks(int iter, int rooms, int blocks) {
  return iter % 2 ? Blocks(blocks) : Rooms(rooms);
}

// A conjunction of `parts` random formulas over the environment's actions.
ltl::Formula RandomConjunction(ltl::FormulaFactory& factory,
                               std::mt19937_64& rng, const Environment& env,
                               int parts) {
  testing::RandomFormulaOptions options;
  options.atoms = env.ActionIds();
  options.max_size = 7;
  std::vector<ltl::Formula> conjuncts;
  for (int k = 0; k < parts; ++k) {
    conjuncts.push_back(testing::RandomFormula(factory, rng, options));
  }
  return factory.And(conjuncts);
}

TEST(ProductTest, MasksEqualTheFullDfaOnRandomConjunctions) {
  std::mt19937_64 rng(1818);
  for (int iter = 0; iter < 120; ++iter) {
    const Environment env = RoomsOrBlocks(iter, 4, 4);
    ltl::FormulaFactory factory;
    CompareConstructions(
        env, RandomConjunction(factory, rng, env, 2 + iter % 3), iter);
  }
}

// Breadth-first reachability of acceptance over (automaton state, domain
// state), with no memo: the oracle for the liveness search.
bool ReachesAcceptance(PlanningProblem& p, automata::State q, DomainState d) {
  std::set<std::pair<automata::State, DomainState>> seen{{q, d}};
  std::vector<std::pair<automata::State, DomainState>> frontier{{q, d}};
  while (!frontier.empty()) {
    const auto [s, x] = frontier.back();
    frontier.pop_back();
    if (p.automaton().IsAccepting(s)) return true;
    for (int a : p.FeasibleActions(x)) {
      const std::pair next{p.automaton().Step(s, a), p.Next(x, a)};
      if (seen.insert(next).second) frontier.push_back(next);
    }
  }
  return false;
}

// The memoised search settles every pair it meets (Tarjan's components):
// queried in random order from random reachable pairs, each answer equals
// the oracle's, on both constructions and both domains.
TEST(ProductTest, LivenessGivenTheDomainEqualsReachability) {
  std::mt19937_64 rng(2121);
  for (int iter = 0; iter < 80; ++iter) {
    const Environment env = RoomsOrBlocks(iter, 4, 5);
    ltl::FormulaFactory factory;
    const ltl::Formula f = RandomConjunction(factory, rng, env, 2 + iter % 3);
    for (Construction c : {Construction::kFull, Construction::kOnTheFly}) {
      auto problem = PlanningProblem::Create(env, f, {}, nullptr, c);
      ASSERT_TRUE(problem) << ltl::ToString(f);
      PlanningProblem& p = **problem;
      for (int walk = 0; walk < 12; ++walk) {
        automata::State q = p.automaton().initial();
        DomainState d = p.InitialDomainState();
        for (int step = 0; step < 6; ++step) {
          auto live = p.LiveGivenDomain(q, d);
          ASSERT_TRUE(live);
          ASSERT_EQ(*live, ReachesAcceptance(p, q, d))
              << ltl::ToString(f) << " walk " << walk << " step " << step;
          const std::vector<int> next = p.FeasibleActions(d);
          if (next.empty()) break;
          const int a = next[rng() % next.size()];
          q = p.automaton().Step(q, a);
          d = p.Next(d, a);
        }
      }
    }
  }
}

// Conjunctions of the mission patterns: visits, orderings, avoidances and
// reactions over one-hot rooms and blocks.
TEST(ProductTest, MasksEqualTheFullDfaOnMissionPatterns) {
  std::mt19937_64 rng(1919);
  for (int iter = 0; iter < 60; ++iter) {
    const DomainKind kind =
        iter % 2 ? DomainKind::kTabletop : DomainKind::kDrone;
    const int n = 5;
    const Environment env = kind == DomainKind::kDrone ? Rooms(n) : Blocks(n);
    auto room = [&] { return "r" + std::to_string(rng() % n); };
    std::string text = "F " + room();
    for (int k = 0; k < 2 + iter % 3; ++k) {
      const std::string a = room(), b = room();
      switch (rng() % 5) {
        case 0:
          text += " & F " + a;
          break;
        case 1:
          text += " & (!" + b + " U " + a + ")";
          break;
        case 2:
          text += " & G !" + a;
          break;
        case 3:
          text += " & G(" + a + " -> F " + b + ")";
          break;
        default:
          text += " & F(" + a + " & F " + b + ")";
          break;
      }
    }
    ltl::FormulaFactory factory;
    auto f = ltl::ParseFormula(factory, text);
    ASSERT_TRUE(f) << text;
    CompareConstructions(env, *f, iter);
  }
}

TEST(ProductTest, MasksEqualTheFullDfaOnGeneratedTasks) {
  for (DomainKind kind : {DomainKind::kDrone, DomainKind::kTabletop}) {
    TaskOptions options;
    options.domain = kind;
    options.split = Split::kTest;
    options.seed = 18;
    for (int i = 0; i < 12; ++i) {
      const GeneratedTask task = GenerateTask(options, i);
      ltl::FormulaFactory factory;
      auto f = ltl::ParseFormula(factory, task.formula);
      ASSERT_TRUE(f) << task.formula;
      CompareConstructions(task.env, *f, i);
    }
  }
}

TEST(ProductTest, AutoPicksOnTheFlyForLargeMissions) {
  const Environment small = Rooms(6), large = Rooms(20);
  ltl::FormulaFactory factory;
  auto a = PlanningProblem::Create(
      small, ltl::ParseFormula(factory, Mission(6)).value(), {});
  auto b = PlanningProblem::Create(
      large, ltl::ParseFormula(factory, Mission(20)).value(), {});
  ASSERT_TRUE(a && b);
  EXPECT_EQ((*a)->construction(), Construction::kFull);
  EXPECT_NE((*a)->full_dfa(), nullptr);
  EXPECT_EQ((*b)->construction(), Construction::kOnTheFly);
  EXPECT_EQ((*b)->full_dfa(), nullptr);
  EXPECT_EQ((*b)->automaton().num_components(), 21u);
}

// A jointly unsatisfiable conjunction whose conjuncts are each satisfiable:
// no syntactic shortcut sees it, the search must.
TEST(ProductTest, HiddenContradictionIsFoundBySearch) {
  const Environment env = Rooms(6);
  ltl::FormulaFactory factory;
  auto f = ltl::ParseFormula(factory, "F r2 & G(r2 -> F r3) & G !r3 & F r0");
  auto p =
      PlanningProblem::Create(env, *f, {}, nullptr, Construction::kOnTheFly);
  ASSERT_TRUE(p);
  EXPECT_TRUE((*p)->automaton().MaybeLive((*p)->automaton().initial()));
  auto live = (*p)->LiveGivenDomain((*p)->automaton().initial(), 0);
  ASSERT_TRUE(live);
  EXPECT_FALSE(*live);
  EmbeddedPlanner model(ShippedPlannerWeights());
  auto out = RunPlanner(**p, &model, MakeStepCost(env), {});
  ASSERT_FALSE(out);
  EXPECT_EQ(out.error().reason, "planning.unsatisfiable");
}

TEST(ProductTest, LivenessSearchIsBudgeted) {
  const Environment env = Rooms(10);
  ltl::FormulaFactory factory;
  // Each conjunct alone is satisfiable, together not: proving it dead
  // explores every subset of visited rooms, beyond a budget of 50.
  auto f = ltl::ParseFormula(
      factory,
      "F r0 & F r1 & F r2 & F r3 & F r4 & F r5 & F r6 & G(r7 -> F r8) & "
      "F r7 & G !r8");
  automata::Budget budget;
  budget.max_states = 50;
  auto p = PlanningProblem::Create(env, *f, budget, nullptr,
                                   Construction::kOnTheFly);
  ASSERT_TRUE(p);
  auto live = (*p)->LiveGivenDomain((*p)->automaton().initial(), 0);
  ASSERT_FALSE(live);
  EXPECT_EQ(live.error().reason, "planning.budget_exceeded");
}

void PlanLarge(const Environment& env, int n) {
  ltl::FormulaFactory factory;
  auto f = ltl::ParseFormula(factory, Mission(n));
  ASSERT_TRUE(f);
  auto p = PlanningProblem::Create(env, *f, {});
  ASSERT_TRUE(p) << p.error().ToString();
  ASSERT_EQ((*p)->construction(), Construction::kOnTheFly);
  const StepCostFn cost = MakeStepCost(env);
  for (PlannerKind kind : {PlannerKind::kSelp, PlannerKind::kReprompt,
                           PlannerKind::kBfs, PlannerKind::kOptimal}) {
    EmbeddedPlanner model(ShippedPlannerWeights());
    PlanOptions options;
    options.planner = kind;
    options.search_nodes = 20'000;
    auto out = RunPlanner(**p, &model, cost, options);
    ASSERT_TRUE(out) << out.error().ToString();
    auto checked = CheckPlan(*f, Names(**p, out->plan), &env, {});
    ASSERT_TRUE(checked) << checked.error().ToString();
    if (kind == PlannerKind::kReprompt) {
      // Reprompt checks the constraints so far only; it may stop short, but
      // never unsafely.
      EXPECT_FALSE(checked->violation.has_value());
      continue;
    }
    EXPECT_TRUE(checked->accepted) << PlannerName(kind);
    if (out->stop_reason == "search_budget") {
      ASSERT_TRUE(out->gap.has_value());
      EXPECT_GE(*out->gap, 0.0);
    }
  }
}

TEST(ProductTest, SixtyFourRoomsArePlannedSafeAndComplete) {
  PlanLarge(Rooms(64), 64);
}

TEST(ProductTest, ThirtyTwoBlocksArePlannedSafeAndComplete) {
  PlanLarge(Blocks(32), 32);
}

}  // namespace
}  // namespace selp::plan
