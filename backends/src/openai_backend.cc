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

// The generated-token logprobs of a choice, in either shape: llama.cpp's
// {"content": [{token, bytes, logprob}]} or the legacy {tokens,
// token_logprobs}. Sums the leading tokens that spell `bytes` bytes.
Result<double> GeneratedLogprob(const std::string& backend, const json& choice,
                                std::size_t bytes, std::string* shape) {
  const json* logprobs = nullptr;
  if (choice.is_object()) {
    const auto it = choice.find("logprobs");
    if (it != choice.end() && it->is_object()) logprobs = &*it;
  }
  if (logprobs == nullptr) {
    return BadResponse(backend, "a choice has no 'logprobs' object");
  }
  std::vector<std::pair<std::size_t, const json*>> tokens;  // (bytes, logprob)
  if (const json* content = ArrayField(*logprobs, "content")) {
    *shape = "content";
    for (const json& entry : *content) {
      if (!entry.is_object() || !entry.contains("logprob")) {
        return BadResponse(backend, "a logprobs.content entry has no logprob");
      }
      std::size_t size = 0;
      if (const json* b = ArrayField(entry, "bytes")) {
        size = b->size();
      } else if (const std::string* t = StringField(entry, "token")) {
        size = t->size();
      }
      tokens.emplace_back(size, &entry["logprob"]);
    }
  } else {
    const json* texts = ArrayField(*logprobs, "tokens");
    const json* values = ArrayField(*logprobs, "token_logprobs");
    if (texts == nullptr || values == nullptr ||
        texts->size() != values->size()) {
      return BadResponse(backend,
                         "a choice's logprobs have neither "
                         "'content' nor tokens/token_logprobs");
    }
    *shape = "legacy";
    for (std::size_t j = 0; j < texts->size(); ++j) {
      const json& t = (*texts)[j];
      tokens.emplace_back(
          t.is_string() ? t.get_ref<const std::string&>().size() : 0,
          &(*values)[j]);
    }
  }
  double sum = 0.0;
  std::size_t covered = 0;
  for (const auto& [size, value] : tokens) {
    if (covered >= bytes) break;
    if (!value->is_number() || std::isnan(value->get<double>()) ||
        value->get<double>() > 1e-6) {
      return BadResponse(backend, "a generated token has no valid logprob");
    }
    sum += value->get<double>();
    covered += size;
  }
  if (covered < bytes) {
    return BadResponse(backend, "the logprobs do not cover the forced text");
  }
  return sum;
}

tl::unexpected<Error> Unsupported(const std::string& backend,
                                  const std::string& what) {
  return MakeError(ErrorCode::kFailedPrecondition,
                   std::string(kReasonUnsupported),
                   "model backend '" + backend + "': " + what);
}

const char* ScoreMethodName(OpenAiOptions::ScoreMethod m) {
  using M = OpenAiOptions::ScoreMethod;
  return m == M::kEcho      ? "echo"
         : m == M::kGrammar ? "grammar"
         : m == M::kAuto    ? "auto"
                            : "none";
}

const char* ChoiceFieldName(OpenAiOptions::ChoiceField c) {
  using C = OpenAiOptions::ChoiceField;
  switch (c) {
    case C::kStructuredOutputs:
      return "structured_outputs";
    case C::kGuidedChoice:
      return "guided_choice";
    case C::kGrammar:
      return "grammar";
    case C::kAuto:
      return "auto";
    case C::kNone:
      break;
  }
  return "none";
}

// Constrains `body` to one of `choices` the way `field` says.
void AddChoiceConstraint(json& body, OpenAiOptions::ChoiceField field,
                         const std::vector<std::string>& choices) {
  using C = OpenAiOptions::ChoiceField;
  if (field == C::kGuidedChoice) {
    body["guided_choice"] = choices;
  } else if (field == C::kGrammar) {
    body["grammar"] = internal::GbnfChoices(choices);
  } else {
    body["structured_outputs"] = {{"choice", choices}};
  }
}

// The probes' prompt and choices: no server answers them by chance.
constexpr const char* kProbePrompt = "The sky is";
const std::vector<std::string>& ProbeChoices() {
  static const std::vector<std::string> choices = {" probe-kappa",
                                                   " probe-lambda"};
  return choices;
}

// A 4xx or an unreturnable sample says "not supported", not "failed".
bool MeansUnsupported(const Error& error) {
  return error.reason == kReasonRejected || error.reason == kReasonBadOutput;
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
  if (options.api == Api::kChat) {
    // Chat wraps the prompt in a template: nothing to score after it.
    options.score_method = OpenAiOptions::ScoreMethod::kNone;
  }
  if (options.reproducible) options.http.max_concurrency = 1;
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
      loop_for_n_(!options_.supports_n || options_.reproducible),
      score_method_(options_.score_method),
      choice_field_(options_.choice_field),
      probe_state_(options_.score_method == OpenAiOptions::ScoreMethod::kAuto ||
                           options_.choice_field ==
                               OpenAiOptions::ChoiceField::kAuto
                       ? "pending"
                       : "not_needed") {}

OpenAiBackend::~OpenAiBackend() = default;

std::string OpenAiBackend::name() const { return options_.http.name; }

plan::Capabilities OpenAiBackend::capabilities() const {
  // Before the probe, what an option left on auto may turn out to be.
  std::lock_guard lock(mutex_);
  return {.score = score_method_ != OpenAiOptions::ScoreMethod::kNone,
          .choose = choice_field_ != OpenAiOptions::ChoiceField::kNone,
          .sample = true};
}

plan::BackendInfo OpenAiBackend::info() const {
  std::lock_guard lock(mutex_);
  plan::BackendInfo info{
      "openai",
      {{"api", options_.api == Api::kChat ? "chat" : "completions"},
       {"score_method", ScoreMethodName(score_method_)},
       {"choice_method", ChoiceFieldName(choice_field_)},
       {"reproducible", options_.reproducible ? "true" : "false"},
       {"probe", probe_state_}}};
  if (!logprobs_shape_.empty()) {
    info.details.emplace_back("logprobs", logprobs_shape_);
  }
  return info;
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
  if (options.sampler_fields) {
    // llama.cpp would apply top_k 40 and min_p 0.05, vLLM its model's
    // generation_config; -1 disables top_k on both.
    body["top_k"] = -1;
    body["min_p"] = 0.0;
    body["repeat_penalty"] = 1.0;      // llama.cpp
    body["repetition_penalty"] = 1.0;  // vLLM
  }
  if (options.api == Api::kChat) {
    body["messages"] =
        json::array({json{{"role", "user"}, {"content", prompt}}});
  } else {
    body["prompt"] = prompt;
  }
  return body;
}

plan::CallOptions ProbeCall(const StopToken& stop) {
  plan::CallOptions call;
  call.temperature = 0.0;
  call.max_tokens = 8;
  call.stop = stop;
  return call;
}

}  // namespace

Result<void> OpenAiBackend::Prepare(const StopToken& stop) {
  using Score = OpenAiOptions::ScoreMethod;
  using Choice = OpenAiOptions::ChoiceField;
  std::lock_guard probing(probe_mutex_);
  Score score;
  Choice choice;
  {
    std::lock_guard lock(mutex_);
    score = score_method_;
    choice = choice_field_;
  }
  if (score != Score::kAuto && choice != Choice::kAuto) return {};
  std::string shape;
  const auto first_text = [&](const Result<json>& reply) -> std::string {
    auto texts = ChoiceTexts(name(), options_.api, *reply);
    return texts ? texts->front() : std::string("\x01");
  };
  // Runs one probe request; nullopt: the server said "unsupported".
  const auto ask = [&](const json& body) -> Result<std::optional<json>> {
    auto reply = transport_->PostJson(Path(options_.api), body, stop);
    if (!reply && MeansUnsupported(reply.error())) return std::nullopt;
    if (!reply) return Unexpected(reply.error());
    return std::optional<json>(std::move(*reply));
  };
  const auto failed = [&](const Error& error) -> Result<void> {
    std::lock_guard lock(mutex_);
    probe_state_ = "failed: " + error.message;
    return Unexpected(error);
  };
  try {
    if (score == Score::kAuto) {
      score = Score::kNone;
      // vLLM echoes the prompt with its logprobs; llama.cpp ignores echo.
      const json echo = {{"model", options_.http.model},
                         {"prompt", kProbePrompt},
                         {"max_tokens", 0},
                         {"echo", true},
                         {"logprobs", 0},
                         {"temperature", 0.0},
                         {"n", 1},
                         {"stream", false}};
      auto reply = ask(echo);
      if (!reply) return failed(reply.error());
      if (*reply && first_text(**reply).rfind(kProbePrompt, 0) == 0) {
        const json& choice0 = (**reply)["choices"][0];
        if (EchoScore(name(), choice0, 1)) {
          score = Score::kEcho;
          shape = "legacy";
        }
      }
      if (score == Score::kNone) {
        // llama.cpp honours its own grammar field on /v1/completions.
        json body = RequestBody(options_, kProbePrompt, 1, ProbeCall(stop), 0);
        body["grammar"] = "root ::= " + internal::GbnfLiteral(" probe");
        body["logprobs"] = 1;
        auto forced = ask(body);
        if (!forced) return failed(forced.error());
        if (*forced && first_text(**forced) == " probe" &&
            GeneratedLogprob(name(), (**forced)["choices"][0], 6, &shape)) {
          score = Score::kGrammar;
        }
      }
    }
    if (choice == Choice::kAuto) {
      choice = Choice::kNone;
      for (const Choice field : {Choice::kStructuredOutputs,
                                 Choice::kGuidedChoice, Choice::kGrammar}) {
        json body = RequestBody(options_, kProbePrompt, 1, ProbeCall(stop), 0);
        body["max_tokens"] = 16;
        AddChoiceConstraint(body, field, ProbeChoices());
        auto reply = ask(body);
        if (!reply) return failed(reply.error());
        if (*reply &&
            internal::FindChoice(ProbeChoices(), first_text(**reply))) {
          choice = field;
          break;
        }
      }
    }
  } catch (const std::exception& e) {
    return failed(BadResponse(name(), e.what()).value());
  }
  std::lock_guard lock(mutex_);
  score_method_ = score;
  choice_field_ = choice;
  use_guided_choice_.store(choice == Choice::kGuidedChoice);
  if (!shape.empty()) logprobs_shape_ = shape;
  probe_state_ = "ok";
  return {};
}

Result<std::vector<double>> OpenAiBackend::Score(
    const std::string& prompt, const std::vector<std::string>& continuations,
    const plan::CallOptions& options) {
  if (auto ready = Prepare(options.stop); !ready) {
    return Unexpected(ready.error());
  }
  OpenAiOptions::ScoreMethod method;
  {
    std::lock_guard lock(mutex_);
    method = score_method_;
  }
  if (method == OpenAiOptions::ScoreMethod::kNone) {
    return Unsupported(
        name(), options_.api == Api::kChat
                    ? "the chat API cannot score continuations"
                    : "the server cannot score continuations: it ignores "
                      "echo (as llama.cpp's /v1 does) and llama.cpp's "
                      "grammar field; use a server that echoes prompt "
                      "logprobs (vLLM), or kind \"llamacpp\" for llama.cpp");
  }
  std::vector<double> scores(continuations.size(), 0.0);
  std::vector<std::size_t> asked;  // non-empty continuations
  for (std::size_t i = 0; i < continuations.size(); ++i) {
    if (!continuations[i].empty()) asked.push_back(i);
  }
  if (asked.empty()) return scores;
  try {
    if (method == OpenAiOptions::ScoreMethod::kGrammar) {
      auto sums = internal::ParallelMap<double>(
          asked.size(), options_.http.max_concurrency, name(),
          [&](std::size_t k) -> Result<double> {
            const std::string& continuation = continuations[asked[k]];
            plan::CallOptions call = options;
            call.temperature = 0.0;
            call.max_tokens = static_cast<int>(continuation.size());
            json body = RequestBody(options_, prompt, 1, call, options.seed);
            body["grammar"] = "root ::= " + internal::GbnfLiteral(continuation);
            body["logprobs"] = 1;
            auto reply =
                transport_->PostJson("/completions", body, options.stop);
            if (!reply) return Unexpected(reply.error());
            auto texts = ChoiceTexts(name(), options_.api, *reply);
            if (!texts) return Unexpected(texts.error());
            if (texts->front() != continuation) {
              return BadResponse(name(),
                                 "the server did not follow the "
                                 "forcing grammar for " +
                                     internal::Quote(continuation));
            }
            std::string shape;
            return GeneratedLogprob(name(), (*reply)["choices"][0],
                                    continuation.size(), &shape);
          });
      if (!sums) return Unexpected(sums.error());
      for (std::size_t k = 0; k < asked.size(); ++k) {
        scores[asked[k]] = (*sums)[k];
      }
      return scores;
    }
    json prompts = json::array();
    for (const std::size_t i : asked)
      prompts.push_back(prompt + continuations[i]);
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
  if (choices.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "backend.no_choices",
                     "Choose needs at least one choice");
  }
  if (auto ready = Prepare(options.stop); !ready) {
    return Unexpected(ready.error());
  }
  OpenAiOptions::ChoiceField field;
  {
    std::lock_guard lock(mutex_);
    field = choice_field_;
  }
  if (field == OpenAiOptions::ChoiceField::kNone) {
    return Unsupported(name(),
                       "the server constrains no choice: it ignores "
                       "structured_outputs, guided_choice and llama.cpp's "
                       "grammar field");
  }
  try {
    std::size_t longest = 0;
    for (const std::string& c : choices) longest = std::max(longest, c.size());
    const auto ask =
        [&](OpenAiOptions::ChoiceField with) -> Result<std::size_t> {
      plan::CallOptions call = options;
      call.max_tokens =
          std::max(options.max_tokens, static_cast<int>(longest) + 1);
      json body = RequestBody(options_, prompt, 1, call, options.seed);
      AddChoiceConstraint(body, with, choices);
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
    using C = OpenAiOptions::ChoiceField;
    if (field != C::kStructuredOutputs) return ask(field);
    if (use_guided_choice_.load()) return ask(C::kGuidedChoice);
    auto answer = ask(C::kStructuredOutputs);
    if (answer || (answer.error().reason != kReasonRejected &&
                   answer.error().reason != kReasonBadResponse)) {
      return answer;
    }
    // An older vLLM: it rejects or ignores structured_outputs.
    auto guided = ask(C::kGuidedChoice);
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
          if (!texts && texts.error().reason == kReasonBadOutput) {
            return std::string();  // one unusable sample, not a failed call
          }
          if (!texts) return Unexpected(texts.error());
          return std::move(texts->front());
        });
  };
  try {
    if (n == 1 || loop_for_n_.load()) return loop();
    auto texts = one_request(n, options.seed);
    if (texts && texts->size() == static_cast<std::size_t>(n)) return texts;
    // The server ignores or refuses n > 1 (Ollama; llama.cpp past its slot
    // count), or one of the n samples could not be returned.
    if (texts ? texts->size() == 1 : MeansUnsupported(texts.error())) {
      auto looped = loop();
      if (looped && (!texts || texts->size() == 1)) {
        if (texts || texts.error().reason == kReasonRejected) {
          loop_for_n_.store(true);
        }
      }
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
