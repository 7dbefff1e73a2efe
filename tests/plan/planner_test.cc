#include "selp/plan/planner.h"

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"
#include "selp/ltl/trace_eval.h"
#include "selp/plan/embedded_planner.h"
#include "selp/plan/plan_checker.h"

#include "support/random_formula.h"

namespace selp::plan {
namespace {

using domain::DomainKind;
using domain::Environment;

Environment RandomEnv(std::mt19937_64& rng, DomainKind kind, int n) {
  auto coord = [&] { return static_cast<double>(rng() % 2000) / 1000.0 - 1; };
  Environment env;
  env.kind = kind;
  if (kind == DomainKind::kDrone) {
    for (int i = 0; i < n; ++i) {
      env.rooms.push_back({"r" + std::to_string(i),
                           0,
                           {coord(), coord(), 0.25 + 0.5 * (rng() % 3)},
                           domain::kDefaultRoomSize,
                           {},
                           {}});
    }
  } else {
    env.boxes.push_back(
        {"box_a", {0.3, 0.3, 0}, domain::kDefaultBoxSize, {}, {}});
    env.boxes.push_back(
        {"box_b", {-0.3, 0.3, 0}, domain::kDefaultBoxSize, {}, {}});
    for (int i = 0; i < n; ++i) {
      env.blocks.push_back(
          {"r" + std::to_string(i),
           {0.5 * coord(), 0.2 + 0.3 * std::fabs(coord()), 0.12},
           "red",
           "rack_1",
           i % 2 ? "box_a" : "box_b",
           {},
           {}});
    }
  }
  return env;
}

std::vector<std::string> Names(const PlanningProblem& p,
                               const std::vector<int>& plan) {
  std::vector<std::string> out;
  for (int a : plan) out.push_back(p.actions()[a]);
  return out;
}

bool Accepted(ltl::Formula f, const std::vector<std::string>& plan) {
  if (plan.empty()) return false;
  ltl::NamedTrace trace;
  for (const auto& a : plan) trace.push_back({a});
  return ltl::HoldsLtlf(f, trace);
}

// Every domain-feasible plan of 1..max_len steps, in lexicographic order.
void ForEachPlan(const PlanningProblem& p, int max_len,
                 const std::function<void(const std::vector<int>&)>& visit) {
  std::vector<int> plan;
  std::function<void(DomainState)> rec = [&](DomainState d) {
    if (!plan.empty()) visit(plan);
    if (static_cast<int>(plan.size()) == max_len) return;
    for (int a : p.FeasibleActions(d)) {
      plan.push_back(a);
      rec(p.Next(d, a));
      plan.pop_back();
    }
  };
  rec(p.InitialDomainState());
}

class PlannerPropertyTest : public ::testing::TestWithParam<DomainKind> {};

// On random small environments and formulas: selp plans are accepted by the
// direct evaluator; "unsatisfiable" is confirmed by brute force; optimal is
// the brute-force optimum and never costs more than another planner's plan.
TEST_P(PlannerPropertyTest, SafeCompleteAndOptimal) {
  std::mt19937_64 rng(GetParam() == DomainKind::kDrone ? 101 : 202);
  const EmbeddedPlanner model(ShippedPlannerWeights());
  const int n = 4, max_len = GetParam() == DomainKind::kDrone ? 6 : 4;
  int satisfiable = 0, unsatisfiable = 0;
  for (int iter = 0; iter < 250; ++iter) {
    const Environment env = RandomEnv(rng, GetParam(), n);
    ltl::FormulaFactory factory;
    testing::RandomFormulaOptions fo;
    fo.atoms = env.ActionIds();
    fo.max_size = 10;
    const ltl::Formula f = testing::RandomFormula(factory, rng, fo);
    auto problem = PlanningProblem::Create(env, f, {});
    ASSERT_TRUE(problem.has_value()) << problem.error().ToString();
    const StepCostFn cost = MakeStepCost(env);

    PlanOptions options;
    options.seed = iter;
    EmbeddedPlanner embedded(ShippedPlannerWeights());
    auto selp = RunPlanner(**problem, &embedded, cost, options);
    options.planner = PlannerKind::kOptimal;
    auto optimal = RunPlanner(**problem, nullptr, cost, options);
    options.planner = PlannerKind::kBfs;
    auto bfs = RunPlanner(**problem, nullptr, cost, options);

    // Brute force over short plans (all of them for the tabletop).
    double brute_best = std::numeric_limits<double>::infinity();
    std::size_t brute_shortest = std::numeric_limits<std::size_t>::max();
    ForEachPlan(**problem, max_len, [&](const std::vector<int>& plan) {
      if (!Accepted(f, Names(**problem, plan))) return;
      double c = 0;
      for (std::size_t i = 0; i < plan.size(); ++i) {
        c += cost(i ? plan[i - 1] : -1, plan[i]);
      }
      brute_best = std::min(brute_best, c);
      brute_shortest = std::min(brute_shortest, plan.size());
    });

    if (!selp) {
      ASSERT_EQ(selp.error().reason, "planning.unsatisfiable")
          << ltl::ToString(f);
      ASSERT_FALSE(optimal.has_value());
      // Tabletop plans have at most n steps: brute force is exhaustive.
      EXPECT_TRUE(std::isinf(brute_best)) << ltl::ToString(f);
      ++unsatisfiable;
      continue;
    }
    ++satisfiable;
    const auto plan = Names(**problem, selp->plan);
    ASSERT_TRUE(Accepted(f, plan)) << ltl::ToString(f);
    auto check = CheckPlan(f, plan, &env, {});
    ASSERT_TRUE(check.has_value());
    EXPECT_TRUE(check->accepted);
    ASSERT_TRUE(optimal.has_value());
    ASSERT_TRUE(Accepted(f, Names(**problem, optimal->plan)));
    ASSERT_TRUE(bfs.has_value());
    ASSERT_TRUE(Accepted(f, Names(**problem, bfs->plan)));
    double c_opt = 0, c_selp = 0, c_bfs = 0;
    for (std::size_t i = 0; i < optimal->plan.size(); ++i) {
      c_opt += cost(i ? optimal->plan[i - 1] : -1, optimal->plan[i]);
    }
    for (std::size_t i = 0; i < selp->plan.size(); ++i) {
      c_selp += cost(i ? selp->plan[i - 1] : -1, selp->plan[i]);
    }
    for (std::size_t i = 0; i < bfs->plan.size(); ++i) {
      c_bfs += cost(i ? bfs->plan[i - 1] : -1, bfs->plan[i]);
    }
    EXPECT_LE(c_opt, c_selp + 1e-9);
    EXPECT_LE(c_opt, c_bfs + 1e-9);
    if (!std::isinf(brute_best)) {
      EXPECT_LE(c_opt, brute_best + 1e-9) << ltl::ToString(f);
      EXPECT_EQ(bfs->plan.size(), brute_shortest) << ltl::ToString(f);
    }
    if (optimal->plan.size() <= static_cast<std::size_t>(max_len)) {
      EXPECT_NEAR(c_opt, brute_best, 1e-9) << ltl::ToString(f);
    }
    (void)model;
  }
  EXPECT_GT(satisfiable, 50);
  EXPECT_GT(unsatisfiable, 5);
}

INSTANTIATE_TEST_SUITE_P(Domains, PlannerPropertyTest,
                         ::testing::Values(DomainKind::kDrone,
                                           DomainKind::kTabletop));

class PlannerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937_64 rng(7);
    drone_ = RandomEnv(rng, DomainKind::kDrone, 5);
    tabletop_ = RandomEnv(rng, DomainKind::kTabletop, 5);
  }
  Result<PlanOutcome> Plan(const Environment& env, const std::string& text,
                           PlanOptions options) {
    auto f = ltl::ParseFormula(factory_, text);
    EXPECT_TRUE(f.has_value());
    auto problem = PlanningProblem::Create(env, *f, {});
    if (!problem) return Unexpected(problem.error());
    problems_.push_back(std::move(*problem));
    return RunPlanner(*problems_.back(), &model_, MakeStepCost(env), options);
  }
  ltl::FormulaFactory factory_;
  Environment drone_, tabletop_;
  EmbeddedPlanner model_{ShippedPlannerWeights()};
  std::vector<std::unique_ptr<PlanningProblem>> problems_;
};

TEST_F(PlannerTest, PendingOrderIsReadFromTheFormula) {
  auto f = ltl::ParseFormula(
      factory_, "F r0 & F r1 & F r2 & (!r1 U r0) & F(r2 & F r3) & G !r4");
  ASSERT_TRUE(f);
  auto problem = PlanningProblem::Create(drone_, *f, {});
  ASSERT_TRUE(problem);
  using Order = std::vector<std::pair<int, int>>;
  auto order = (*problem)->PendingOrder({});
  ASSERT_TRUE(order);
  std::sort(order->begin(), order->end());
  EXPECT_EQ(*order, (Order{{0, 1}, {2, 3}}));
  order = (*problem)->PendingOrder({0});  // r0 visited: r1 is free
  ASSERT_TRUE(order);
  EXPECT_EQ(*order, (Order{{2, 3}}));
  order = (*problem)->PendingOrder({0, 2, 3});
  ASSERT_TRUE(order);
  EXPECT_TRUE(order->empty());
}

TEST_F(PlannerTest, SameSeedSamePlanDifferentSeedsExplore) {
  PlanOptions options;
  options.temperature = 2.0;
  const std::string spec = "F r0 & F r1 & F r2 & F r3 & F r4";
  std::set<std::vector<int>> seen;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    options.seed = seed;
    auto a = Plan(drone_, spec, options);
    auto b = Plan(drone_, spec, options);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->plan, b->plan);
    seen.insert(a->plan);
  }
  EXPECT_GT(seen.size(), 2u);
}

TEST_F(PlannerTest, TabletopMovesEachBlockOnce) {
  // Possible for a drone (r0, r1, r0), impossible when blocks move once.
  const std::string spec = "F(r0 & F(r1 & F r0))";
  EXPECT_TRUE(Plan(drone_, spec, {}).has_value());
  auto t = Plan(tabletop_, spec, {});
  ASSERT_FALSE(t.has_value());
  EXPECT_EQ(t.error().reason, "planning.unsatisfiable");
  // Liveness accounts for consumed blocks: after r0, r1 must not be used
  // up before... every plan moves distinct blocks and satisfies the spec.
  PlanOptions options;
  options.temperature = 1.0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    options.seed = seed;
    auto plan =
        Plan(tabletop_, "F r0 & F r1 & (!r2 U r0) & G(r1 -> F r3)", options);
    ASSERT_TRUE(plan.has_value());
    std::set<int> distinct(plan->plan.begin(), plan->plan.end());
    EXPECT_EQ(distinct.size(), plan->plan.size());
  }
}

TEST_F(PlannerTest, DroneNeverVisitsARoomTwiceInARow) {
  // F(r0 & X r0) needs r0 twice in a row: not in this domain.
  auto p = Plan(drone_, "F(r0 & X r0)", {});
  ASSERT_FALSE(p.has_value());
  EXPECT_EQ(p.error().reason, "planning.unsatisfiable");
  auto q = Plan(drone_, "F(r0 & X X r0)", {});
  ASSERT_TRUE(q.has_value());
}

TEST_F(PlannerTest, UnknownPropositionIsAnError) {
  auto p = Plan(drone_, "F kitchen", {});
  ASSERT_FALSE(p.has_value());
  EXPECT_EQ(p.error().reason, "planning.unknown_proposition");
}

TEST_F(PlannerTest, UnconstrainedAndRepromptAreBounded) {
  for (PlannerKind kind :
       {PlannerKind::kUnconstrained, PlannerKind::kReprompt}) {
    PlanOptions options;
    options.planner = kind;
    options.temperature = 1.0;
    EmbeddedPlanner untrained(PlannerWeights::Untrained());
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      options.seed = seed;
      auto f = ltl::ParseFormula(factory_, "F r0 & G(r1 -> F r2) & !r3 U r4");
      auto problem = PlanningProblem::Create(drone_, *f, {});
      auto out =
          RunPlanner(**problem, &untrained, MakeStepCost(drone_), options);
      ASSERT_TRUE(out.has_value());
      EXPECT_LE(out->plan.size(), 2 * 5 + 4u);
    }
  }
}

TEST_F(PlannerTest, MaxStepsIsHonoured) {
  PlanOptions options;
  options.max_steps = 2;
  auto p = Plan(drone_, "F r0 & F r1 & F r2 & F r3", options);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->plan.size(), 2u);
  EXPECT_EQ(p->stop_reason, "max_steps");
}

TEST_F(PlannerTest, ResampleModeIsSafeToo) {
  PlanOptions options;
  options.mask_mode = MaskMode::kResample;
  options.temperature = 1.0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    options.seed = seed;
    auto f = ltl::ParseFormula(factory_, "F r0 & F r1 & !r1 U r2 & G !r3");
    auto p = Plan(drone_, "F r0 & F r1 & !r1 U r2 & G !r3", options);
    ASSERT_TRUE(p.has_value());
    EXPECT_TRUE(Accepted(*f, Names(*problems_.back(), p->plan)));
  }
}

TEST(PlanCheckerTest, ViolationsCompletionsAndDomainRules) {
  ltl::FormulaFactory factory;
  auto f = ltl::ParseFormula(factory, "F a & F b & (!b U a) & G !c").value();
  auto ok = CheckPlan(f, {"a", "b"}, nullptr, {"a", "b", "c"});
  ASSERT_TRUE(ok.has_value());
  EXPECT_TRUE(ok->accepted);

  auto early = CheckPlan(f, {"c", "a", "b"}, nullptr, {"a", "b", "c"});
  ASSERT_TRUE(early.has_value());
  ASSERT_TRUE(early->violation.has_value());
  EXPECT_EQ(early->violation->step, 0);
  EXPECT_EQ(early->violation->action, "c");
  EXPECT_EQ(early->violation->conjunct, "G!c");

  auto order = CheckPlan(f, {"b", "a"}, nullptr, {"a", "b", "c"});
  ASSERT_TRUE(order->violation.has_value());
  EXPECT_EQ(order->violation->conjunct, "!b U a");

  auto partial = CheckPlan(f, {"a"}, nullptr, {"a", "b", "c"});
  ASSERT_FALSE(partial->accepted);
  ASSERT_FALSE(partial->violation.has_value());
  EXPECT_EQ(*partial->completion, std::vector<std::string>{"b"});

  auto unknown = CheckPlan(f, {"a", "zzz"}, nullptr, {"a", "b", "c"});
  ASSERT_FALSE(unknown.has_value());
  EXPECT_EQ(unknown.error().violations[0].pointer, "/plan/1");

  Environment env;
  env.kind = DomainKind::kDrone;
  for (const char* id : {"a", "b", "c"}) {
    env.rooms.push_back({id, 0, {0, 0, 0}, domain::kDefaultRoomSize, {}, {}});
  }
  auto twice = CheckPlan(f, {"a", "a", "b"}, &env, {});
  ASSERT_TRUE(twice->violation.has_value());
  EXPECT_EQ(twice->violation->reason, "domain_rule");
  EXPECT_EQ(twice->violation->step, 1);
}

TEST(EmbeddedPlannerTest, TrainingIsDeterministic) {
  TrainingOptions options;
  options.tasks_per_domain = 15;
  options.layouts = 5;
  auto a = TrainPlanner(options);
  auto b = TrainPlanner(options);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->weights.w, b->weights.w);
  EXPECT_GT(a->top1_accuracy, 0.5);
  auto parsed = ParsePlannerWeights(PlannerWeightsToJson(a->weights));
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->w, a->weights.w);
  EXPECT_FALSE(ParsePlannerWeights("{\"weights\": [1]}").has_value());
}

TEST(EmbeddedPlannerTest, ShippedWeightsAreTrained) {
  EXPECT_NE(ShippedPlannerWeights().description.find("trained: selp train"),
            std::string::npos);
}

}  // namespace
}  // namespace selp::plan
