/// @file
/// A ModelBackend over any OpenAI-compatible server (vLLM, llama.cpp's /v1,
/// Ollama, hosted OpenAI): /v1/completions or /v1/chat/completions
/// (docs/llm.md).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "selp/backends/http_options.h"
#include "selp/common/error.h"
#include "selp/plan/model_backend.h"

namespace selp::backends {

namespace internal {
class HttpTransport;
}

struct OpenAiOptions {
  enum class Api {
    kCompletions,  // POST {prefix}/v1/completions, prompt string
    kChat,         // POST {prefix}/v1/chat/completions, one user message
  };
  enum class ChoiceField {
    kNone,               // Choose unsupported
    kStructuredOutputs,  // vLLM >= 0.12: "structured_outputs": {"choice": …}
    kGuidedChoice,       // older vLLM: "guided_choice": […]
    kGrammar,            // llama.cpp's /v1: "grammar": GBNF of the choices
    kAuto,               // probe the server for the first that works
  };
  enum class ScoreMethod {
    kNone,     // Score unsupported
    kEcho,     // vLLM: echo + logprobs + max_tokens 0, all in one request
    kGrammar,  // llama.cpp's /v1: force the text with "grammar", T = 0
    kAuto,     // probe: echo if the server echoes, else grammar, else none
  };
  HttpBackendOptions http;
  Api api{Api::kCompletions};
  /// How Choose constrains the server. With kStructuredOutputs, a 400 or an
  /// answer outside the choices makes the backend retry once with
  /// guided_choice and keep using it if that works.
  ChoiceField choice_field{ChoiceField::kAuto};
  /// How Score gets log P(continuation | prompt); completions API only.
  ScoreMethod score_method{ScoreMethod::kAuto};
  /// The server honours `n` > 1; when it answers one choice (or rejects n,
  /// as llama.cpp does past its slot count), the backend falls back to n
  /// requests with seeds seed … seed+n-1.
  bool supports_n{true};
  /// Send the neutral sampler settings llama.cpp and vLLM accept besides
  /// temperature and top_p (top_k -1, min_p 0, repeat_penalty /
  /// repetition_penalty 1), so no server default truncates the
  /// distribution. Hosted OpenAI rejects them: set false there.
  bool sampler_fields{true};
  /// Same seed, same text as far as the server allows: one request at a
  /// time, n as single seeded requests (see LlamaCppOptions::reproducible).
  bool reproducible{false};
};

/// Thread safety: all methods may be called concurrently; at most
/// `http.max_concurrency` requests are in flight.
class OpenAiBackend final : public plan::ModelBackend {
 public:
  /// @returns kInvalidArgument ("backend.config") for a bad base URL, an
  /// empty model or an API key variable that is named but unset.
  static Result<std::unique_ptr<OpenAiBackend>> Create(OpenAiOptions options);
  ~OpenAiBackend() override;

  [[nodiscard]] std::string name() const override;
  [[nodiscard]] plan::Capabilities capabilities() const override;
  /// kind "openai"; score_method, choice_method, logprobs (the shape the
  /// server answers: "legacy" tokens/token_logprobs or "content"), probe
  /// ("not_needed", "pending", "ok" or the error of the last try).
  [[nodiscard]] plan::BackendInfo info() const override;
  /// The capability probe (for every option left on kAuto): a few requests
  /// of at most 8 tokens. Transport errors are returned and the probe runs
  /// again on the next call.
  [[nodiscard]] Result<void> Prepare(const StopToken& stop) override;

  /// kEcho: one request, every prompt+continuation with echo, max_tokens 0,
  /// logprobs 0; sums the logprobs of the tokens after the prompt.
  /// kGrammar: one request per continuation, forced by a string-literal
  /// grammar at temperature 0; sums the reported logprobs. The server picks
  /// the token split (greedy under the grammar), which need not be the
  /// canonical one: the llamacpp kind scores exactly.
  [[nodiscard]] Result<std::vector<double>> Score(
      const std::string& prompt, const std::vector<std::string>& continuations,
      const plan::CallOptions& options) override;
  [[nodiscard]] Result<std::size_t> Choose(
      const std::string& prompt, const std::vector<std::string>& choices,
      const plan::CallOptions& options) override;
  [[nodiscard]] Result<std::vector<std::string>> Sample(
      const std::string& prompt, int n,
      const plan::CallOptions& options) override;

  /// GET {prefix}/v1/models answers 200.
  [[nodiscard]] Result<void> Health(const StopToken& stop = {});

 private:
  OpenAiBackend(OpenAiOptions options,
                std::unique_ptr<internal::HttpTransport> transport);

  OpenAiOptions options_;
  std::unique_ptr<internal::HttpTransport> transport_;
  std::atomic<bool> use_guided_choice_{false};
  std::atomic<bool> loop_for_n_{false};
  // What the probe found (or the configured methods); guarded by mutex_.
  std::mutex probe_mutex_;  // one probe at a time
  mutable std::mutex mutex_;
  OpenAiOptions::ScoreMethod score_method_;
  OpenAiOptions::ChoiceField choice_field_;
  std::string logprobs_shape_;
  std::string probe_state_;
};

}  // namespace selp::backends
