/// @file
/// The model backends a daemon offers besides the embedded ones, read from
/// a JSON file: `{"<name>": {"kind": "llamacpp" | "openai", "base_url",
/// …}}`. Strict: unknown keys and wrong types are errors located by JSON
/// Pointer, like every request body.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "selp/common/error.h"
#include "selp/plan/model_backend.h"

namespace selp::backends {

struct NamedBackend {
  std::string name;
  std::shared_ptr<plan::ModelBackend> backend;
};

/// Keys per backend: kind (required), base_url (required), model,
/// api ("completions" | "chat"), choice_field ("auto" |
/// "structured_outputs" | "guided_choice" | "grammar" | "none"),
/// score_method ("auto" | "echo" | "grammar" | "none"), echo_scoring (the
/// older boolean form of score_method echo/none), supports_n,
/// sampler_fields (openai); token_grammar_scoring, choice_grammar
/// ("tokens" | "text"), cache_prompt, id_slot (llamacpp); and for both
/// reproducible, api_key_env, ca_cert_file, verify_tls, connect_timeout_s,
/// read_timeout_s, max_retries, max_concurrency. docs/llm.md explains them.
[[nodiscard]] Result<std::vector<NamedBackend>> ParseBackendsJson(
    std::string_view text);

/// ParseBackendsJson on the file at `path`; a file that cannot be read is
/// config.unreadable, and every message starts with the path.
[[nodiscard]] Result<std::vector<NamedBackend>> LoadBackendsFile(
    const std::string& path);

}  // namespace selp::backends
