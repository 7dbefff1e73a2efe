// TabletopManip runs: the iiwa in ODE moving blocks into boxes.
#include <gtest/gtest.h>

#include "selp/sim/scenarios.h"
#include "selp/sim/simulate.h"

namespace selp::sim {
namespace {

domain::Environment SmallScene() {
  domain::Environment env;
  env.kind = domain::DomainKind::kTabletop;
  env.boxes = {{"tray", {0.0, 0.5, 0.0}, domain::kDefaultBoxSize, {}, {}},
               {"cup", {0.0, -0.5, 0.0}, {0.06, 0.06, 0.10}, {}, {}}};
  env.blocks = {{"a", {0.5, 0.1, 0.12}, "red", "rack1", "tray", {}, {}},
                {"b", {0.5, -0.1, 0.12}, "blue", "rack1", "cup", {}, {}},
                {"c", {0.45, 0.2, 0.02}, "green", "", "cup", {}, {}},
                {"far", {1.5, 0.0, 0.12}, "yellow", "", "tray", {}, {}}};
  return env;
}

TEST(TabletopTest, BlocksEndInsideTheirBoxes) {
  const domain::Environment env = GenerateTabletopScene(5);
  // Two blocks for one box (they take different cells) and one for another.
  std::vector<std::string> plan;
  const std::string first_box = env.blocks[0].target;
  for (const domain::Block& b : env.blocks) {
    if (b.target == first_box && plan.size() < 2) plan.push_back(b.id);
  }
  for (const domain::Block& b : env.blocks) {
    if (b.target != first_box) {
      plan.push_back(b.id);
      break;
    }
  }
  ASSERT_EQ(plan.size(), 3u);
  SimulationOptions options;
  options.trajectory = true;
  auto result = Simulate(env, plan, options);
  ASSERT_TRUE(result) << result.error().ToString();
  EXPECT_TRUE(result->success)
      << result->failure_reason << ": " << result->failure_detail;
  ASSERT_EQ(result->legs.size(), 3u);
  int total = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(result->legs[i].to, plan[i]);
    ASSERT_EQ(result->legs[i].phases.size(), 8u);
    EXPECT_EQ(result->legs[i].phases[2], 12);  // grasp hold
    EXPECT_EQ(result->legs[i].phases[6], 12);  // release hold
    total += result->legs[i].steps;
  }
  EXPECT_EQ(total, result->execution_steps);
  // The trajectory shows each block held in turn.
  std::vector<std::string> held;
  for (const TrajectorySample& s : result->trajectory) {
    if (!s.holding.empty() && (held.empty() || held.back() != s.holding)) {
      held.push_back(s.holding);
    }
  }
  EXPECT_EQ(held, plan);
}

TEST(TabletopTest, BlocksStackInASmallBoxAndOffTheTable) {
  auto result = Simulate(SmallScene(), {"b", "c", "a"});
  ASSERT_TRUE(result) << result.error().ToString();
  EXPECT_TRUE(result->success)
      << result->failure_reason << ": " << result->failure_detail;
  EXPECT_EQ(result->legs.size(), 3u);
}

TEST(TabletopTest, UnreachableBlockFailsBeforeMoving) {
  auto result = Simulate(SmallScene(), {"far"});
  ASSERT_TRUE(result);
  EXPECT_FALSE(result->success);
  EXPECT_EQ(result->failure_reason, "unreachable");
  EXPECT_EQ(result->failed_step, 0);
  EXPECT_EQ(result->execution_steps, 0);
  EXPECT_NE(result->failure_detail.find("'far'"), std::string::npos)
      << result->failure_detail;
}

TEST(TabletopTest, UnreachableSecondStepKeepsTheFirst) {
  auto result = Simulate(SmallScene(), {"a", "far"});
  ASSERT_TRUE(result);
  EXPECT_FALSE(result->success);
  EXPECT_EQ(result->failure_reason, "unreachable");
  EXPECT_EQ(result->failed_step, 1);
  ASSERT_EQ(result->legs.size(), 1u);
  EXPECT_EQ(result->execution_steps, result->legs[0].steps);
}

TEST(TabletopTest, BudgetBoundsTheRun) {
  SimulationOptions options;
  options.max_sim_time_s = 1.0;
  auto result = Simulate(SmallScene(), {"a", "b"}, options);
  ASSERT_TRUE(result);
  EXPECT_FALSE(result->success);
  EXPECT_EQ(result->failure_reason, "timeout");
  EXPECT_EQ(result->execution_steps, 48);
}

}  // namespace
}  // namespace selp::sim
