#include "selp/sim/drone.h"

#include <cmath>

#include <gtest/gtest.h>

#include "selp/sim/scenarios.h"
#include "selp/sim/simulate.h"

namespace selp::sim {
namespace {

double Distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) +
                   (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

double Speed(const DroneState& s) {
  return std::sqrt(s.velocity[0] * s.velocity[0] +
                   s.velocity[1] * s.velocity[1] +
                   s.velocity[2] * s.velocity[2]);
}

TEST(DroneParamsTest, DerivedRpmsMatchGymPybulletDrones) {
  const DroneParams p;
  EXPECT_NEAR(p.HoverRpm(), 14468.4, 0.1);
  EXPECT_NEAR(p.MaxRpm(), 21702.6, 0.1);
}

TEST(DroneFlightTest, HoverHoldsPosition) {
  const Vec3 hover{0.3, -0.2, 1.0};
  DroneFlight flight(hover, {});
  double drift = 0;
  for (int i = 0; i < 5 * 48; ++i) {  // 5 s
    ASSERT_TRUE(flight.Step(hover, {0, 0, 0}));
    drift = std::max(drift, Distance(flight.state().position, hover));
  }
  EXPECT_LT(drift, 0.02);
  EXPECT_NEAR(flight.time(), 5.0, 1e-12);
}

TEST(DroneFlightTest, HoverRecoversFromAnOffsetStart) {
  const Vec3 hover{0, 0, 1};
  DroneFlight flight({0.05, -0.03, 1.02}, {});
  double late_drift = 0;
  for (int i = 0; i < 5 * 48; ++i) {
    ASSERT_TRUE(flight.Step(hover, {0, 0, 0}));
    if (i >= 3 * 48) {
      late_drift =
          std::max(late_drift, Distance(flight.state().position, hover));
    }
  }
  EXPECT_LT(late_drift, 0.02);
}

// A 0.5 m step of the position target (no feed-forward). The DSL PID
// gets within 5 cm fast on every axis, overshoots sideways by a few cm and
// then creeps in on its integral term (P = 0.4; see docs/simulation.md,
// "Drone PID").
TEST(DroneFlightTest, StepResponsesSettle) {
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE(axis);
    Vec3 target{0, 0, 1};
    target[std::size_t(axis)] += 0.5;
    DroneFlight flight({0, 0, 1}, {});
    int settled_at = -1;
    double overshoot = 0;
    for (int i = 0; i < 12 * 48; ++i) {
      ASSERT_TRUE(flight.Step(target, {0, 0, 0}));
      const DroneState s = flight.state();
      overshoot = std::max(
          overshoot, s.position[std::size_t(axis)] - target[std::size_t(axis)]);
      if (Distance(s.position, target) < 0.05) {
        if (settled_at < 0) settled_at = i;
      } else {
        settled_at = -1;
      }
    }
    ASSERT_GE(settled_at, 0) << "never settled within 5 cm";
    EXPECT_LT(settled_at / 48.0, 1.5);
    EXPECT_LT(overshoot, 0.05);
    EXPECT_LT(Distance(flight.state().position, target), 0.02);
    EXPECT_LT(Speed(flight.state()), 0.05);
  }
}

TEST(DroneFlightTest, LandingOnTheGroundIsACrash) {
  DroneFlight flight({0, 0, 0.3}, {});
  bool ok = true;
  for (int i = 0; i < 10 * 48 && ok; ++i) ok = flight.Step({0, 0, -1}, {});
  EXPECT_FALSE(ok);
  EXPECT_TRUE(flight.crashed());
  EXPECT_EQ(flight.crash_reason(), "hit the ground");
  const int steps = flight.control_steps();
  EXPECT_FALSE(flight.Step({0, 0, 1}, {}));  // stays crashed
  EXPECT_EQ(flight.control_steps(), steps);
}

TEST(DroneFlightTest, StaticBoxesAreObstacles) {
  DroneFlight flight({0, 0, 1}, {{{1, 0, 1}, {0.1, 1, 1}, "a wall"}});
  bool ok = true;
  for (int i = 0; i < 5 * 48 && ok; ++i) ok = flight.Step({2, 0, 1}, {});
  EXPECT_FALSE(ok);
  EXPECT_EQ(flight.crash_reason(), "hit a wall");
}

class BuildingTest : public ::testing::TestWithParam<int> {};

TEST_P(BuildingTest, EveryRoomIsReached) {
  const int floors = GetParam();
  const domain::Environment env = GenerateAtriumBuilding(40 + floors, floors);
  ASSERT_EQ(env.rooms.size(), 12u);
  const std::vector<std::string> plan = RandomPlan(env, 7, 12);
  auto result = Simulate(env, plan);
  ASSERT_TRUE(result) << result.error().ToString();
  EXPECT_TRUE(result->success) << result->failure_detail;
  ASSERT_EQ(result->legs.size(), 12u);
  int total = 0;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    EXPECT_EQ(result->legs[i].to, plan[i]);
    EXPECT_GT(result->legs[i].steps, 0);
    total += result->legs[i].steps;
  }
  EXPECT_EQ(total, result->execution_steps);
  EXPECT_EQ(result->control_hz, 48);
  EXPECT_EQ(result->physics_hz, 240);
  EXPECT_DOUBLE_EQ(result->sim_time_s, result->execution_steps / 48.0);
}

INSTANTIATE_TEST_SUITE_P(ThreeAndFourFloors, BuildingTest,
                         ::testing::Values(3, 4));

TEST(DroneRunTest, ARoomUnderTheFloorIsACrash) {
  domain::Environment env;
  env.rooms = {{"up", 0, {0, 0, 1}, domain::kDefaultRoomSize, {}, {}},
               {"down", 0, {0.5, 0, -1}, domain::kDefaultRoomSize, {}, {}}};
  auto result = Simulate(env, {"up", "down"});
  ASSERT_TRUE(result);
  EXPECT_FALSE(result->success);
  EXPECT_EQ(result->failure_reason, "crash");
  EXPECT_EQ(result->failed_step, 1);
  EXPECT_EQ(result->legs.size(), 1u);
  EXPECT_NE(result->failure_detail.find("hit the ground"), std::string::npos)
      << result->failure_detail;
}

TEST(DroneRunTest, AFarRoomTimesOutWithinTheBudget) {
  domain::Environment env;
  env.rooms = {{"far", 0, {1000, 0, 1}, domain::kDefaultRoomSize, {}, {}}};
  SimulationOptions options;
  options.max_sim_time_s = 5;
  auto result = Simulate(env, {"far"}, options);
  ASSERT_TRUE(result);
  EXPECT_FALSE(result->success);
  EXPECT_EQ(result->failure_reason, "timeout");
  EXPECT_EQ(result->failed_step, 0);
  EXPECT_EQ(result->execution_steps, 5 * 48);
}

}  // namespace
}  // namespace selp::sim
