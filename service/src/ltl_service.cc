#include "selp/service/ltl_service.h"

#include <algorithm>
#include <chrono>

#include "selp/automata/buchi.h"
#include "selp/automata/equivalence.h"
#include "selp/automata/export.h"
#include "selp/automata/ltlf_to_dfa.h"
#include "selp/common/json_request.h"
#include "selp/ltl/printer.h"
#include "selp/voting/equivalence_vote.h"

namespace selp::service {
namespace {

using nlohmann::json;

// Parses the formula found at `pointer`, locating errors there.
Result<ltl::Formula> ParseAt(ltl::FormulaFactory& factory,
                             const std::string& text,
                             const std::string& pointer,
                             const ltl::ParseOptions& options) {
  auto f = ltl::ParseFormula(factory, text, options);
  if (!f) return Unexpected(f.error().WithPointer(pointer));
  return f;
}

Result<ltl::Syntax> SyntaxFrom(const std::optional<std::string>& name) {
  if (!name || *name == "auto") return ltl::Syntax::kAuto;
  if (*name == "infix") return ltl::Syntax::kInfix;
  if (*name == "prefix") return ltl::Syntax::kPrefix;
  return MakeError(ErrorCode::kInvalidArgument, "request.invalid_field",
                   "/syntax must be \"auto\", \"infix\" or \"prefix\"",
                   {Violation{"/syntax", "unknown syntax", std::nullopt}});
}

// `format: "stats"`: the sizes only (automata::AutomatonStats), and the
// time taken to get the automaton (a cache hit is quick).
json StatsJson(const automata::AutomatonStats& stats, double build_ms) {
  auto optional = [](const std::optional<std::uint64_t>& n) {
    return n ? json(*n) : json(nullptr);
  };
  return json{{"states", stats.states},
              {"edges", stats.edges},
              {"transitions", optional(stats.transitions)},
              {"accepting", stats.accepting},
              {"acceptance_sets", stats.acceptance_sets},
              {"props", stats.props},
              {"letters", optional(stats.letters)},
              {"build_ms", build_ms}};
}

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now() - start)
      .count();
}

// semantics "ltl": the generalised Büchi automaton of `f` over the sorted
// `props`, in `format` (json, hoa, dot or stats).
Result<json> BuchiAnswer(ltl::Formula f, std::vector<std::string> props,
                         const std::string& format, const LtlLimits& limits) {
  std::sort(props.begin(), props.end());
  props.erase(std::unique(props.begin(), props.end()), props.end());
  const auto start = std::chrono::steady_clock::now();
  auto built = automata::LtlToBuchi(f, limits.budget);
  if (!built) return Unexpected(built.error());
  auto automaton = automata::WithProps(*built, props);
  if (!automaton) return Unexpected(automaton.error().WithPointer("/props"));
  const double build_ms = MsSince(start);
  const std::string printed = ltl::ToString(f);
  if (format == "stats") {
    return json{{"formula", printed},
                {"semantics", "ltl"},
                {"props", automaton->props()},
                {"alphabet", "full"},
                {"stats", StatsJson(automata::Stats(*automaton), build_ms)}};
  }
  automata::ExportLimits export_limits{limits.max_response_bytes,
                                       limits.budget.stop};
  auto json_text = automata::BuchiToJson(*automaton, export_limits);
  if (!json_text) return Unexpected(json_text.error());
  export_limits.max_bytes -=
      std::min(export_limits.max_bytes, json_text->size());
  json out = json::parse(*json_text);
  json_text->clear();
  out["formula"] = printed;
  out["semantics"] = "ltl";
  if (format == "hoa" || format == "dot") {
    auto graph = format == "hoa"
                     ? automata::BuchiToHoa(*automaton, printed, export_limits)
                     : automata::BuchiToDot(*automaton, printed, export_limits);
    if (!graph) return Unexpected(graph.error());
    out[format] = std::move(*graph);
  }
  return out;
}

json TraceJson(const automata::Trace& trace) {
  json steps = json::array();
  for (const auto& step : trace) steps.push_back(step);
  return steps;
}

}  // namespace

Result<voting::Semantics> SemanticsFrom(
    const std::optional<std::string>& name) {
  if (!name) return voting::Semantics::kLtlf;
  auto s = voting::ParseSemantics(*name);
  if (!s) return Unexpected(s.error().WithPointer("/semantics"));
  return s;
}

std::string SemanticsName(voting::Semantics semantics) {
  return semantics == voting::Semantics::kLtl ? "ltl" : "ltlf";
}

Result<json> LtlParse(const json& body, const LtlLimits& limits) {
  ObjectReader reader(body);
  auto text = reader.String("formula", true);
  auto syntax_name = reader.String("syntax", false);
  if (auto ok = reader.Finish(); !ok) return Unexpected(ok.error());
  auto syntax = SyntaxFrom(syntax_name);
  if (!syntax) return Unexpected(syntax.error());
  ltl::ParseOptions options = limits.parse;
  options.syntax = *syntax;
  ltl::FormulaFactory factory;
  auto f = ParseAt(factory, *text, "/formula", options);
  if (!f) return Unexpected(f.error());
  return json{{"formula", ltl::ToString(*f)}, {"props", ltl::Propositions(*f)}};
}

Result<json> LtlEquivalent(const json& body, const LtlLimits& limits) {
  ObjectReader reader(body);
  auto a_text = reader.String("a", true);
  auto b_text = reader.String("b", true);
  auto semantics_name = reader.String("semantics", false);
  if (auto ok = reader.Finish(); !ok) return Unexpected(ok.error());
  auto semantics = SemanticsFrom(semantics_name);
  if (!semantics) return Unexpected(semantics.error());
  ltl::FormulaFactory factory;
  auto a = ParseAt(factory, *a_text, "/a", limits.parse);
  if (!a) return Unexpected(a.error());
  auto b = ParseAt(factory, *b_text, "/b", limits.parse);
  if (!b) return Unexpected(b.error());
  if (*semantics == voting::Semantics::kLtl) {
    // Infinite traces: the witness is a lasso, prefix then cycle forever.
    auto result = automata::CheckLtlEquivalence(*a, *b, limits.budget);
    if (!result) return Unexpected(result.error());
    json witness = nullptr;
    if (result->witness) {
      witness = {{"prefix", TraceJson(result->witness->prefix)},
                 {"cycle", TraceJson(result->witness->cycle)}};
    }
    return json{{"equivalent", result->equivalent},
                {"witness", std::move(witness)},
                {"semantics", "ltl"}};
  }
  auto result = automata::CheckLtlfEquivalence(*a, *b, limits.budget);
  if (!result) return Unexpected(result.error());
  return json{{"equivalent", result->equivalent},
              {"witness",
               result->witness ? TraceJson(*result->witness) : json(nullptr)},
              {"semantics", "ltlf"}};
}

Result<json> LtlAutomaton(const json& body, const LtlLimits& limits) {
  ObjectReader reader(body);
  auto text = reader.String("formula", true);
  auto props = reader.StringArray("props", false);
  auto alphabet_name = reader.String("alphabet", false);
  auto format = reader.String("format", false);
  auto semantics_name = reader.String("semantics", false);
  if (alphabet_name && *alphabet_name != "full" && *alphabet_name != "onehot") {
    reader.Fail("alphabet", "must be \"full\" or \"onehot\"");
  }
  if (format && *format != "json" && *format != "hoa" && *format != "dot" &&
      *format != "svg" && *format != "stats") {
    reader.Fail("format",
                "must be \"json\", \"hoa\", \"dot\", \"svg\" or \"stats\"");
  }
  if (auto ok = reader.Finish(); !ok) return Unexpected(ok.error());
  auto semantics = SemanticsFrom(semantics_name);
  if (!semantics) return Unexpected(semantics.error());
  const bool infinite = *semantics == voting::Semantics::kLtl;
  if (infinite && alphabet_name && *alphabet_name == "onehot") {
    return MakeError(ErrorCode::kInvalidArgument, "request.invalid_field",
                     "semantics \"ltl\" builds a Büchi automaton over the "
                     "full alphabet only (for one-hot words, conjoin the "
                     "one-hot constraint to the formula)",
                     {Violation{"/alphabet",
                                "must be \"full\" with semantics "
                                "\"ltl\"",
                                std::nullopt}});
  }
  if (infinite && format && *format == "svg") {
    return MakeError(
        ErrorCode::kInvalidArgument, "request.invalid_field",
        "format \"svg\" draws DFAs only; with semantics \"ltl\" "
        "ask for \"json\", \"hoa\", \"dot\" or \"stats\"",
        {Violation{"/format", "no svg with semantics \"ltl\"", std::nullopt}});
  }

  ltl::FormulaFactory factory;
  auto f = ParseAt(factory, *text, "/formula", limits.parse);
  if (!f) return Unexpected(f.error());
  const std::vector<std::string> mentioned = ltl::Propositions(*f);
  std::vector<std::string> alphabet_props = props ? *props : mentioned;
  for (const std::string& p : mentioned) {
    if (std::find(alphabet_props.begin(), alphabet_props.end(), p) ==
        alphabet_props.end()) {
      return MakeError(
          ErrorCode::kInvalidArgument, "automata.unknown_proposition",
          "the formula mentions '" + p + "', which is not among /props",
          {Violation{"/formula", "unknown proposition '" + p + "'",
                     std::nullopt}});
    }
  }
  if (infinite) {
    return BuchiAnswer(*f, std::move(alphabet_props), format.value_or("json"),
                       limits);
  }
  const bool onehot = alphabet_name && *alphabet_name == "onehot";
  auto alphabet = onehot ? automata::Alphabet::OneHot(alphabet_props)
                         : automata::Alphabet::Full(alphabet_props);
  if (!alphabet) return Unexpected(alphabet.error().WithPointer("/props"));
  const auto start = std::chrono::steady_clock::now();
  auto dfa = automata::BuildDfa(limits.cache, *f, *alphabet, limits.budget);
  if (!dfa) return Unexpected(dfa.error());
  if (format && *format == "stats") {
    return json{{"formula", ltl::ToString(*f)},
                {"semantics", "ltlf"},
                {"props", (*dfa)->alphabet().props()},
                {"alphabet", std::string((*dfa)->alphabet().kind_name())},
                {"stats", StatsJson(automata::Stats(**dfa), MsSince(start))}};
  }
  // The answer is bounded in bytes and by the deadline while it is written.
  automata::ExportLimits export_limits{limits.max_response_bytes,
                                       limits.budget.stop};
  auto json_text = automata::ToJson(**dfa, export_limits);
  if (!json_text) return Unexpected(json_text.error());
  export_limits.max_bytes -=
      std::min(export_limits.max_bytes, json_text->size());
  json out = json::parse(*json_text);
  json_text->clear();
  const std::string printed = ltl::ToString(*f);
  out["formula"] = printed;
  out["semantics"] = "ltlf";
  if (format && (*format == "hoa" || *format == "dot")) {
    auto graph = *format == "hoa"
                     ? automata::ToHoa(**dfa, printed, export_limits)
                     : automata::ToDot(**dfa, printed, export_limits);
    if (!graph) return Unexpected(graph.error());
    out[*format] = std::move(*graph);
  }
  if (format && *format == "svg") {
    auto svg = draw::AutomatonSvg(**dfa, printed, limits.draw);
    if (!svg) return Unexpected(svg.error().WithPointer("/format"));
    if (svg->size() > export_limits.max_bytes) {
      return MakeError(
          ErrorCode::kInvalidArgument, "automata.response_budget_exceeded",
          "the automaton's picture exceeds the response budget "
          "of " +
              std::to_string(limits.max_response_bytes) + " bytes");
    }
    out["svg"] = std::move(*svg);
  }
  return out;
}

Result<json> LtlVote(const json& body, const LtlLimits& limits) {
  ObjectReader reader(body);
  auto candidates = reader.StringArray("candidates", true);
  auto semantics_name = reader.String("semantics", false);
  if (candidates && candidates->size() > limits.max_candidates) {
    reader.Fail("candidates", "at most " +
                                  std::to_string(limits.max_candidates) +
                                  " candidates are accepted");
  }
  if (auto ok = reader.Finish(); !ok) return Unexpected(ok.error());
  auto semantics = SemanticsFrom(semantics_name);
  if (!semantics) return Unexpected(semantics.error());
  ltl::FormulaFactory factory;
  voting::VoteOptions options;
  options.semantics = *semantics;
  options.parse = limits.parse;
  options.budget = limits.budget;
  auto vote = voting::EquivalenceVote(factory, *candidates, options);
  if (!vote) return Unexpected(vote.error());
  json votes = json::array();
  for (const voting::VoteGroup& g : vote->votes) {
    votes.push_back({{"formula", g.formula},
                     {"count", g.count},
                     {"members", g.members},
                     {"indices", g.indices}});
  }
  json rejected = json::array();
  for (const voting::RejectedCandidate& r : vote->syntax_errors) {
    json entry = {{"index", r.index},
                  {"candidate", r.candidate},
                  {"reason", r.error.reason},
                  {"detail", r.error.message}};
    if (!r.error.violations.empty() && r.error.violations.front().span) {
      entry["position"] = r.error.violations.front().span->begin;
    }
    rejected.push_back(std::move(entry));
  }
  return json{{"formula", vote->votes.front().formula},
              {"votes", std::move(votes)},
              {"confidence", vote->confidence},
              {"syntax_errors", std::move(rejected)},
              {"semantics", SemanticsName(*semantics)}};
}

}  // namespace selp::service
