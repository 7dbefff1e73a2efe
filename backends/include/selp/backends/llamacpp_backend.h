/// @file
/// A ModelBackend over llama.cpp's native HTTP API (`llama-server`):
/// POST /completion, POST /tokenize, GET /health; docs/llm.md.
#pragma once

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

struct LlamaCppOptions {
  enum class ChoiceGrammar {
    /// The choices' canonical token ids in context (`<[id]> …`, from
    /// /tokenize): Choose samples exactly the distribution Score gives.
    kTokens,
    /// String literals: the server may spell a choice with any token split,
    /// so Choose and Score can disagree (older llama.cpp without token-id
    /// grammars).
    kText,
  };
  HttpBackendOptions http;
  /// Score by teacher forcing: tokenize prompt and continuation (/tokenize),
  /// then force the continuation's token ids with a token-id grammar
  /// (`root ::= <[id]> …`, recent llama.cpp) and sum the raw logprobs the
  /// server reports. False: Score is unsupported.
  bool token_grammar_scoring{true};
  ChoiceGrammar choice_grammar{ChoiceGrammar::kTokens};
  /// Pin requests to a slot (`id_slot`); -1: any idle slot.
  int id_slot{-1};
  bool cache_prompt{true};
  /// Same seed, same text: one request at a time, on one slot (id_slot, 0
  /// unless set), without prompt cache reuse. Concurrent requests on a
  /// llama.cpp server share batches, whose sizes change the logits in the
  /// last bits, so parallel samples with the same seed need not repeat.
  bool reproducible{false};
};

/// Every request sends explicit sampler settings (`samplers:
/// ["temperature"]`, top_k 0, top_p 1, min_p 0, repeat_penalty 1), so that
/// grammar-constrained choice is an exact masked sample (docs/llm.md).
///
/// - Score: log P(continuation | prompt) at T = 1 (see token_grammar_scoring).
/// - Choose: a GBNF grammar whose alternatives are exactly the choices (as
///   token ids, see ChoiceGrammar).
/// - Sample(n): n requests with seeds seed … seed+n-1. A sample the server
///   cannot return (HTTP 500, backend.bad_output) is an empty string, so it
///   counts as one unusable sample, not a failed call.
///
/// Thread safety: all methods may be called concurrently; at most
/// `http.max_concurrency` requests are in flight.
class LlamaCppBackend final : public plan::ModelBackend {
 public:
  /// @returns kInvalidArgument ("backend.config") for a bad base URL or an
  /// API key variable that is named but unset.
  static Result<std::unique_ptr<LlamaCppBackend>> Create(
      LlamaCppOptions options);
  ~LlamaCppBackend() override;

  [[nodiscard]] std::string name() const override;
  [[nodiscard]] plan::Capabilities capabilities() const override;
  [[nodiscard]] plan::BackendInfo info() const override;

  [[nodiscard]] Result<std::vector<double>> Score(
      const std::string& prompt, const std::vector<std::string>& continuations,
      const plan::CallOptions& options) override;
  [[nodiscard]] Result<std::size_t> Choose(
      const std::string& prompt, const std::vector<std::string>& choices,
      const plan::CallOptions& options) override;
  [[nodiscard]] Result<std::vector<std::string>> Sample(
      const std::string& prompt, int n,
      const plan::CallOptions& options) override;

  /// GET /health: ok when the model is loaded (503 while loading).
  [[nodiscard]] Result<void> Health(const StopToken& stop = {});

  /// The GBNF grammar that matches exactly one of `choices`, as string
  /// literals (exposed for tests).
  [[nodiscard]] static std::string ChoiceGrammar(
      const std::vector<std::string>& choices);

 private:
  LlamaCppBackend(LlamaCppOptions options,
                  std::unique_ptr<internal::HttpTransport> transport);
  Result<std::vector<int>> Tokenize(const std::string& text, bool add_special,
                                    const StopToken& stop);
  // The token ids of `continuation` after `prompt` (tokenized as
  // `prompt_ids`): in context when the prompt's ids are a prefix of
  // prompt+continuation's; standalone otherwise (`*merged` set).
  Result<std::vector<int>> ContinuationIds(const std::vector<int>& prompt_ids,
                                           const std::string& prompt,
                                           const std::string& continuation,
                                           const StopToken& stop, bool* merged);

  LlamaCppOptions options_;
  std::unique_ptr<internal::HttpTransport> transport_;
};

}  // namespace selp::backends
