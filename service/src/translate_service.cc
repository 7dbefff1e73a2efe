#include "selp/service/translate_service.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>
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

}  // namespace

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
  const std::size_t n_samples =
      static_cast<std::size_t>(samples.value_or(kDefaultSamples));
  const std::size_t n_paraphrases =
      static_cast<std::size_t>(paraphrases.value_or(1));
  if (n_samples * n_paraphrases > limits.max_samples) {
    reader.Fail("samples", "samples x paraphrases must be at most " +
                               std::to_string(limits.max_samples));
  }
  if (auto ok = reader.Finish(); !ok) return Unexpected(ok.error());
  // The embedded translator, or a model backend that can sample text.
  const std::string backend_name = backend.value_or("embedded");
  std::shared_ptr<plan::ModelBackend> model;
  if (backend_name != "embedded") {
    if (backends == nullptr) {
      return MakeError(
          ErrorCode::kInvalidArgument, "backend.unknown",
          "unknown backend \"" + backend_name + "\"; available: \"embedded\"",
          {Violation{"/backend", "unknown backend", std::nullopt}});
    }
    auto found = backends->Find(backend_name);
    if (!found) return Unexpected(found.error());
    model = *found;
    // Checked here, where the request's name for the backend is known (the
    // backend only knows its kind, e.g. "embedded" for embedded_untrained).
    if (!model->capabilities().sample) {
      return MakeError(
          ErrorCode::kInvalidArgument, "backend.unsupported",
          "backend '" + backend_name +
              "' cannot sample text, so it cannot translate",
          {Violation{"/backend", "cannot sample text", std::nullopt}});
    }
  }
  auto semantics_or = SemanticsFrom(semantics_name);
  if (!semantics_or) return Unexpected(semantics_or.error());
  const voting::Semantics semantics = *semantics_or;

  std::vector<translate::Landmark> landmarks;
  if (env_json != nullptr) {
    auto env = domain::ParseEnvironment(*env_json, "/env");
    if (!env) return Unexpected(env.error());
    landmarks = translate::LandmarksFromEnvironment(*env);
  } else {
    auto from_props = LandmarksFromProps(*props);
    if (!from_props) return Unexpected(from_props.error());
    landmarks = std::move(*from_props);
  }

  auto lifted_or = translate::LiftGrounded(*text, landmarks);
  if (!lifted_or) return Unexpected(lifted_or.error());
  const translate::LiftedCommand& lifted = *lifted_or;
  std::vector<std::string> placeholders = lifted.placeholders();

  const double temp = temperature.value_or(kDefaultTemperature);
  const auto base_seed = static_cast<std::uint64_t>(seed.value_or(0));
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
  json votes = json::array();
  for (const voting::VoteGroup& g : vote->votes) {
    json members = json::array();
    for (const std::string& m : g.members) {
      auto gm = ground(m);
      if (!gm) return Unexpected(gm.error());
      members.push_back(*gm);
    }
    auto gf = ground(g.formula);
    if (!gf) return Unexpected(gf.error());
    votes.push_back(
        {{"formula", *gf}, {"count", g.count}, {"members", members}});
  }
  json candidates = json::array();
  for (const std::string& d : drawn) {
    auto gd = ground(d);  // model samples may not parse: kept as written
    candidates.push_back(gd ? *gd : d);
  }
  json nbest_json = json::array();
  for (const translate::Candidate& c : nbest) {
    auto gc = ground(c.formula);
    if (!gc) return Unexpected(gc.error());
    nbest_json.push_back(
        {{"formula", *gc}, {"score", c.score}, {"pattern", c.pattern}});
  }
  json rejected = json::array();
  for (const voting::RejectedCandidate& r : rejected_samples) {
    rejected.push_back({{"index", r.index},
                        {"candidate", r.candidate},
                        {"reason", r.error.reason},
                        {"detail", r.error.message}});
  }
  json mapping_json = json::object();
  for (const auto& [placeholder, id] : mapping) mapping_json[placeholder] = id;
  const double ms = std::chrono::duration<double, std::milli>(
                        std::chrono::steady_clock::now() - start)
                        .count();
  json answer{{"formula", votes.front()["formula"]},
              {"lifted",
               {{"text", lifted.text},
                {"formula", ltl::ToString(vote->votes.front().representative)},
                {"mapping", std::move(mapping_json)}}},
              {"groundings", GroundingsJson(lifted.groundings)},
              {"votes", std::move(votes)},
              {"confidence", vote->confidence},
              {"candidates", std::move(candidates)},
              {"nbest", std::move(nbest_json)},
              {"paraphrases", std::move(texts)},
              {"syntax_errors", std::move(rejected)},
              {"semantics", SemanticsName(semantics)},
              {"backend", backend_name},
              {"model_calls", model_calls},
              {"timing_ms", ms}};
  if (!explanation.empty()) answer["explanation"] = std::move(explanation);
  return answer;
}

}  // namespace selp::service
