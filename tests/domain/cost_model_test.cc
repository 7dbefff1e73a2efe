// The planner's cost model (core/domain/cost_model.h) against the
// simulator: median |estimate - simulated ET| / ET over generated plans.
#include "selp/domain/cost_model.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "selp/sim/scenarios.h"
#include "selp/sim/simulate.h"

namespace selp::domain {
namespace {

using namespace motion;

TEST(MotionTest, TrapezoidProfile) {
  EXPECT_EQ(TrapezoidDuration(0, 1, 1), 0);
  EXPECT_DOUBLE_EQ(TrapezoidDuration(0.5, 1, 1), 2 * std::sqrt(0.5));
  EXPECT_DOUBLE_EQ(TrapezoidDuration(3, 1, 1), 4);
  for (double d : {0.3, 1.0, 2.5}) {
    const double t = TrapezoidDuration(d, 1, 1);
    double last = 0;
    for (int i = 0; i <= 100; ++i) {
      const ProfileState p = TrapezoidAt(d, 1, 1, t * i / 100);
      EXPECT_GE(p.s, last - 1e-12);
      EXPECT_LE(p.v, 1 + 1e-12);
      last = p.s;
    }
    EXPECT_DOUBLE_EQ(TrapezoidAt(d, 1, 1, t).s, d);
    EXPECT_EQ(TrapezoidAt(d, 1, 1, t).v, 0);
  }
}

TEST(MotionTest, ArcsGoAroundTheBase) {
  const Vec3 base{0, 0, 0};
  const Vec3 a{0.5, 0, 0.3}, b{0, 0.5, 0.3};
  const Vec3 mid = ArcPoint(a, b, base, 0.5);
  EXPECT_NEAR(std::hypot(mid[0], mid[1]), 0.5, 1e-12);
  EXPECT_NEAR(ArcLength(a, b, base), 0.5 * std::numbers::pi / 2, 1e-3);
  // Never through the back (azimuth +-180 degrees): +170 -> -170 goes the
  // long way, through 0.
  const double t = 170 * std::numbers::pi / 180;
  const Vec3 c{0.5 * std::cos(t), 0.5 * std::sin(t), 0.3};
  const Vec3 d{0.5 * std::cos(t), -0.5 * std::sin(t), 0.3};
  EXPECT_NEAR(ArcPoint(c, d, base, 0.5)[0], 0.5, 1e-12);
}

TEST(CostModelTest, DroneLegsFollowTheProfile) {
  const Environment env = sim::GenerateAtriumBuilding(2, 3);
  const CostModel model(env);
  ASSERT_EQ(model.num_actions(), 12);
  const Vec3& p = env.rooms[4].position;
  const double d = std::sqrt(std::pow(p[0] - env.start[0], 2) +
                             std::pow(p[1] - env.start[1], 2) +
                             std::pow(p[2] - env.start[2], 2));
  EXPECT_DOUBLE_EQ(model.StepCost(-1, 4), 48 * TrapezoidDuration(d, 1, 1) +
                                              CostModel::kDroneLegOffset);
  EXPECT_EQ(model.StepCost(3, 3), 1);  // already there: one control step
  EXPECT_DOUBLE_EQ(
      model.PlanCost({4, 7, 1}),
      model.StepCost(-1, 4) + model.StepCost(4, 7) + model.StepCost(7, 1));
  EXPECT_EQ(model.PlanCost({}), 0);
  EXPECT_THROW((void)model.StepCost(-2, 0), std::exception);
  EXPECT_THROW((void)model.StepCost(0, 12), std::exception);
}

TEST(CostModelTest, TabletopMovesCostTheirPhases) {
  const Environment env = sim::GenerateTabletopScene(2);
  const CostModel model(env);
  ASSERT_EQ(model.num_actions(), 16);
  for (int a = 0; a < 16; ++a) {
    // Two holds plus six moving phases; at least the vertical moves.
    EXPECT_GT(model.StepCost(-1, a), 2 * kHoldSteps + 100);
    EXPECT_LT(model.StepCost(-1, a), 600);
  }
}

double MedianRelativeError(bool drone, int plans) {
  std::vector<double> errors;
  for (int i = 0; i < plans; ++i) {
    const Environment env =
        drone ? sim::GenerateAtriumBuilding(100 + i, 3 + i % 2)
              : sim::GenerateTabletopScene(200 + i);
    const int length = drone ? 4 + i % 4 : 2 + i % 2;
    const std::vector<std::string> plan = sim::RandomPlan(env, 300 + i, length);
    auto result = sim::Simulate(env, plan);
    EXPECT_TRUE(result && result->success)
        << (result ? result->failure_detail : result.error().ToString());
    if (!result || !result->success) continue;
    std::vector<int> actions;
    for (const std::string& id : plan) actions.push_back(env.ActionIndex(id));
    const double estimate = CostModel(env).PlanCost(actions);
    errors.push_back(std::fabs(estimate - result->execution_steps) /
                     result->execution_steps);
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_EQ(errors.size(), std::size_t(plans));
  if (errors.empty()) return 1;
  const double median = errors[errors.size() / 2];
  std::cout << (drone ? "DroneNav" : "TabletopManip") << ": median |estimate - "
            << "ET| / ET = " << median * 100 << " % (max "
            << errors.back() * 100 << " %) over " << errors.size()
            << " plans\n";
  return median;
}

TEST(CostModelAgreementTest, DroneWithinTenPercent) {
  const double median = MedianRelativeError(true, 50);
  ::testing::Test::RecordProperty("median_relative_error_percent",
                                  std::to_string(median * 100));
  EXPECT_LE(median, 0.10);
}

TEST(CostModelAgreementTest, TabletopWithinTenPercent) {
  const double median = MedianRelativeError(false, 50);
  ::testing::Test::RecordProperty("median_relative_error_percent",
                                  std::to_string(median * 100));
  EXPECT_LE(median, 0.10);
}

}  // namespace
}  // namespace selp::domain
