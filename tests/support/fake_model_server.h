// Fake llama.cpp and OpenAI-compatible model servers for the backend
// tests (selp::server::HttpServer on 127.0.0.1, port 0), for fault
// injection. Their answers have the shapes a real llama-server (llama.cpp
// 81ff7abe) sends: /completion's completion_probabilities entries {id,
// token, bytes, logprob, top_logprobs}, llama.cpp's {"error": {code,
// message, type}} bodies, and, with OpenAiFakeSettings::llama_v1, llama.cpp's
// /v1 (echo ignored, logprobs as {"content": [...]}, structured_outputs and
// guided_choice ignored, `grammar` honoured, n capped by the slot count).
// Behind them is a tiny deterministic byte-level "language model" so tests
// can compute the exact scores.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "selp/common/error.h"
#include "selp/server/http_server.h"

namespace selp::testing {

using server::HttpRequest;
using server::HttpResponse;
using server::HttpServer;
using server::HttpServerOptions;

// The fake tokenizer: bytes are ids, BOS is kBos, and ": " is the one
// merged token kColonSpace (so "Plan:" + " x" tokenizes differently in
// context than standalone).
inline constexpr int kBos = 1000;
inline constexpr int kColonSpace = 2001;
/// The text of token `id`.
std::string Piece(int id);

/// The fake model: log P(next byte | context), over newline and printable
/// ASCII, from a hash of the last 8 context bytes.
double LogProb(std::string_view context, char next);
double SequenceLogProb(const std::string& context, const std::string& text);
/// Up to `max_tokens` bytes sampled after `context` (stops at a newline).
std::string Generate(const std::string& context, int max_tokens,
                     double temperature, std::mt19937_64& rng);

/// `root ::= "a" | "b"` -> {"a", "b"}; nullopt for other grammars.
std::optional<std::vector<std::string>> ParseStringGrammar(
    const std::string& grammar);
/// `root ::= <[1]> <[2]>` -> {1, 2}; alternatives (`|`) of such sequences
/// -> each sequence.
std::optional<std::vector<std::vector<int>>> ParseTokenGrammar(
    const std::string& grammar);

/// Problems the fakes found in the requests they were sent.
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

enum class Fault {
  kNone,
  kFailFirst,   // the first `fail_count` requests answer 500
  kSleep,       // handlers sleep `sleep` first
  kMalformed,   // 200 with a body that is not JSON
  kWrongShape,  // 200 with JSON of the wrong shape
  kReject,      // 400
  kLoading,     // GET /health answers 503
  kBadOutput,   // free-text /completion answers llama.cpp's HTTP 500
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

  /// Binds 127.0.0.1 (a free port) and serves on a thread.
  void Start();
  void Stop();
  std::string Url(const std::string& prefix = "") const {
    return "http://127.0.0.1:" + std::to_string(port_) + prefix;
  }

  // Applies the configured fault; returns a response/error to send instead
  // of the real answer, if any.
  std::optional<Result<HttpResponse>> Inject(bool is_health = false);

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

struct OpenAiFakeSettings {
  bool old_vllm{false};   // rejects structured_outputs, knows guided_choice
  bool ignores_n{false};  // answers one choice whatever n is
  std::string api_key;    // required bearer key, if set
  // Behaves like llama.cpp's /v1: ignores echo, structured_outputs and
  // guided_choice; honours `grammar`; logprobs as {"content": [...]};
  // answers 400 for n > max_n.
  bool llama_v1{false};
  int max_n{4};
};

void AddLlamaRoutes(FakeServer& fake);
void AddOpenAiRoutes(FakeServer& fake, const OpenAiFakeSettings& settings);

}  // namespace selp::testing
