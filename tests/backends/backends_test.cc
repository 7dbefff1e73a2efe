// The HTTP model backends against fake llama.cpp and OpenAI-compatible
// servers (support/fake_model_server.h). The fakes check the shape of every
// request the backends send and answer with the shapes a real llama-server
// sends; fault injection covers refused connections, timeouts, 5xx then
// success, malformed JSON, wrong shapes and unreturnable samples. The real
// server is exercised by llama_server_test.cc.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>

#include "selp/backends/backend_config.h"
#include "selp/backends/llamacpp_backend.h"
#include "selp/backends/openai_backend.h"
#include "selp/server/http_server.h"
#include "selp/service/translate_service.h"

#include "support/fake_model_server.h"

namespace selp::backends {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using server::HttpRequest;
using server::HttpResponse;
using server::HttpServer;
using server::HttpServerOptions;
using testing::AddLlamaRoutes;
using testing::AddOpenAiRoutes;
using testing::FakeServer;
using testing::Fault;
using testing::Generate;
using testing::OpenAiFakeSettings;
using testing::ParseStringGrammar;
using testing::SequenceLogProb;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------
// Fixtures.

HttpBackendOptions FastHttp(const std::string& url) {
  HttpBackendOptions http;
  http.base_url = url;
  http.model = "fake-model";
  http.connect_timeout = 1s;
  http.read_timeout = 5s;
  http.max_retries = 2;
  http.initial_backoff = 10ms;
  http.max_backoff = 50ms;
  http.max_concurrency = 4;
  return http;
}

class LlamaTest : public ::testing::Test {
 protected:
  void SetUp() override {
    AddLlamaRoutes(fake_);
    fake_.Start();
  }
  void TearDown() override {
    fake_.Stop();
    std::lock_guard lock(fake_.validator.mutex);
    for (const auto& p : fake_.validator.problems) ADD_FAILURE() << p;
  }
  std::unique_ptr<LlamaCppBackend> Make(
      std::function<void(LlamaCppOptions&)> tweak = {}) {
    LlamaCppOptions options;
    options.http = FastHttp(fake_.Url());
    if (tweak) tweak(options);
    auto backend = LlamaCppBackend::Create(options);
    EXPECT_TRUE(backend.has_value()) << backend.error().ToString();
    return backend ? std::move(*backend) : nullptr;
  }
  FakeServer fake_;
};

const std::string kPrompt =
    "Environment Info: {rooms}\nGo to the kitchen.\nPlan:\n";
const std::vector<std::string> kActions = {"kitchen\n", "bedroom\n", "hall\n",
                                           "DONE\n"};

TEST_F(LlamaTest, ScoreIsTheSumOfForcedTokenLogprobs) {
  auto backend = Make();
  ASSERT_TRUE(backend);
  EXPECT_EQ(backend->name(), "llamacpp");
  EXPECT_TRUE(backend->capabilities().score);
  EXPECT_TRUE(backend->capabilities().choose);
  EXPECT_TRUE(backend->capabilities().sample);
  plan::CallOptions call;
  const auto scores = backend->Score(kPrompt, kActions, call);
  ASSERT_TRUE(scores.has_value()) << scores.error().ToString();
  ASSERT_EQ(scores->size(), kActions.size());
  for (std::size_t i = 0; i < kActions.size(); ++i) {
    EXPECT_NEAR((*scores)[i], SequenceLogProb(kPrompt, kActions[i]), 1e-9);
  }
  // ScorePlanStep's default scores each candidate as its line " id\n".
  plan::PlanStepQuery query;
  query.prompt = "Next action (or DONE):";
  query.continuations = {"lab", "lab_2", "DONE"};
  const auto step = backend->ScorePlanStep(query, call);
  ASSERT_TRUE(step.has_value()) << step.error().ToString();
  ASSERT_EQ(step->size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(
        (*step)[i],
        SequenceLogProb(query.prompt, " " + query.continuations[i] + "\n"),
        1e-9);
  }
  // Empty list and empty continuation.
  EXPECT_TRUE(backend->Score(kPrompt, {}, call)->empty());
  EXPECT_EQ(backend->Score(kPrompt, {""}, call)->front(), 0.0);
}

TEST_F(LlamaTest, ScoreFallsBackToStandaloneTokensAtAMergedBoundary) {
  auto backend = Make();
  ASSERT_TRUE(backend);
  // "Plan:" + " kitchen" tokenizes as "Plan" ": " "kitchen": the prompt's
  // ids are not a prefix, so the continuation's own tokens are forced.
  const std::vector<std::string> continuations = {" kitchen\n", "\nhall: x"};
  const auto scores = backend->Score("Plan:", continuations, {});
  ASSERT_TRUE(scores.has_value()) << scores.error().ToString();
  EXPECT_NEAR((*scores)[0], SequenceLogProb("Plan:", " kitchen\n"), 1e-9);
  EXPECT_NEAR((*scores)[1], SequenceLogProb("Plan:", "\nhall: x"), 1e-9);
}

TEST_F(LlamaTest, ScoringCanBeTurnedOff) {
  auto backend =
      Make([](LlamaCppOptions& o) { o.token_grammar_scoring = false; });
  ASSERT_TRUE(backend);
  EXPECT_FALSE(backend->capabilities().score);
  const auto scores = backend->Score(kPrompt, kActions, {});
  ASSERT_FALSE(scores.has_value());
  EXPECT_EQ(scores.error().reason, "backend.unsupported");
}

TEST_F(LlamaTest, ChooseSendsAGrammarOfExactlyTheChoices) {
  const std::vector<std::string> tricky = {"say \"hi\"\n", "back\\slash",
                                           "tab\there", "bell\x07", "hall\n"};
  const std::string grammar = LlamaCppBackend::ChoiceGrammar(tricky);
  const auto parsed = ParseStringGrammar(grammar);
  ASSERT_TRUE(parsed.has_value()) << grammar;
  EXPECT_EQ(*parsed, tricky);

  auto backend = Make();
  ASSERT_TRUE(backend);
  plan::CallOptions call;
  call.temperature = 0.0;
  const auto greedy = backend->Choose(kPrompt, kActions, call);
  ASSERT_TRUE(greedy.has_value()) << greedy.error().ToString();
  std::vector<double> exact;
  for (const auto& a : kActions) exact.push_back(SequenceLogProb(kPrompt, a));
  EXPECT_EQ(*greedy,
            static_cast<std::size_t>(
                std::max_element(exact.begin(), exact.end()) - exact.begin()));
  call.temperature = 1.0;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    call.seed = seed;
    const auto a = backend->Choose(kPrompt, tricky, call);
    const auto b = backend->Choose(kPrompt, tricky, call);
    ASSERT_TRUE(a.has_value()) << a.error().ToString();
    ASSERT_TRUE(b.has_value());
    EXPECT_EQ(*a, *b);
    EXPECT_LT(*a, tricky.size());
  }
  const auto none = backend->Choose(kPrompt, {}, call);
  ASSERT_FALSE(none.has_value());
  EXPECT_EQ(none.error().code, ErrorCode::kInvalidArgument);
}

TEST_F(LlamaTest, SampleUsesConsecutiveSeedsAndIsReproducible) {
  auto backend = Make([](LlamaCppOptions& o) { o.http.stop = {"\n"}; });
  ASSERT_TRUE(backend);
  plan::CallOptions call;
  call.seed = 42;
  call.max_tokens = 12;
  const auto first = backend->Sample("F a & G !b means", 5, call);
  ASSERT_TRUE(first.has_value()) << first.error().ToString();
  ASSERT_EQ(first->size(), 5u);
  {
    std::lock_guard lock(fake_.seeds_mutex);
    std::vector<std::int64_t> seeds = fake_.seeds;
    std::sort(seeds.begin(), seeds.end());
    EXPECT_EQ(seeds, (std::vector<std::int64_t>{42, 43, 44, 45, 46}));
  }
  const auto second = backend->Sample("F a & G !b means", 5, call);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(*first, *second);
  std::mt19937_64 rng(42);
  EXPECT_EQ(first->front(), Generate("F a & G !b means", 12, 1.0, rng));
  call.seed = 7;
  const auto other = backend->Sample("F a & G !b means", 5, call);
  ASSERT_TRUE(other.has_value());
  EXPECT_NE(*first, *other);
  EXPECT_TRUE(backend->Sample("x", 0, call)->empty());
}

TEST_F(LlamaTest, HealthReportsLoadingAsUnavailable) {
  auto backend = Make();
  ASSERT_TRUE(backend);
  EXPECT_TRUE(backend->Health().has_value());
  fake_.fault = Fault::kLoading;
  const auto loading = backend->Health();
  ASSERT_FALSE(loading.has_value());
  EXPECT_EQ(loading.error().reason, kReasonUnavailable);
  EXPECT_EQ(loading.error().code, ErrorCode::kUnavailable);
}

TEST_F(LlamaTest, RetriesServerErrorsThenSucceeds) {
  auto backend = Make();
  ASSERT_TRUE(backend);
  fake_.fault = Fault::kFailFirst;
  fake_.fail_count = 2;  // max_retries is 2: the third attempt works
  plan::CallOptions call;
  const auto samples = backend->Sample("p", 1, call);
  ASSERT_TRUE(samples.has_value()) << samples.error().ToString();
  EXPECT_EQ(fake_.requests.load(), 3);

  fake_.failed = 0;
  fake_.requests = 0;
  fake_.fail_count = 100;
  const auto failing = backend->Sample("p", 1, call);
  ASSERT_FALSE(failing.has_value());
  EXPECT_EQ(failing.error().reason, kReasonUnavailable);
  EXPECT_EQ(failing.error().code, ErrorCode::kUnavailable);
  EXPECT_EQ(fake_.requests.load(), 3);
  EXPECT_NE(failing.error().message.find("500"), std::string::npos)
      << failing.error().message;
}

TEST_F(LlamaTest, ReadTimeoutIsATimeoutAndNotRetried) {
  auto backend = Make([](LlamaCppOptions& o) { o.http.read_timeout = 200ms; });
  ASSERT_TRUE(backend);
  fake_.fault = Fault::kSleep;
  fake_.sleep = 700ms;
  const auto start = Clock::now();
  const auto samples = backend->Sample("p", 1, {});
  ASSERT_FALSE(samples.has_value());
  EXPECT_EQ(samples.error().reason, kReasonTimeout);
  EXPECT_EQ(samples.error().code, ErrorCode::kDeadlineExceeded);
  EXPECT_LT(Clock::now() - start, 650ms);
  EXPECT_EQ(fake_.requests.load(), 1);
}

TEST_F(LlamaTest, TheCallDeadlineBoundsEverything) {
  auto backend = Make();  // read timeout 5 s
  ASSERT_TRUE(backend);
  fake_.fault = Fault::kSleep;
  fake_.sleep = 800ms;
  plan::CallOptions call;
  call.stop = StopToken::WithTimeout(250ms);
  const auto start = Clock::now();
  const auto scores = backend->Score(kPrompt, kActions, call);
  ASSERT_FALSE(scores.has_value());
  EXPECT_EQ(scores.error().reason, kReasonTimeout);
  EXPECT_EQ(scores.error().code, ErrorCode::kDeadlineExceeded);
  EXPECT_LT(Clock::now() - start, 700ms);
  // Cancelled before the call.
  StopSource source;
  source.Cancel();
  call.stop = source.Token();
  const auto cancelled = backend->Sample("p", 1, call);
  ASSERT_FALSE(cancelled.has_value());
  EXPECT_EQ(cancelled.error().reason, kReasonCancelled);
  EXPECT_EQ(cancelled.error().code, ErrorCode::kCancelled);
}

TEST_F(LlamaTest, MalformedAndWrongShapesAreBadResponses) {
  auto backend = Make();
  ASSERT_TRUE(backend);
  for (const Fault fault : {Fault::kMalformed, Fault::kWrongShape}) {
    fake_.fault = fault;
    const auto samples = backend->Sample("p", 2, {});
    ASSERT_FALSE(samples.has_value());
    EXPECT_EQ(samples.error().reason, kReasonBadResponse);
    EXPECT_EQ(samples.error().code, ErrorCode::kUnavailable);
    const auto scores = backend->Score(kPrompt, kActions, {});
    ASSERT_FALSE(scores.has_value());
    EXPECT_EQ(scores.error().reason, kReasonBadResponse);
    const auto choice = backend->Choose(kPrompt, kActions, {});
    ASSERT_FALSE(choice.has_value());
    EXPECT_EQ(choice.error().reason, kReasonBadResponse);
  }
  fake_.fault = Fault::kReject;
  fake_.requests = 0;
  const auto rejected = backend->Choose(kPrompt, kActions, {});
  ASSERT_FALSE(rejected.has_value());
  EXPECT_EQ(rejected.error().reason, kReasonRejected);
  EXPECT_EQ(fake_.requests.load(), 1);  // 4xx is not retried
  EXPECT_NE(rejected.error().message.find("Failed to parse grammar"),
            std::string::npos)
      << rejected.error().message;
}

TEST_F(LlamaTest, ConcurrencyIsBounded) {
  auto backend = Make([](LlamaCppOptions& o) { o.http.max_concurrency = 2; });
  ASSERT_TRUE(backend);
  fake_.delay = 60ms;
  std::vector<std::thread> callers;
  std::atomic<int> ok{0};
  for (int t = 0; t < 3; ++t) {
    callers.emplace_back([&] {
      if (backend->Sample("p", 3, {}).has_value()) ++ok;
    });
  }
  for (auto& t : callers) t.join();
  EXPECT_EQ(ok.load(), 3);
  EXPECT_EQ(fake_.requests.load(), 9);
  EXPECT_LE(fake_.max_in_flight.load(), 2);
  EXPECT_EQ(fake_.max_in_flight.load(), 2);
}

TEST_F(LlamaTest, OversizedResponsesAreBadResponses) {
  auto backend =
      Make([](LlamaCppOptions& o) { o.http.max_response_bytes = 16; });
  ASSERT_TRUE(backend);
  const auto samples = backend->Sample("p", 1, {});
  ASSERT_FALSE(samples.has_value());
  EXPECT_EQ(samples.error().reason, kReasonBadResponse);
  EXPECT_NE(samples.error().message.find("larger than"), std::string::npos);
}

TEST_F(LlamaTest, NoRetryPastTheDeadline) {
  auto backend = Make([](LlamaCppOptions& o) {
    o.http.max_retries = 5;
    o.http.initial_backoff = 2s;
    o.http.max_backoff = 2s;
  });
  ASSERT_TRUE(backend);
  fake_.fault = Fault::kFailFirst;
  fake_.fail_count = 100;
  plan::CallOptions call;
  call.stop = StopToken::WithTimeout(500ms);
  const auto start = Clock::now();
  const auto samples = backend->Sample("p", 1, call);
  ASSERT_FALSE(samples.has_value());
  EXPECT_EQ(samples.error().reason, kReasonUnavailable);
  EXPECT_LT(Clock::now() - start, 1500ms);  // not the 2 s backoff
  EXPECT_EQ(fake_.requests.load(), 1);
}

TEST_F(LlamaTest, WaitingForASlotEndsAtTheDeadline) {
  auto backend = Make([](LlamaCppOptions& o) { o.http.max_concurrency = 1; });
  ASSERT_TRUE(backend);
  fake_.fault = Fault::kSleep;
  fake_.sleep = 600ms;
  std::thread busy([&] { (void)backend->Sample("p", 1, {}); });
  while (fake_.requests.load() == 0) std::this_thread::sleep_for(1ms);
  plan::CallOptions call;
  call.stop = StopToken::WithTimeout(100ms);
  const auto start = Clock::now();
  const auto samples = backend->Sample("p", 1, call);
  ASSERT_FALSE(samples.has_value());
  EXPECT_EQ(samples.error().reason, kReasonTimeout);
  EXPECT_LT(Clock::now() - start, 550ms);  // not when the 600 ms call ends
  busy.join();
  EXPECT_EQ(fake_.requests.load(), 1);
}

TEST(BackendTransport, RefusedConnectionIsUnavailable) {
  // A port that was bound but never listened on, then released.
  int port = 0;
  {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address),
              0);
    socklen_t length = sizeof address;
    ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length),
              0);
    port = ntohs(address.sin_port);
    ::close(fd);
  }
  LlamaCppOptions options;
  options.http = FastHttp("http://127.0.0.1:" + std::to_string(port));
  auto backend = LlamaCppBackend::Create(options);
  ASSERT_TRUE(backend.has_value());
  const auto start = Clock::now();
  const auto samples = (*backend)->Sample("p", 1, {});
  ASSERT_FALSE(samples.has_value());
  EXPECT_EQ(samples.error().reason, kReasonUnavailable);
  EXPECT_EQ(samples.error().code, ErrorCode::kUnavailable);
  EXPECT_LT(Clock::now() - start, 2s);
  const auto health = (*backend)->Health();
  ASSERT_FALSE(health.has_value());
  EXPECT_EQ(health.error().reason, kReasonUnavailable);
}

TEST(BackendTransport, BadOptionsAreConfigErrors) {
  for (const std::string url :
       {"", "127.0.0.1:8080", "ftp://host", "http://", "http://h:0",
        "http://h:99999", "http://user@h", "http://h/a?b"}) {
    LlamaCppOptions options;
    options.http.base_url = url;
    const auto backend = LlamaCppBackend::Create(options);
    ASSERT_FALSE(backend.has_value()) << url;
    EXPECT_EQ(backend.error().reason, kReasonConfig) << url;
    EXPECT_EQ(backend.error().code, ErrorCode::kInvalidArgument);
  }
  OpenAiOptions openai;
  openai.http.base_url = "https://api.example.com/v1";
  EXPECT_FALSE(OpenAiBackend::Create(openai).has_value());  // no model
  openai.http.model = "m";
  openai.http.api_key_env = "SELP_TEST_SURELY_UNSET_KEY";
  ::unsetenv("SELP_TEST_SURELY_UNSET_KEY");
  const auto missing = OpenAiBackend::Create(openai);
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().reason, kReasonConfig);
  openai.http.api_key_env.clear();
  EXPECT_TRUE(OpenAiBackend::Create(openai).has_value());  // https is fine
}

// ---------------------------------------------------------------------------
// OpenAI-compatible.

class OpenAiTest : public ::testing::Test {
 protected:
  void Start(OpenAiFakeSettings settings = {}) {
    AddOpenAiRoutes(fake_, settings);
    fake_.Start();
  }
  void TearDown() override {
    fake_.Stop();
    std::lock_guard lock(fake_.validator.mutex);
    for (const auto& p : fake_.validator.problems) ADD_FAILURE() << p;
  }
  std::unique_ptr<OpenAiBackend> Make(
      std::function<void(OpenAiOptions&)> tweak = {}) {
    OpenAiOptions options;
    options.http = FastHttp(fake_.Url("/v1"));
    options.score_method = OpenAiOptions::ScoreMethod::kEcho;
    options.choice_field = OpenAiOptions::ChoiceField::kStructuredOutputs;
    if (tweak) tweak(options);
    auto backend = OpenAiBackend::Create(options);
    EXPECT_TRUE(backend.has_value()) << backend.error().ToString();
    return backend ? std::move(*backend) : nullptr;
  }
  FakeServer fake_;
};

TEST_F(OpenAiTest, EchoScoringInOneRequest) {
  Start();
  auto backend = Make();
  ASSERT_TRUE(backend);
  EXPECT_EQ(backend->name(), "openai");
  EXPECT_TRUE(backend->capabilities().score);
  const std::vector<std::string> continuations = {"kitchen\n", "", "hall\n",
                                                  "bedroom\n"};
  const auto scores = backend->Score(kPrompt, continuations, {});
  ASSERT_TRUE(scores.has_value()) << scores.error().ToString();
  ASSERT_EQ(scores->size(), continuations.size());
  for (std::size_t i = 0; i < continuations.size(); ++i) {
    EXPECT_NEAR((*scores)[i], SequenceLogProb(kPrompt, continuations[i]), 1e-9)
        << i;
  }
  EXPECT_EQ(fake_.requests.load(), 1);
  // A plan step's candidates are scored as lines " id\n".
  plan::PlanStepQuery query;
  query.prompt = "Next action (or DONE):";
  query.continuations = {"kitchen", "DONE"};
  const auto step = backend->ScorePlanStep(query, {});
  ASSERT_TRUE(step.has_value());
  ASSERT_EQ(step->size(), 2u);
  EXPECT_NEAR((*step)[0], SequenceLogProb(query.prompt, " kitchen\n"), 1e-9);
  EXPECT_NEAR((*step)[1], SequenceLogProb(query.prompt, " DONE\n"), 1e-9);
}

TEST_F(OpenAiTest, ChatHasNoScoring) {
  Start();
  auto backend =
      Make([](OpenAiOptions& o) { o.api = OpenAiOptions::Api::kChat; });
  ASSERT_TRUE(backend);
  EXPECT_FALSE(backend->capabilities().score);
  const auto scores = backend->Score(kPrompt, kActions, {});
  ASSERT_FALSE(scores.has_value());
  EXPECT_EQ(scores.error().reason, "backend.unsupported");
  plan::CallOptions call;
  call.seed = 3;
  const auto samples = backend->Sample("hello", 3, call);
  ASSERT_TRUE(samples.has_value()) << samples.error().ToString();
  EXPECT_EQ(samples->size(), 3u);
  const auto choice = backend->Choose(kPrompt, kActions, call);
  ASSERT_TRUE(choice.has_value()) << choice.error().ToString();
  EXPECT_LT(*choice, kActions.size());
}

TEST_F(OpenAiTest, ChooseWithStructuredOutputs) {
  Start();
  auto backend = Make();
  ASSERT_TRUE(backend);
  plan::CallOptions call;
  call.temperature = 0.0;
  const auto greedy = backend->Choose(kPrompt, kActions, call);
  ASSERT_TRUE(greedy.has_value()) << greedy.error().ToString();
  std::vector<double> exact;
  for (const auto& a : kActions) exact.push_back(SequenceLogProb(kPrompt, a));
  EXPECT_EQ(*greedy,
            static_cast<std::size_t>(
                std::max_element(exact.begin(), exact.end()) - exact.begin()));
  EXPECT_EQ(fake_.requests.load(), 1);
}

TEST_F(OpenAiTest, ChooseFallsBackToGuidedChoice) {
  OpenAiFakeSettings settings;
  settings.old_vllm = true;
  Start(settings);
  auto backend = Make();
  ASSERT_TRUE(backend);
  plan::CallOptions call;
  call.seed = 11;
  const auto first = backend->Choose(kPrompt, kActions, call);
  ASSERT_TRUE(first.has_value()) << first.error().ToString();
  EXPECT_EQ(fake_.requests.load(), 2);  // structured_outputs, guided_choice
  const auto second = backend->Choose(kPrompt, kActions, call);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(*first, *second);
  EXPECT_EQ(fake_.requests.load(), 3);  // remembered
}

TEST_F(OpenAiTest, SampleWithNAndSeeds) {
  Start();
  auto backend = Make([](OpenAiOptions& o) { o.http.stop = {"\n"}; });
  ASSERT_TRUE(backend);
  plan::CallOptions call;
  call.seed = 5;
  call.max_tokens = 10;
  const auto first = backend->Sample("G(a -> F b)", 4, call);
  ASSERT_TRUE(first.has_value()) << first.error().ToString();
  ASSERT_EQ(first->size(), 4u);
  EXPECT_EQ(fake_.requests.load(), 1);
  const auto second = backend->Sample("G(a -> F b)", 4, call);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(*first, *second);
}

// /translate through a model server: a paraphrase request, then one
// request of `samples` translations per text, each ending at a newline; the
// fake's byte-level model writes no usable formula, which is a clear
// backend error, not a crash or a made-up answer.
TEST_F(OpenAiTest, TranslationThroughTheServer) {
  Start();
  auto backend = Make();
  ASSERT_TRUE(backend);
  service::BackendRegistry registry;
  registry.Add("fake", std::shared_ptr<plan::ModelBackend>(std::move(backend)));
  const nlohmann::json body = {{"text", "go to a and then b"},
                               {"props", {"a", "b"}},
                               {"backend", "fake"},
                               {"samples", 5},
                               {"paraphrases", 3},
                               {"seed", 2}};
  auto r = service::TranslateJson(body, {}, &registry);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().reason, "backend.bad_response") << r.error().ToString();
  EXPECT_EQ(HttpStatusFor(r.error().code), 503);
  EXPECT_GE(fake_.requests.load(), 2);  // paraphrases, then translations
  // The same seed asks the same questions and gets the same answer.
  const int requests = fake_.requests.load();
  auto again = service::TranslateJson(body, {}, &registry);
  ASSERT_FALSE(again.has_value());
  EXPECT_EQ(again.error().message, r.error().message);
  EXPECT_EQ(fake_.requests.load(), 2 * requests);
}

TEST_F(OpenAiTest, SampleLoopsWhenTheServerIgnoresN) {
  OpenAiFakeSettings settings;
  settings.ignores_n = true;
  Start(settings);
  auto backend = Make();
  ASSERT_TRUE(backend);
  plan::CallOptions call;
  call.seed = 20;
  const auto samples = backend->Sample("p", 3, call);
  ASSERT_TRUE(samples.has_value()) << samples.error().ToString();
  EXPECT_EQ(samples->size(), 3u);
  std::lock_guard lock(fake_.seeds_mutex);
  std::vector<std::int64_t> seeds(fake_.seeds.begin() + 1, fake_.seeds.end());
  std::sort(seeds.begin(), seeds.end());
  EXPECT_EQ(seeds, (std::vector<std::int64_t>{20, 21, 22}));
}

TEST_F(OpenAiTest, ApiKeyFromTheEnvironment) {
  OpenAiFakeSettings settings;
  settings.api_key = "sekrit-123";
  Start(settings);
  ::setenv("SELP_TEST_OPENAI_KEY", "sekrit-123", 1);
  auto backend = Make(
      [](OpenAiOptions& o) { o.http.api_key_env = "SELP_TEST_OPENAI_KEY"; });
  ::unsetenv("SELP_TEST_OPENAI_KEY");
  ASSERT_TRUE(backend);
  EXPECT_TRUE(backend->Health().has_value());
  const auto samples = backend->Sample("p", 2, {});
  ASSERT_TRUE(samples.has_value()) << samples.error().ToString();
  // A rejected request's error does not carry the key.
  fake_.fault = Fault::kReject;
  const auto rejected = backend->Sample("p", 2, {});
  ASSERT_FALSE(rejected.has_value());
  EXPECT_EQ(rejected.error().reason, kReasonRejected);
  EXPECT_EQ(rejected.error().ToString().find("sekrit"), std::string::npos);
}

TEST_F(OpenAiTest, FaultsHaveTheirReasons) {
  Start();
  // The read timeout is well above a loaded (sanitizer) machine's answer
  // time and well below the slow answer's sleep.
  auto backend = Make([](OpenAiOptions& o) { o.http.read_timeout = 1s; });
  ASSERT_TRUE(backend);
  fake_.fault = Fault::kMalformed;
  auto result = backend->Score(kPrompt, kActions, {});
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().reason, kReasonBadResponse);
  fake_.fault = Fault::kWrongShape;
  result = backend->Score(kPrompt, kActions, {});
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().reason, kReasonBadResponse);
  auto samples = backend->Sample("p", 2, {});
  ASSERT_FALSE(samples.has_value());
  EXPECT_EQ(samples.error().reason, kReasonBadResponse);
  fake_.fault = Fault::kSleep;
  fake_.sleep = 3s;
  samples = backend->Sample("p", 1, {});
  ASSERT_FALSE(samples.has_value());
  EXPECT_EQ(samples.error().reason, kReasonTimeout);
  fake_.fault = Fault::kFailFirst;
  fake_.failed = 0;
  fake_.fail_count = 1;
  samples = backend->Sample("p", 2, {});
  ASSERT_TRUE(samples.has_value()) << samples.error().ToString();
  fake_.fault = Fault::kLoading;
  const auto health = backend->Health();
  ASSERT_FALSE(health.has_value());
  EXPECT_EQ(health.error().reason, kReasonUnavailable);
}

TEST_F(LlamaTest, UnreturnableSamplesAreEmptyAndNotRetried) {
  fake_.fault = Fault::kBadOutput;  // about half the free-text samples
  auto backend = Make();
  ASSERT_TRUE(backend);
  plan::CallOptions call;
  call.seed = 5;
  call.max_tokens = 8;
  const auto samples = backend->Sample("LTL:", 16, call);
  ASSERT_TRUE(samples.has_value()) << samples.error().ToString();
  ASSERT_EQ(samples->size(), 16u);
  const auto empty = std::count(samples->begin(), samples->end(), "");
  EXPECT_GT(empty, 0);
  EXPECT_LT(empty, 16);
  EXPECT_EQ(fake_.requests.load(), 16) << "a bad sample was retried";
}

TEST_F(LlamaTest, ChooseForcesCanonicalTokensAndAgreesWithScore) {
  auto backend = Make();
  ASSERT_TRUE(backend);
  EXPECT_EQ(backend->info().kind, "llamacpp");
  const std::vector<std::string> lines = {" lab\n", " lab_2\n", " DONE\n"};
  const auto scores = backend->Score("Next:", lines, {});
  ASSERT_TRUE(scores.has_value()) << scores.error().ToString();
  plan::CallOptions call;
  call.temperature = 0.0;
  const auto greedy = backend->Choose("Next:", lines, call);
  ASSERT_TRUE(greedy.has_value()) << greedy.error().ToString();
  EXPECT_EQ(*greedy, static_cast<std::size_t>(
                         std::max_element(scores->begin(), scores->end()) -
                         scores->begin()));
  // "Plan:" + " x" merges at the boundary: the string grammar is used.
  const auto merged = backend->Choose("Plan:", lines, call);
  ASSERT_TRUE(merged.has_value()) << merged.error().ToString();
}

TEST_F(LlamaTest, ReproducibleModePinsOneSlotAndSerialises) {
  auto backend = Make([](LlamaCppOptions& o) { o.reproducible = true; });
  ASSERT_TRUE(backend);
  fake_.delay = 20ms;
  plan::CallOptions call;
  call.seed = 1;
  call.max_tokens = 4;
  const auto samples = backend->Sample("x", 6, call);
  ASSERT_TRUE(samples.has_value()) << samples.error().ToString();
  EXPECT_EQ(fake_.max_in_flight.load(), 1);
  const auto info = backend->info();
  EXPECT_NE(
      std::find(info.details.begin(), info.details.end(),
                std::pair<std::string, std::string>("reproducible", "true")),
      info.details.end());
}

TEST(BackendConfig, KindsAndLlamaOptions) {
  auto parsed = ParseBackendsJson(R"({
    "local": {"kind": "llamacpp", "base_url": "http://127.0.0.1:1",
              "id_slot": 2, "reproducible": true, "choice_grammar": "text"},
    "v1": {"kind": "openai", "base_url": "http://127.0.0.1:1/v1",
           "model": "m", "score_method": "grammar", "choice_field": "grammar",
           "sampler_fields": false}})");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().ToString();
  ASSERT_EQ(parsed->size(), 2u);
  EXPECT_EQ((*parsed)[0].backend->info().kind, "llamacpp");
  EXPECT_EQ((*parsed)[1].backend->info().kind, "openai");
  const auto details = (*parsed)[1].backend->info().details;
  EXPECT_NE(
      std::find(details.begin(), details.end(),
                std::pair<std::string, std::string>("score_method", "grammar")),
      details.end());
  for (
      const char* bad :
      {R"({"x": {"kind": "llamacpp", "base_url": "http://h:1", "id_slot": -2}})",
       R"({"x": {"kind": "openai", "base_url": "http://h:1", "model": "m",
                  "score_method": "echo", "echo_scoring": true}})",
       R"({"x": {"kind": "openai", "base_url": "http://h:1", "model": "m",
                  "choice_field": "magic"}})"}) {
    const auto error = ParseBackendsJson(bad);
    ASSERT_FALSE(error.has_value()) << bad;
    EXPECT_EQ(error.error().code, ErrorCode::kInvalidArgument) << bad;
  }
}

// llama.cpp's /v1: the probe finds grammar scoring and grammar choice, and
// what GET /backends shows says so.
TEST_F(OpenAiTest, ProbeFindsLlamaCppGrammarOnV1) {
  OpenAiFakeSettings settings;
  settings.llama_v1 = true;
  Start(settings);
  auto backend = Make([](OpenAiOptions& o) {
    o.score_method = OpenAiOptions::ScoreMethod::kAuto;
    o.choice_field = OpenAiOptions::ChoiceField::kAuto;
  });
  ASSERT_TRUE(backend);
  const auto info_of = [&](const std::string& key) {
    for (const auto& [k, v] : backend->info().details) {
      if (k == key) return v;
    }
    return std::string("(absent)");
  };
  EXPECT_EQ(info_of("probe"), "pending");
  ASSERT_TRUE(backend->Prepare({}).has_value());
  EXPECT_EQ(info_of("probe"), "ok");
  EXPECT_EQ(info_of("score_method"), "grammar");
  EXPECT_EQ(info_of("choice_method"), "grammar");
  EXPECT_EQ(info_of("logprobs"), "content");
  const int probes = fake_.requests.load();
  ASSERT_TRUE(backend->Prepare({}).has_value());
  EXPECT_EQ(fake_.requests.load(), probes) << "the probe runs once";
  const std::vector<std::string> lines = {" lab\n", " lab_2\n", " DONE\n"};
  const auto scores = backend->Score("Next:", lines, {});
  ASSERT_TRUE(scores.has_value()) << scores.error().ToString();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_NEAR((*scores)[i], SequenceLogProb("Next:", lines[i]), 1e-9);
  }
  plan::CallOptions call;
  call.temperature = 0.0;
  const auto choice = backend->Choose("Next:", lines, call);
  ASSERT_TRUE(choice.has_value()) << choice.error().ToString();
  EXPECT_EQ(*choice, static_cast<std::size_t>(
                         std::max_element(scores->begin(), scores->end()) -
                         scores->begin()));
}

// n above the slot count is a 400; the backend falls back to seeded single
// requests and remembers it.
TEST_F(OpenAiTest, NPastTheSlotCountFallsBackToSeededRequests) {
  OpenAiFakeSettings settings;
  settings.llama_v1 = true;
  Start(settings);
  auto backend = Make();
  ASSERT_TRUE(backend);
  plan::CallOptions call;
  call.seed = 100;
  call.max_tokens = 6;
  const auto first = backend->Sample("x", 8, call);
  ASSERT_TRUE(first.has_value()) << first.error().ToString();
  EXPECT_EQ(first->size(), 8u);
  EXPECT_EQ(fake_.requests.load(), 9);  // the refused n = 8, then 8 single
  {
    std::lock_guard lock(fake_.seeds_mutex);
    std::vector<std::int64_t> seeds(fake_.seeds.begin() + 1, fake_.seeds.end());
    std::sort(seeds.begin(), seeds.end());
    EXPECT_EQ(seeds, (std::vector<std::int64_t>{100, 101, 102, 103, 104, 105,
                                                106, 107}));
  }
  const auto second = backend->Sample("x", 8, call);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(*first, *second);
  EXPECT_EQ(fake_.requests.load(), 17);  // no second refusal
}

TEST_F(OpenAiTest, UnsupportedScoringIsAClearError) {
  OpenAiFakeSettings settings;
  settings.llama_v1 = true;
  Start(settings);
  auto backend = Make([](OpenAiOptions& o) {
    o.score_method = OpenAiOptions::ScoreMethod::kNone;
  });
  ASSERT_TRUE(backend);
  const auto scores = backend->Score("x", {" a\n"}, {});
  ASSERT_FALSE(scores.has_value());
  EXPECT_EQ(scores.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_EQ(scores.error().reason, "backend.unsupported");
}

TEST_F(OpenAiTest, UnreturnableSamplesAreEmpty) {
  OpenAiFakeSettings settings;
  settings.llama_v1 = true;
  Start(settings);
  fake_.fault = Fault::kBadOutput;
  auto backend = Make([](OpenAiOptions& o) { o.supports_n = false; });
  ASSERT_TRUE(backend);
  plan::CallOptions call;
  call.seed = 9;
  call.max_tokens = 6;
  const auto samples = backend->Sample("LTL:", 12, call);
  ASSERT_TRUE(samples.has_value()) << samples.error().ToString();
  const auto empty = std::count(samples->begin(), samples->end(), "");
  EXPECT_GT(empty, 0);
  EXPECT_LT(empty, 12);
  EXPECT_EQ(fake_.requests.load(), 12);
}

}  // namespace
}  // namespace selp::backends
