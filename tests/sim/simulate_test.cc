// The Simulate() API: input errors. (The /simulate JSON handler's tests are
// in tests/service/simulate_service_test.cc.)
#include "selp/sim/simulate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selp/sim/scenarios.h"

#include "support/violations.h"

namespace selp::sim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::Pointers;

TEST(SimulateTest, EmptyPlanIsAnError) {
  const domain::Environment env = GenerateAtriumBuilding(1, 3);
  for (const auto& plan :
       {std::vector<std::string>{}, std::vector<std::string>{"DONE"}}) {
    auto r = Simulate(env, plan);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_EQ(r.error().reason, "sim.empty_plan");
    EXPECT_THAT(Pointers(r.error()), ElementsAre("/plan"));
  }
}

TEST(SimulateTest, UnknownActionsAreLocated) {
  const domain::Environment env = GenerateAtriumBuilding(1, 3);
  auto r = Simulate(env, {"room1", "room2", "room3", "attic", "nowhere"});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().reason, "sim.unknown_action");
  EXPECT_THAT(Pointers(r.error()), ElementsAre("/plan/3", "/plan/4"));
  EXPECT_THAT(r.error().violations[0].detail, HasSubstr("'attic'"));
}

TEST(SimulateTest, TrailingDoneIsIgnored) {
  const domain::Environment env = GenerateAtriumBuilding(1, 3);
  auto with = Simulate(env, {"room1", "DONE"});
  auto without = Simulate(env, {"room1"});
  ASSERT_TRUE(with && without);
  EXPECT_EQ(with->execution_steps, without->execution_steps);
  auto inside = Simulate(env, {"DONE", "room1"});
  ASSERT_FALSE(inside);
  EXPECT_THAT(Pointers(inside.error()), ElementsAre("/plan/0"));
}

TEST(SimulateTest, BadOptionsAndScenesAreErrors) {
  const domain::Environment drone = GenerateAtriumBuilding(1, 3);
  SimulationOptions options;
  options.max_sim_time_s = 0;
  auto r = Simulate(drone, {"room1"}, options);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().reason, "sim.invalid_options");

  domain::Environment grounded = drone;
  grounded.start = {0, 0, 0};
  r = Simulate(grounded, {"room1"});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().reason, "sim.invalid_scene");
  EXPECT_THAT(Pointers(r.error()), ElementsAre("/env/start/2"));

  domain::Environment arm = GenerateTabletopScene(1);
  arm.arm.joints[3] = 3.0;  // beyond +-120 degrees
  arm.blocks[0].position[2] = -0.5;
  r = Simulate(arm, {arm.blocks[1].id});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().reason, "sim.invalid_scene");
  EXPECT_THAT(Pointers(r.error()),
              ElementsAre("/env/blocks/0/position/2", "/env/arm/joints/3"));
}

}  // namespace
}  // namespace selp::sim
