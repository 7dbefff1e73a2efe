// Both HTTP backend kinds against a real llama.cpp server: `llamacpp` on the
// native API and `openai` on llama.cpp's /v1, through every call type
// (score, choose, sample, paraphrase), then /plan with each planner,
// /translate and /plan from language through the service layer. The server
// runs tiny random-weight models, so the text is nonsense: the suite checks
// the protocol, the shapes, safety (every plan of the constrained planners
// passes the checker whatever the model says) and determinism, not quality.
//
// Needs SELP_LLAMA_SERVER (the llama-server binary) and SELP_LLAMA_MODELS (a
// directory with tiny-spm.gguf, tiny-gpt2.gguf and ltl.gbnf); skipped when
// they are unset. The server starts on 127.0.0.1 (a free port, one thread)
// with ltl.gbnf as its default grammar, so free-text samples are formulas
// over a, b, c; calls that send their own grammar override it.
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>
#include <sys/wait.h>

#include "selp/backends/llamacpp_backend.h"
#include "selp/backends/openai_backend.h"
#include "selp/service/backend_registry.h"
#include "selp/service/plan_service.h"
#include "selp/service/translate_service.h"

#include "support/test_data.h"

namespace selp::backends {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&addr), len) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    if (fd >= 0) close(fd);
    return 0;
  }
  close(fd);
  return ntohs(addr.sin_port);
}

// One llama-server process on 127.0.0.1, stopped by the destructor.
class LlamaServer {
 public:
  // `split_slots`: `-np 4 -c 4096`, one KV cache per slot; otherwise the
  // server's automatic 4 slots over one unified KV cache of 2048.
  LlamaServer(const fs::path& binary, const fs::path& model,
              const fs::path& grammar, bool split_slots) {
    port_ = FreePort();
    log_ =
        fs::temp_directory_path() / ("selp_llama_" + std::to_string(getpid()) +
                                     "_" + std::to_string(port_) + ".log");
    std::vector<std::string> args = {binary.string(),
                                     "-m",
                                     model.string(),
                                     "--host",
                                     "127.0.0.1",
                                     "--port",
                                     std::to_string(port_),
                                     "-a",
                                     "tiny",
                                     "-t",
                                     "1"};
    for (const char* arg :
         split_slots ? std::vector<const char*>{"-np", "4", "-c", "4096"}
                     : std::vector<const char*>{"-c", "2048"}) {
      args.push_back(arg);
    }
    if (!grammar.empty()) {
      args.push_back("--grammar-file");
      args.push_back(grammar.string());
    }
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
      }
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~LlamaServer() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    for (const auto give_up = Clock::now() + 5s; Clock::now() < give_up;
         std::this_thread::sleep_for(20ms)) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) {
        fs::remove(log_);
        return;
      }
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    fs::remove(log_);
  }
  std::string url() const {
    return "http://127.0.0.1:" + std::to_string(port_);
  }
  std::string Log() const {
    std::ifstream in(log_);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Polls /health (through the backend) until the model is loaded.
  bool WaitReady(LlamaCppBackend& backend) const {
    for (const auto give_up = Clock::now() + 30s; Clock::now() < give_up;
         std::this_thread::sleep_for(50ms)) {
      if (pid_ <= 0 || waitpid(pid_, nullptr, WNOHANG) == pid_) return false;
      if (backend.Health(StopToken::WithTimeout(2s))) return true;
    }
    return false;
  }

 private:
  pid_t pid_{-1};
  int port_{0};
  fs::path log_;
};

HttpBackendOptions Http(const std::string& name, const std::string& url) {
  HttpBackendOptions http;
  http.name = name;
  http.base_url = url;
  http.model = "tiny";
  http.connect_timeout = 2s;
  http.read_timeout = 30s;
  http.request_timeout = 30s;
  http.max_retries = 1;
  http.initial_backoff = 50ms;
  http.max_concurrency = 4;
  return http;
}

// Every test gets fresh backends over two servers started once per suite.
class LlamaServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* binary = std::getenv("SELP_LLAMA_SERVER");
    const char* models = std::getenv("SELP_LLAMA_MODELS");
    if (binary == nullptr || models == nullptr || *binary == '\0' ||
        *models == '\0') {
      return;
    }
    const fs::path dir(models);
    spm_ =
        new LlamaServer(binary, dir / "tiny-spm.gguf", dir / "ltl.gbnf", true);
    gpt2_ = new LlamaServer(binary, dir / "tiny-gpt2.gguf", {}, false);
  }
  static void TearDownTestSuite() {
    delete spm_;
    delete gpt2_;
    spm_ = gpt2_ = nullptr;
  }
  void SetUp() override {
    if (spm_ == nullptr) {
      GTEST_SKIP() << "set SELP_LLAMA_SERVER and SELP_LLAMA_MODELS to run "
                      "against a real llama-server";
    }
    llama_ = MakeLlama("llama", spm_->url());
    ASSERT_TRUE(llama_);
    ASSERT_TRUE(spm_->WaitReady(*llama_)) << spm_->Log();
    OpenAiOptions options;
    options.http = Http("v1", spm_->url() + "/v1");
    auto made = OpenAiBackend::Create(options);
    ASSERT_TRUE(made.has_value()) << made.error().ToString();
    v1_ = std::move(*made);
  }
  static std::shared_ptr<LlamaCppBackend> MakeLlama(const std::string& name,
                                                    const std::string& url,
                                                    bool reproducible = false) {
    LlamaCppOptions options;
    options.http = Http(name, url);
    options.reproducible = reproducible;
    auto made = LlamaCppBackend::Create(options);
    EXPECT_TRUE(made.has_value()) << made.error().ToString();
    return made ? std::shared_ptr<LlamaCppBackend>(std::move(*made)) : nullptr;
  }
  service::BackendRegistry Registry() const {
    service::BackendRegistry registry =
        service::BackendRegistry::WithEmbedded();
    registry.Add("llama", llama_);
    registry.Add("v1", v1_);
    return registry;
  }
  static json Example(const std::string& name) {
    std::ifstream in(testing::SourceDir() / "data/examples" / name);
    return json::parse(in, nullptr, false);
  }

  static LlamaServer* spm_;
  static LlamaServer* gpt2_;
  std::shared_ptr<LlamaCppBackend> llama_;
  std::shared_ptr<OpenAiBackend> v1_;
};

LlamaServer* LlamaServerTest::spm_ = nullptr;
LlamaServer* LlamaServerTest::gpt2_ = nullptr;

const std::string kStepPrompt =
    "Environment actions: lobby kitchen lab lab_2\nPlan so far:\nlobby\n"
    "Next action (or DONE):";
const std::vector<std::string> kLines = {" kitchen\n", " lab\n", " lab_2\n",
                                         " DONE\n"};

bool ValidLogprob(double x) { return std::isfinite(x) && x < 0.0; }

// Score: finite log-probabilities, the same twice; a prefix id is not
// favoured by construction (" lab\n" ends with its newline). Both
// tokenizers (SentencePiece, GPT-2 BPE).
TEST_F(LlamaServerTest, LlamaCppScoresEachLineWithItsTerminator) {
  auto gpt2 = MakeLlama("gpt2", gpt2_->url());
  ASSERT_TRUE(gpt2_->WaitReady(*gpt2)) << gpt2_->Log();
  for (LlamaCppBackend* backend : {llama_.get(), gpt2.get()}) {
    const auto first = backend->Score(kStepPrompt, kLines, {});
    ASSERT_TRUE(first.has_value()) << first.error().ToString();
    ASSERT_EQ(first->size(), kLines.size());
    for (const double s : *first) EXPECT_TRUE(ValidLogprob(s)) << s;
    const auto again = backend->Score(kStepPrompt, kLines, {});
    ASSERT_TRUE(again.has_value()) << again.error().ToString();
    for (std::size_t i = 0; i < kLines.size(); ++i) {
      EXPECT_NEAR((*first)[i], (*again)[i], 1e-3) << kLines[i];
    }
    // Both " lab\n" and " lab_2\n" are whole lines: neither is the other's
    // prefix, so "lab" no longer scores >= "lab_2" by construction.
    EXPECT_NE((*first)[1], (*first)[2]);
  }
}

// Choose forces the canonical token ids: every answer is one of the
// choices, and a fixed seed repeats (sequentially).
TEST_F(LlamaServerTest, LlamaCppChoosesAmongCanonicalTokenSequences) {
  plan::CallOptions call;
  call.temperature = 1.0;
  std::vector<int> counts(kLines.size(), 0);
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    call.seed = seed;
    const auto a = llama_->Choose(kStepPrompt, kLines, call);
    ASSERT_TRUE(a.has_value()) << a.error().ToString();
    ASSERT_LT(*a, kLines.size());
    ++counts[*a];
    const auto b = llama_->Choose(kStepPrompt, kLines, call);
    ASSERT_TRUE(b.has_value()) << b.error().ToString();
    EXPECT_EQ(*a, *b) << "seed " << seed;
  }
}

// Free text under ltl.gbnf; samples the server cannot return (HTTP 500 for
// a lone byte-fallback byte) are empty strings, never a failed call.
TEST_F(LlamaServerTest, LlamaCppSamplesAndSurvivesUnreturnableSamples) {
  plan::CallOptions call;
  call.temperature = 1.0;
  call.seed = 1;
  call.max_tokens = 24;
  const auto samples = llama_->Sample("LTL:", 8, call);
  ASSERT_TRUE(samples.has_value()) << samples.error().ToString();
  ASSERT_EQ(samples->size(), 8u);
  for (const std::string& s : *samples) {
    if (!s.empty()) {
      EXPECT_EQ(s.front(), ' ') << s;  // the grammar's root
    }
  }
  // Without a grammar the random model writes lone bytes now and then.
  auto free = MakeLlama("free", gpt2_->url());
  ASSERT_TRUE(gpt2_->WaitReady(*free));
  call.max_tokens = 48;
  const auto text = free->Sample("LTL:", 24, call);
  ASSERT_TRUE(text.has_value()) << text.error().ToString();
  EXPECT_EQ(text->size(), 24u);
  EXPECT_GT(std::count(text->begin(), text->end(), ""), 0)
      << "no sample hit the server's HTTP 500";
}

TEST_F(LlamaServerTest, OpenAiKindProbesLlamaCppV1) {
  ASSERT_TRUE(v1_->Prepare(StopToken::WithTimeout(20s)).has_value());
  std::map<std::string, std::string> info;
  for (const auto& [k, v] : v1_->info().details) info[k] = v;
  EXPECT_EQ(v1_->info().kind, "openai");
  EXPECT_EQ(info["probe"], "ok");
  EXPECT_EQ(info["score_method"], "grammar");
  EXPECT_EQ(info["choice_method"], "grammar");
  EXPECT_EQ(info["logprobs"], "content");
  EXPECT_TRUE(v1_->capabilities().score);
  EXPECT_TRUE(v1_->capabilities().choose);

  const auto scores = v1_->Score(kStepPrompt, kLines, {});
  ASSERT_TRUE(scores.has_value()) << scores.error().ToString();
  for (const double s : *scores) EXPECT_TRUE(ValidLogprob(s)) << s;
  plan::CallOptions call;
  call.temperature = 1.0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    call.seed = seed;
    const auto choice = v1_->Choose(kStepPrompt, kLines, call);
    ASSERT_TRUE(choice.has_value()) << choice.error().ToString();
    EXPECT_LT(*choice, kLines.size());
  }
  // n = 8 is past the 4 slots: the server refuses it, the backend falls
  // back to 8 seeded requests.
  call.seed = 3;
  call.max_tokens = 16;
  const auto samples = v1_->Sample("LTL:", 8, call);
  ASSERT_TRUE(samples.has_value()) << samples.error().ToString();
  EXPECT_EQ(samples->size(), 8u);
}

// Same seed, same samples: sequentially always; with reproducible mode
// also when the calls run side by side.
TEST_F(LlamaServerTest, SameSeedSamplesRepeatInReproducibleMode) {
  auto pinned = MakeLlama("pinned", spm_->url(), true);
  plan::CallOptions call;
  call.temperature = 1.0;
  call.seed = 77;
  call.max_tokens = 16;
  const auto reference = pinned->Sample("LTL:", 4, call);
  ASSERT_TRUE(reference.has_value()) << reference.error().ToString();
  std::vector<std::vector<std::string>> runs(3);
  {
    std::vector<std::jthread> threads;
    for (auto& run : runs) {
      threads.emplace_back([&] {
        if (auto got = pinned->Sample("LTL:", 4, call)) {
          run = std::move(*got);
        }
      });
    }
  }
  for (const auto& run : runs) EXPECT_EQ(run, *reference);
}

// The fraction of same-seed samples that repeat, with 4 requests in flight
// on the 4 slots of a unified KV cache (llama.cpp's default) and in
// reproducible mode (printed for docs/llm.md; only the reproducible mode's
// is a promise).
TEST_F(LlamaServerTest, ReproducibilityConcurrentAndSequential) {
  auto pinned = MakeLlama("pinned", gpt2_->url(), true);
  auto parallel = MakeLlama("parallel", gpt2_->url());
  ASSERT_TRUE(gpt2_->WaitReady(*parallel));
  plan::CallOptions call;
  call.temperature = 1.0;
  call.seed = 1000;
  call.max_tokens = 32;
  const auto repeats = [&](LlamaCppBackend& backend) {
    const auto a = backend.Sample("Plan:", 16, call);
    const auto b = backend.Sample("Plan:", 16, call);
    int same = 0;
    if (a && b) {
      for (std::size_t i = 0; i < 16; ++i) same += (*a)[i] == (*b)[i];
    }
    return same;
  };
  const int concurrent = repeats(*parallel);
  const int sequential = repeats(*pinned);
  std::cout << "[ measured ] same-seed samples repeated: concurrent "
            << concurrent << "/16, reproducible mode " << sequential << "/16\n";
  EXPECT_EQ(sequential, 16);
}

// Paraphrase + translate + vote through each kind; the answer's shape holds
// whatever the model wrote.
TEST_F(LlamaServerTest, TranslateThroughEachKind) {
  const service::BackendRegistry registry = Registry();
  for (const char* backend : {"llama", "v1"}) {
    json request = Example("translate_drone.json");
    request["backend"] = backend;
    request["samples"] = 4;
    request["paraphrases"] = 2;
    request["seed"] = 5;
    const auto start = Clock::now();
    const auto answer = service::TranslateJson(request, {}, &registry);
    std::cout << "[ measured ] /translate via " << backend << ": "
              << (answer ? (*answer)["model_calls"].get<int>() : -1)
              << " calls, "
              << std::chrono::duration<double, std::milli>(Clock::now() - start)
                     .count()
              << " ms\n";
    if (!answer) {
      // Every sample was unusable: a clear 503-class error, never a crash.
      EXPECT_EQ(answer.error().code, ErrorCode::kUnavailable)
          << answer.error().ToString();
      continue;
    }
    EXPECT_EQ((*answer)["backend"], backend);
    EXPECT_GE((*answer)["model_calls"].get<int>(), 2);  // paraphrase, LTL
    EXPECT_TRUE((*answer)["formula"].is_string());
    // Every drawn sample is either a vote or a syntax error (the
    // unreturnable ones included).
    const json& candidates = (*answer)["candidates"];
    EXPECT_EQ(candidates.size(), 4 * (*answer)["paraphrases"].size());
    std::size_t voted = 0;
    for (const json& v : (*answer)["votes"]) voted += v["count"].get<int>();
    EXPECT_EQ(voted + (*answer)["syntax_errors"].size(), candidates.size())
        << answer->dump();
    const auto again = service::TranslateJson(request, {}, &registry);
    ASSERT_TRUE(again.has_value());
    EXPECT_EQ((*again)["formula"], (*answer)["formula"]);
  }
}

// /plan with every planner through each kind: the constrained planners'
// plans always pass the checker; a fixed seed repeats.
TEST_F(LlamaServerTest, PlanWithEveryPlannerThroughEachKind) {
  const service::BackendRegistry registry = Registry();
  for (const char* backend : {"llama", "v1"}) {
    for (const char* planner :
         {"selp", "unconstrained", "reprompt", "bfs", "optimal"}) {
      json request = Example("plan_drone.json");
      request["backend"] = backend;
      request["planner"] = planner;
      request["temperature"] = 0.6;
      request["max_steps"] = 6;
      const auto answer = service::PlanJson(request, registry, {});
      ASSERT_TRUE(answer.has_value())
          << backend << " " << planner << ": " << answer.error().ToString();
      const json& decoding = (*answer)["decoding"];
      std::cout << "[ measured ] " << backend << " " << planner << ": "
                << decoding["steps"] << " steps, " << decoding["model_calls"]
                << " calls, planning "
                << (*answer)["timing_ms"]["planning"].get<double>() << " ms\n";
      EXPECT_EQ((*answer)["backend"], backend);
      const json& verdict = (*answer)["verdict"];
      const std::string kind = planner;
      if (kind == "selp" || kind == "bfs" || kind == "optimal") {
        EXPECT_TRUE(verdict["safe"].get<bool>())
            << backend << " " << planner << ": " << answer->dump();
      }
      // The verdict is the checker's, whatever the model said.
      const json check = {{"formula", (*answer)["formula"]},
                          {"plan", (*answer)["plan"]},
                          {"env", request["env"]}};
      const auto checked = service::CheckJson(check, {});
      ASSERT_TRUE(checked.has_value()) << checked.error().ToString();
      EXPECT_EQ((*checked)["accepted"], verdict["safe"]);
      if (kind != "bfs" && kind != "optimal") {
        EXPECT_GE((*answer)["decoding"]["model_calls"].get<int>(), 1);
      }
      if (kind == "selp") {
        const auto again = service::PlanJson(request, registry, {});
        ASSERT_TRUE(again.has_value());
        EXPECT_EQ((*again)["plan"], (*answer)["plan"]) << backend << planner;
      }
    }
  }
}

// /plan from language: the plan's backend translates task and constraints
// and is named in translation.backend; the plan is safe for the formula
// it got, whatever that is.
TEST_F(LlamaServerTest, PlanFromLanguageTranslatesWithTheBackend) {
  const service::BackendRegistry registry = Registry();
  json request = Example("plan_drone_language.json");
  request["backend"] = "llama";
  request["seed"] = 3;
  const auto answer = service::PlanJson(request, registry, {});
  if (!answer) {
    // The random model's formulas may all be unusable for a text.
    EXPECT_EQ(answer.error().code, ErrorCode::kUnavailable)
        << answer.error().ToString();
  } else {
    EXPECT_EQ((*answer)["translation"]["backend"], "llama");
    EXPECT_GE((*answer)["translation"]["model_calls"].get<int>(), 1);
    EXPECT_TRUE((*answer)["verdict"]["safe"].get<bool>()) << answer->dump();
  }
  // translation_backend picks the embedded translator instead.
  request["translation_backend"] = "embedded";
  const auto embedded = service::PlanJson(request, registry, {});
  ASSERT_TRUE(embedded.has_value()) << embedded.error().ToString();
  EXPECT_EQ((*embedded)["translation"]["backend"], "embedded");
  EXPECT_EQ((*embedded)["translation"]["model_calls"], 0);
  EXPECT_EQ((*embedded)["backend"], "llama");
  EXPECT_TRUE((*embedded)["verdict"]["safe"].get<bool>());
}

}  // namespace
}  // namespace selp::backends
