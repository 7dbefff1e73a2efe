#include "support/fake_model_server.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

namespace selp::testing {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

}  // namespace

std::string Piece(int id) {
  return id == kColonSpace ? std::string(": ")
                           : std::string(1, static_cast<char>(id));
}

// ---------------------------------------------------------------------------
// The fake language model: P(next byte | context) over newline and printable
// ASCII, with weights from a hash of the last 8 context bytes and the byte.

namespace {
const std::string& Vocab() {
  static const std::string vocab = [] {
    std::string v = "\n";
    for (char c = ' '; c <= '~'; ++c) v += c;
    return v;
  }();
  return vocab;
}
}  // namespace

namespace {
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
}  // namespace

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

namespace {
double Uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}
}  // namespace

// Index sampled from exp(logits / T); argmax when T <= 0.
namespace {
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
}  // namespace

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

namespace {
std::size_t ChooseAmong(const std::string& context,
                        const std::vector<std::string>& choices,
                        double temperature, std::mt19937_64& rng) {
  std::vector<double> scores;
  for (const auto& c : choices) scores.push_back(SequenceLogProb(context, c));
  return SampleIndex(scores, temperature, rng);
}
}  // namespace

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

std::optional<std::vector<std::vector<int>>> ParseTokenGrammar(
    const std::string& g) {
  const std::string head = "root ::=";
  if (g.rfind(head, 0) != 0) return std::nullopt;
  std::vector<std::vector<int>> sequences(1);
  std::size_t i = head.size();
  while (i < g.size()) {
    if (g.compare(i, 3, " | ") == 0 && !sequences.back().empty()) {
      sequences.emplace_back();
      i += 2;
      continue;
    }
    if (g.compare(i, 3, " <[") != 0) return std::nullopt;
    const std::size_t end = g.find("]>", i + 3);
    if (end == std::string::npos) return std::nullopt;
    sequences.back().push_back(std::stoi(g.substr(i + 3, end - i - 3)));
    i = end + 2;
  }
  if (sequences.back().empty()) return std::nullopt;
  return sequences;
}

HttpResponse LlamaError(int status, const std::string& message,
                        const std::string& type) {
  const json body = {
      {"error", {{"code", status}, {"message", message}, {"type", type}}}};
  return HttpResponse{status, "application/json", body.dump(), {}};
}

void FakeServer::Start() {
  const Result<int> port = server_->Bind();
  ASSERT_TRUE(port.has_value()) << port.error().ToString();
  port_ = *port;
  thread_ = std::thread([this] { (void)server_->Serve(); });
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while (!server_->is_running() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(server_->is_running());
}
void FakeServer::Stop() {
  if (thread_.joinable()) {
    server_->Stop();
    thread_.join();
  }
}

std::optional<Result<HttpResponse>> FakeServer::Inject(bool is_health) {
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
            LlamaError(500, "injected", "server_error"));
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
      return Result<HttpResponse>(
          LlamaError(400, "Failed to parse grammar", "invalid_request_error"));
    case Fault::kLoading:
      if (is_health) {
        return Result<HttpResponse>(
            LlamaError(503, "Loading model", "unavailable_error"));
      }
      return std::nullopt;
    case Fault::kBadOutput:
      return std::nullopt;  // handled by the free-text handlers
  }
  return std::nullopt;
}

namespace {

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

}  // namespace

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
          if (auto sequences = ParseTokenGrammar(grammar)) {
            // Forcing (one sequence) or choosing among token sequences.
            std::vector<std::string> texts;
            std::size_t longest = 0;
            for (const auto& ids : *sequences) {
              std::string text;
              for (const int id : ids) text += Piece(id);
              texts.push_back(text);
              longest = std::max(longest, ids.size());
            }
            v.Require(static_cast<int>(longest) <= n_predict,
                      "n_predict covers the forced tokens");
            const std::size_t pick =
                sequences->size() == 1
                    ? 0
                    : ChooseAmong(context, texts, temperature, rng);
            std::string ctx = context;
            for (const int id : (*sequences)[pick]) {
              const std::string piece = Piece(id);
              json bytes = json::array();
              for (const char c : piece) {
                bytes.push_back(static_cast<unsigned char>(c));
              }
              json entry = {{"id", id},
                            {"token", piece},
                            {"bytes", bytes},
                            {"logprob", SequenceLogProb(ctx, piece)}};
              entry["top_logprobs"] = json::array({entry});
              probs.push_back(std::move(entry));
              ctx += piece;
            }
            content = texts[pick];
          } else if (auto choices = ParseStringGrammar(grammar)) {
            content =
                (*choices)[ChooseAmong(context, *choices, temperature, rng)];
          } else {
            v.Fail("unparsable grammar: " + grammar);
            return MakeError(ErrorCode::kInvalidArgument, "fake.bad",
                             "Failed to parse grammar");
          }
        } else {
          if (fake.fault == Fault::kBadOutput && (rng() & 1) == 0) {
            return LlamaError(500,
                              "The model produced output that does not match "
                              "the expected Content-only format",
                              "server_error");
          }
          content = Generate(context, n_predict, temperature, rng);
        }
        if (fake.fault == Fault::kWrongShape) {
          return server::JsonResponse({{"content", 42}});
        }
        json answer = {{"index", 0},
                       {"content", content},
                       {"tokens", json::array()},
                       {"id_slot", body.value("id_slot", 0)},
                       {"stop", true},
                       {"model", "fake-model"},
                       {"tokens_predicted", content.size()},
                       {"tokens_evaluated", context.size()},
                       {"stop_type", "eos"},
                       {"stopping_word", ""},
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
      if (body.contains("top_k") || body.contains("min_p")) {
        v.Require(body.value("top_k", 0) == -1 &&
                      body.value("min_p", 1.0) == 0.0 &&
                      body.value("top_p", 0.0) == 1.0,
                  "neutral sampler settings: top_k -1, min_p 0, top_p 1");
      }
      const int n = body["n"].get<int>();
      if (settings.llama_v1 && (n < 1 || n > settings.max_n)) {
        return LlamaError(400,
                          "Field 'n': Value must be between 1 <= value <= " +
                              std::to_string(settings.max_n) + ", but got " +
                              std::to_string(n),
                          "invalid_request_error");
      }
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
      // Echo scoring (completions only; llama.cpp ignores echo).
      if (body.value("echo", false) && !settings.llama_v1) {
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
      if (settings.llama_v1) {
        // Only llama.cpp's own grammar field constrains the output.
        if (body.contains("grammar")) {
          allowed = ParseStringGrammar(body["grammar"].get<std::string>());
          if (!allowed) {
            return LlamaError(400, "Failed to parse grammar",
                              "invalid_request_error");
          }
        }
      } else if (body.contains("structured_outputs")) {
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
      // llama.cpp generates a token even for max_tokens 0.
      const int max_tokens =
          std::max(settings.llama_v1 ? 1 : 0, body["max_tokens"].get<int>());
      for (int i = 0; i < count; ++i) {
        std::mt19937_64 rng(seed * 1000003ULL + static_cast<std::uint64_t>(i));
        if (allowed) {
          push((*allowed)[ChooseAmong(prompt, *allowed, temperature, rng)],
               static_cast<std::size_t>(i));
        } else {
          if (fake.fault == Fault::kBadOutput && (rng() & 1) == 0) {
            return LlamaError(500,
                              "The model produced output that does not match "
                              "the expected Content-only format",
                              "server_error");
          }
          push(Generate(prompt, max_tokens, temperature, rng),
               static_cast<std::size_t>(i));
        }
        if (settings.llama_v1 && body.value("logprobs", 0) > 0) {
          // llama.cpp's shape: one entry per generated token (bytes here).
          json content = json::array();
          std::string ctx = prompt;
          const json& text = chat ? choices.back()["message"]["content"]
                                  : choices.back()["text"];
          for (const char c : text.get<std::string>()) {
            json entry = {
                {"id", static_cast<unsigned char>(c)},
                {"token", std::string(1, c)},
                {"bytes", json::array({static_cast<unsigned char>(c)})},
                {"logprob", LogProb(ctx, c)}};
            entry["top_logprobs"] = json::array({entry});
            content.push_back(std::move(entry));
            ctx += c;
          }
          choices.back()["logprobs"] = {{"content", std::move(content)}};
        } else if (settings.llama_v1) {
          choices.back()["logprobs"] = nullptr;
        }
      }
      json answer = {{"choices", choices}};
      if (settings.llama_v1) answer["system_fingerprint"] = "b0-81ff7abe";
      return server::JsonResponse(answer);
    };
  };
  fake.server().Route("POST", "/v1/completions", handler(false));
  fake.server().Route("POST", "/v1/chat/completions", handler(true));
}

}  // namespace selp::testing
