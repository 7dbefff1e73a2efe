// The /simulate JSON handler (service/src/simulate_service.cc): strict
// request fields, located errors, response shape, determinism and
// concurrent runs.
#include "selp/service/simulate_service.h"

#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "selp/sim/scenarios.h"

#include "support/violations.h"

namespace selp::service {
namespace {

using nlohmann::json;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::Pointers;

json DroneBody() {
  const domain::Environment env = sim::GenerateAtriumBuilding(3, 3);
  return {{"env", domain::EnvironmentToJson(env)},
          {"plan", sim::RandomPlan(env, 5, 5)}};
}

json TabletopBody() {
  const domain::Environment env = sim::GenerateTabletopScene(2);
  return {{"env", domain::EnvironmentToJson(env)},
          {"plan", sim::RandomPlan(env, 4, 2)}};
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
}  // namespace selp::service
