// HttpServer in-process (real sockets on 127.0.0.1, any free port) and the
// selpd binary end to end. The client side is a minimal raw-socket HTTP/1.1
// client, so that tests see exactly what goes over the wire and do not need
// httplib. Every network wait is bounded.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>
#include <sys/wait.h>

#include "selp/server/http_server.h"

#include "server/wire_client.h"
#include "support/test_data.h"

namespace selp::server {
namespace {

using namespace wire;  // NOLINT: the test client

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::Not;

// ---------------------------------------------------------------- in-process

class ServerTest : public ::testing::Test {
 protected:
  static constexpr std::size_t kMaxBody = 1024;

  void SetUp() override {
    HttpServerOptions options;
    options.host = "127.0.0.1";
    options.port = 0;  // any free port
    options.http_threads = 2;
    options.max_body_bytes = kMaxBody;
    Configure(options);
    server_ = std::make_unique<HttpServer>(options);
    server_->Route("POST", "/echo", [this](const HttpRequest& request) {
      ++echo_calls_;
      HttpResponse response;
      response.content_type = "text/plain";
      response.body = request.body;
      response.headers.emplace_back("X-Echo-Id", request.request_id);
      return Result<HttpResponse>(response);
    });
    server_->Route("GET", "/throws",
                   [](const HttpRequest&) -> Result<HttpResponse> {
                     throw std::runtime_error("secret internal detail");
                   });
    server_->Route(
        "GET", "/invalid", [](const HttpRequest&) -> Result<HttpResponse> {
          return MakeError(ErrorCode::kInvalidArgument, "test.bad_formula",
                           "unexpected ')'",
                           {{"/formula", "unexpected ')'", Span{7, 8}}});
        });
    server_->Route("GET", "/bug",
                   [](const HttpRequest&) -> Result<HttpResponse> {
                     return MakeError(ErrorCode::kInternal, "test.bug",
                                      "secret invariant");
                   });
    server_->Route("GET", "/busy",
                   [](const HttpRequest&) -> Result<HttpResponse> {
                     return MakeError(ErrorCode::kUnavailable,
                                      "test.warming_up", "model is loading");
                   });
    const Result<int> port = server_->Bind();
    ASSERT_TRUE(port.has_value()) << port.error().ToString();
    port_ = *port;
    ASSERT_GT(port_, 0);
    EXPECT_EQ(server_->port(), port_);
    thread_ = std::thread([this] { served_ = server_->Serve().has_value(); });
    const auto give_up = Clock::now() + 10s;
    while (!server_->is_running() && Clock::now() < give_up) {
      std::this_thread::sleep_for(1ms);
    }
    ASSERT_TRUE(server_->is_running()) << "server did not start in 10 s";
  }

  // Lets a derived fixture change the options before the server is made.
  virtual void Configure(HttpServerOptions& /*options*/) {}

  void TearDown() override {
    if (server_ == nullptr) return;
    server_->Stop();
    if (thread_.joinable()) thread_.join();
    EXPECT_FALSE(server_->is_running());
    EXPECT_TRUE(served_);
  }

  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  std::atomic<bool> served_{false};
  std::atomic<int> echo_calls_{0};
  int port_{0};
};

TEST_F(ServerTest, HealthzAnswersOkWithVersion) {
  const WireResponse response = Request(port_, Get("/healthz"));
  EXPECT_EQ(response.status, 200);
  EXPECT_EQ(response.Header("content-type"), "application/json");
  const Json body = response.BodyJson();
  EXPECT_EQ(body,
            (Json{{"status", "ok"}, {"version", std::string(Version())}}));
  EXPECT_EQ(Version(), "0.1.0");
}

TEST_F(ServerTest, ReadyzAnswersReady) {
  const WireResponse response = Request(port_, Get("/readyz"));
  EXPECT_EQ(response.status, 200);
  EXPECT_EQ(response.BodyJson(), (Json{{"ready", true}}));
}

TEST_F(ServerTest, HeadIsServedByGetRoutes) {
  const WireResponse response = Request(
      port_, "HEAD /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
      /*head=*/true);
  EXPECT_EQ(response.status, 200);
  EXPECT_EQ(response.Header("content-type"), "application/json");
}

TEST_F(ServerTest, UnknownPathIsProblem404) {
  const WireResponse response = Request(port_, Get("/no/such/thing"));
  ExpectProblem(response, 404, "http.not_found");
  const Json body = response.BodyJson();
  EXPECT_EQ(body["type"], "about:blank");
  EXPECT_EQ(body["title"], "Not Found");
  EXPECT_EQ(body["code"], "NOT_FOUND");
  EXPECT_EQ(body["errors"], Json::array());
}

TEST_F(ServerTest, WrongMethodIsProblem405WithAllow) {
  const WireResponse response =
      Request(port_,
              "DELETE /healthz HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n"
              "Connection: close\r\n\r\n");
  ExpectProblem(response, 405, "http.method_not_allowed");
  EXPECT_EQ(response.Header("allow"), "GET, HEAD");
  EXPECT_EQ(response.BodyJson()["title"], "Method Not Allowed");

  const WireResponse get_on_post = Request(port_, Get("/echo"));
  ExpectProblem(get_on_post, 405, "http.method_not_allowed");
  EXPECT_EQ(get_on_post.Header("allow"), "POST");
}

TEST_F(ServerTest, WrongMethodWithBodyKeepsTheConnectionUsable) {
  // The 405 must not leave the body behind to be parsed as the next request
  // on the same keep-alive connection.
  Connection connection(port_);
  ASSERT_TRUE(connection.connected());
  connection.Send(WithBody("POST", "/healthz", R"({"x": 1})", true));
  const std::optional<WireResponse> first = connection.Read();
  ASSERT_TRUE(first.has_value());
  ExpectProblem(*first, 405, "http.method_not_allowed");
  connection.Send(Get("/readyz"));
  const std::optional<WireResponse> second = connection.Read();
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->status, 200);
  EXPECT_EQ(second->BodyJson(), (Json{{"ready", true}}));
}

TEST_F(ServerTest, RoutedPostReceivesItsBody) {
  const WireResponse response =
      Request(port_, WithBody("POST", "/echo", R"({"hello":"world"})"));
  EXPECT_EQ(response.status, 200);
  EXPECT_EQ(response.body, R"({"hello":"world"})");
  EXPECT_EQ(response.Header("x-echo-id"), response.Header("x-request-id"));
  EXPECT_EQ(echo_calls_.load(), 1);
}

TEST_F(ServerTest, OversizedBodyIsProblem413) {
  const std::string body(kMaxBody + 1, 'x');
  const WireResponse response = Request(port_, WithBody("POST", "/echo", body));
  ExpectProblem(response, 413, "http.payload_too_large");
  EXPECT_EQ(response.BodyJson()["type"], "about:blank");
  EXPECT_THAT(response.BodyJson().value("detail", ""), HasSubstr("1024"));
  EXPECT_EQ(echo_calls_.load(), 0) << "the handler must not run";

  const WireResponse at_limit =
      Request(port_, WithBody("POST", "/echo", std::string(kMaxBody, 'y')));
  EXPECT_EQ(at_limit.status, 200);
}

// Room for two maximal bodies at once.
class BodyBudgetTest : public ServerTest {
 protected:
  void Configure(HttpServerOptions& options) override {
    options.max_buffered_body_bytes = 2 * kMaxBody;
  }
};

TEST_F(BodyBudgetTest, BodiesPastTheBudgetAre503BeforeTheyAreRead) {
  const std::string head =
      "POST /echo HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
      "Content-Length: " +
      std::to_string(kMaxBody) + "\r\n\r\n";
  const std::string half(kMaxBody / 2, 'a');
  // Two slow clients hold the whole budget with half-sent bodies.
  Connection first(port_);
  Connection second(port_);
  first.Send(head + half);
  second.Send(head + half);
  std::this_thread::sleep_for(200ms);  // both heads are framed

  Connection third(port_);
  third.Send(head);
  const std::optional<WireResponse> refused = third.Read();
  ASSERT_TRUE(refused.has_value()) << "no answer past the body budget";
  ExpectProblem(*refused, 503, "server.overloaded");
  EXPECT_EQ(refused->Header("retry-after"), "1");
  EXPECT_THAT(refused->BodyJson().value("detail", ""),
              HasSubstr(std::to_string(2 * kMaxBody)));
  // A request without a body needs none of the budget.
  EXPECT_EQ(Request(port_, Get("/healthz")).status, 200);

  // A finished request gives its bytes back.
  first.Send(half);
  const std::optional<WireResponse> answered = first.Read();
  ASSERT_TRUE(answered.has_value());
  EXPECT_EQ(answered->status, 200);
  EXPECT_EQ(answered->body, half + half);
  EXPECT_EQ(
      Request(port_, WithBody("POST", "/echo", std::string(kMaxBody, 'b')))
          .status,
      200);
  EXPECT_EQ(echo_calls_.load(), 2);
}

TEST_F(BodyBudgetTest, AVanishedClientGivesItsBytesBack) {
  const std::string head =
      "POST /echo HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
      "Content-Length: " +
      std::to_string(kMaxBody) + "\r\n\r\n";
  for (int round = 0; round < 4; ++round) {
    {
      Connection a(port_);
      Connection b(port_);
      a.Send(head + "x");
      b.Send(head + "x");
      std::this_thread::sleep_for(100ms);
    }  // both close with their bodies half-sent
    std::this_thread::sleep_for(100ms);
  }
  const WireResponse after =
      Request(port_, WithBody("POST", "/echo", std::string(kMaxBody, 'c')));
  EXPECT_EQ(after.status, 200) << after.body;
}

TEST_F(ServerTest, ChunkedBodyIsProblem411) {
  // Chunked bodies are not accepted: their size is not known up front.
  const std::string chunk(4 * kMaxBody, 'x');
  std::ostringstream hex;
  hex << std::hex << chunk.size();
  const WireResponse response =
      Request(port_,
              "POST /echo HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n"
              "Connection: close\r\n\r\n" +
                  hex.str() + "\r\n" + chunk + "\r\n0\r\n\r\n");
  ExpectProblem(response, 411, "http.length_required");
  EXPECT_EQ(echo_calls_.load(), 0);
}

TEST_F(ServerTest, PostWithoutContentLengthIsProblem411) {
  const WireResponse response =
      Request(port_, "POST /echo HTTP/1.1\r\nHost: x\r\n\r\n");
  ExpectProblem(response, 411, "http.length_required");
}

TEST_F(ServerTest, ValidRequestIdIsEchoed) {
  const WireResponse ok =
      Request(port_, Get("/healthz", "X-Request-Id: trace-42.a:b_c\r\n"));
  EXPECT_EQ(ok.Header("x-request-id"), "trace-42.a:b_c");

  const WireResponse problem =
      Request(port_, Get("/missing", "X-Request-Id: my-request-1\r\n"));
  ExpectProblem(problem, 404, "http.not_found");
  EXPECT_EQ(problem.Header("x-request-id"), "my-request-1");
  EXPECT_EQ(problem.BodyJson()["request_id"], "my-request-1");
}

TEST_F(ServerTest, MissingOrInvalidRequestIdIsGenerated) {
  const WireResponse generated = Request(port_, Get("/healthz"));
  EXPECT_THAT(generated.Header("x-request-id"), MatchesRegex("[0-9a-f]{32}"));

  const WireResponse other = Request(port_, Get("/healthz"));
  EXPECT_NE(other.Header("x-request-id"), generated.Header("x-request-id"));

  const WireResponse invalid =
      Request(port_, Get("/healthz", "X-Request-Id: has spaces{}\r\n"));
  EXPECT_THAT(invalid.Header("x-request-id"), MatchesRegex("[0-9a-f]{32}"));

  const WireResponse too_long = Request(
      port_,
      Get("/healthz", "X-Request-Id: " + std::string(129, 'a') + "\r\n"));
  EXPECT_THAT(too_long.Header("x-request-id"), MatchesRegex("[0-9a-f]{32}"));
}

TEST_F(ServerTest, HandlerExceptionIsGeneric500) {
  const WireResponse response = Request(port_, Get("/throws"));
  ExpectProblem(response, 500, "internal");
  EXPECT_EQ(response.BodyJson()["code"], "INTERNAL");
  EXPECT_THAT(response.body, Not(HasSubstr("secret")));
  for (const auto& [name, value] : response.headers) {
    EXPECT_THAT(value, Not(HasSubstr("secret"))) << name;
  }
  EXPECT_FALSE(response.HasHeader("exception_what"));
}

TEST_F(ServerTest, HandlerErrorBecomesProblemWithCodeReasonAndErrors) {
  const WireResponse response = Request(port_, Get("/invalid"));
  ExpectProblem(response, 400, "test.bad_formula");
  const Json body = response.BodyJson();
  EXPECT_EQ(body["type"], "urn:selp:problem:test.bad_formula");
  EXPECT_EQ(body["code"], "INVALID_ARGUMENT");
  EXPECT_EQ(body["detail"], "unexpected ')'");
  ASSERT_TRUE(body["errors"].is_array());
  ASSERT_EQ(body["errors"].size(), 1u);
  EXPECT_EQ(body["errors"][0]["pointer"], "/formula");
  EXPECT_EQ(body["errors"][0]["position"], 7);
}

TEST_F(ServerTest, InternalErrorDetailIsNotLeaked) {
  const WireResponse response = Request(port_, Get("/bug"));
  ExpectProblem(response, 500, "internal");
  EXPECT_THAT(response.body, Not(HasSubstr("secret")));
}

TEST_F(ServerTest, UnavailableIs503WithRetryAfter) {
  const WireResponse response = Request(port_, Get("/busy"));
  ExpectProblem(response, 503, "test.warming_up");
  EXPECT_EQ(response.Header("retry-after"), "1");
  EXPECT_EQ(response.BodyJson()["code"], "UNAVAILABLE");
}

TEST_F(ServerTest, MalformedRequestIsProblem400) {
  const WireResponse response = Request(port_, "NONSENSE\r\n\r\n");
  ExpectProblem(response, 400, "http.bad_request");
}

TEST_F(ServerTest, RoutesCannotBeAddedAfterBind) {
  EXPECT_THROW(server_->Route("GET", "/late",
                              [](const HttpRequest&) -> Result<HttpResponse> {
                                return HttpResponse{};
                              }),
               std::exception);
}

TEST(HttpServerTest, DuplicateRouteIsAProgrammerError) {
  HttpServer server(HttpServerOptions{});
  EXPECT_THROW(server.Route("GET", "/healthz",
                            [](const HttpRequest&) -> Result<HttpResponse> {
                              return HttpResponse{};
                            }),
               std::exception);
}

TEST(HttpServerTest, StopBeforeServeMakesServeReturn) {
  HttpServerOptions options;
  options.port = 0;
  HttpServer server(options);
  ASSERT_TRUE(server.Bind().has_value());
  server.Stop();
  std::atomic<bool> returned{false};
  std::thread serving([&] {
    EXPECT_TRUE(server.Serve().has_value());
    returned = true;
  });
  const auto give_up = Clock::now() + 10s;
  while (!returned && Clock::now() < give_up) std::this_thread::sleep_for(1ms);
  EXPECT_TRUE(returned.load());
  if (!returned) server.Stop();
  serving.join();
}

TEST(HttpServerTest, BindFailureIsUnavailable) {
  HttpServerOptions first_options;
  first_options.port = 0;
  HttpServer first(first_options);
  const Result<int> port = first.Bind();
  ASSERT_TRUE(port.has_value());

  HttpServerOptions options;
  options.port = *port;  // taken
  HttpServer second(options);
  const Result<int> again = second.Bind();
  ASSERT_FALSE(again.has_value());
  EXPECT_EQ(again.error().code, ErrorCode::kUnavailable);
  EXPECT_EQ(again.error().reason, "server.bind_failed");
}

TEST(HttpRequestTest, HeaderLookupIsCaseInsensitive) {
  HttpRequest request;
  request.headers = {{"Content-Type", "application/json"}, {"X-A", "1"}};
  EXPECT_EQ(request.Header("content-type"), "application/json");
  EXPECT_EQ(request.Header("x-a"), "1");
  EXPECT_EQ(request.Header("missing"), "");
}

// ---------------------------------------------------------------- selpd binary

// selpd is built into the same directory as this test (build/bin/).
std::filesystem::path SelpdPath() {
  std::error_code error;
  const std::filesystem::path self =
      std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) return self.parent_path() / "selpd";
  const char* dir = std::getenv("SELP_BINARY_DIR");
  return std::filesystem::path(dir != nullptr ? dir : ".") / "bin" / "selpd";
}

// A port that was free a moment ago.
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(fd);
  return ntohs(address.sin_port);
}

class SelpdBinaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    selpd_ = SelpdPath();
    ASSERT_TRUE(std::filesystem::exists(selpd_))
        << selpd_ << " is missing; build the selpd target first";
    dir_ = std::filesystem::temp_directory_path() /
           ("selpd_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    // A test that failed half-way leaves no daemon behind.
    for (const pid_t pid : running_) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
    std::filesystem::remove_all(dir_);
  }

  std::string WriteFile(const std::string& name, const std::string& text) {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  // Runs selpd with a clean environment plus `env`, capturing stdout and
  // stderr together.
  testing::CommandResult RunSelpd(const std::vector<std::string>& env,
                                  const std::string& args) {
    std::string command = "exec env -i";
    for (const std::string& e : env) command += " " + e;
    command += " '" + selpd_.string() + "' " + args + " 2>&1";
    return testing::RunCommand({"/bin/sh", "-c", command}, "", 20);
  }

  // Starts selpd with `args` in the background, its output to `log_path`.
  pid_t Spawn(const std::vector<std::string>& args,
              const std::string& log_path) {
    std::vector<std::string> argv = {"selpd"};
    argv.insert(argv.end(), args.begin(), args.end());
    const pid_t pid = ::fork();
    if (pid != 0) {
      if (pid > 0) running_.push_back(pid);
      return pid;
    }
    const int log =
        ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) {
      ::dup2(log, 1);
      ::dup2(log, 2);
    }
    std::vector<char*> c_argv;
    for (std::string& a : argv) c_argv.push_back(a.data());
    c_argv.push_back(nullptr);
    ::execv(selpd_.c_str(), c_argv.data());
    ::_exit(127);
  }

  // SIGTERM, then the wait status; SIGKILL (and a failure) after 15 s.
  int Stop(pid_t pid) {
    std::erase(running_, pid);
    ::kill(pid, SIGTERM);
    int status = 0;
    pid_t waited = 0;
    const auto stop_by = Clock::now() + 15s;
    while ((waited = ::waitpid(pid, &status, WNOHANG)) == 0 &&
           Clock::now() < stop_by) {
      std::this_thread::sleep_for(10ms);
    }
    if (waited == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ADD_FAILURE() << "selpd did not stop within 15 s of SIGTERM";
    }
    return status;
  }

  Json PrintConfig(const std::vector<std::string>& env,
                   const std::string& args) {
    const testing::CommandResult result =
        RunSelpd(env, args + " --print-config");
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return Json::parse(result.output, nullptr, false);
  }

  std::filesystem::path selpd_;
  std::filesystem::path dir_;
  std::vector<pid_t> running_;  // spawned and not yet stopped
};

TEST_F(SelpdBinaryTest, ServesHealthzAndStopsCleanlyOnSigterm) {
  ASSERT_TRUE(testing::HaveProgram("curl"))
      << "curl is needed (scripts/install-deps.sh installs it)";
  const int port = FreePort();
  const std::string log_path = (dir_ / "selpd.log").string();
  const std::string port_text = std::to_string(port);
  const pid_t pid =
      Spawn({"--host", "127.0.0.1", "--port", port_text}, log_path);
  ASSERT_GT(pid, 0);
  bool healthy = false;
  const auto give_up = Clock::now() + 15s;
  while (!healthy && Clock::now() < give_up) {
    const std::optional<WireResponse> response =
        TryRequest(port, Get("/healthz"), false, 1s);
    healthy = response.has_value() && response->status == 200;
    if (!healthy) std::this_thread::sleep_for(50ms);
  }
  if (healthy) {
    const testing::CommandResult curl = testing::RunCommand(
        {"curl", "-sS", "--max-time", "5",
         "http://127.0.0.1:" + std::to_string(port) + "/healthz"},
        "", 10);
    EXPECT_EQ(curl.exit_code, 0);
    EXPECT_EQ(Json::parse(curl.output, nullptr, false),
              (Json{{"status", "ok"}, {"version", "0.1.0"}}))
        << curl.output;
  }
  const int status = Stop(pid);
  std::ifstream log_file(log_path);
  const std::string log((std::istreambuf_iterator<char>(log_file)), {});
  EXPECT_TRUE(healthy) << "selpd never answered /healthz; log:\n" << log;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log;
  EXPECT_THAT(
      log, HasSubstr("listening on http://127.0.0.1:" + std::to_string(port)));
}

// HTTPS with a certificate made here, bearer API keys and /metrics, all
// through curl against the real binary.
TEST_F(SelpdBinaryTest, ServesTlsWithApiKeysAndMetrics) {
  ASSERT_TRUE(testing::HaveProgram("curl") && testing::HaveProgram("openssl"))
      << "curl and openssl are needed (scripts/install-deps.sh)";
  const std::string cert = (dir_ / "cert.pem").string();
  const std::string key = (dir_ / "key.pem").string();
  const testing::CommandResult made = testing::RunCommand(
      {"openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout",
       key, "-out", cert, "-days", "1", "-subj", "/CN=127.0.0.1", "-addext",
       "subjectAltName=IP:127.0.0.1"},
      "", 60);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const std::string keys =
      WriteFile("keys", "# team keys\nalpha-key\n\nbeta-key\n");
  const int port = FreePort();
  const std::string base = "https://127.0.0.1:" + std::to_string(port);
  const std::string log_path = (dir_ / "tls.log").string();
  const pid_t pid = Spawn({"--port", std::to_string(port), "--tls-cert-file",
                           cert, "--tls-key-file", key, "--api-key-file", keys},
                          log_path);
  ASSERT_GT(pid, 0);
  // curl prints the status code last; returns (status, body).
  auto curl = [&](const std::string& path, const std::string& auth) {
    std::vector<std::string> argv = {"curl", "-sS",           "--max-time",
                                     "5",    "--cacert",      cert,
                                     "-w",   "\n%{http_code}"};
    if (!auth.empty()) {
      argv.push_back("-H");
      argv.push_back("Authorization: " + auth);
    }
    argv.push_back(base + path);
    const testing::CommandResult r = testing::RunCommand(argv, "", 10);
    const std::size_t cut = r.output.rfind('\n');
    if (r.exit_code != 0 || cut == std::string::npos) {
      return std::pair<int, std::string>{0, r.output};
    }
    return std::pair<int, std::string>{std::atoi(r.output.c_str() + cut + 1),
                                       r.output.substr(0, cut)};
  };
  bool up = false;
  for (const auto give_up = Clock::now() + 15s; !up && Clock::now() < give_up;
       std::this_thread::sleep_for(50ms)) {
    up = curl("/healthz", "").first == 200;  // no key needed
  }
  ASSERT_TRUE(up) << "selpd did not answer over HTTPS";
  EXPECT_EQ(curl("/backends", "").first, 401);
  const auto wrong = curl("/backends", "Bearer alpha-kez");
  EXPECT_EQ(wrong.first, 401);
  EXPECT_EQ(Json::parse(wrong.second, nullptr, false).value("reason", ""),
            "auth.unauthenticated");
  EXPECT_EQ(wrong.second.find("alpha"), std::string::npos);
  EXPECT_EQ(curl("/backends", "Bearer alpha-key").first, 200);
  EXPECT_EQ(curl("/backends", "bearer beta-key").first, 200);
  // Metrics are recorded once a response has been written: poll briefly.
  const std::string unauthorized =
      "selp_http_requests_total{route=\"/backends\","
      "method=\"GET\",status=\"401\"} 2";
  std::pair<int, std::string> metrics;
  for (const auto give_up = Clock::now() + 5s; Clock::now() < give_up;
       std::this_thread::sleep_for(20ms)) {
    metrics = curl("/metrics", "Bearer beta-key");
    if (metrics.second.find(unauthorized) != std::string::npos) break;
  }
  EXPECT_EQ(metrics.first, 200);
  EXPECT_THAT(metrics.second, HasSubstr(unauthorized));
  EXPECT_THAT(metrics.second, HasSubstr("selp_http_request_duration_seconds_"
                                        "bucket{route=\"/backends\""));
  // Plain HTTP to the TLS port gets no answer.
  const testing::CommandResult plain = testing::RunCommand(
      {"curl", "-sS", "--max-time", "5",
       "http://127.0.0.1:" + std::to_string(port) + "/healthz"},
      "", 10);
  EXPECT_NE(plain.exit_code, 0);
  const int status = Stop(pid);
  std::ifstream log_file(log_path);
  const std::string log((std::istreambuf_iterator<char>(log_file)), {});
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log;
  EXPECT_THAT(log, HasSubstr("listening on https://"));
  EXPECT_EQ(log.find("alpha-key"), std::string::npos) << "a key was logged";
}

// A configured llama.cpp backend is listed and, with no server behind it,
// a plan that asks for it is a clear 503.
TEST_F(SelpdBinaryTest, ConfiguredBackendsAreListedAndFailCleanly) {
  ASSERT_TRUE(testing::HaveProgram("curl"));
  const int dead_port = FreePort();  // nothing listens there
  const std::string file = WriteFile(
      "backends.json",
      R"({"local_llama": {"kind": "llamacpp", "base_url": "http://127.0.0.1:)" +
          std::to_string(dead_port) +
          R"(", "max_retries": 0, "connect_timeout_s": 1}})");
  const int port = FreePort();
  const std::string log_path = (dir_ / "backends.log").string();
  const pid_t pid = Spawn(
      {"--port", std::to_string(port), "--backends-file", file}, log_path);
  ASSERT_GT(pid, 0);
  const std::string base = "http://127.0.0.1:" + std::to_string(port);
  bool up = false;
  for (const auto give_up = Clock::now() + 15s; !up && Clock::now() < give_up;
       std::this_thread::sleep_for(50ms)) {
    const auto r = TryRequest(port, Get("/healthz"), false, 1s);
    up = r && r->status == 200;
  }
  ASSERT_TRUE(up);
  const WireResponse listed = Request(port, Get("/backends"));
  const Json backends = listed.BodyJson();
  ASSERT_TRUE(backends.is_object()) << listed.status << " " << listed.body;
  ASSERT_EQ(backends["backends"].size(), 3u) << backends;
  EXPECT_EQ(backends["backends"][2]["name"], "local_llama");
  EXPECT_TRUE(backends["backends"][2]["choose"].get<bool>());
  EXPECT_TRUE(backends["backends"][2]["sample"].get<bool>());
  std::ifstream example(testing::SourceDir() / "data/examples/plan_drone.json");
  Json plan = Json::parse(example, nullptr, false);
  plan["backend"] = "local_llama";
  const WireResponse r = Request(port, WithBody("POST", "/plan", plan.dump()));
  ExpectProblem(r, 503, "backend.unavailable");
  // Translation through the same backend fails the same way.
  const Json translate = {{"text", "go to the lab"},
                          {"props", {"lab"}},
                          {"backend", "local_llama"}};
  ExpectProblem(Request(port, WithBody("POST", "/translate", translate.dump())),
                503, "backend.unavailable");
  const int status = Stop(pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

TEST_F(SelpdBinaryTest, BadBackendsFileExitsWith2) {
  const std::string unknown = WriteFile(
      "unknown_key.json",
      R"({"x": {"kind": "openai", "base_url": "http://127.0.0.1:1", "model": "m", "colour": 1}})");
  testing::CommandResult r = RunSelpd({}, "--backends-file " + unknown);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("/x/colour"));
  const std::string kind = WriteFile(
      "kind.json", R"({"x": {"kind": "magic", "base_url": "http://h:1"}})");
  EXPECT_EQ(RunSelpd({}, "--backends-file " + kind).exit_code, 2);
  const std::string reserved = WriteFile(
      "reserved.json",
      R"({"embedded": {"kind": "llamacpp", "base_url": "http://h:1"}})");
  EXPECT_EQ(RunSelpd({}, "--backends-file " + reserved).exit_code, 2);
  EXPECT_EQ(RunSelpd({}, "--backends-file /nonexistent/b.json").exit_code, 2);
}

TEST_F(SelpdBinaryTest, BadTlsOrKeyFilesExitWith2) {
  const std::string empty = WriteFile("empty_keys", "# none\n");
  EXPECT_EQ(RunSelpd({}, "--api-key-file " + empty).exit_code, 2);
  EXPECT_EQ(RunSelpd({}, "--api-key-file /nonexistent/keys").exit_code, 2);
  EXPECT_EQ(RunSelpd({}, "--tls-cert-file " + empty).exit_code, 2);
  const testing::CommandResult bad = RunSelpd(
      {}, "--port 0 --tls-cert-file " + empty + " --tls-key-file " + empty);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.output, HasSubstr("server.tls_invalid"));
}

TEST_F(SelpdBinaryTest, UnknownConfigKeyExitsWith2) {
  const std::string path =
      WriteFile("unknown.json", R"({"port": 1, "bogus": true})");
  const testing::CommandResult result = RunSelpd({}, "--config " + path);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_THAT(result.output,
              ContainsRegex("unknown\\.json: /bogus: unknown key"));
}

TEST_F(SelpdBinaryTest, WrongTypeInConfigExitsWith2) {
  const std::string path = WriteFile("type.json", R"({"port": "8080"})");
  const testing::CommandResult result = RunSelpd({}, "--config " + path);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_THAT(result.output,
              HasSubstr("/port: expected an integer, got string"));
}

TEST_F(SelpdBinaryTest, MalformedConfigExitsWith2WithLocation) {
  const std::string path = WriteFile("broken.json", "{\n  \"port\": \n");
  const testing::CommandResult result = RunSelpd({}, "--config " + path);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_THAT(result.output, ContainsRegex("broken\\.json: .*line [0-9]+"));
}

TEST_F(SelpdBinaryTest, BadEnvironmentAndFlagsExitWith2) {
  EXPECT_EQ(RunSelpd({"SELP_PORT=http"}, "").exit_code, 2);
  EXPECT_EQ(RunSelpd({"SELP_LOG_LEVEL=loud"}, "").exit_code, 2);
  EXPECT_EQ(RunSelpd({}, "--port 70000").exit_code, 2);
  EXPECT_EQ(RunSelpd({}, "--no-such-flag").exit_code, 2);
  EXPECT_EQ(RunSelpd({}, "--config /nonexistent/selpd.json").exit_code, 2);
}

TEST_F(SelpdBinaryTest, DefaultsMatchTheDocumentedOnes) {
  const Json config = PrintConfig({}, "");
  EXPECT_EQ(config["host"], "127.0.0.1");
  EXPECT_EQ(config["port"], 8080);
  EXPECT_EQ(config["max_body_bytes"], 16 * 1024 * 1024);
  EXPECT_EQ(config["max_buffered_body_bytes"], 256 * 1024 * 1024);
}

TEST_F(SelpdBinaryTest, FileThenEnvironmentThenFlags) {
  const std::string path = WriteFile(
      "layers.json", R"({"port": 1111, "http_threads": 3, "host": "0.0.0.0"})");
  const Json file_only = PrintConfig({}, "--config " + path);
  EXPECT_EQ(file_only["port"], 1111);
  EXPECT_EQ(file_only["http_threads"], 3);

  const Json with_env = PrintConfig({"SELP_PORT=2222", "SELP_HOST=127.0.0.1"},
                                    "--config " + path);
  EXPECT_EQ(with_env["port"], 2222);
  EXPECT_EQ(with_env["host"], "127.0.0.1");
  EXPECT_EQ(with_env["http_threads"], 3);

  const Json with_flag =
      PrintConfig({"SELP_PORT=2222"}, "--config " + path + " --port 3333");
  EXPECT_EQ(with_flag["port"], 3333);
  EXPECT_EQ(with_flag["http_threads"], 3);
}

}  // namespace
}  // namespace selp::server
