// The dataset generator and the evaluation harness (eval/): datasets
// are deterministic, satisfiable, /plan-ready and varied in their English;
// the evaluator's metrics behave and shard reports merge exactly.
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selp/eval/dataset.h"
#include "selp/eval/metrics.h"
#include "selp/eval/report.h"
#include "selp/eval/runner.h"
#include "selp/service/endpoints.h"
#include "selp/service/plan_service.h"

namespace selp::eval {
namespace {

using nlohmann::json;

std::vector<json> Generate(domain::DomainKind domain, int tasks,
                           std::uint64_t seed,
                           plan::Split split = plan::Split::kTest) {
  DatasetOptions options;
  options.domain = domain;
  options.tasks = tasks;
  options.seed = seed;
  options.split = split;
  auto rows = GenerateDataset(options);
  EXPECT_TRUE(rows) << rows.error().ToString();
  return rows ? *rows : std::vector<json>{};
}

std::vector<DatasetRow> Read(const std::vector<json>& rows) {
  std::stringstream text;
  for (const json& r : rows) text << r.dump() << "\n";
  auto read = ReadDataset(text, "test.jsonl", true);
  EXPECT_TRUE(read) << read.error().ToString();
  return read ? *read : std::vector<DatasetRow>{};
}

// In-process endpoints, as `selp eval` without --server builds them: the
// endpoint table's routes over one shared context.
Endpoints Local() {
  static const service::EndpointContext context(
      service::EndpointOptions{},
      std::make_shared<const service::BackendRegistry>(
          service::BackendRegistry::WithEmbedded()));
  const auto route = [](std::string_view path) -> Endpoint {
    const service::Endpoint* endpoint = service::FindEndpoint("POST", path);
    EXPECT_NE(endpoint, nullptr) << path;
    return [endpoint](const json& b) {
      return service::CallEndpoint(context, *endpoint, b);
    };
  };
  Endpoints ep;
  ep.translate = route("/translate");
  ep.equivalent = route("/equivalent");
  ep.plan = route("/plan");
  ep.check = route("/check");
  ep.simulate = route("/simulate");
  return ep;
}

RunOptions Options(std::vector<std::string> planners, Source source) {
  RunOptions options;
  for (const std::string& p : planners)
    options.variants.push_back(*ParseVariant(p));
  options.source = source;
  options.concurrency = 2;
  return options;
}

// A report without the measured timings.
json Deterministic(json report) {
  for (json& s : report["summaries"]) {
    s.erase("pt");
    for (auto& [n, b] : s["by_constraints"].items()) b.erase("pt");
  }
  for (json& t : report["tasks"]) {
    if (t.contains("translation")) t["translation"].erase("ms");
    for (auto& [label, r] : t["results"].items()) r.erase("planning_ms");
  }
  return json{{"summaries", report["summaries"]}, {"tasks", report["tasks"]}};
}

TEST(DatasetTest, GenerationIsDeterministic) {
  const auto a = Generate(domain::DomainKind::kDrone, 15, 5);
  const auto b = Generate(domain::DomainKind::kDrone, 15, 5);
  const auto c = Generate(domain::DomainKind::kDrone, 15, 6);
  ASSERT_EQ(a.size(), 15u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(DatasetTest, DefaultTestSplitHas100LayoutsDisjointFromTraining) {
  std::set<std::string> test_layouts, test_envs, train_envs;
  for (const json& row : Generate(domain::DomainKind::kDrone, 500, 7)) {
    test_layouts.insert(row["layout_id"].get<std::string>());
    test_envs.insert(row["env"].dump());
  }
  EXPECT_EQ(test_layouts.size(), 100u);
  EXPECT_EQ(test_envs.size(), 100u);
  for (const json& row :
       Generate(domain::DomainKind::kDrone, 200, 7, plan::Split::kTrain)) {
    train_envs.insert(row["env"].dump());
    EXPECT_THAT(row["layout_id"].get<std::string>(),
                testing::HasSubstr("-train-"));
  }
  for (const std::string& env : train_envs) {
    EXPECT_EQ(test_envs.count(env), 0u)
        << "a training layout is in the test set";
  }
}

TEST(DatasetTest, RowsArePlanRequestsWithGroundTruth) {
  const service::BackendRegistry backends =
      service::BackendRegistry::WithEmbedded();
  for (auto domain :
       {domain::DomainKind::kDrone, domain::DomainKind::kTabletop}) {
    for (const json& row : Generate(domain, 8, 11)) {
      ASSERT_TRUE(row.contains("ground_truth"));
      EXPECT_EQ(row["num_constraints"].get<std::size_t>(),
                row["constraints"].size());
      EXPECT_GE(row["num_constraints"].get<int>(), 1);
      EXPECT_LE(row["num_constraints"].get<int>(), 5);
      json body = PlanRequestOf(row);
      EXPECT_FALSE(body.contains("ground_truth"));
      EXPECT_FALSE(body.contains("id"));
      body["planner"] = "optimal";
      auto answer = service::PlanJson(body, backends, {});
      ASSERT_TRUE(answer) << answer.error().ToString();
      EXPECT_TRUE((*answer)["verdict"]["safe"].get<bool>()) << row["id"];
      // The raw row, ground truth included, is no /plan request.
      EXPECT_FALSE(service::PlanJson(row, backends, {}));
    }
  }
}

TEST(DatasetTest, SeveralPhrasingsPerPattern) {
  for (auto domain :
       {domain::DomainKind::kDrone, domain::DomainKind::kTabletop}) {
    std::map<std::string, std::set<int>> phrasings;
    std::set<int> main_phrasings;
    for (const json& row : Generate(domain, 150, 3)) {
      main_phrasings.insert(row["ground_truth"]["task_phrasing"].get<int>());
      for (const json& c : row["ground_truth"]["constraints"]) {
        phrasings[c["pattern"]].insert(c["phrasing"].get<int>());
      }
    }
    EXPECT_GE(main_phrasings.size(), 3u);
    EXPECT_EQ(phrasings.size(), domain == domain::DomainKind::kDrone ? 7u : 5u);
    for (const auto& [pattern, used] : phrasings) {
      EXPECT_GE(used.size(), 3u) << pattern;
    }
  }
}

TEST(DatasetTest, BadRowsAreLocatedByLine) {
  const auto rows = Generate(domain::DomainKind::kDrone, 2, 1);
  std::stringstream text;
  text << rows[0].dump() << "\n\n{\"id\": 3\n";
  auto read = ReadDataset(text, "d.jsonl", true);
  ASSERT_FALSE(read);
  EXPECT_EQ(read.error().reason, "eval.dataset_invalid");
  EXPECT_THAT(read.error().message, testing::StartsWith("d.jsonl:3:"));
  json missing = rows[1];
  missing.erase("env");
  std::stringstream text2(rows[0].dump() + "\n" + missing.dump() + "\n");
  read = ReadDataset(text2, "d.jsonl", true);
  ASSERT_FALSE(read);
  EXPECT_THAT(read.error().message, testing::HasSubstr("d.jsonl:2:"));
  EXPECT_THAT(read.error().message, testing::HasSubstr("env"));
}

TEST(EvaluatorTest, SelpIsSafeFromFormulasUnconstrainedIsNot) {
  const auto rows = Read(Generate(domain::DomainKind::kDrone, 20, 3));
  auto tasks = RunEvaluation(
      rows, Options({"selp", "unconstrained"}, Source::kFormula), Local);
  ASSERT_TRUE(tasks) << tasks.error().ToString();
  const json report =
      MakeReport(*tasks, Options({"selp", "unconstrained"}, Source::kFormula),
                 DatasetInfo(rows));
  const json& selp = report["summaries"][0];
  const json& unconstrained = report["summaries"][1];
  for (const char* key :
       {"sf", "cp", "et", "pt", "by_constraints", "planner"}) {
    EXPECT_TRUE(selp.contains(key)) << key;
  }
  EXPECT_EQ(selp["planner"], "selp");
  EXPECT_EQ(selp["tasks"], 20);
  EXPECT_DOUBLE_EQ(selp["sf"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(selp["cp"].get<double>(), 100.0);
  EXPECT_GT(selp["et"].get<double>(), 0.0);
  EXPECT_LT(unconstrained["sf"].get<double>(), 100.0);
  EXPECT_TRUE(selp["translation"].is_null());
  int by_n = 0;
  for (const auto& [n, b] : selp["by_constraints"].items())
    by_n += b["tasks"].get<int>();
  EXPECT_EQ(by_n, 20);
  // The report files render every planner.
  const std::string md = MarkdownReport(report);
  EXPECT_THAT(md, testing::HasSubstr("| selp | 100.0 | 100.0 |"));
  EXPECT_THAT(md, testing::HasSubstr("| unconstrained |"));
  const std::string svg =
      SvgByConstraints(report["summaries"], "sf", "SF", "SF (%)");
  EXPECT_THAT(svg, testing::StartsWith("<svg"));
  EXPECT_THAT(svg, testing::HasSubstr("unconstrained"));
}

TEST(EvaluatorTest, FromTextTranslatesAndShardsMergeExactly) {
  const auto rows = Read(Generate(domain::DomainKind::kDrone, 12, 4));
  RunOptions whole = Options({"selp", "bfs"}, Source::kText);
  auto all = RunEvaluation(rows, whole, Local);
  ASSERT_TRUE(all) << all.error().ToString();
  const json single = MakeReport(*all, whole, DatasetInfo(rows));
  const json& t = single["summaries"][0]["translation"];
  ASSERT_TRUE(t.is_object());
  EXPECT_GE(t["command_accuracy"].get<double>(), 80.0);
  EXPECT_TRUE(t["accuracy_no_voting"].is_number());
  EXPECT_TRUE(single["summaries"][0]["by_constraints"]
                  .begin()
                  ->at("translation")
                  .is_object());

  std::vector<json> shards;
  for (int i = 0; i < 2; ++i) {
    RunOptions part = whole;
    part.shard_index = i;
    part.shard_count = 2;
    part.concurrency = 1 + i;
    auto tasks = RunEvaluation(rows, part, Local);
    ASSERT_TRUE(tasks) << tasks.error().ToString();
    EXPECT_EQ(tasks->size(), i == 0 ? 6u : 6u);
    shards.push_back(MakeReport(*tasks, part, DatasetInfo(rows)));
  }
  auto merged = MergeReports({shards[1], shards[0]});
  ASSERT_TRUE(merged) << merged.error().ToString();
  EXPECT_TRUE((*merged)["complete_merge"].get<bool>());
  EXPECT_EQ(Deterministic(*merged), Deterministic(single));

  // Overlapping or foreign reports do not merge.
  EXPECT_FALSE(MergeReports({shards[0], shards[0]}));
  json other = shards[1];
  other["from"] = "formula";
  EXPECT_FALSE(MergeReports({shards[0], other}));
}

TEST(EvaluatorTest, PlanningErrorsAreUnsafeTransportErrorsStopTheRun) {
  const auto rows = Read(Generate(domain::DomainKind::kDrone, 3, 9));
  auto failing = [] {
    Endpoints ep = Local();
    ep.plan = [](const json&) -> Result<json> {
      return MakeError(ErrorCode::kInvalidArgument, "planning.unsatisfiable",
                       "no plan");
    };
    return ep;
  };
  auto tasks =
      RunEvaluation(rows, Options({"selp"}, Source::kFormula), failing);
  ASSERT_TRUE(tasks);
  const json s =
      Summarise(*tasks, VariantJson(*ParseVariant("selp")), "formula");
  EXPECT_EQ(s["errors"], 3);
  EXPECT_DOUBLE_EQ(s["sf"].get<double>(), 0.0);
  EXPECT_EQ((*tasks)[0]["results"]["selp"]["error"]["reason"],
            "planning.unsatisfiable");

  auto down = [] {
    Endpoints ep = Local();
    ep.plan = [](const json&) -> Result<json> {
      return MakeError(ErrorCode::kUnavailable, "client.unreachable",
                       "connection refused");
    };
    return ep;
  };
  auto stopped = RunEvaluation(rows, Options({"selp"}, Source::kFormula), down);
  ASSERT_FALSE(stopped);
  EXPECT_EQ(stopped.error().reason, "client.unreachable");
}

TEST(EvaluatorTest, OptionsAreChecked) {
  EXPECT_FALSE(ParseVariant(""));
  EXPECT_FALSE(ParseVariant("a:b:c:d"));
  auto v = ParseVariant("selp:embedded_untrained:resample");
  ASSERT_TRUE(v);
  EXPECT_EQ(v->backend, "embedded_untrained");
  EXPECT_EQ(v->mask_mode, "resample");
  RunOptions options = Options({"selp", "selp"}, Source::kText);
  EXPECT_FALSE(options.Validate());
  options = Options({"selp"}, Source::kText);
  options.shard_index = 2;
  options.shard_count = 2;
  EXPECT_FALSE(options.Validate());
}

}  // namespace
}  // namespace selp::eval
