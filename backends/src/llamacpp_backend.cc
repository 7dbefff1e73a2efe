#include "selp/backends/llamacpp_backend.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "backend_util.h"
#include "http_transport.h"

namespace selp::backends {
namespace {

using internal::ArrayField;
using internal::BadResponse;
using internal::StringField;
using nlohmann::json;

// The settings every /completion request carries: explicit samplers so
// server defaults (top_k 40, top_p 0.95, min_p 0.05, …) never apply.
json CompletionBody(const LlamaCppOptions& options, json prompt, int n_predict,
                    double temperature, std::uint64_t seed) {
  json body = {{"prompt", std::move(prompt)},
               {"n_predict", n_predict},
               {"temperature", temperature},
               {"top_k", 0},
               {"top_p", 1.0},
               {"min_p", 0.0},
               {"repeat_penalty", 1.0},
               {"samplers", json::array({"temperature"})},
               {"seed", internal::WireSeed(seed)},
               {"n_probs", 0},
               {"cache_prompt", options.cache_prompt},
               {"stream", false}};
  if (options.id_slot >= 0) body["id_slot"] = options.id_slot;
  return body;
}

Result<std::string> Content(const std::string& backend, const json& reply) {
  const std::string* content = StringField(reply, "content");
  if (content == nullptr) {
    return BadResponse(backend, "/completion answer has no string 'content'");
  }
  return *content;
}

// Log-probability of one completion_probabilities (or legacy `probs`) entry.
std::optional<double> EntryLogprob(const json& entry) {
  if (!entry.is_object()) return std::nullopt;
  if (const auto it = entry.find("logprob");
      it != entry.end() && it->is_number()) {
    return it->get<double>();
  }
  if (const auto it = entry.find("prob");
      it != entry.end() && it->is_number()) {
    const double p = it->get<double>();
    if (p >= 0.0 && p <= 1.0) return std::log(p);
  }
  return std::nullopt;
}

// `<[id]> <[id]> …`: a GBNF sequence of exactly these tokens.
std::string TokenIdSequence(const std::vector<int>& ids) {
  std::string out;
  for (const int id : ids) {
    out += (out.empty() ? "<[" : " <[") + std::to_string(id) + "]>";
  }
  return out;
}

}  // namespace

Result<std::unique_ptr<LlamaCppBackend>> LlamaCppBackend::Create(
    LlamaCppOptions options) {
  if (options.http.name.empty()) options.http.name = "llamacpp";
  if (options.reproducible) {
    options.id_slot = std::max(0, options.id_slot);
    options.cache_prompt = false;
    options.http.max_concurrency = 1;
  }
  auto transport = internal::HttpTransport::Create(options.http);
  if (!transport) return Unexpected(transport.error());
  return std::unique_ptr<LlamaCppBackend>(
      new LlamaCppBackend(std::move(options), std::move(*transport)));
}

LlamaCppBackend::LlamaCppBackend(
    LlamaCppOptions options, std::unique_ptr<internal::HttpTransport> transport)
    : options_(std::move(options)), transport_(std::move(transport)) {}

LlamaCppBackend::~LlamaCppBackend() = default;

std::string LlamaCppBackend::name() const { return options_.http.name; }

plan::Capabilities LlamaCppBackend::capabilities() const {
  return {
      .score = options_.token_grammar_scoring, .choose = true, .sample = true};
}

plan::BackendInfo LlamaCppBackend::info() const {
  const bool tokens =
      options_.choice_grammar == LlamaCppOptions::ChoiceGrammar::kTokens;
  return {"llamacpp",
          {{"score_method",
            options_.token_grammar_scoring ? "token_grammar" : "none"},
           {"choice_method", tokens ? "token_grammar" : "text_grammar"},
           {"reproducible", options_.reproducible ? "true" : "false"}}};
}

std::string LlamaCppBackend::ChoiceGrammar(
    const std::vector<std::string>& choices) {
  return internal::GbnfChoices(choices);
}

Result<std::vector<int>> LlamaCppBackend::Tokenize(const std::string& text,
                                                   bool add_special,
                                                   const StopToken& stop) {
  const json body = {
      {"content", text}, {"add_special", add_special}, {"with_pieces", false}};
  auto reply = transport_->PostJson("/tokenize", body, stop);
  if (!reply) return Unexpected(reply.error());
  const json* tokens = ArrayField(*reply, "tokens");
  if (tokens == nullptr) {
    return BadResponse(name(), "/tokenize answer has no 'tokens' array");
  }
  std::vector<int> ids;
  ids.reserve(tokens->size());
  for (const json& token : *tokens) {
    // Plain ids, or {"id", "piece"} objects.
    const json* id = &token;
    if (token.is_object()) {
      const auto it = token.find("id");
      if (it == token.end()) break;
      id = &*it;
    }
    if (!id->is_number_integer() || id->get<std::int64_t>() < 0 ||
        id->get<std::int64_t>() > 0x7fffffff) {
      return BadResponse(name(), "/tokenize answer has a non-id token");
    }
    ids.push_back(static_cast<int>(id->get<std::int64_t>()));
  }
  if (ids.size() != tokens->size()) {
    return BadResponse(name(), "/tokenize answer has a token without an id");
  }
  return ids;
}

Result<std::vector<int>> LlamaCppBackend::ContinuationIds(
    const std::vector<int>& prompt_ids, const std::string& prompt,
    const std::string& continuation, const StopToken& stop, bool* merged) {
  auto full = Tokenize(prompt + continuation, true, stop);
  if (!full) return Unexpected(full.error());
  std::vector<int> ids;
  *merged = !(full->size() > prompt_ids.size() &&
              std::equal(prompt_ids.begin(), prompt_ids.end(), full->begin()));
  if (!*merged) {
    ids.assign(full->begin() + static_cast<std::ptrdiff_t>(prompt_ids.size()),
               full->end());
  } else {
    auto alone = Tokenize(continuation, false, stop);
    if (!alone) return Unexpected(alone.error());
    ids = std::move(*alone);
  }
  if (ids.empty()) {
    return BadResponse(name(), "/tokenize gave no tokens for " +
                                   internal::Quote(continuation));
  }
  return ids;
}

Result<std::vector<double>> LlamaCppBackend::Score(
    const std::string& prompt, const std::vector<std::string>& continuations,
    const plan::CallOptions& options) {
  if (!options_.token_grammar_scoring) {
    return ModelBackend::Score(prompt, continuations, options);
  }
  if (continuations.empty()) return std::vector<double>{};
  try {
    const auto prompt_ids = Tokenize(prompt, true, options.stop);
    if (!prompt_ids) return Unexpected(prompt_ids.error());
    return internal::ParallelMap<double>(
        continuations.size(), options_.http.max_concurrency, name(),
        [&](std::size_t i) -> Result<double> {
          const std::string& continuation = continuations[i];
          if (continuation.empty()) return 0.0;
          bool merged = false;
          auto forced = ContinuationIds(*prompt_ids, prompt, continuation,
                                        options.stop, &merged);
          if (!forced) return Unexpected(forced.error());
          json body = CompletionBody(options_, json(*prompt_ids),
                                     static_cast<int>(forced->size()), 0.0,
                                     options.seed);
          body["grammar"] = "root ::= " + TokenIdSequence(*forced);
          body["n_probs"] = 1;
          body["post_sampling_probs"] = false;
          auto reply = transport_->PostJson("/completion", body, options.stop);
          if (!reply) return Unexpected(reply.error());
          const json* probs = ArrayField(*reply, "completion_probabilities");
          if (probs == nullptr) probs = ArrayField(*reply, "probs");
          if (probs == nullptr) {
            return BadResponse(
                name(), "/completion answer has no completion_probabilities");
          }
          if (probs->size() < forced->size()) {
            return BadResponse(name(),
                               "/completion stopped before the forced tokens "
                               "of " +
                                   internal::Quote(continuation));
          }
          double sum = 0.0;
          for (std::size_t j = 0; j < forced->size(); ++j) {
            const json& entry = (*probs)[j];
            if (entry.is_object()) {
              const auto id = entry.find("id");
              if (id != entry.end() && id->is_number_integer() &&
                  id->get<std::int64_t>() != (*forced)[j]) {
                return BadResponse(name(),
                                   "/completion did not follow the forcing "
                                   "grammar (token-id grammars need a recent "
                                   "llama.cpp)");
              }
            }
            const auto logprob = EntryLogprob(entry);
            if (!logprob || std::isnan(*logprob) || *logprob > 1e-6) {
              return BadResponse(name(),
                                 "/completion answer has an entry "
                                 "without a valid logprob");
            }
            sum += *logprob;
          }
          return sum;
        });
  } catch (const std::exception& e) {
    return BadResponse(name(), e.what());
  }
}

Result<std::size_t> LlamaCppBackend::Choose(
    const std::string& prompt, const std::vector<std::string>& choices,
    const plan::CallOptions& options) {
  if (choices.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "backend.no_choices",
                     "Choose needs at least one choice");
  }
  try {
    std::size_t longest = 0;
    for (const std::string& choice : choices) {
      longest = std::max(longest, choice.size());
    }
    // A token spells at least one byte, so `longest` tokens always suffice.
    const int n_predict = static_cast<int>(std::max<std::size_t>(
        longest + 1,
        static_cast<std::size_t>(std::max(1, options.max_tokens))));
    json body = CompletionBody(options_, prompt, n_predict, options.temperature,
                               options.seed);
    body["grammar"] = ChoiceGrammar(choices);
    if (options_.choice_grammar == LlamaCppOptions::ChoiceGrammar::kTokens) {
      // The canonical token ids of each choice in context, as Score forces
      // them; the text grammar when a choice merges with the prompt's end.
      const auto prompt_ids = Tokenize(prompt, true, options.stop);
      if (!prompt_ids) return Unexpected(prompt_ids.error());
      std::vector<char> merged(choices.size(), 0);  // written concurrently
      auto ids = internal::ParallelMap<std::vector<int>>(
          choices.size(), options_.http.max_concurrency, name(),
          [&](std::size_t i) -> Result<std::vector<int>> {
            bool m = false;
            auto out = ContinuationIds(*prompt_ids, prompt, choices[i],
                                       options.stop, &m);
            merged[i] = m;
            return out;
          });
      if (!ids) return Unexpected(ids.error());
      if (std::find(merged.begin(), merged.end(), 1) == merged.end()) {
        std::string grammar = "root ::= ";
        std::size_t most = 0;
        for (std::size_t i = 0; i < ids->size(); ++i) {
          grammar += (i > 0 ? " | " : "") + TokenIdSequence((*ids)[i]);
          most = std::max(most, (*ids)[i].size());
        }
        body["prompt"] = *prompt_ids;
        body["grammar"] = std::move(grammar);
        body["n_predict"] = static_cast<int>(most) + 1;
      }
    }
    auto reply = transport_->PostJson("/completion", body, options.stop);
    if (!reply) return Unexpected(reply.error());
    auto content = Content(name(), *reply);
    if (!content) return Unexpected(content.error());
    if (const auto index = internal::FindChoice(choices, *content)) {
      return *index;
    }
    return BadResponse(name(), "/completion answered " +
                                   internal::Quote(*content) +
                                   ", which is not one of the choices");
  } catch (const std::exception& e) {
    return BadResponse(name(), e.what());
  }
}

Result<std::vector<std::string>> LlamaCppBackend::Sample(
    const std::string& prompt, int n, const plan::CallOptions& options) {
  if (n < 0 || n > 1000) {
    return MakeError(ErrorCode::kInvalidArgument, "backend.bad_n",
                     "Sample needs 0 <= n <= 1000");
  }
  return internal::ParallelMap<std::string>(
      static_cast<std::size_t>(n), options_.http.max_concurrency, name(),
      [&](std::size_t i) -> Result<std::string> {
        json body =
            CompletionBody(options_, prompt, std::max(1, options.max_tokens),
                           options.temperature, options.seed + i);
        internal::AddStopStrings(body, options_.http.stop,
                                 options.stop_strings);
        auto reply = transport_->PostJson("/completion", body, options.stop);
        if (!reply && reply.error().reason == kReasonBadOutput) {
          return std::string();  // one unusable sample, not a failed call
        }
        if (!reply) return Unexpected(reply.error());
        return Content(name(), *reply);
      });
}

Result<void> LlamaCppBackend::Health(const StopToken& stop) {
  auto reply = transport_->GetJson("/health", stop, false);
  if (!reply) return Unexpected(reply.error());
  const std::string* status = StringField(*reply, "status");
  if (status == nullptr || *status != "ok") {
    return BadResponse(name(), "/health answered without status \"ok\"");
  }
  return {};
}

}  // namespace selp::backends
