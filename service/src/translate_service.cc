#include "selp/service/translate_service.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "selp/common/json_request.h"
#include "selp/domain/environment.h"
#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"
#include "selp/translate/embedded_translator.h"
#include "selp/translate/lifting.h"
#include "selp/translate/model_translator.h"
#include "selp/voting/equivalence_vote.h"

namespace selp::service {
namespace {

using nlohmann::json;

constexpr std::int64_t kDefaultSamples = 20;
constexpr double kDefaultTemperature = 0.7;
constexpr std::int64_t kMaxParaphrases = 64;

// Grounds one printed lifted formula.
Result<std::string> GroundText(
    ltl::FormulaFactory& factory, const std::string& lifted,
    const std::vector<std::pair<std::string, std::string>>& mapping,
    const ltl::ParseOptions& options) {
  auto f = ltl::ParseFormula(factory, lifted, options);
  if (!f) return Unexpected(f.error());
  return ltl::ToString(translate::Ground(factory, *f, mapping));
}

// The first proposition of `text` that is not one of `placeholders`, or ""
// (also when `text` does not parse: the vote reports that).
std::string ForeignProposition(ltl::FormulaFactory& factory,
                               const std::string& text,
                               std::span<const std::string> placeholders,
                               const ltl::ParseOptions& options) {
  auto f = ltl::ParseFormula(factory, text, options);
  if (!f) return "";
  for (const std::string& p : ltl::Propositions(*f)) {
    if (std::find(placeholders.begin(), placeholders.end(), p) ==
        placeholders.end()) {
      return p;
    }
  }
  return "";
}

// The request's `props`: ids, or {id, names?} objects.
Result<std::vector<translate::Landmark>> LandmarksFromProps(const json& props) {
  auto invalid = [](const std::string& pointer, const std::string& detail) {
    return MakeError(ErrorCode::kInvalidArgument, "request.invalid_field",
                     pointer + " " + detail,
                     {Violation{pointer, detail, std::nullopt}});
  };
  if (!props.is_array()) return invalid("/props", "must be an array");
  std::vector<translate::Landmark> landmarks;
  for (std::size_t i = 0; i < props.size(); ++i) {
    const std::string pointer = "/props/" + std::to_string(i);
    std::string id, id_pointer = pointer;
    std::vector<std::string> names;
    if (props[i].is_string()) {
      id = props[i].get<std::string>();
    } else if (props[i].is_object()) {
      ObjectReader entry(props[i], pointer);
      auto entry_id = entry.String("id", true);
      auto entry_names = entry.StringArray("names", false);
      if (auto ok = entry.Finish(); !ok) return Unexpected(ok.error());
      id = *entry_id;
      if (entry_names) names = std::move(*entry_names);
      id_pointer += "/id";
    } else {
      return invalid(pointer, "must be a proposition id or {id, names}");
    }
    if (!domain::IsValidId(id)) {
      return invalid(id_pointer, "must match [a-z_][a-z0-9_]*");
    }
    landmarks.push_back(translate::MakeLandmark(id, names));
  }
  return landmarks;
}

json GroundingsJson(const std::vector<translate::Grounding>& groundings) {
  json out = json::array();
  for (const translate::Grounding& g : groundings) {
    out.push_back({{"text", g.text}, {"prop", g.prop}, {"score", g.score}});
  }
  return out;
}

// An error of one request field, in the shape ObjectReader gives it.
Error FieldError(std::string_view key, std::string detail) {
  ObjectReader reader(json::object());
  reader.Fail(key, std::move(detail));
  return reader.Finish().error();
}

// The model backend called `name` (null: the embedded translator), checked
// where the request's name for it is known (the backend only knows its
// kind, e.g. "embedded" for embedded_untrained).
Result<std::shared_ptr<plan::ModelBackend>> TranslationBackend(
    const std::string& name, const BackendRegistry* backends) {
  if (name == "embedded") return std::shared_ptr<plan::ModelBackend>();
  if (backends == nullptr) {
    return MakeError(
        ErrorCode::kInvalidArgument, "backend.unknown",
        "unknown backend \"" + name + "\"; available: \"embedded\"",
        {Violation{"/backend", "unknown backend", std::nullopt}});
  }
  auto found = backends->Find(name);
  if (!found) return Unexpected(found.error());
  if (!(*found)->capabilities().sample) {
    return MakeError(
        ErrorCode::kInvalidArgument, "backend.unsupported",
        "backend '" + name + "' cannot sample text, so it cannot translate",
        {Violation{"/backend", "cannot sample text", std::nullopt}});
  }
  return *found;
}

}  // namespace

Result<TranslateResult> Translate(const TranslateRequest& request,
                                  const TranslateLimits& limits,
                                  const BackendRegistry* backends) {
  const auto start = std::chrono::steady_clock::now();
  if (request.text.size() > limits.max_text_bytes) {
    return Unexpected(FieldError(
        "text",
        "is longer than " + std::to_string(limits.max_text_bytes) + " bytes"));
  }
  const std::size_t n_samples = request.samples;
  const std::size_t n_paraphrases = request.paraphrases;
  if (n_samples < 1 || n_paraphrases < 1 ||
      n_samples * n_paraphrases > limits.max_samples) {
    return Unexpected(
        FieldError("samples", "samples x paraphrases must be at most " +
                                  std::to_string(limits.max_samples)));
  }
  // The embedded translator, or a model backend that can sample text.
  const std::string& backend_name = request.backend;
  auto model_or = TranslationBackend(backend_name, backends);
  if (!model_or) return Unexpected(model_or.error());
  const std::shared_ptr<plan::ModelBackend> model = std::move(*model_or);
  const voting::Semantics semantics = request.semantics;

  auto lifted_or = translate::LiftGrounded(request.text, request.landmarks);
  if (!lifted_or) return Unexpected(lifted_or.error());
  const translate::LiftedCommand& lifted = *lifted_or;
  std::vector<std::string> placeholders = lifted.placeholders();

  const double temp = request.temperature;
  const std::uint64_t base_seed = request.seed;
  ltl::FormulaFactory factory;
  std::vector<std::string> drawn;
  std::vector<std::string> texts{lifted.text};
  std::string explanation;
  int model_calls = 0;
  std::vector<translate::Candidate> nbest;
  if (!model) {
    auto list = translate::TranslateLifted(
        lifted.text, placeholders,
        limits.weights != nullptr ? *limits.weights
                                  : translate::ShippedTranslatorWeights());
    if (!list) return Unexpected(list.error());
    nbest = std::move(*list);
    drawn.reserve(n_samples * n_paraphrases);
    for (std::size_t k = 0; k < n_paraphrases; ++k) {
      for (std::size_t i : translate::SampleCandidates(
               nbest, n_samples, temp, base_seed + 0x9e3779b97f4a7c15ULL * k)) {
        drawn.push_back(nbest[i].formula);
      }
    }
  } else {
    if (placeholders.empty()) {
      return MakeError(ErrorCode::kInvalidArgument, "translate.no_translation",
                       "the command names no known landmark or proposition",
                       {Violation{"/text", "no landmark found", std::nullopt}});
    }
    translate::ModelTranslateOptions options;
    options.paraphrases = static_cast<int>(n_paraphrases);
    options.samples = static_cast<int>(n_samples);
    options.temperature = temp;
    options.seed = base_seed;
    options.stop = limits.ltl.budget.stop;
    auto translation = translate::TranslateWithModel(*model, lifted.text,
                                                     placeholders, options);
    if (!translation) return Unexpected(translation.error());
    drawn = std::move(translation->candidates);
    texts = std::move(translation->texts);
    explanation = std::move(translation->explanation);
    model_calls = translation->model_calls;
  }

  // A model's sample that names propositions outside the command cannot be
  // grounded: it is rejected like a syntax error, before the vote. (The
  // embedded translator only writes the command's placeholders.)
  std::vector<voting::RejectedCandidate> rejected_samples;
  std::vector<std::string> usable;
  std::vector<std::size_t> usable_index;
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    const std::string foreign =
        model ? ForeignProposition(factory, drawn[i], placeholders,
                                   limits.ltl.parse)
              : std::string();
    if (!foreign.empty()) {
      rejected_samples.push_back(
          {i, drawn[i],
           Error{
               .code = ErrorCode::kInvalidArgument,
               .message = "'" + foreign + "' is not a landmark of the command",
               .reason = "translate.unknown_proposition",
               .violations = {}}});
      continue;
    }
    usable.push_back(drawn[i]);
    usable_index.push_back(i);
  }
  voting::VoteOptions options;
  options.semantics = semantics;
  options.parse = limits.ltl.parse;
  options.budget = limits.ltl.budget;
  const auto no_usable_sample = [&] {
    if (model == nullptr) {
      // The embedded translator is deterministic: retrying cannot help, so
      // this is the request's fault (400), not an unavailable backend.
      return MakeError(
          ErrorCode::kInvalidArgument, "translate.no_translation",
          "the embedded translator found no formula for this "
          "command",
          {Violation{"/text", "no usable translation", std::nullopt}});
    }
    return MakeError(ErrorCode::kUnavailable, "backend.bad_response",
                     "none of the " + std::to_string(drawn.size()) +
                         " samples of backend '" + backend_name +
                         "' is a usable formula");
  };
  if (usable.empty()) return no_usable_sample();
  auto vote = voting::EquivalenceVote(factory, usable, options);
  if (!vote && vote.error().reason == "voting.no_valid_candidates") {
    return no_usable_sample();
  }
  if (!vote) return Unexpected(vote.error());
  for (voting::RejectedCandidate& r : vote->syntax_errors) {
    r.index = usable_index[r.index];
    rejected_samples.push_back(std::move(r));
  }
  std::sort(rejected_samples.begin(), rejected_samples.end(),
            [](const auto& a, const auto& b) { return a.index < b.index; });

  const auto& mapping = lifted.mapping;
  auto ground = [&](const std::string& f) -> Result<std::string> {
    return GroundText(factory, f, mapping, limits.ltl.parse);
  };
  TranslateResult result;
  for (const voting::VoteGroup& g : vote->votes) {
    TranslateVote grounded;
    for (const std::string& m : g.members) {
      auto gm = ground(m);
      if (!gm) return Unexpected(gm.error());
      grounded.members.push_back(std::move(*gm));
    }
    auto gf = ground(g.formula);
    if (!gf) return Unexpected(gf.error());
    grounded.formula = std::move(*gf);
    grounded.count = g.count;
    result.votes.push_back(std::move(grounded));
  }
  for (const std::string& d : drawn) {
    auto gd = ground(d);  // model samples may not parse: kept as written
    result.candidates.push_back(gd ? *gd : d);
  }
  for (const translate::Candidate& c : nbest) {
    auto gc = ground(c.formula);
    if (!gc) return Unexpected(gc.error());
    result.nbest.push_back({std::move(*gc), c.score, c.pattern});
  }
  for (const voting::RejectedCandidate& r : rejected_samples) {
    result.syntax_errors.push_back(
        {r.index, r.candidate, r.error.reason, r.error.message});
  }
  result.formula = result.votes.front().formula;
  result.lifted_text = lifted.text;
  result.lifted_formula = ltl::ToString(vote->votes.front().representative);
  result.mapping = mapping;
  result.groundings = lifted.groundings;
  result.confidence = vote->confidence;
  result.paraphrases = std::move(texts);
  result.explanation = std::move(explanation);
  result.semantics = semantics;
  result.backend = backend_name;
  result.model_calls = model_calls;
  result.timing_ms = std::chrono::duration<double, std::milli>(
                         std::chrono::steady_clock::now() - start)
                         .count();
  return result;
}

json TranslateResultToJson(const TranslateResult& result) {
  json votes = json::array();
  for (const TranslateVote& v : result.votes) {
    votes.push_back(
        {{"formula", v.formula}, {"count", v.count}, {"members", v.members}});
  }
  json nbest = json::array();
  for (const TranslateNbestEntry& c : result.nbest) {
    nbest.push_back(
        {{"formula", c.formula}, {"score", c.score}, {"pattern", c.pattern}});
  }
  json rejected = json::array();
  for (const TranslateSyntaxError& r : result.syntax_errors) {
    rejected.push_back({{"index", r.index},
                        {"candidate", r.candidate},
                        {"reason", r.reason},
                        {"detail", r.detail}});
  }
  json mapping = json::object();
  for (const auto& [placeholder, id] : result.mapping)
    mapping[placeholder] = id;
  json answer{{"formula", result.formula},
              {"lifted",
               {{"text", result.lifted_text},
                {"formula", result.lifted_formula},
                {"mapping", std::move(mapping)}}},
              {"groundings", GroundingsJson(result.groundings)},
              {"votes", std::move(votes)},
              {"confidence", result.confidence},
              {"candidates", result.candidates},
              {"nbest", std::move(nbest)},
              {"paraphrases", result.paraphrases},
              {"syntax_errors", std::move(rejected)},
              {"semantics", SemanticsName(result.semantics)},
              {"backend", result.backend},
              {"model_calls", result.model_calls},
              {"timing_ms", result.timing_ms}};
  if (!result.explanation.empty()) answer["explanation"] = result.explanation;
  return answer;
}

Result<json> TranslateJson(const json& body, const TranslateLimits& limits,
                           const BackendRegistry* backends) {
  const auto start = std::chrono::steady_clock::now();
  ObjectReader reader(body);
  auto text = reader.String("text", true);
  const json* env_json = reader.Raw("env", false);
  const json* props = reader.Raw("props", false);
  auto backend = reader.String("backend", false);
  auto samples = reader.Integer("samples", 1,
                                static_cast<std::int64_t>(limits.max_samples));
  auto paraphrases = reader.Integer("paraphrases", 1, kMaxParaphrases);
  auto semantics_name = reader.String("semantics", false);
  auto seed =
      reader.Integer("seed", 0, std::numeric_limits<std::int64_t>::max());
  auto temperature = reader.Number("temperature", 0, 100);
  if (text && text->size() > limits.max_text_bytes) {
    reader.Fail("text", "is longer than " +
                            std::to_string(limits.max_text_bytes) + " bytes");
  }
  if (env_json != nullptr && props != nullptr) {
    reader.Fail("props", "give either env or props, not both");
  }
  if (env_json == nullptr && props == nullptr) {
    reader.Fail("env", "env or props is required (the landmark vocabulary)");
  }
  TranslateRequest request;
  request.samples = static_cast<std::size_t>(samples.value_or(kDefaultSamples));
  request.paraphrases = static_cast<std::size_t>(paraphrases.value_or(1));
  if (request.samples * request.paraphrases > limits.max_samples) {
    reader.Fail("samples", "samples x paraphrases must be at most " +
                               std::to_string(limits.max_samples));
  }
  if (auto ok = reader.Finish(); !ok) return Unexpected(ok.error());
  // Checked in the order of the fields' documentation: the backend, the
  // semantics, then the vocabulary.
  request.backend = backend.value_or("embedded");
  if (auto model = TranslationBackend(request.backend, backends); !model) {
    return Unexpected(model.error());
  }
  auto semantics = SemanticsFrom(semantics_name);
  if (!semantics) return Unexpected(semantics.error());
  request.semantics = *semantics;
  if (env_json != nullptr) {
    auto env = domain::ParseEnvironment(*env_json, "/env");
    if (!env) return Unexpected(env.error());
    request.landmarks = translate::LandmarksFromEnvironment(*env);
  } else {
    auto from_props = LandmarksFromProps(*props);
    if (!from_props) return Unexpected(from_props.error());
    request.landmarks = std::move(*from_props);
  }
  request.text = std::move(*text);
  request.seed = static_cast<std::uint64_t>(seed.value_or(0));
  request.temperature = temperature.value_or(kDefaultTemperature);
  auto result = Translate(request, limits, backends);
  if (!result) return Unexpected(result.error());
  // The time reading the body (the environment) counts too.
  result->timing_ms = std::chrono::duration<double, std::milli>(
                          std::chrono::steady_clock::now() - start)
                          .count();
  return TranslateResultToJson(*result);
}

}  // namespace selp::service
