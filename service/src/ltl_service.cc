#include "selp/service/ltl_service.h"

#include <algorithm>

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
  if (alphabet_name && *alphabet_name != "full" && *alphabet_name != "onehot") {
    reader.Fail("alphabet", "must be \"full\" or \"onehot\"");
  }
  if (format && *format != "json" && *format != "hoa" && *format != "dot" &&
      *format != "svg") {
    reader.Fail("format", "must be \"json\", \"hoa\", \"dot\" or \"svg\"");
  }
  if (auto ok = reader.Finish(); !ok) return Unexpected(ok.error());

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
  const bool onehot = alphabet_name && *alphabet_name == "onehot";
  auto alphabet = onehot ? automata::Alphabet::OneHot(alphabet_props)
                         : automata::Alphabet::Full(alphabet_props);
  if (!alphabet) return Unexpected(alphabet.error().WithPointer("/props"));
  auto dfa = automata::BuildDfa(limits.cache, *f, *alphabet, limits.budget);
  if (!dfa) return Unexpected(dfa.error());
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
      return MakeError(ErrorCode::kInvalidArgument,
                       "automata.response_budget_exceeded",
                       "the automaton's picture exceeds the response budget "
                       "of " + std::to_string(limits.max_response_bytes) +
                           " bytes");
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
