/// @file
/// `POST /translate` as a JSON-in, JSON-out function, shared by the daemon
/// and `selp translate --jsonl`: lift the command's landmarks, translate the
/// lifted command with the embedded translator, draw `samples` candidates
/// from its n-best list (seeded), vote over them by equivalence and ground
/// the winner back to the landmarks' ids.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"
#include "selp/service/backend_registry.h"
#include "selp/service/ltl_service.h"
#include "selp/translate/grounding.h"
#include "selp/translate/translator_scorer.h"
#include "selp/voting/equivalence_vote.h"

namespace selp::service {

struct TranslateLimits {
  /// Parse and automaton limits for the candidates and the vote.
  LtlLimits ltl{};
  /// Longest accepted command, in bytes.
  std::size_t max_text_bytes{64 * 1024};
  /// Most candidates one request may draw (samples x paraphrases).
  std::size_t max_samples{1000};
  /// The embedded translator's scorer weights (the shipped ones when null;
  /// `selp eval translate` evaluates freshly trained ones).
  const translate::TranslatorWeights* weights{nullptr};
};

/// A /translate request as a typed value: what TranslateJson reads, and
/// what other services (/plan) build. Validated by Translate.
struct TranslateRequest {
  std::string text;
  /// The vocabulary: an environment's landmarks or the request's `props`.
  std::vector<translate::Landmark> landmarks;
  std::string backend{"embedded"};
  std::size_t samples{20};
  std::size_t paraphrases{1};
  voting::Semantics semantics{voting::Semantics::kLtlf};
  std::uint64_t seed{0};
  double temperature{0.7};
};

/// One equivalence class of the vote, grounded.
struct TranslateVote {
  std::string formula;
  std::size_t count{0};
  std::vector<std::string> members;
};

/// An n-best entry of the embedded translator, grounded.
struct TranslateNbestEntry {
  std::string formula;
  double score{0};
  std::string pattern;
};

/// A drawn sample that was not a usable formula.
struct TranslateSyntaxError {
  std::size_t index{0};
  std::string candidate;
  std::string reason;
  std::string detail;
};

/// A /translate answer as a typed value (TranslateResultToJson writes the
/// response body below).
struct TranslateResult {
  /// The winning formula, grounded to the landmark ids.
  std::string formula;
  std::string lifted_text;
  std::string lifted_formula;
  /// Placeholder -> landmark id, in order of first appearance.
  std::vector<std::pair<std::string, std::string>> mapping;
  std::vector<translate::Grounding> groundings;
  std::vector<TranslateVote> votes;
  double confidence{0};
  std::vector<std::string> candidates;
  std::vector<TranslateNbestEntry> nbest;
  std::vector<std::string> paraphrases;
  std::vector<TranslateSyntaxError> syntax_errors;
  /// The model's explanation ("" for the embedded translator).
  std::string explanation;
  voting::Semantics semantics{voting::Semantics::kLtlf};
  std::string backend;
  int model_calls{0};
  double timing_ms{0};
};

/// Translates `request` (the pipeline below, without JSON). Errors point
/// at the request fields of /translate (/text, /backend, /samples).
/// `backends` null: only "embedded".
[[nodiscard]] Result<TranslateResult> Translate(
    const TranslateRequest& request, const TranslateLimits& limits,
    const BackendRegistry* backends = nullptr);

/// The /translate response body of `result`.
[[nodiscard]] nlohmann::json TranslateResultToJson(
    const TranslateResult& result);

/// Request: {text, env? | props?, backend?: "embedded", samples?: 20,
/// paraphrases?: 1, semantics?: "ltlf", seed?: 0, temperature?: 0.7}.
/// Exactly one of `env` (docs/environments.md) and `props` (proposition
/// ids, or {id, names?} objects) gives the vocabulary; the command's
/// landmark mentions are grounded to it first (grounding.h). The embedded
/// backend has no paraphrase stage:
/// each of the `paraphrases` rounds draws `samples` candidates from the same
/// n-best list with its own seed stream. Any other backend of `backends`
/// that can sample text translates with SELP's pipeline
/// (model_translator.h): the model paraphrases the lifted command
/// (`paraphrases` - 1 paraphrases) and each text is translated `samples`
/// times; unparsable samples are syntax errors.
///
/// Response: {formula, groundings: [{text, prop, score}] (command order),
/// lifted: {text, formula, mapping: {placeholder: id}},
/// votes: [{formula, count, members}], confidence, candidates: [formula...]
/// (the drawn samples, grounded, in draw order), nbest: [{formula, score,
/// pattern}] (embedded only), paraphrases: [lifted texts translated],
/// explanation? (model only), syntax_errors: [...], semantics, backend,
/// model_calls, timing_ms}.
///
/// Errors (all kInvalidArgument unless noted): request.invalid_field (strict
/// reading, unknown fields), backend.unknown (/backend), backend.unsupported
/// (a backend that cannot sample text), the backend's call errors
/// (backend.unavailable, backend.timeout, ...), translate.no_candidates
/// (kUnavailable) when no sample parses, environment errors
/// under /env, translate.ambiguous_landmark / translate.unmatched_landmark
/// (/text) from grounding, translate.no_translation (/text) when the
/// command names no landmark or matches no pattern.
/// Thread safety: a pure function; safe to call concurrently.
/// `backends` null: only "embedded".
[[nodiscard]] Result<nlohmann::json> TranslateJson(
    const nlohmann::json& body, const TranslateLimits& limits,
    const BackendRegistry* backends = nullptr);

}  // namespace selp::service
