// selpd's API routes in-process over real sockets: each endpoint answers
// exactly what the service functions (and so the CLI's --jsonl modes)
// answer, and a catalogue of bad inputs gets its documented status and
// problem body while the server stays up.
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "selp/common/json_request.h"
#include "selp/server/api_routes.h"
#include "selp/server/http_server.h"
#include "selp/service/endpoints.h"
#include "selp/service/ltl_service.h"
#include "selp/service/plan_service.h"
#include "selp/service/problem.h"
#include "selp/service/translate_service.h"

#include "server/background_server.h"
#include "server/wire_client.h"
#include "support/test_data.h"

namespace selp::server {
namespace {

using namespace wire;  // NOLINT: the test client

Json ExamplePlanRequest() {
  std::ifstream in(selp::testing::SourceDir() /
                   "data/examples/plan_drone.json");
  Json body = Json::parse(in, nullptr, false);
  EXPECT_TRUE(body.is_object()) << "data/examples/plan_drone.json";
  return body;
}

// Drops the measured times, which differ between two runs.
Json WithoutTiming(Json body) {
  body.erase("timing_ms");
  return body;
}

class ApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    HttpServerOptions options;
    options.port = 0;
    options.http_threads = 2;
    options.max_body_bytes = std::size_t{1} << 20;
    server_ = std::make_unique<HttpServer>(options);
    AddApiRoutes(*server_, Options(), Backends());
    serving_ = std::make_unique<testing::BackgroundServer>(*server_);
    ASSERT_TRUE(serving_->started());
    port_ = serving_->port();
  }

  void TearDown() override { serving_.reset(); }

  static ApiOptions Options() {
    ApiOptions api;
    api.limits.ltl.budget.max_states = 5000;
    api.limits.ltl.parse.max_depth = 1000;
    return api;
  }
  static std::shared_ptr<const service::BackendRegistry> Backends() {
    return std::make_shared<const service::BackendRegistry>(
        service::BackendRegistry::WithEmbedded());
  }

  WireResponse Post(const std::string& path, const std::string& body) {
    return Request(port_, WithBody("POST", path, body));
  }
  WireResponse Post(const std::string& path, const Json& body) {
    return Post(path, body.dump());
  }

  std::unique_ptr<HttpServer> server_;
  std::unique_ptr<testing::BackgroundServer> serving_;
  int port_{0};
};

TEST_F(ApiTest, PlanAnswersWhatTheServiceAnswers) {
  const Json body = ExamplePlanRequest();
  const WireResponse response = Post("/plan", body);
  ASSERT_EQ(response.status, 200) << response.body;
  EXPECT_EQ(response.Header("content-type"), "application/json");
  const Json answer = response.BodyJson();
  const auto direct = service::PlanJson(
      body, service::BackendRegistry::WithEmbedded(), service::PlanLimits{});
  ASSERT_TRUE(direct.has_value()) << direct.error().ToString();
  EXPECT_EQ(WithoutTiming(answer), WithoutTiming(*direct));
  EXPECT_TRUE(answer["verdict"]["safe"].get<bool>());
  EXPECT_TRUE(answer["verdict"]["complete"].get<bool>());
  EXPECT_FALSE(answer["plan"].empty());
  EXPECT_TRUE(answer["timing_ms"].is_object());

  // Metrics are recorded once a response has been written: poll briefly.
  const std::string calls =
      "selp_backend_calls_total{backend=\"embedded\"} " +
      std::to_string(answer["decoding"]["model_calls"].get<int>());
  const std::string requests =
      "selp_http_requests_total{route=\"/plan\",method=\"POST\","
      "status=\"200\"} 1";
  std::string metrics;
  for (const auto give_up = Clock::now() + 5s; Clock::now() < give_up;
       std::this_thread::sleep_for(10ms)) {
    metrics = Request(port_, Get("/metrics")).body;
    if (metrics.find(requests) != std::string::npos) break;
  }
  EXPECT_NE(metrics.find(calls), std::string::npos) << metrics;
  EXPECT_NE(metrics.find(requests), std::string::npos) << metrics;
  // The same specification again: its automata come from the cache.
  EXPECT_EQ(Post("/plan", body).status, 200);
  metrics = Request(port_, Get("/metrics")).body;
  EXPECT_EQ(metrics.find("selp_automaton_cache_hits_total 0\n"),
            std::string::npos)
      << metrics;
}

TEST_F(ApiTest, EveryPlannerAnswers) {
  Json body = ExamplePlanRequest();
  for (const char* planner :
       {"selp", "unconstrained", "reprompt", "bfs", "optimal"}) {
    body["planner"] = planner;
    const WireResponse response = Post("/plan", body);
    EXPECT_EQ(response.status, 200) << planner << ": " << response.body;
    EXPECT_EQ(response.BodyJson().value("planner", ""), planner);
  }
}

TEST_F(ApiTest, PlanFromLanguageTranslatesEachPartAndConjoins) {
  Json body = ExamplePlanRequest();
  body.erase("formula");
  body.erase("main_formula");
  body["task"] = "visit the lab, the storage and the kitchen";
  body["constraints"] = {"do not go to the storage before the lab",
                         "never enter the office"};
  const WireResponse response = Post("/plan", body);
  ASSERT_EQ(response.status, 200) << response.body;
  const Json answer = response.BodyJson();
  const Json& translation = answer["translation"];
  EXPECT_EQ(translation["task"]["formula"], "Fkitchen & Flab & Fstorage");
  ASSERT_EQ(translation["constraints"].size(), 2u);
  EXPECT_EQ(translation["constraints"][0]["formula"], "!storage U lab");
  EXPECT_EQ(translation["constraints"][1]["formula"], "G!office");
  EXPECT_EQ(answer["main_formula"], "Fkitchen & Flab & Fstorage");
  // The conjunction is the hand-written specification of the example.
  const WireResponse same = Post(
      "/equivalent",
      Json{{"a", answer["formula"]}, {"b", ExamplePlanRequest()["formula"]}});
  ASSERT_EQ(same.status, 200) << same.body;
  EXPECT_TRUE(same.BodyJson()["equivalent"].get<bool>());
  EXPECT_TRUE(answer["verdict"]["safe"].get<bool>());
  EXPECT_TRUE(answer["verdict"]["complete"].get<bool>());
  const Json from_formula = Post("/plan", ExamplePlanRequest()).BodyJson();
  EXPECT_EQ(answer["plan"], from_formula["plan"]);
  EXPECT_FALSE(from_formula.contains("translation"));

  // An untranslatable constraint is pointed at by its index.
  body["constraints"][1] = "the weather is lovely";
  const WireResponse bad = Post("/plan", body);
  ExpectProblem(bad, 400, "translate.no_translation");
  EXPECT_EQ(bad.BodyJson()["errors"][0]["pointer"], "/constraints/1")
      << bad.body;
}

TEST_F(ApiTest, CosafePlansAreGoodPrefixes) {
  Json body = ExamplePlanRequest();
  body.erase("main_formula");
  body["semantics"] = "cosafe";
  // "the kitchen, and right after it the lab", X strong: the plan cannot
  // stop at the kitchen.
  body["formula"] = "F(kitchen & X lab) & (!storage U lab)";
  const WireResponse response = Post("/plan", body);
  ASSERT_EQ(response.status, 200) << response.body;
  const Json answer = response.BodyJson();
  EXPECT_EQ(answer["semantics"], "cosafe");
  EXPECT_EQ(answer["formula"], "F(kitchen & Xlab) & (!storage U lab)");
  EXPECT_TRUE(answer["verdict"]["safe"].get<bool>());
  const auto& plan = answer["plan"];
  const auto kitchen = std::find(plan.begin(), plan.end(), "kitchen");
  ASSERT_NE(kitchen, plan.end());
  ASSERT_NE(kitchen + 1, plan.end());
  EXPECT_EQ(*(kitchen + 1), "lab");

  body["formula"] = "F lab & G !office";  // "never" has no good prefix
  const WireResponse safety = Post("/plan", body);
  ExpectProblem(safety, 400, "plan.not_cosafe");
  EXPECT_EQ(safety.BodyJson()["errors"][0]["pointer"], "/formula");
}

TEST_F(ApiTest, CheckSimulateEquivalentAutomatonAndVote) {
  const Json env = ExamplePlanRequest()["env"];
  const Json check = {{"formula", "F lab & G !office"},
                      {"plan", {"office", "lab"}},
                      {"env", env}};
  WireResponse r = Post("/check", check);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_FALSE(r.BodyJson()["accepted"].get<bool>());
  EXPECT_EQ(r.BodyJson()["violation"]["step"], 0);
  EXPECT_EQ(r.BodyJson(), *service::CheckJson(check, {}));

  // An empty plan gets a shortest completion.
  r = Post(
      "/check",
      Json{{"formula", "F a"}, {"plan", Json::array()}, {"props", {"a", "b"}}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.BodyJson()["completion"], Json({"a"}));
  // The main task decides completeness, and the reason says so.
  Json partial = ExamplePlanRequest();
  partial["formula"] = "F lab";
  partial["main_formula"] = "F office";
  r = Post("/plan", partial);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_FALSE(r.BodyJson()["verdict"]["complete"].get<bool>());
  EXPECT_NE(r.BodyJson()["verdict"]["reason"].get<std::string>().find(
                "does not complete the main task"),
            std::string::npos)
      << r.body;

  r = Post("/simulate", Json{{"env", env}, {"plan", {"kitchen", "lab"}}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_TRUE(r.BodyJson()["success"].get<bool>());
  EXPECT_GT(r.BodyJson()["execution_steps"].get<int>(), 0);
  EXPECT_EQ(r.BodyJson()["legs"].size(), 2u);

  const Json equivalent = {{"a", "!b U a"}, {"b", "F a & (a R !b)"}};
  r = Post("/equivalent", equivalent);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.BodyJson(), *service::LtlEquivalent(equivalent, {}));
  r = Post("/equivalent", Json{{"a", "F a"}, {"b", "G a"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_FALSE(r.BodyJson()["equivalent"].get<bool>());
  EXPECT_TRUE(r.BodyJson()["witness"].is_array());

  r = Post("/automaton", Json{{"formula", "F a & G !b"},
                              {"props", {"a", "b"}},
                              {"alphabet", "onehot"},
                              {"format", "hoa"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_NE(r.BodyJson().value("hoa", "").find("HOA: v1"), std::string::npos);

  const Json translate = {
      {"text", "go to the kitchen, then the lab, and never the office"},
      {"env", env},
      {"seed", 3}};
  r = Post("/translate", translate);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(WithoutTiming(r.BodyJson()),
            WithoutTiming(*service::TranslateJson(translate, {})));
  const auto same =
      service::LtlEquivalent(Json{{"a", r.BodyJson()["formula"]},
                                  {"b", "F(kitchen & F lab) & G !office"}},
                             {});
  ASSERT_TRUE(same.has_value());
  EXPECT_TRUE((*same)["equivalent"].get<bool>()) << r.body;

  r = Post("/vote", Json{{"candidates", {"F a & F b", "F b & F a", "F a"}}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.BodyJson()["votes"][0]["count"], 2);
}

// format "stats" and semantics "ltl" on /automaton answer what the service
// answers (build time aside).
TEST_F(ApiTest, AutomatonStatsAndLtlSemantics) {
  const Json stats_body = {
      {"formula", "F a & F b"}, {"alphabet", "onehot"}, {"format", "stats"}};
  WireResponse r = Post("/automaton", stats_body);
  ASSERT_EQ(r.status, 200) << r.body;
  Json stats = r.BodyJson();
  EXPECT_FALSE(stats.contains("transitions")) << r.body;
  EXPECT_EQ(stats["semantics"], "ltlf");
  // Start, a seen, b seen, both: no sink; every state has both letters.
  EXPECT_EQ(stats["stats"]["states"], 4);
  EXPECT_EQ(stats["stats"]["transitions"], 8);
  EXPECT_EQ(stats["stats"]["edges"], 7);
  EXPECT_EQ(stats["stats"]["accepting"], 1);
  EXPECT_EQ(stats["stats"]["letters"], 2);
  EXPECT_GE(stats["stats"]["build_ms"].get<double>(), 0.0);
  auto local = service::LtlAutomaton(stats_body, {});
  ASSERT_TRUE(local.has_value());
  stats["stats"].erase("build_ms");
  (*local)["stats"].erase("build_ms");
  EXPECT_EQ(stats, *local);

  const Json ltl_body = {
      {"formula", "G F a"}, {"semantics", "ltl"}, {"format", "hoa"}};
  r = Post("/automaton", ltl_body);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.BodyJson(), *service::LtlAutomaton(ltl_body, {}));
  EXPECT_EQ(r.BodyJson()["semantics"], "ltl");
  EXPECT_NE(r.BodyJson()["hoa"].get<std::string>().find("Acceptance: 1 Inf(0)"),
            std::string::npos)
      << r.body;
  EXPECT_EQ(r.BodyJson()["acceptance_sets"], 1);
  const Json gba = r.BodyJson();  // the loop must not range over a temporary
  for (const auto& t : gba["transitions"]) {
    EXPECT_TRUE(t.contains("marks")) << t;
  }
  r = Post("/automaton", Json{{"formula", "G F a & F b"},
                              {"semantics", "ltl"},
                              {"format", "stats"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.BodyJson()["stats"]["acceptance_sets"], 2);
  EXPECT_EQ(r.BodyJson()["stats"]["letters"], 4);

  // The DFA answers name their semantics too; old fields are unchanged.
  r = Post("/automaton", Json{{"formula", "F a"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.BodyJson()["semantics"], "ltlf");
  EXPECT_TRUE(r.BodyJson().contains("sink"));
}

TEST_F(ApiTest, BackendsAreListed) {
  const WireResponse r = Request(port_, Get("/backends"));
  ASSERT_EQ(r.status, 200) << r.body;
  const Json body = r.BodyJson();
  std::vector<std::string> names;
  for (const Json& b : body["backends"]) names.push_back(b["name"]);
  EXPECT_EQ(names,
            (std::vector<std::string>{"embedded", "embedded_untrained"}));
}

struct BadInput {
  std::string name, path, body;
  int status;
  std::string reason;
};

// Bodies of the catalogue; `env` is the example's environment.
std::vector<BadInput> Catalogue() {
  const Json request = ExamplePlanRequest();
  const std::string env = request["env"].dump();
  auto plan = [&](const std::string& extra) {
    return R"({"env":)" + env + "," + extra + "}";
  };
  Json conjuncts = {
      {"formula", ""}, {"props", Json::array()}, {"alphabet", "full"}};
  for (int i = 0; i < 8; ++i) {
    const std::string p = "p" + std::to_string(i), q = "q" + std::to_string(i);
    std::string& formula = conjuncts["formula"].get_ref<std::string&>();
    formula += (i ? " & F(" : "F(") + p + " & X(X(X(" + q + "))))";
    conjuncts["props"].push_back(p);
    conjuncts["props"].push_back(q);
  }
  const std::string independent_conjuncts = conjuncts.dump();
  return {
      {"malformed json", "/plan", R"({"env": )", 400, "request.malformed_json"},
      {"not an object", "/plan", "[1, 2]", 400, "request.invalid_field"},
      {"empty object", "/plan", "{}", 400, "request.invalid_field"},
      {"unknown field", "/plan", plan(R"("formula": "F lab", "colour": 1)"),
       400, "request.invalid_field"},
      {"formula wrong type", "/plan", plan(R"("formula": 7)"), 400,
       "request.invalid_field"},
      {"seed wrong type", "/plan", plan(R"("formula": "F lab", "seed": "x")"),
       400, "request.invalid_field"},
      {"negative max_steps", "/plan",
       plan(R"("formula": "F lab", "max_steps": -1)"), 400,
       "request.invalid_field"},
      {"temperature not finite", "/plan",
       plan(R"("formula": "F lab", "temperature": 1e999)"), 400,
       "request.malformed_json"},
      {"unknown planner", "/plan",
       plan(R"("formula": "F lab", "planner": "magic")"), 400,
       "planning.unknown_planner"},
      {"unknown backend", "/plan",
       plan(R"("formula": "F lab", "backend": "gpt-9")"), 400,
       "backend.unknown"},
      {"unparsable formula", "/plan", plan(R"("formula": "F (lab &")"), 400,
       "ltl.parse.unexpected_end"},
      {"unknown proposition", "/plan", plan(R"("formula": "F garage")"), 400,
       "planning.unknown_proposition"},
      {"unsatisfiable", "/plan", plan(R"("formula": "F lab & G !lab")"), 400,
       "planning.unsatisfiable"},
      {"formula nesting bomb", "/plan",
       plan(R"("formula": ")" + std::string(5000, '(') + "lab" +
            std::string(5000, ')') + "\""),
       400, "ltl.parse.too_deep"},
      {"json nesting bomb", "/plan", std::string(200000, '['), 400,
       "request.too_deep"},
      {"no rooms", "/plan",
       R"({"env":{"domain":"drone","rooms":[]},"formula":"F a"})", 400,
       "env.invalid"},
      {"duplicate room", "/plan",
       R"({"env":{"domain":"drone","rooms":[{"id":"a","floor":1,"position":[0,0,1]},{"id":"a","floor":1,"position":[1,0,1]}]},"formula":"F a"})",
       400, "env.invalid"},
      {"non-finite position", "/plan",
       R"({"env":{"domain":"drone","rooms":[{"id":"a","floor":1,"position":[0,"x",1]}]},"formula":"F a"})",
       400, "env.invalid"},
      {"unknown domain", "/plan",
       R"({"env":{"domain":"submarine"},"formula":"F a"})", 400, "env.invalid"},
      {"check without plan", "/check", R"({"formula":"F a","props":["a"]})",
       400, "request.invalid_field"},
      {"check empty plan, unsatisfiable", "/check",
       R"({"formula":"!a","plan":[],"props":["a"]})", 400,
       "planning.unsatisfiable"},
      {"check empty plan, always violated", "/check",
       R"({"formula":"G !a","plan":[],"props":["a"]})", 400,
       "planning.unsatisfiable"},
      {"check without actions", "/check", R"({"formula":"true","plan":[]})",
       400, "planning.no_actions"},
      {"check empty plan, unsatisfiable in env", "/check",
       R"({"env":)" + env + R"(,"formula":"F lab & G !lab","plan":[]})", 400,
       "planning.unsatisfiable"},
      {"check unknown action", "/check",
       R"({"formula":"F a","plan":["zz"],"props":["a"]})", 400,
       "planning.unknown_action"},
      {"simulate empty plan", "/simulate",
       R"({"env":)" + env + R"(,"plan":[]})", 400, "sim.empty_plan"},
      {"simulate unknown action", "/simulate",
       R"({"env":)" + env + R"(,"plan":["garage"]})", 400,
       "sim.unknown_action"},
      {"simulate bad render", "/simulate",
       R"({"env":)" + env + R"(,"plan":["lab"],"render":"png"})", 400,
       "request.invalid_field"},
      {"equivalent missing b", "/equivalent", R"({"a":"F a"})", 400,
       "request.invalid_field"},
      {"equivalent bad semantics", "/equivalent",
       R"({"a":"F a","b":"F a","semantics":"ctl"})", 400,
       "voting.unknown_semantics"},
      {"equivalent unparsable", "/equivalent", R"({"a":"F a","b":"a U"})", 400,
       "ltl.parse.unexpected_end"},
      {"automaton over budget", "/automaton",
       R"j({"formula":"F(a & X[20] b)","alphabet":"full"})j", 400,
       "automata.budget_exceeded"},
      // Issue 15: the product of eight small conjuncts over 2^16 letters is
      // refused from the conjuncts' sizes (before, a 504 at the deadline).
      {"automaton of independent conjuncts over budget", "/automaton",
       independent_conjuncts, 400, "automata.budget_exceeded"},
      {"automaton bad format", "/automaton",
       R"({"formula":"F a","format":"png"})", 400, "request.invalid_field"},
      {"automaton ltl svg", "/automaton",
       R"({"formula":"G F a","semantics":"ltl","format":"svg"})", 400,
       "request.invalid_field"},
      {"automaton ltl onehot", "/automaton",
       R"({"formula":"G F a","semantics":"ltl","alphabet":"onehot"})", 400,
       "request.invalid_field"},
      {"automaton bad semantics", "/automaton",
       R"({"formula":"F a","semantics":"ctl"})", 400,
       "voting.unknown_semantics"},
      {"translate nonsense", "/translate",
       R"({"text":"the weather is lovely","props":["a"]})", 400,
       "translate.no_translation"},
      {"translate unknown backend", "/translate",
       R"({"text":"go to a","props":["a"],"backend":"gpt-9"})", 400,
       "backend.unknown"},
      {"vote without candidates", "/vote", R"({"candidates":[]})", 400,
       "voting.no_candidates"},
  };
}

TEST_F(ApiTest, BadInputCatalogue) {
  const std::vector<BadInput> cases = Catalogue();
  ASSERT_GE(cases.size(), 30u);
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.name);
    const WireResponse r = Post(c.path, c.body);
    ExpectProblem(r, c.status, c.reason);
    if (c.status == 400) {
      EXPECT_EQ(r.BodyJson().value("type", ""), "urn:selp:problem:" + c.reason)
          << r.body;
    }
  }
  // Still up and answering.
  EXPECT_EQ(Request(port_, Get("/healthz")).status, 200);
  EXPECT_EQ(Post("/plan", ExamplePlanRequest()).status, 200);
}

// The contract from the one endpoint table in both modes: selpd over HTTP,
// and in-process as the CLI (and `selp eval`) run it (service::CallEndpoint
// over a context with selpd's options, the body parsed as --jsonl parses a
// line). Every route of the table needs a sample here.
Json ExampleBody(const std::string& name) {
  std::ifstream in(selp::testing::SourceDir() / "data/examples" / name);
  Json body = Json::parse(in, nullptr, false);
  EXPECT_TRUE(body.is_object()) << name;
  return body;
}

std::map<std::string, Json> RouteSamples() {
  return {{"POST /plan", ExampleBody("plan_drone.json")},
          {"POST /check", ExampleBody("check_drone.json")},
          {"POST /simulate", ExampleBody("simulate_drone.json")},
          {"POST /equivalent", ExampleBody("equivalent_until.json")},
          {"POST /automaton", ExampleBody("automaton_onehot.json")},
          {"POST /translate", ExampleBody("translate_drone.json")},
          {"POST /vote", ExampleBody("vote_candidates.json")},
          {"GET /backends", Json()}};
}

// The in-process answer (or the problem as the CLI prints it) to `text`.
Json InProcess(const service::EndpointContext& context,
               const service::Endpoint& endpoint, const std::string& text) {
  Result<Json> body = endpoint.has_body() ? ParseJsonBody(text) : Json();
  Result<Json> answer = body ? service::CallEndpoint(context, endpoint, *body)
                             : Result<Json>(Unexpected(body.error()));
  if (!answer) return {{"error", service::ProblemJson(answer.error())}};
  return *answer;
}

// What both modes must agree on in a problem (selpd adds the request's id
// and instance).
Json ProblemContract(Json problem) {
  problem.erase("request_id");
  problem.erase("instance");
  return problem;
}

TEST_F(ApiTest, EveryTableRouteAnswersTheSameInProcess) {
  const service::EndpointContext context(Options(), Backends());
  const std::map<std::string, Json> samples = RouteSamples();
  ASSERT_EQ(samples.size(), service::EndpointTable().size());
  for (const service::Endpoint& endpoint : service::EndpointTable()) {
    const std::string route =
        std::string(endpoint.method) + " " + std::string(endpoint.path);
    SCOPED_TRACE(route);
    ASSERT_TRUE(samples.contains(route)) << "no sample body for " << route;
    const Json& body = samples.at(route);
    const WireResponse r =
        endpoint.has_body()
            ? Request(port_, WithBody(std::string(endpoint.method),
                                      std::string(endpoint.path), body.dump()))
            : Request(port_, Get(std::string(endpoint.path)));
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(service::FindEndpoint(endpoint.method, endpoint.path), &endpoint);
    EXPECT_EQ(WithoutTiming(r.BodyJson()),
              WithoutTiming(InProcess(context, endpoint, body.dump())));
  }
  EXPECT_EQ(service::FindEndpoint("POST", "/healthz"), nullptr);
  EXPECT_EQ(service::FindEndpoint("GET", "/plan"), nullptr);
}

// Every shipped example plan request gives a plan that the simulator flies
// to the end: an example that fails in physics misleads every new user.
TEST_F(ApiTest, ExamplePlansFlyInTheSimulator) {
  const service::EndpointContext context(Options(), Backends());
  const service::Endpoint* plan = service::FindEndpoint("POST", "/plan");
  const service::Endpoint* simulate =
      service::FindEndpoint("POST", "/simulate");
  ASSERT_NE(plan, nullptr);
  ASSERT_NE(simulate, nullptr);
  int flown = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           selp::testing::SourceDir() / "data/examples")) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with("plan_")) continue;
    std::ifstream in(entry.path());
    const Json body = Json::parse(in, nullptr, false);
    ASSERT_TRUE(body.is_object()) << name;
    if (!body.contains("env")) continue;  // props only: nothing to fly
    const Result<Json> planned = service::CallEndpoint(context, *plan, body);
    ASSERT_TRUE(planned.has_value())
        << name << ": " << planned.error().ToString();
    const Result<Json> flight = service::CallEndpoint(
        context, *simulate,
        {{"env", body["env"]}, {"plan", (*planned)["plan"]}});
    ASSERT_TRUE(flight.has_value())
        << name << ": " << flight.error().ToString();
    EXPECT_TRUE((*flight)["success"].get<bool>())
        << name << ": " << flight->value("failure_detail", "");
    ++flown;
  }
  EXPECT_GE(flown, 3);
}

TEST_F(ApiTest, BadInputCatalogueInProcess) {
  const service::EndpointContext context(Options(), Backends());
  for (const BadInput& c : Catalogue()) {
    SCOPED_TRACE(c.name);
    const service::Endpoint* endpoint = service::FindEndpoint("POST", c.path);
    ASSERT_NE(endpoint, nullptr);
    const Json local = InProcess(context, *endpoint, c.body);
    ASSERT_TRUE(local.contains("error")) << local.dump();
    EXPECT_EQ(local["error"].value("status", 0), c.status);
    EXPECT_EQ(local["error"].value("reason", ""), c.reason);
    const WireResponse r = Post(c.path, c.body);
    EXPECT_EQ(ProblemContract(local["error"]), ProblemContract(r.BodyJson()));
  }
}

TEST_F(ApiTest, TranslateGroundsNamedLandmarks) {
  const Json props = {{{"id", "marlow_theatre"}, {"names", {"Marlow Theatre"}}},
                      "globe_theatre",
                      "goldleaf_bakery"};
  WireResponse r =
      Post("/translate",
           Json{{"text", "visit the Ruth K. Marlow Theater, then the bakery"},
                {"props", props}});
  ASSERT_EQ(r.status, 200) << r.body;
  const Json groundings = r.BodyJson()["groundings"];
  ASSERT_EQ(groundings.size(), 2u) << r.body;
  EXPECT_EQ(groundings[0]["text"], "Ruth K. Marlow Theater");
  EXPECT_EQ(groundings[0]["prop"], "marlow_theatre");
  EXPECT_EQ(groundings[1]["prop"], "goldleaf_bakery");

  r = Post("/translate", Json{{"text", "go to the theatre"}, {"props", props}});
  ExpectProblem(r, 400, "translate.ambiguous_landmark");
  const Json problem = r.BodyJson();
  ASSERT_EQ(problem["errors"].size(), 2u) << r.body;
  EXPECT_EQ(problem["errors"][0]["pointer"], "/text");
  EXPECT_NE(problem["detail"].get<std::string>().find("globe_theatre"),
            std::string::npos);

  r = Post("/translate",
           Json{{"text", "go to Zorblax Tower"}, {"props", props}});
  ExpectProblem(r, 400, "translate.unmatched_landmark");
  EXPECT_NE(r.BodyJson()["detail"].get<std::string>().find("Zorblax Tower"),
            std::string::npos);
}

TEST_F(ApiTest, TransportProblems) {
  // Not JSON.
  WireResponse r =
      Request(port_,
              "POST /plan HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: "
              "text/plain\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{}");
  ExpectProblem(r, 415, "http.unsupported_media_type");
  // JSON with parameters is fine.
  r = Request(port_,
              "POST /vote HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: "
              "Application/JSON; charset=utf-8\r\nContent-Length: 24\r\n"
              "Connection: close\r\n\r\n{\"candidates\":[\"F a\"]}  ");
  EXPECT_EQ(r.status, 200) << r.body;
  // Wrong method, unknown path, oversized body.
  r = Request(port_, Get("/plan"));
  ExpectProblem(r, 405, "http.method_not_allowed");
  EXPECT_EQ(r.Header("allow"), "POST");
  ExpectProblem(Post("/planz", std::string("{}")), 404, "http.not_found");
  ExpectProblem(Post("/plan", std::string((1 << 20) + 1, ' ')), 413,
                "http.payload_too_large");
}

TEST(ApiLimitsTest, DeadlineIs504AndInFlightLimitIs429) {
  HttpServerOptions options;
  options.port = 0;
  options.http_threads = 4;
  options.max_in_flight = 1;
  HttpServer server(options);
  ApiOptions api;
  api.deadline = std::chrono::milliseconds(1);
  AddApiRoutes(server, api,
               std::make_shared<const service::BackendRegistry>(
                   service::BackendRegistry::WithEmbedded()));
  // A route that holds its slot until released, to fill the limit.
  std::atomic<bool> entered{false}, release{false};
  server.Route("POST", "/hold",
               [&](const HttpRequest&) -> Result<HttpResponse> {
                 entered = true;
                 const auto give_up = Clock::now() + 10s;
                 while (!release && Clock::now() < give_up)
                   std::this_thread::sleep_for(1ms);
                 return JsonResponse(Json::object());
               });
  testing::BackgroundServer serving(server);
  ASSERT_TRUE(serving.started());
  const int port = serving.port();

  // An automaton big enough to take far longer than 1 ms.
  WireResponse r = Request(
      port, WithBody("POST", "/automaton",
                     R"j({"formula":"F(a & X[14] b) & F(c & X[14] d)"})j"));
  ExpectProblem(r, 504, "automata.deadline_exceeded");

  std::thread holder(
      [&] { (void)Request(port, WithBody("POST", "/hold", "{}")); });
  while (!entered) std::this_thread::sleep_for(1ms);
  r = Request(port, WithBody("POST", "/vote", R"({"candidates":["F a"]})"));
  ExpectProblem(r, 429, "server.overloaded");
  EXPECT_EQ(r.Header("retry-after"), "1");
  EXPECT_EQ(Request(port, Get("/healthz")).status, 200);  // never refused
  release = true;
  holder.join();
  r = Request(port, WithBody("POST", "/vote", R"({"candidates":["F a"]})"));
  EXPECT_EQ(r.status, 200) << r.body;
}

}  // namespace
}  // namespace selp::server
