#include "selp/backends/openai_backend.h"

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
using Api = OpenAiOptions::Api;

// Length of `text` in code points (OpenAI and vLLM count text_offset in
// characters, not bytes).
std::size_t CodePoints(std::string_view text) {
  std::size_t count = 0;
  for (const char c : text) {
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++count;
  }
  return count;
}

const char* Path(Api api) {
  return api == Api::kChat ? "/chat/completions" : "/completions";
}

// The texts of a completions/chat answer, in choice order.
Result<std::vector<std::string>> ChoiceTexts(const std::string& backend,
                                             Api api, const json& reply) {
  const json* choices = ArrayField(reply, "choices");
  if (choices == nullptr || choices->empty()) {
    return BadResponse(backend, "the answer has no 'choices'");
  }
  std::vector<std::pair<std::int64_t, std::string>> indexed;
  for (std::size_t i = 0; i < choices->size(); ++i) {
    const json& choice = (*choices)[i];
    if (!choice.is_object()) {
      return BadResponse(backend, "a choice is not an object");
    }
    std::int64_t index = static_cast<std::int64_t>(i);
    if (const auto it = choice.find("index");
        it != choice.end() && it->is_number_integer()) {
      index = it->get<std::int64_t>();
    }
    const std::string* text = nullptr;
    if (api == Api::kChat) {
      const auto message = choice.find("message");
      if (message != choice.end()) text = StringField(*message, "content");
    } else {
      text = StringField(choice, "text");
    }
    if (text == nullptr) {
      return BadResponse(backend, api == Api::kChat
                                      ? "a choice has no message.content"
                                      : "a choice has no string 'text'");
    }
    indexed.emplace_back(index, *text);
  }
  std::stable_sort(
      indexed.begin(), indexed.end(),
      [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> texts;
  for (auto& [index, text] : indexed) texts.push_back(std::move(text));
  return texts;
}

// Sum of the logprobs of the echoed tokens from code point `start` on (a
// token straddling the boundary counts as the continuation's).
Result<double> EchoScore(const std::string& backend, const json& choice,
                         std::size_t start) {
  const json* logprobs = nullptr;
  if (choice.is_object()) {
    const auto it = choice.find("logprobs");
    if (it != choice.end() && it->is_object()) logprobs = &*it;
  }
  if (logprobs == nullptr) {
    return BadResponse(backend, "an echo choice has no 'logprobs' object");
  }
  const json* tokens = ArrayField(*logprobs, "tokens");
  const json* values = ArrayField(*logprobs, "token_logprobs");
  const json* offsets = ArrayField(*logprobs, "text_offset");
  if (tokens == nullptr || values == nullptr ||
      values->size() != tokens->size() || tokens->empty()) {
    return BadResponse(backend,
                       "echo logprobs need equally long 'tokens' and "
                       "'token_logprobs'");
  }
  std::vector<std::size_t> offset(tokens->size());
  if (offsets != nullptr && offsets->size() == tokens->size()) {
    for (std::size_t j = 0; j < offsets->size(); ++j) {
      const json& value = (*offsets)[j];
      if (!value.is_number_integer() || value.get<std::int64_t>() < 0) {
        return BadResponse(backend, "a text_offset is not an offset");
      }
      offset[j] = static_cast<std::size_t>(value.get<std::int64_t>());
    }
  } else {
    std::size_t at = 0;
    for (std::size_t j = 0; j < tokens->size(); ++j) {
      const json& token = (*tokens)[j];
      if (!token.is_string()) {
        return BadResponse(backend, "an echoed token is not a string");
      }
      offset[j] = at;
      at += CodePoints(token.get<std::string>());
    }
  }
  // The last token starting at or before `start`.
  std::size_t first = 0;
  for (std::size_t j = 0; j < offset.size(); ++j) {
    if (offset[j] <= start) first = j;
  }
  double sum = 0.0;
  for (std::size_t j = first; j < values->size(); ++j) {
    const json& value = (*values)[j];
    if (value.is_null() && j == 0) continue;  // no context before token 0
    if (!value.is_number() || std::isnan(value.get<double>()) ||
        value.get<double>() > 1e-6) {
      return BadResponse(backend, "an echoed token has no valid logprob");
    }
    sum += value.get<double>();
  }
  return sum;
}

}  // namespace

Result<std::unique_ptr<OpenAiBackend>> OpenAiBackend::Create(
    OpenAiOptions options) {
  if (options.http.name.empty()) options.http.name = "openai";
  if (options.http.model.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, std::string(kReasonConfig),
                     "model backend '" + options.http.name +
                         "': OpenAI-compatible servers need a model name");
  }
  auto transport = internal::HttpTransport::Create(options.http);
  if (!transport) return Unexpected(transport.error());
  return std::unique_ptr<OpenAiBackend>(
      new OpenAiBackend(std::move(options), std::move(*transport)));
}

OpenAiBackend::OpenAiBackend(OpenAiOptions options,
                             std::unique_ptr<internal::HttpTransport> transport)
    : options_(std::move(options)),
      transport_(std::move(transport)),
      use_guided_choice_(options_.choice_field ==
                         OpenAiOptions::ChoiceField::kGuidedChoice),
      loop_for_n_(!options_.supports_n) {}

OpenAiBackend::~OpenAiBackend() = default;

std::string OpenAiBackend::name() const { return options_.http.name; }

plan::Capabilities OpenAiBackend::capabilities() const {
  return {.score = options_.echo_scoring && options_.api == Api::kCompletions,
          .choose = options_.choice_field != OpenAiOptions::ChoiceField::kNone,
          .sample = true};
}

namespace {

json RequestBody(const OpenAiOptions& options, const std::string& prompt, int n,
                 const plan::CallOptions& call, std::uint64_t seed) {
  json body = {{"model", options.http.model},
               {"max_tokens", std::max(1, call.max_tokens)},
               {"temperature", std::max(0.0, call.temperature)},
               {"top_p", 1.0},
               {"n", n},
               {"seed", internal::WireSeed(seed)},
               {"stream", false}};
  if (options.api == Api::kChat) {
    body["messages"] =
        json::array({json{{"role", "user"}, {"content", prompt}}});
  } else {
    body["prompt"] = prompt;
  }
  return body;
}

}  // namespace

Result<std::vector<double>> OpenAiBackend::Score(
    const std::string& prompt, const std::vector<std::string>& continuations,
    const plan::CallOptions& options) {
  if (!capabilities().score) {
    return ModelBackend::Score(prompt, continuations, options);
  }
  std::vector<double> scores(continuations.size(), 0.0);
  std::vector<std::size_t> asked;  // non-empty continuations
  json prompts = json::array();
  for (std::size_t i = 0; i < continuations.size(); ++i) {
    if (continuations[i].empty()) continue;
    asked.push_back(i);
    prompts.push_back(prompt + continuations[i]);
  }
  if (asked.empty()) return scores;
  try {
    const json body = {{"model", options_.http.model},
                       {"prompt", std::move(prompts)},
                       {"max_tokens", 0},
                       {"echo", true},
                       {"logprobs", 0},
                       {"temperature", 0.0},
                       {"n", 1},
                       {"stream", false}};
    auto reply = transport_->PostJson("/completions", body, options.stop);
    if (!reply) return Unexpected(reply.error());
    const json* choices = ArrayField(*reply, "choices");
    if (choices == nullptr || choices->size() != asked.size()) {
      return BadResponse(name(), "an echo answer needs one choice per prompt");
    }
    std::vector<const json*> by_index(asked.size(), nullptr);
    for (std::size_t i = 0; i < choices->size(); ++i) {
      const json& choice = (*choices)[i];
      std::size_t index = i;
      if (choice.is_object()) {
        const auto it = choice.find("index");
        if (it != choice.end() && it->is_number_integer()) {
          const auto value = it->get<std::int64_t>();
          if (value < 0 || static_cast<std::size_t>(value) >= asked.size()) {
            return BadResponse(name(), "an echo choice has a bad index");
          }
          index = static_cast<std::size_t>(value);
        }
      }
      if (by_index[index] != nullptr) {
        return BadResponse(name(), "two echo choices have the same index");
      }
      by_index[index] = &choice;
    }
    const std::size_t start = CodePoints(prompt);
    for (std::size_t k = 0; k < asked.size(); ++k) {
      auto score = EchoScore(name(), *by_index[k], start);
      if (!score) return Unexpected(score.error());
      scores[asked[k]] = *score;
    }
    return scores;
  } catch (const std::exception& e) {
    return BadResponse(name(), e.what());
  }
}

Result<std::size_t> OpenAiBackend::Choose(
    const std::string& prompt, const std::vector<std::string>& choices,
    const plan::CallOptions& options) {
  if (!capabilities().choose) {
    return ModelBackend::Choose(prompt, choices, options);
  }
  if (choices.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "backend.no_choices",
                     "Choose needs at least one choice");
  }
  try {
    const auto ask = [&](bool guided) -> Result<std::size_t> {
      json body = RequestBody(options_, prompt, 1, options, options.seed);
      if (guided) {
        body["guided_choice"] = choices;
      } else {
        body["structured_outputs"] = {{"choice", choices}};
      }
      auto reply = transport_->PostJson(Path(options_.api), body, options.stop);
      if (!reply) return Unexpected(reply.error());
      auto texts = ChoiceTexts(name(), options_.api, *reply);
      if (!texts) return Unexpected(texts.error());
      if (const auto index = internal::FindChoice(choices, texts->front())) {
        return *index;
      }
      return BadResponse(name(), "the server answered " +
                                     internal::Quote(texts->front()) +
                                     ", which is not one of the choices");
    };
    if (use_guided_choice_.load()) return ask(true);
    auto answer = ask(false);
    if (answer || (answer.error().reason != kReasonRejected &&
                   answer.error().reason != kReasonBadResponse)) {
      return answer;
    }
    // An older vLLM: it rejects or ignores structured_outputs.
    auto guided = ask(true);
    if (guided) use_guided_choice_.store(true);
    return guided ? guided : answer;
  } catch (const std::exception& e) {
    return BadResponse(name(), e.what());
  }
}

Result<std::vector<std::string>> OpenAiBackend::Sample(
    const std::string& prompt, int n, const plan::CallOptions& options) {
  if (n < 0 || n > 1000) {
    return MakeError(ErrorCode::kInvalidArgument, "backend.bad_n",
                     "Sample needs 0 <= n <= 1000");
  }
  if (n == 0) return std::vector<std::string>{};
  const auto one_request =
      [&](int count, std::uint64_t seed) -> Result<std::vector<std::string>> {
    json body = RequestBody(options_, prompt, count, options, seed);
    internal::AddStopStrings(body, options_.http.stop, options.stop_strings);
    auto reply = transport_->PostJson(Path(options_.api), body, options.stop);
    if (!reply) return Unexpected(reply.error());
    return ChoiceTexts(name(), options_.api, *reply);
  };
  const auto loop = [&]() -> Result<std::vector<std::string>> {
    return internal::ParallelMap<std::string>(
        static_cast<std::size_t>(n), options_.http.max_concurrency, name(),
        [&](std::size_t i) -> Result<std::string> {
          auto texts = one_request(1, options.seed + i);
          if (!texts) return Unexpected(texts.error());
          return std::move(texts->front());
        });
  };
  try {
    if (n == 1 || loop_for_n_.load()) return loop();
    auto texts = one_request(n, options.seed);
    if (texts && texts->size() == static_cast<std::size_t>(n)) return texts;
    // The server ignores or refuses n > 1 (llama.cpp, Ollama).
    if (texts ? texts->size() == 1 : texts.error().reason == kReasonRejected) {
      auto looped = loop();
      if (looped) loop_for_n_.store(true);
      return looped;
    }
    if (!texts) return texts;
    return BadResponse(name(), "asked for " + std::to_string(n) +
                                   " choices, got " +
                                   std::to_string(texts->size()));
  } catch (const std::exception& e) {
    return BadResponse(name(), e.what());
  }
}

Result<void> OpenAiBackend::Health(const StopToken& stop) {
  auto reply = transport_->GetJson("/models", stop, false);
  if (!reply) return Unexpected(reply.error());
  return {};
}

}  // namespace selp::backends
