/// @file
/// A ModelBackend over any OpenAI-compatible server (vLLM, llama.cpp's /v1,
/// Ollama, hosted OpenAI): /v1/completions or /v1/chat/completions
/// (see backends/README.md).
#pragma once

#include <atomic>
#include <memory>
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
  };
  HttpBackendOptions http;
  Api api{Api::kCompletions};
  /// How Choose constrains the server. With kStructuredOutputs, a 400 or an
  /// answer outside the choices makes the backend retry once with
  /// guided_choice and keep using it if that works.
  ChoiceField choice_field{ChoiceField::kStructuredOutputs};
  /// The server scores prompts with `echo: true` + `logprobs` on
  /// /v1/completions (vLLM; not llama.cpp, not chat). Enables Score.
  bool echo_scoring{false};
  /// The server honours `n` > 1; when it answers one choice (or rejects n),
  /// the backend falls back to n requests with seeds seed … seed+n-1.
  bool supports_n{true};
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

  /// One request: every prompt+continuation with echo, max_tokens 0,
  /// logprobs 0; sums the logprobs of the tokens after the prompt.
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
};

}  // namespace selp::backends
