#include "selp/backends/backend_config.h"

#include <cctype>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "selp/backends/llamacpp_backend.h"
#include "selp/backends/openai_backend.h"
#include "selp/common/json_request.h"

namespace selp::backends {
namespace {

std::chrono::milliseconds Millis(double seconds) {
  return std::chrono::milliseconds(
      static_cast<std::int64_t>(std::llround(seconds * 1000)));
}

bool ValidName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    if (!(std::islower(static_cast<unsigned char>(c)) ||
          std::isdigit(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
          c == '.')) {
      return false;
    }
  }
  return name.rfind("embedded", 0) != 0;  // reserved for the built-ins
}

}  // namespace

Result<std::vector<NamedBackend>> ParseBackendsJson(std::string_view text) {
  auto root = ParseJsonBody(text);
  if (!root) return Unexpected(root.error());
  if (!root->is_object()) {
    return MakeError(ErrorCode::kInvalidArgument, "config.invalid",
                     "the backends file must hold a JSON object",
                     {Violation{"", "expected an object", std::nullopt}});
  }
  std::vector<NamedBackend> out;
  for (const auto& [name, value] : root->items()) {
    const std::string pointer = "/" + PointerToken(name);
    if (!ValidName(name)) {
      return MakeError(
          ErrorCode::kInvalidArgument, "config.invalid",
          "backend name '" + name +
              "' must be 1-64 characters of [a-z0-9_.-] and not start with "
              "'embedded'",
          {Violation{pointer, "invalid backend name", std::nullopt}});
    }
    ObjectReader r(value, pointer);
    const auto kind = r.String("kind", true);
    HttpBackendOptions http;
    http.name = name;
    http.base_url = r.String("base_url", true).value_or("");
    http.model = r.String("model", false).value_or("");
    http.api_key_env = r.String("api_key_env", false).value_or("");
    http.ca_cert_file = r.String("ca_cert_file", false).value_or("");
    http.verify_tls = r.Bool("verify_tls").value_or(true);
    if (auto s = r.Number("connect_timeout_s", 0.001, 3600)) {
      http.connect_timeout = Millis(*s);
    }
    if (auto s = r.Number("read_timeout_s", 0.001, 3600)) {
      http.read_timeout = Millis(*s);
    }
    http.max_retries =
        static_cast<int>(r.Integer("max_retries", 0, 20).value_or(2));
    http.max_concurrency =
        static_cast<int>(r.Integer("max_concurrency", 1, 1024).value_or(4));
    std::shared_ptr<plan::ModelBackend> backend;
    if (kind == "llamacpp") {
      LlamaCppOptions options;
      options.http = http;
      options.token_grammar_scoring =
          r.Bool("token_grammar_scoring").value_or(true);
      options.cache_prompt = r.Bool("cache_prompt").value_or(true);
      options.id_slot =
          static_cast<int>(r.Integer("id_slot", -1, 1024).value_or(-1));
      options.reproducible = r.Bool("reproducible").value_or(false);
      const auto grammar = r.String("choice_grammar", false).value_or("tokens");
      if (grammar == "text") {
        options.choice_grammar = LlamaCppOptions::ChoiceGrammar::kText;
      } else if (grammar != "tokens") {
        r.Fail("choice_grammar", "must be \"tokens\" or \"text\"");
      }
      if (auto done = r.Finish(); !done) return Unexpected(done.error());
      auto made = LlamaCppBackend::Create(std::move(options));
      if (!made) return Unexpected(made.error().WithPointer(pointer));
      backend = std::move(*made);
    } else if (kind == "openai") {
      OpenAiOptions options;
      options.http = http;
      const auto api = r.String("api", false).value_or("completions");
      if (api == "chat") {
        options.api = OpenAiOptions::Api::kChat;
      } else if (api != "completions") {
        r.Fail("api", "must be \"completions\" or \"chat\"");
      }
      using Choice = OpenAiOptions::ChoiceField;
      using Score = OpenAiOptions::ScoreMethod;
      const auto choice = r.String("choice_field", false).value_or("auto");
      if (choice == "structured_outputs") {
        options.choice_field = Choice::kStructuredOutputs;
      } else if (choice == "guided_choice") {
        options.choice_field = Choice::kGuidedChoice;
      } else if (choice == "grammar") {
        options.choice_field = Choice::kGrammar;
      } else if (choice == "none") {
        options.choice_field = Choice::kNone;
      } else if (choice != "auto") {
        r.Fail("choice_field",
               "must be \"auto\", \"structured_outputs\", "
               "\"guided_choice\", \"grammar\" or \"none\"");
      }
      const auto score = r.String("score_method", false);
      if (!score || *score == "auto") {
        options.score_method = Score::kAuto;
      } else if (*score == "echo") {
        options.score_method = Score::kEcho;
      } else if (*score == "grammar") {
        options.score_method = Score::kGrammar;
      } else if (*score == "none") {
        options.score_method = Score::kNone;
      } else {
        r.Fail("score_method",
               "must be \"auto\", \"echo\", \"grammar\" or \"none\"");
      }
      // The older switch: echo_scoring true/false = score_method echo/none.
      if (const auto echo = r.Bool("echo_scoring")) {
        if (score) {
          r.Fail("echo_scoring", "give score_method or echo_scoring, not both");
        }
        options.score_method = *echo ? Score::kEcho : Score::kNone;
      }
      options.sampler_fields = r.Bool("sampler_fields").value_or(true);
      options.reproducible = r.Bool("reproducible").value_or(false);
      options.supports_n = r.Bool("supports_n").value_or(true);
      if (auto done = r.Finish(); !done) return Unexpected(done.error());
      auto made = OpenAiBackend::Create(std::move(options));
      if (!made) return Unexpected(made.error().WithPointer(pointer));
      backend = std::move(*made);
    } else {
      if (kind) r.Fail("kind", "must be \"llamacpp\" or \"openai\"");
      if (auto done = r.Finish(); !done) return Unexpected(done.error());
      return MakeError(ErrorCode::kInvalidArgument, "config.invalid",
                       "backend kind is missing");
    }
    out.push_back({name, std::move(backend)});
  }
  return out;
}

Result<std::vector<NamedBackend>> LoadBackendsFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  auto backends = in ? ParseBackendsJson(text.str())
                     : Result<std::vector<NamedBackend>>(MakeError(
                           ErrorCode::kInvalidArgument, "config.unreadable",
                           "cannot read the file"));
  if (!backends) {
    Error error = backends.error();
    error.message = path + ": " + error.message;
    return Unexpected(std::move(error));
  }
  return backends;
}

}  // namespace selp::backends
