// The Simulate() API and the /simulate JSON handler: input errors,
// response shape, determinism and concurrent runs.
#include "selp/sim/simulate.h"

#include <cmath>
#include <limits>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "selp/service/simulate_service.h"
#include "selp/sim/scenarios.h"

namespace selp::sim {

// The /simulate JSON layer is service/'s; its tests stay next to the
// simulator's.
using service::SimulateJson;
namespace {

using nlohmann::json;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<std::string> Pointers(const Error& e) {
  std::vector<std::string> out;
  for (const Violation& v : e.violations) out.push_back(v.pointer);
  return out;
}

json DroneBody() {
  const domain::Environment env = GenerateAtriumBuilding(3, 3);
  return {{"env", domain::EnvironmentToJson(env)},
          {"plan", RandomPlan(env, 5, 5)}};
}

json TabletopBody() {
  const domain::Environment env = GenerateTabletopScene(2);
  return {{"env", domain::EnvironmentToJson(env)},
          {"plan", RandomPlan(env, 4, 2)}};
}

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

TEST(SimulateJsonTest, StrictRequestFields) {
  json body = DroneBody();
  body["extra"] = 1;
  body["render"] = "png";
  body["trajectory"] = "yes";
  auto r = SimulateJson(body);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().reason, "request.invalid_field");
  EXPECT_THAT(Pointers(r.error()), ::testing::UnorderedElementsAre(
                                       "/extra", "/render", "/trajectory"));

  r = SimulateJson(json{{"plan", {"a"}}});
  ASSERT_FALSE(r);
  EXPECT_THAT(Pointers(r.error()), ElementsAre("/env"));

  r = SimulateJson(json::array());
  ASSERT_FALSE(r);

  body = DroneBody();
  body["max_sim_time_s"] = 1e9;
  r = SimulateJson(body);
  ASSERT_FALSE(r);
  EXPECT_THAT(Pointers(r.error()), ElementsAre("/max_sim_time_s"));
}

TEST(SimulateJsonTest, EnvironmentErrorsKeepTheirPointers) {
  json body = DroneBody();
  body["env"]["rooms"][2]["position"][1] =
      std::numeric_limits<double>::quiet_NaN();
  auto r = SimulateJson(body);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().reason, "env.invalid");
  EXPECT_THAT(Pointers(r.error()), ElementsAre("/env/rooms/2/position/1"));

  body["bogus"] = true;  // both kinds of problem: one error with all of them
  r = SimulateJson(body);
  ASSERT_FALSE(r);
  EXPECT_THAT(Pointers(r.error()),
              ElementsAre("/bogus", "/env/rooms/2/position/1"));
}

TEST(SimulateJsonTest, ResponseShape) {
  json body = DroneBody();
  body["render"] = "svg";
  body["trajectory"] = true;
  auto r = SimulateJson(body);
  ASSERT_TRUE(r) << r.error().ToString();
  const json& out = *r;
  EXPECT_TRUE(out["success"].get<bool>());
  EXPECT_FALSE(out.contains("failure_reason"));
  EXPECT_EQ(out["control_hz"], 48);
  EXPECT_EQ(out["physics_hz"], 240);
  EXPECT_EQ(out["legs"].size(), 5u);
  EXPECT_TRUE(out["legs"][0].contains("to"));
  EXPECT_GT(out["execution_steps"].get<int>(), 0);
  EXPECT_GT(out["trajectory"].size(), 10u);
  EXPECT_TRUE(out["trajectory"][0].contains("position"));
  EXPECT_THAT(out["svg"].get<std::string>(), HasSubstr("<svg"));
  EXPECT_THAT(out["svg"].get<std::string>(), HasSubstr(">room1<"));

  body = DroneBody();
  body["max_sim_time_s"] = 0.5;
  r = SimulateJson(body);
  ASSERT_TRUE(r);
  EXPECT_FALSE((*r)["success"].get<bool>());
  EXPECT_EQ((*r)["failure_reason"], "timeout");
  EXPECT_EQ((*r)["failed_step"], 0);
  EXPECT_FALSE(r->contains("trajectory"));
  EXPECT_FALSE(r->contains("svg"));
}

TEST(SimulateJsonTest, TwoRunsAreIdentical) {
  for (json body : {DroneBody(), TabletopBody()}) {
    body["render"] = "svg";
    body["trajectory"] = true;
    auto a = SimulateJson(body);
    auto b = SimulateJson(body);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->dump(), b->dump());
  }
}

TEST(SimulateJsonTest, ConcurrentRunsAreIdentical) {
  json drone = DroneBody(), arm = TabletopBody();
  drone["trajectory"] = true;
  arm["trajectory"] = true;
  auto drone_alone = SimulateJson(drone);
  auto arm_alone = SimulateJson(arm);
  ASSERT_TRUE(drone_alone && arm_alone);
  std::string results[4];
  std::thread t1([&] {
    results[0] = SimulateJson(drone)->dump();
    results[1] = SimulateJson(arm)->dump();
  });
  std::thread t2([&] {
    results[2] = SimulateJson(arm)->dump();
    results[3] = SimulateJson(drone)->dump();
  });
  t1.join();
  t2.join();
  EXPECT_EQ(results[0], drone_alone->dump());
  EXPECT_EQ(results[3], drone_alone->dump());
  EXPECT_EQ(results[1], arm_alone->dump());
  EXPECT_EQ(results[2], arm_alone->dump());
}

}  // namespace
}  // namespace selp::sim
