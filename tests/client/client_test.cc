// selp::Client against an in-process selpd (HttpServer + AddApiRoutes on
// 127.0.0.1, any free port): every typed method answers what the service
// functions answer, problem+json comes back as the server's selp::Error,
// 429/503 are retried as Retry-After says, and timeouts and unreachable
// servers become client.timeout / client.unreachable. Every wait is bounded.
#include "selp/client/client.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>

#include "selp/server/api_routes.h"
#include "selp/server/http_server.h"
#include "selp/service/ltl_service.h"
#include "selp/service/plan_service.h"
#include "selp/service/simulate_service.h"
#include "selp/service/translate_service.h"

#include "server/background_server.h"
#include "support/test_data.h"

namespace selp {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

json ExamplePlanRequest() {
  std::ifstream in(testing::SourceDir() / "data/examples/plan_drone.json");
  json body = json::parse(in, nullptr, false);
  EXPECT_TRUE(body.is_object()) << "data/examples/plan_drone.json";
  return body;
}

json WithoutTiming(json body) {
  body.erase("timing_ms");
  return body;
}

// A port nothing listens on (bound once, then released).
int UnusedPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof(addr);
  int port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    port = ntohs(addr.sin_port);
  }
  ::close(fd);
  return port;
}

class ClientTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server::HttpServerOptions options;
    options.port = 0;
    options.http_threads = 4;
    options.max_body_bytes = std::size_t{1} << 20;
    server_ = std::make_unique<server::HttpServer>(options);
    server::ApiOptions api;
    api.limits.ltl.budget.max_states = 5000;
    api.limits.ltl.parse.max_depth = 1000;
    server::AddApiRoutes(*server_, api,
                         std::make_shared<const service::BackendRegistry>(
                             service::BackendRegistry::WithEmbedded()));
    // Busy twice, then fine: a kResourceExhausted Error becomes 429 with
    // Retry-After: 1.
    server_->Route(
        "POST", "/test/flaky",
        [this](const server::HttpRequest& request)
            -> Result<server::HttpResponse> {
          if (flaky_calls_++ < 2) {
            return MakeError(ErrorCode::kResourceExhausted, "test.busy",
                             "busy, retry later");
          }
          return server::JsonResponse({{"calls", flaky_calls_.load()},
                                       {"echo", json::parse(request.body)}});
        });
    server_->Route(
        "POST", "/test/busy",
        [this](const server::HttpRequest&) -> Result<server::HttpResponse> {
          ++busy_calls_;
          return MakeError(ErrorCode::kUnavailable, "test.down", "warming up");
        });
    server_->Route(
        "GET", "/test/slow",
        [](const server::HttpRequest&) -> Result<server::HttpResponse> {
          std::this_thread::sleep_for(1500ms);
          return server::JsonResponse({{"slow", true}});
        });
    server_->Route(
        "GET", "/test/headers",
        [](const server::HttpRequest& request) -> Result<server::HttpResponse> {
          return server::JsonResponse(
              {{"authorization", std::string(request.Header("Authorization"))},
               {"x_test", std::string(request.Header("X-Test"))},
               {"request_id", request.request_id}});
        });
    server_->Route(
        "GET", "/test/text",
        [](const server::HttpRequest&) -> Result<server::HttpResponse> {
          server::HttpResponse response;
          response.content_type = "text/plain";
          response.body = "not json";
          return response;
        });
    serving_ = std::make_unique<server::testing::BackgroundServer>(*server_);
    ASSERT_TRUE(serving_->started());
    url_ = "http://127.0.0.1:" + std::to_string(serving_->port());
  }

  void TearDown() override { serving_.reset(); }

  static ClientOptions Fast() {
    ClientOptions options;
    options.connect_timeout = 5s;
    options.read_timeout = 60s;
    options.max_retry_wait = 20ms;
    return options;
  }

  std::unique_ptr<server::HttpServer> server_;
  std::unique_ptr<server::testing::BackgroundServer> serving_;
  std::string url_;
  std::atomic<int> flaky_calls_{0};
  std::atomic<int> busy_calls_{0};
};

TEST_F(ClientTest, PlanAnswersWhatTheServiceAnswers) {
  Client client(url_);
  ASSERT_TRUE(client.is_valid());
  const json body = ExamplePlanRequest();
  const Result<json> answer = client.Plan(body);
  ASSERT_TRUE(answer.has_value()) << answer.error().ToString();
  const auto direct = service::PlanJson(
      body, service::BackendRegistry::WithEmbedded(), service::PlanLimits{});
  ASSERT_TRUE(direct.has_value()) << direct.error().ToString();
  EXPECT_EQ(WithoutTiming(*answer), WithoutTiming(*direct));
  EXPECT_TRUE((*answer)["verdict"]["safe"].get<bool>());
}

TEST_F(ClientTest, EveryTypedMethodAnswers) {
  Client client(url_, Fast());
  const json env = ExamplePlanRequest()["env"];

  const json check = {{"formula", "F lab & G !office"},
                      {"plan", {"office", "lab"}},
                      {"env", env}};
  Result<json> r = client.Check(check);
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ(*r, *service::CheckJson(check, {}));

  const json simulate = {{"env", env}, {"plan", {"kitchen", "lab"}}};
  r = client.Simulate(simulate);
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ(*r, *service::SimulateJson(simulate));

  const json equivalent = {{"a", "!b U a"}, {"b", "F a & (a R !b)"}};
  r = client.Equivalent(equivalent);
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ(*r, *service::LtlEquivalent(equivalent, {}));

  const json automaton = {{"formula", "F a & G !b"},
                          {"props", {"a", "b"}},
                          {"alphabet", "onehot"},
                          {"format", "hoa"}};
  r = client.Automaton(automaton);
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ(*r, *service::LtlAutomaton(automaton, {}));

  const json vote = {{"candidates", {"F a & F b", "F b & F a", "F a"}}};
  r = client.Vote(vote);
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ(*r, *service::LtlVote(vote, {}));

  const json translate = {
      {"text", "visit a, then b"}, {"props", {"a", "b"}}, {"seed", 5}};
  r = client.Translate(translate);
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  json direct = *service::TranslateJson(translate, {});
  r->erase("timing_ms");
  direct.erase("timing_ms");
  EXPECT_EQ(*r, direct);

  r = client.Backends();
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  ASSERT_TRUE((*r)["backends"].is_array());
  EXPECT_EQ((*r)["backends"][0]["name"], "embedded");

  r = client.Healthz();
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ((*r)["status"], "ok");

  // The generic calls reach the same routes.
  r = client.Post("/check", check);
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ(*r, *service::CheckJson(check, {}));
  r = client.Get("healthz");
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
}

TEST_F(ClientTest, ProblemIsDecodedIntoTheServersError) {
  Client client(url_, Fast());
  json body = ExamplePlanRequest();
  body["formula"] = "F (lab &";
  const Result<json> r = client.Plan(body);
  ASSERT_FALSE(r.has_value());
  const auto direct = service::PlanJson(
      body, service::BackendRegistry::WithEmbedded(), service::PlanLimits{});
  ASSERT_FALSE(direct.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(r.error().reason, "ltl.parse.unexpected_end");
  EXPECT_EQ(r.error().reason, direct.error().reason);
  EXPECT_EQ(r.error().message, direct.error().message);
  ASSERT_EQ(r.error().violations.size(), direct.error().violations.size());
  ASSERT_FALSE(r.error().violations.empty());
  for (std::size_t i = 0; i < r.error().violations.size(); ++i) {
    const Violation& got = r.error().violations[i];
    const Violation& want = direct.error().violations[i];
    EXPECT_EQ(got.pointer, want.pointer);
    EXPECT_EQ(got.detail, want.detail);
    EXPECT_EQ(got.span, want.span);
  }
  EXPECT_EQ(r.error().violations[0].pointer, "/formula");
  EXPECT_TRUE(r.error().violations[0].span.has_value());

  // Several violations, each located.
  const Result<json> fields =
      client.Check({{"formula", 7}, {"plan", "x"}, {"colour", 1}});
  ASSERT_FALSE(fields.has_value());
  EXPECT_EQ(fields.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(fields.error().reason, "request.invalid_field");
  std::vector<std::string> pointers;
  for (const Violation& v : fields.error().violations) {
    pointers.push_back(v.pointer);
  }
  EXPECT_NE(std::find(pointers.begin(), pointers.end(), "/formula"),
            pointers.end());
  EXPECT_NE(std::find(pointers.begin(), pointers.end(), "/colour"),
            pointers.end());
}

TEST_F(ClientTest, HttpErrorsWithoutRoutesAreDecoded) {
  Client client(url_, Fast());
  Result<json> r = client.Get("/no/such/path");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(r.error().reason, "http.not_found");
  r = client.Get("/plan");  // wrong method: 405
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(r.error().reason.empty());
  r = client.Get("/test/text");  // a 200 that is not JSON
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kInternal);
  EXPECT_EQ(r.error().reason, "client.bad_response");
}

TEST_F(ClientTest, RetriesTooManyRequestsHonouringRetryAfter) {
  Client client(url_, Fast());
  const Result<json> r = client.Post("/test/flaky", {{"x", 1}});
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ((*r)["calls"], 3);
  EXPECT_EQ((*r)["echo"], json({{"x", 1}}));
  EXPECT_EQ(flaky_calls_.load(), 3);
}

TEST_F(ClientTest, RetryAfterIsWaitedForUpToTheCap) {
  ClientOptions options = Fast();
  options.max_retries = 1;
  options.max_retry_wait = 300ms;  // Retry-After says 1 s
  Client client(url_, options);
  const auto start = Clock::now();
  const Result<json> r = client.Post("/test/busy", json::object());
  const auto elapsed = Clock::now() - start;
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUnavailable);
  EXPECT_EQ(r.error().reason, "test.down");
  EXPECT_EQ(busy_calls_.load(), 2);
  EXPECT_GE(elapsed, 300ms);
  EXPECT_LT(elapsed, 900ms);
}

TEST_F(ClientTest, GivesUpAfterMaxRetries) {
  ClientOptions options = Fast();
  options.max_retries = 2;
  Client client(url_, options);
  const Result<json> r = client.Post("/test/busy", json::object());
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUnavailable);
  EXPECT_EQ(busy_calls_.load(), 3);

  options.max_retries = 0;
  Client once(url_, options);
  const Result<json> flaky = once.Post("/test/flaky", json::object());
  ASSERT_FALSE(flaky.has_value());
  EXPECT_EQ(flaky.error().code, ErrorCode::kResourceExhausted);
  EXPECT_EQ(flaky.error().reason, "test.busy");
  EXPECT_EQ(flaky.error().message, "busy, retry later");
}

TEST_F(ClientTest, ReadTimeoutIsDeadlineExceeded) {
  ClientOptions options = Fast();
  options.read_timeout = 200ms;
  Client client(url_, options);
  const auto start = Clock::now();
  const Result<json> r = client.Get("/test/slow");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kDeadlineExceeded);
  EXPECT_EQ(r.error().reason, "client.timeout");
  EXPECT_LT(Clock::now() - start, 1400ms);
}

TEST_F(ClientTest, SendsApiKeyAndExtraHeaders) {
  ClientOptions options = Fast();
  options.api_key = "s3cret";
  options.headers = {{"X-Test", "yes"}, {"X-Request-Id", "client-test-1"}};
  Client client(url_, options);
  const Result<json> r = client.Get("/test/headers");
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ((*r)["authorization"], "Bearer s3cret");
  EXPECT_EQ((*r)["x_test"], "yes");
  EXPECT_EQ((*r)["request_id"], "client-test-1");
}

TEST_F(ClientTest, BaseUrlPathPrefixIsPrepended) {
  // A prefix that does not exist on this server: 404 for /api/healthz.
  Client prefixed(url_ + "/api/", Fast());
  ASSERT_TRUE(prefixed.is_valid());
  const Result<json> r = prefixed.Healthz();
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
  Client trailing(url_ + "/", Fast());
  EXPECT_TRUE(trailing.Healthz().has_value());
}

TEST(ClientTransportTest, UnreachableServerIsUnavailable) {
  const int port = UnusedPort();
  ASSERT_GT(port, 0);
  ClientOptions options;
  options.connect_timeout = 2s;
  Client client("http://127.0.0.1:" + std::to_string(port), options);
  const auto start = Clock::now();
  const Result<json> r = client.Healthz();
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kUnavailable);
  EXPECT_EQ(r.error().reason, "client.unreachable");
  EXPECT_LT(Clock::now() - start, 2s);
}

TEST(ClientTransportTest, BadBaseUrlIsInvalidArgument) {
  for (const char* url :
       {"", "127.0.0.1:8080", "ftp://host", "http://", "http://host:0",
        "http://host:99999", "http://host:80x", "http://host/a?b=1"}) {
    Client client(url);
    EXPECT_FALSE(client.is_valid()) << url;
    const Result<json> r = client.Healthz();
    ASSERT_FALSE(r.has_value()) << url;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument) << url;
    EXPECT_EQ(r.error().reason, "client.bad_url") << url;
  }
  for (const char* url : {"http://127.0.0.1:8080", "https://example.org",
                          "HTTP://[::1]:8080/prefix", "http://localhost/"}) {
    EXPECT_TRUE(Client(url).is_valid()) << url;
  }
}

TEST(ClientProblemTest, DecodesFieldsAndFallsBackToTheStatus) {
  const json problem = {
      {"type", "urn:selp:problem:ltl.parse.unexpected_token"},
      {"status", 400},
      {"detail", "unexpected ')'"},
      {"code", "INVALID_ARGUMENT"},
      {"reason", "ltl.parse.unexpected_token"},
      {"errors",
       {{{"pointer", "/a"}, {"detail", "here"}, {"position", 3}},
        {{"pointer", "/b"},
         {"detail", "there"},
         {"position", 1},
         {"span", {{"begin", 1}, {"end", 4}}}}}}};
  const Error error = ErrorFromProblem(problem, 400);
  EXPECT_EQ(error.code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(error.reason, "ltl.parse.unexpected_token");
  EXPECT_EQ(error.message, "unexpected ')'");
  ASSERT_EQ(error.violations.size(), 2u);
  EXPECT_EQ(error.violations[0].pointer, "/a");
  EXPECT_EQ(error.violations[0].span, (Span{3, 3}));
  EXPECT_EQ(error.violations[1].span, (Span{1, 4}));

  const Error bare = ErrorFromProblem(json(), 503);
  EXPECT_EQ(bare.code, ErrorCode::kUnavailable);
  EXPECT_EQ(bare.reason, "client.http_error");
  EXPECT_EQ(ErrorFromProblem({{"code", "NO_SUCH_CODE"}}, 504).code,
            ErrorCode::kDeadlineExceeded);
  EXPECT_EQ(ErrorCodeFromName("RESOURCE_EXHAUSTED"),
            ErrorCode::kResourceExhausted);
}

}  // namespace
}  // namespace selp
