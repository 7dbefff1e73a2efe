// The planner registry is the one list of planners: the API schemas' enum,
// the console's choices and the evaluation defaults name exactly the
// registered planners, in order; planners are strategies made by name.
#include <fstream>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "selp/plan/planner.h"

#include "support/test_data.h"

namespace selp {
namespace {

using nlohmann::json;

std::string ReadSource(const std::string& relative) {
  std::ifstream in(testing::SourceDir() / relative, std::ios::binary);
  EXPECT_TRUE(in.good()) << relative;
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A planner that plans nothing, to try names with.
class NamedPlanner final : public plan::Planner {
 public:
  explicit NamedPlanner(std::string name) : name_(std::move(name)) {}
  std::string_view name() const override { return name_; }
  bool needs_model() const override { return false; }
  Result<plan::PlanOutcome> Plan(
      const plan::PlanRequestContext&) const override {
    return plan::PlanOutcome{};
  }

 private:
  std::string name_;
};

std::vector<std::string> Builtins() {
  std::vector<std::string> names = plan::PlannerNames();
  names.resize(5);  // plug-ins registered by other tests come after these
  return names;
}

TEST(PlannerRegistry, BuiltinsInOrder) {
  EXPECT_THAT(Builtins(), ::testing::ElementsAre("selp", "unconstrained",
                                                 "reprompt", "bfs", "optimal"));
  for (const std::string& name : plan::PlannerNames()) {
    const plan::Planner* planner = plan::FindPlanner(name);
    ASSERT_NE(planner, nullptr) << name;
    EXPECT_EQ(planner->name(), name);
    auto kind = plan::ParsePlannerKind(name);
    ASSERT_TRUE(kind.has_value());
    EXPECT_EQ(plan::PlannerName(*kind), name);
  }
  EXPECT_EQ(plan::FindPlanner("selp")->needs_model(), true);
  EXPECT_EQ(plan::FindPlanner("optimal")->needs_model(), false);
  EXPECT_EQ(plan::PlannerKind::kBfs, plan::ParsePlannerKind("bfs").value());
}

TEST(PlannerRegistry, UnknownNamesAreErrors) {
  auto kind = plan::ParsePlannerKind("dijkstra");
  ASSERT_FALSE(kind.has_value());
  EXPECT_EQ(kind.error().reason, "planning.unknown_planner");
  EXPECT_THAT(kind.error().message,
              ::testing::HasSubstr(
                  "(expected selp, unconstrained, reprompt, bfs or optimal"));
  EXPECT_EQ(plan::FindPlanner("dijkstra"), nullptr);
  auto duplicate = plan::RegisterPlanner(std::make_unique<NamedPlanner>("bfs"));
  ASSERT_FALSE(duplicate.has_value());
  EXPECT_EQ(duplicate.error().reason, "planning.duplicate_planner");
  auto invalid = plan::RegisterPlanner(std::make_unique<NamedPlanner>("A*"));
  ASSERT_FALSE(invalid.has_value());
  EXPECT_EQ(invalid.error().reason, "planning.invalid_planner_name");
  EXPECT_EQ(plan::PlannerNames().size(), 5u);
}

TEST(PlannerRegistry, SchemasListTheRegisteredPlanners) {
  const json request =
      json::parse(ReadSource("schemas/plan.request.schema.json"));
  EXPECT_EQ(
      request["properties"]["planner"]["enum"].get<std::vector<std::string>>(),
      Builtins());
  const json response =
      json::parse(ReadSource("schemas/plan.response.schema.json"));
  EXPECT_EQ(
      response["properties"]["planner"]["enum"].get<std::vector<std::string>>(),
      Builtins());
  // openapi.json takes the plan bodies from those schemas, not a copy.
  const json openapi = json::parse(ReadSource("schemas/openapi.json"));
  EXPECT_EQ(openapi["components"]["schemas"]["PlanRequest"]["$ref"],
            "plan.request.schema.json");
  EXPECT_EQ(openapi["components"]["schemas"]["PlanResponse"]["$ref"],
            "plan.response.schema.json");
}

TEST(PlannerRegistry, ConsoleAndEvaluationDefaultsListThem) {
  const std::string html = ReadSource("server/console/index.html");
  const auto begin = html.find("<select id=\"plan-planner\">");
  ASSERT_NE(begin, std::string::npos);
  const std::string select =
      html.substr(begin, html.find("</select>", begin) - begin);
  std::vector<std::string> options;
  const std::regex option("<option>([a-z_]+)</option>");
  for (auto it = std::sregex_iterator(select.begin(), select.end(), option);
       it != std::sregex_iterator(); ++it) {
    options.push_back((*it)[1]);
  }
  std::vector<std::string> sorted = Builtins();
  std::sort(sorted.begin(), sorted.end());
  std::sort(options.begin(), options.end());
  EXPECT_EQ(options, sorted);

  std::string all;
  for (const std::string& name : Builtins())
    all += (all.empty() ? "" : ",") + name;
  EXPECT_THAT(ReadSource("docker/compose.yaml"), ::testing::HasSubstr(all));
  EXPECT_THAT(ReadSource("docker/k8s/eval-job.yaml"),
              ::testing::HasSubstr(all));
}

}  // namespace
}  // namespace selp
