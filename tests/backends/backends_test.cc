// The HTTP model backends against fake llama.cpp and OpenAI-compatible
// servers (selp::server::HttpServer on 127.0.0.1, port 0). The fakes check
// the shape of every request the backends send and answer with the
// documented response shapes (backends/README.md), driven by a tiny
// deterministic byte-level "language model"; fault injection covers refused
// connections, timeouts, 5xx then success, malformed JSON and wrong shapes.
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

#include "selp/backends/llamacpp_backend.h"
#include "selp/backends/openai_backend.h"
#include "selp/server/http_server.h"
#include "selp/service/translate_service.h"

namespace selp::backends {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using server::HttpRequest;
using server::HttpResponse;
using server::HttpServer;
using server::HttpServerOptions;
using Clock = std::chrono::steady_clock;

// The fake tokenizer: bytes are ids, BOS is kBos, and ": " is the one
// merged token kColonSpace (so "Plan:" + " x" tokenizes differently in
// context than standalone).
constexpr int kBos = 1000;
constexpr int kColonSpace = 2001;

std::string Piece(int id) {
  return id == kColonSpace ? std::string(": ")
                           : std::string(1, static_cast<char>(id));
}

// ---------------------------------------------------------------------------
// The fake language model: P(next byte | context) over newline and printable
// ASCII, with weights from a hash of the last 8 context bytes and the byte.

const std::string& Vocab() {
  static const std::string vocab = [] {
    std::string v = "\n";
    for (char c = ' '; c <= '~'; ++c) v += c;
    return v;
  }();
  return vocab;
}

double Weight(std::string_view context, char next) {
  std::uint64_t h = 1469598103934665603ULL;
  const std::string_view tail =
      context.substr(context.size() > 8 ? context.size() - 8 : 0);
  for (const char c : tail)
    h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  h = (h ^ static_cast<unsigned char>(next)) * 1099511628211ULL;
  h ^= h >> 29;
  return 1.0 + static_cast<double>(h % 1000) / 50.0;
}

double LogProb(std::string_view context, char next) {
  double total = 0;
  for (const char c : Vocab()) total += Weight(context, c);
  return std::log(Weight(context, next) / total);
}

double SequenceLogProb(const std::string& context, const std::string& text) {
  double sum = 0;
  std::string ctx = context;
  for (const char c : text) {
    sum += LogProb(ctx, c);
    ctx += c;
  }
  return sum;
}

double Uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Index sampled from exp(logits / T); argmax when T <= 0.
std::size_t SampleIndex(const std::vector<double>& logits, double temperature,
                        std::mt19937_64& rng) {
  if (temperature <= 0) {
    return static_cast<std::size_t>(
        std::max_element(logits.begin(), logits.end()) - logits.begin());
  }
  const double top = *std::max_element(logits.begin(), logits.end());
  std::vector<double> w;
  double total = 0;
  for (const double l : logits) {
    w.push_back(std::exp((l - top) / temperature));
    total += w.back();
  }
  double u = Uniform(rng) * total;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if ((u -= w[i]) <= 0) return i;
  }
  return w.size() - 1;
}

std::string Generate(const std::string& context, int max_tokens,
                     double temperature, std::mt19937_64& rng) {
  std::string out;
  for (int i = 0; i < max_tokens; ++i) {
    std::vector<double> logits;
    for (const char c : Vocab()) logits.push_back(LogProb(context + out, c));
    const char c = Vocab()[SampleIndex(logits, temperature, rng)];
    if (c == '\n') break;
    out += c;
  }
  return out;
}

std::size_t ChooseAmong(const std::string& context,
                        const std::vector<std::string>& choices,
                        double temperature, std::mt19937_64& rng) {
  std::vector<double> scores;
  for (const auto& c : choices) scores.push_back(SequenceLogProb(context, c));
  return SampleIndex(scores, temperature, rng);
}

// ---------------------------------------------------------------------------
// Request validation and GBNF parsing (of the two forms the backend writes).

struct Validator {
  std::mutex mutex;
  std::vector<std::string> problems;
  void Fail(const std::string& what) {
    std::lock_guard lock(mutex);
    problems.push_back(what);
  }
  bool Require(bool ok, const std::string& what) {
    if (!ok) Fail(what);
    return ok;
  }
};

// `root ::= "a" | "b"` → {"a", "b"}; `root ::= <[1]> <[2]>` → ids.
std::optional<std::vector<std::string>> ParseStringGrammar(
    const std::string& g) {
  const std::string head = "root ::= ";
  if (g.rfind(head, 0) != 0) return std::nullopt;
  std::vector<std::string> out;
  std::size_t i = head.size();
  while (true) {
    if (i >= g.size() || g[i] != '"') return std::nullopt;
    std::string lit;
    for (++i; i < g.size() && g[i] != '"'; ++i) {
      if (g[i] != '\\') {
        lit += g[i];
        continue;
      }
      if (++i >= g.size()) return std::nullopt;
      switch (g[i]) {
        case 'n':
          lit += '\n';
          break;
        case 'r':
          lit += '\r';
          break;
        case 't':
          lit += '\t';
          break;
        case '"':
          lit += '"';
          break;
        case '\\':
          lit += '\\';
          break;
        case 'x':
          if (i + 2 >= g.size()) return std::nullopt;
          lit += static_cast<char>(std::stoi(g.substr(i + 1, 2), nullptr, 16));
          i += 2;
          break;
        default:
          return std::nullopt;
      }
    }
    if (i >= g.size()) return std::nullopt;
    out.push_back(lit);
    ++i;
    if (i == g.size()) return out;
    if (g.compare(i, 3, " | ") != 0) return std::nullopt;
    i += 3;
  }
}

std::optional<std::vector<int>> ParseTokenGrammar(const std::string& g) {
  const std::string head = "root ::=";
  if (g.rfind(head, 0) != 0) return std::nullopt;
  std::vector<int> ids;
  std::size_t i = head.size();
  while (i < g.size()) {
    if (g.compare(i, 3, " <[") != 0) return std::nullopt;
    const std::size_t end = g.find("]>", i + 3);
    if (end == std::string::npos) return std::nullopt;
    ids.push_back(std::stoi(g.substr(i + 3, end - i - 3)));
    i = end + 2;
  }
  if (ids.empty()) return std::nullopt;
  return ids;
}

// ---------------------------------------------------------------------------
// Fault injection shared by the fakes.

enum class Fault {
  kNone,
  kFailFirst,   // the first `fail_count` requests answer 500
  kSleep,       // handlers sleep `sleep` first
  kMalformed,   // 200 with a body that is not JSON
  kWrongShape,  // 200 with JSON of the wrong shape
  kReject,      // 400
  kLoading,     // GET /health answers 503
};

class FakeServer {
 public:
  FakeServer() {
    HttpServerOptions options;
    options.port = 0;
    options.http_threads = 6;
    server_ = std::make_unique<HttpServer>(options);
  }
  ~FakeServer() { Stop(); }

  void Start() {
    const Result<int> port = server_->Bind();
    ASSERT_TRUE(port.has_value()) << port.error().ToString();
    port_ = *port;
    thread_ = std::thread([this] { (void)server_->Serve(); });
    const auto give_up = Clock::now() + 10s;
    while (!server_->is_running() && Clock::now() < give_up) {
      std::this_thread::sleep_for(1ms);
    }
    ASSERT_TRUE(server_->is_running());
  }
  void Stop() {
    if (thread_.joinable()) {
      server_->Stop();
      thread_.join();
    }
  }
  std::string Url(const std::string& prefix = "") const {
    return "http://127.0.0.1:" + std::to_string(port_) + prefix;
  }

  // Applies the configured fault; returns a response/error to send instead
  // of the real answer, if any.
  std::optional<Result<HttpResponse>> Inject(bool is_health = false) {
    ++requests;
    const int now = ++in_flight;
    int seen = max_in_flight.load();
    while (now > seen && !max_in_flight.compare_exchange_weak(seen, now)) {
    }
    struct Leave {
      std::atomic<int>& n;
      ~Leave() { --n; }
    } leave{in_flight};
    std::this_thread::sleep_for(delay);
    switch (fault.load()) {
      case Fault::kNone:
        return std::nullopt;
      case Fault::kFailFirst:
        if (failed++ < fail_count) {
          return Result<HttpResponse>(
              MakeError(ErrorCode::kInternal, "fake.failure", "injected"));
        }
        return std::nullopt;
      case Fault::kSleep:
        std::this_thread::sleep_for(sleep);
        return std::nullopt;
      case Fault::kMalformed:
        return Result<HttpResponse>(
            HttpResponse{200, "application/json", "{\"content\": \"x", {}});
      case Fault::kWrongShape:
        return std::nullopt;  // handled by each handler
      case Fault::kReject:
        return Result<HttpResponse>(MakeError(ErrorCode::kInvalidArgument,
                                              "fake.rejected",
                                              "Failed to parse grammar"));
      case Fault::kLoading:
        if (is_health) {
          return Result<HttpResponse>(MakeError(
              ErrorCode::kUnavailable, "fake.loading", "Loading model"));
        }
        return std::nullopt;
    }
    return std::nullopt;
  }

  HttpServer& server() { return *server_; }

  Validator validator;
  std::atomic<Fault> fault{Fault::kNone};
  std::atomic<int> fail_count{0};
  std::atomic<int> failed{0};
  std::atomic<int> requests{0};
  std::atomic<int> in_flight{0};
  std::atomic<int> max_in_flight{0};
  std::chrono::milliseconds sleep{0};
  std::chrono::milliseconds delay{0};
  std::mutex seeds_mutex;
  std::vector<std::int64_t> seeds;

 private:
  std::unique_ptr<HttpServer> server_;
  std::thread thread_;
  int port_{0};
};

Result<json> ParseBody(FakeServer& fake, const HttpRequest& request) {
  json body = json::parse(request.body, nullptr, false);
  if (!fake.validator.Require(body.is_object(), "body is not a JSON object")) {
    return MakeError(ErrorCode::kInvalidArgument, "fake.bad", "not JSON");
  }
  return body;
}

bool Has(Validator& v, const json& body, const char* key, json::value_t type) {
  const auto it = body.find(key);
  bool ok = it != body.end();
  if (ok && type == json::value_t::number_float) {
    ok = it->is_number();
  } else if (ok && type == json::value_t::number_integer) {
    ok = it->is_number_integer();
  } else if (ok) {
    ok = it->type() == type;
  }
  return v.Require(ok, std::string("field '") + key + "' missing or mistyped");
}

// ---------------------------------------------------------------------------
// The fake llama.cpp server.

void AddLlamaRoutes(FakeServer& fake) {
  fake.server().Route("GET", "/health",
                      [&fake](const HttpRequest&) -> Result<HttpResponse> {
                        if (auto injected = fake.Inject(true)) return *injected;
                        return server::JsonResponse({{"status", "ok"}});
                      });
  fake.server().Route(
      "POST", "/tokenize",
      [&fake](const HttpRequest& request) -> Result<HttpResponse> {
        if (auto injected = fake.Inject()) return *injected;
        auto body = ParseBody(fake, request);
        if (!body) return Unexpected(body.error());
        Validator& v = fake.validator;
        if (!Has(v, *body, "content", json::value_t::string) ||
            !Has(v, *body, "add_special", json::value_t::boolean)) {
          return MakeError(ErrorCode::kInvalidArgument, "fake.bad", "shape");
        }
        json tokens = json::array();
        if ((*body)["add_special"].get<bool>()) tokens.push_back(kBos);
        const std::string content = (*body)["content"].get<std::string>();
        for (std::size_t i = 0; i < content.size(); ++i) {
          if (content.compare(i, 2, ": ") == 0) {
            tokens.push_back(kColonSpace);
            ++i;
          } else {
            tokens.push_back(static_cast<unsigned char>(content[i]));
          }
        }
        if (fake.fault == Fault::kWrongShape) {
          return server::JsonResponse({{"tokens", "nope"}});
        }
        return server::JsonResponse({{"tokens", tokens}});
      });
  fake.server().Route(
      "POST", "/completion",
      [&fake](const HttpRequest& request) -> Result<HttpResponse> {
        if (auto injected = fake.Inject()) return *injected;
        auto parsed = ParseBody(fake, request);
        if (!parsed) return Unexpected(parsed.error());
        const json& body = *parsed;
        Validator& v = fake.validator;
        using T = json::value_t;
        bool ok = Has(v, body, "n_predict", T::number_integer) &&
                  Has(v, body, "temperature", T::number_float) &&
                  Has(v, body, "seed", T::number_integer) &&
                  Has(v, body, "n_probs", T::number_integer) &&
                  Has(v, body, "cache_prompt", T::boolean) &&
                  Has(v, body, "top_k", T::number_integer) &&
                  Has(v, body, "top_p", T::number_float) &&
                  Has(v, body, "min_p", T::number_float) &&
                  Has(v, body, "repeat_penalty", T::number_float) &&
                  Has(v, body, "samplers", T::array);
        ok = ok && v.Require(body.contains("prompt"), "no prompt");
        ok = ok && v.Require(body["samplers"] == json::array({"temperature"}),
                             "samplers must be [\"temperature\"]");
        ok = ok && v.Require(body["top_k"] == 0 && body["top_p"] == 1.0 &&
                                 body["min_p"] == 0.0 &&
                                 body["repeat_penalty"] == 1.0,
                             "explicit neutral sampler settings");
        ok =
            ok && v.Require(body["seed"].get<std::int64_t>() >= 0 &&
                                body["seed"].get<std::int64_t>() < 0xffffffffLL,
                            "seed is a fixed uint32");
        if (!ok)
          return MakeError(ErrorCode::kInvalidArgument, "fake.bad", "shape");
        {
          std::lock_guard lock(fake.seeds_mutex);
          fake.seeds.push_back(body["seed"].get<std::int64_t>());
        }
        // The context as text.
        std::string context;
        const json& prompt = body["prompt"];
        if (prompt.is_string()) {
          context = prompt.get<std::string>();
        } else if (v.Require(prompt.is_array(), "prompt: string or ids")) {
          for (const json& id : prompt) {
            if (!v.Require(id.is_number_integer(), "prompt ids are ints")) {
              return MakeError(ErrorCode::kInvalidArgument, "fake.bad", "ids");
            }
            if (id.get<int>() == kBos) continue;
            context += Piece(id.get<int>());
          }
        } else {
          return MakeError(ErrorCode::kInvalidArgument, "fake.bad", "prompt");
        }
        std::mt19937_64 rng(body["seed"].get<std::uint64_t>());
        const double temperature = body["temperature"].get<double>();
        const int n_predict = body["n_predict"].get<int>();
        std::string content;
        json probs = json::array();
        if (body.contains("grammar")) {
          if (!Has(v, body, "grammar", T::string)) {
            return MakeError(ErrorCode::kInvalidArgument, "fake.bad",
                             "grammar");
          }
          const std::string grammar = body["grammar"].get<std::string>();
          if (auto ids = ParseTokenGrammar(grammar)) {
            v.Require(static_cast<int>(ids->size()) == n_predict,
                      "n_predict = forced tokens");
            v.Require(body["n_probs"].get<int>() >= 1, "n_probs >= 1");
            std::string ctx = context;
            for (const int id : *ids) {
              const std::string piece = Piece(id);
              probs.push_back({{"id", id},
                               {"token", piece},
                               {"logprob", SequenceLogProb(ctx, piece)},
                               {"bytes", json::array({id})},
                               {"top_logprobs", json::array()}});
              ctx += piece;
              content += piece;
            }
          } else if (auto choices = ParseStringGrammar(grammar)) {
            content =
                (*choices)[ChooseAmong(context, *choices, temperature, rng)];
          } else {
            v.Fail("unparsable grammar: " + grammar);
            return MakeError(ErrorCode::kInvalidArgument, "fake.bad",
                             "Failed to parse grammar");
          }
        } else {
          content = Generate(context, n_predict, temperature, rng);
        }
        if (fake.fault == Fault::kWrongShape) {
          return server::JsonResponse({{"content", 42}});
        }
        json answer = {{"content", content},
                       {"stop_type", "eos"},
                       {"tokens_cached", 0},
                       {"truncated", false}};
        if (body["n_probs"].get<int>() > 0) {
          answer["completion_probabilities"] = probs;
        }
        return server::JsonResponse(answer);
      });
}

// ---------------------------------------------------------------------------
// The fake OpenAI-compatible server (vLLM-like), under /v1.

struct OpenAiFakeSettings {
  bool old_vllm{false};   // rejects structured_outputs, knows guided_choice
  bool ignores_n{false};  // answers one choice whatever n is
  std::string api_key;    // required bearer key, if set
};

void AddOpenAiRoutes(FakeServer& fake, const OpenAiFakeSettings& settings) {
  const auto check_auth = [&fake, settings](const HttpRequest& request) {
    if (settings.api_key.empty()) return true;
    return fake.validator.Require(
        request.Header("Authorization") == "Bearer " + settings.api_key,
        "Authorization: Bearer <key>");
  };
  fake.server().Route(
      "GET", "/v1/models",
      [&fake, check_auth](const HttpRequest& request) -> Result<HttpResponse> {
        if (auto injected = fake.Inject(true)) return *injected;
        if (!check_auth(request)) {
          return MakeError(ErrorCode::kInvalidArgument, "fake.auth", "key");
        }
        return server::JsonResponse(
            {{"object", "list"},
             {"data", json::array({{{"id", "fake-model"}}})}});
      });
  const auto handler = [&fake, settings, check_auth](bool chat) {
    return [&fake, settings, check_auth,
            chat](const HttpRequest& request) -> Result<HttpResponse> {
      if (auto injected = fake.Inject()) return *injected;
      const auto bad = [] {
        return MakeError(ErrorCode::kInvalidArgument, "fake.bad", "shape");
      };
      if (!check_auth(request)) return bad();
      auto parsed = ParseBody(fake, request);
      if (!parsed) return Unexpected(parsed.error());
      const json& body = *parsed;
      Validator& v = fake.validator;
      using T = json::value_t;
      if (!Has(v, body, "model", T::string) ||
          !Has(v, body, "max_tokens", T::number_integer) ||
          !Has(v, body, "temperature", T::number_float) ||
          !Has(v, body, "n", T::number_integer)) {
        return bad();
      }
      v.Require(body["model"] == "fake-model", "model name");
      if (body.contains("stop")) {
        v.Require(body["stop"].is_array() && body["stop"].size() <= 4,
                  "stop: at most 4 strings");
      }
      if (body.contains("seed")) {
        std::lock_guard lock(fake.seeds_mutex);
        fake.seeds.push_back(body["seed"].get<std::int64_t>());
      }
      const int n = body["n"].get<int>();
      const double temperature = body["temperature"].get<double>();
      const std::uint64_t seed =
          body.contains("seed") ? body["seed"].get<std::uint64_t>() : 0;
      std::vector<std::string> prompts;
      if (chat) {
        if (!Has(v, body, "messages", T::array) ||
            !v.Require(body["messages"].size() == 1 &&
                           body["messages"][0]["role"] == "user" &&
                           body["messages"][0]["content"].is_string(),
                       "one user message")) {
          return bad();
        }
        prompts.push_back(body["messages"][0]["content"].get<std::string>());
      } else if (body.contains("prompt") && body["prompt"].is_string()) {
        prompts.push_back(body["prompt"].get<std::string>());
      } else if (v.Require(body.contains("prompt") && body["prompt"].is_array(),
                           "prompt: string or strings")) {
        for (const json& p : body["prompt"]) {
          if (!v.Require(p.is_string(), "prompts are strings")) return bad();
          prompts.push_back(p.get<std::string>());
        }
      } else {
        return bad();
      }
      if (fake.fault == Fault::kWrongShape) {
        return server::JsonResponse(
            {{"choices", json::array({{{"text", 1}}})}});
      }
      json choices = json::array();
      const auto push = [&](const std::string& text, std::size_t index) {
        if (chat) {
          choices.push_back(
              {{"index", index},
               {"message", {{"role", "assistant"}, {"content", text}}},
               {"finish_reason", "stop"}});
        } else {
          choices.push_back(
              {{"index", index}, {"text", text}, {"finish_reason", "stop"}});
        }
      };
      // Echo scoring (completions only).
      if (body.value("echo", false)) {
        v.Require(!chat, "echo on chat");
        v.Require(body["max_tokens"] == 0 && body["logprobs"] == 0,
                  "echo with max_tokens 0, logprobs 0");
        for (std::size_t i = 0; i < prompts.size(); ++i) {
          json tokens = json::array(), lps = json::array(),
               offsets = json::array();
          for (std::size_t j = 0; j < prompts[i].size(); ++j) {
            tokens.push_back(std::string(1, prompts[i][j]));
            offsets.push_back(j);
            lps.push_back(
                j == 0 ? json(nullptr)
                       : json(LogProb(prompts[i].substr(0, j), prompts[i][j])));
          }
          // Answer in reverse order: the backend must use "index".
          json choice = {{"index", i},
                         {"text", prompts[i]},
                         {"finish_reason", "length"},
                         {"logprobs",
                          {{"tokens", tokens},
                           {"token_logprobs", lps},
                           {"top_logprobs", nullptr},
                           {"text_offset", offsets}}}};
          choices.insert(choices.begin(), std::move(choice));
        }
        return server::JsonResponse(
            {{"object", "text_completion"}, {"choices", choices}});
      }
      v.Require(prompts.size() == 1, "one prompt");
      const std::string& prompt = prompts.front();
      std::optional<std::vector<std::string>> allowed;
      if (body.contains("structured_outputs")) {
        if (settings.old_vllm) {
          return MakeError(ErrorCode::kInvalidArgument, "fake.unknown",
                           "extra field structured_outputs");
        }
        const json& so = body["structured_outputs"];
        if (!v.Require(so.is_object() && so.contains("choice") &&
                           so["choice"].is_array(),
                       "structured_outputs.choice")) {
          return bad();
        }
        allowed = so["choice"].get<std::vector<std::string>>();
      } else if (body.contains("guided_choice")) {
        if (!settings.old_vllm) {
          // vLLM >= 0.12 ignores the removed field: free text comes back.
        } else if (v.Require(body["guided_choice"].is_array(),
                             "guided_choice")) {
          allowed = body["guided_choice"].get<std::vector<std::string>>();
        }
      }
      const int count = settings.ignores_n ? 1 : n;
      for (int i = 0; i < count; ++i) {
        std::mt19937_64 rng(seed * 1000003ULL + static_cast<std::uint64_t>(i));
        if (allowed) {
          push((*allowed)[ChooseAmong(prompt, *allowed, temperature, rng)],
               static_cast<std::size_t>(i));
        } else {
          push(
              Generate(prompt, body["max_tokens"].get<int>(), temperature, rng),
              static_cast<std::size_t>(i));
        }
      }
      return server::JsonResponse({{"choices", choices}});
    };
  };
  fake.server().Route("POST", "/v1/completions", handler(false));
  fake.server().Route("POST", "/v1/chat/completions", handler(true));
}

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
  // ScorePlanStep's default scores prompt + continuations the same way.
  plan::PlanStepQuery query;
  query.prompt = kPrompt;
  query.continuations = kActions;
  const auto step = backend->ScorePlanStep(query, call);
  ASSERT_TRUE(step.has_value()) << step.error().ToString();
  EXPECT_EQ(*step, *scores);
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
    options.echo_scoring = true;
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
  plan::PlanStepQuery query;
  query.prompt = kPrompt;
  query.continuations = continuations;
  const auto step = backend->ScorePlanStep(query, {});
  ASSERT_TRUE(step.has_value());
  EXPECT_EQ(*step, *scores);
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
  auto backend = Make([](OpenAiOptions& o) { o.http.read_timeout = 200ms; });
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
  fake_.sleep = 600ms;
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

}  // namespace
}  // namespace selp::backends
