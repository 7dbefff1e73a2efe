#include "selp/service/translate_service.h"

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

}  // namespace

Result<json> TranslateJson(const json& body, const TranslateLimits& limits) {
  const auto start = std::chrono::steady_clock::now();
  ObjectReader reader(body);
  auto text = reader.String("text", true);
  const json* env_json = reader.Raw("env", false);
  auto props = reader.StringArray("props", false);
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
  if (env_json != nullptr && props) {
    reader.Fail("props", "give either env or props, not both");
  }
  if (env_json == nullptr && !props) {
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
  if (backend && *backend != "embedded") {
    return MakeError(
        ErrorCode::kInvalidArgument, "backend.unknown",
        "unknown backend \"" + *backend + "\"; available: \"embedded\"",
        {Violation{"/backend", "unknown backend", std::nullopt}});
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
    for (std::size_t i = 0; i < props->size(); ++i) {
      if (!domain::IsValidId((*props)[i])) {
        return MakeError(
            ErrorCode::kInvalidArgument, "request.invalid_field",
            "/props/" + std::to_string(i) + " is not a proposition id",
            {Violation{"/props/" + std::to_string(i),
                       "must match [a-z_][a-z0-9_]*", std::nullopt}});
      }
    }
    landmarks = translate::LandmarksFromProps(*props);
  }

  translate::LiftedCommand lifted = translate::Lift(*text, landmarks);
  std::vector<std::string> placeholders = lifted.placeholders();
  auto nbest = translate::TranslateLifted(lifted.text, placeholders);
  if (!nbest) return Unexpected(nbest.error());

  const double temp = temperature.value_or(kDefaultTemperature);
  const auto base_seed = static_cast<std::uint64_t>(seed.value_or(0));
  std::vector<std::string> drawn;
  drawn.reserve(n_samples * n_paraphrases);
  for (std::size_t k = 0; k < n_paraphrases; ++k) {
    for (std::size_t i : translate::SampleCandidates(
             *nbest, n_samples, temp, base_seed + 0x9e3779b97f4a7c15ULL * k)) {
      drawn.push_back((*nbest)[i].formula);
    }
  }

  ltl::FormulaFactory factory;
  voting::VoteOptions options;
  options.semantics = semantics;
  options.parse = limits.ltl.parse;
  options.budget = limits.ltl.budget;
  auto vote = voting::EquivalenceVote(factory, drawn, options);
  if (!vote) return Unexpected(vote.error());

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
    auto gd = ground(d);
    if (!gd) return Unexpected(gd.error());
    candidates.push_back(*gd);
  }
  json nbest_json = json::array();
  for (const translate::Candidate& c : *nbest) {
    auto gc = ground(c.formula);
    if (!gc) return Unexpected(gc.error());
    nbest_json.push_back(
        {{"formula", *gc}, {"score", c.score}, {"pattern", c.pattern}});
  }
  json rejected = json::array();
  for (const voting::RejectedCandidate& r : vote->syntax_errors) {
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
  return json{{"formula", votes.front()["formula"]},
              {"lifted",
               {{"text", lifted.text},
                {"formula", ltl::ToString(vote->votes.front().representative)},
                {"mapping", std::move(mapping_json)}}},
              {"votes", std::move(votes)},
              {"confidence", vote->confidence},
              {"candidates", std::move(candidates)},
              {"nbest", std::move(nbest_json)},
              {"syntax_errors", std::move(rejected)},
              {"semantics", "ltlf"},
              {"backend", "embedded"},
              {"timing_ms", ms}};
}

}  // namespace selp::service
