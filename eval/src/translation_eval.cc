#include "selp/eval/translation_eval.h"

#include <chrono>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "selp/automata/buchi.h"
#include "selp/automata/equivalence.h"
#include "selp/ltl/parser.h"
#include "selp/ltl/printer.h"
#include "selp/service/ltl_service.h"
#include "selp/service/translate_service.h"
#include "selp/translate/lifting.h"

namespace selp::eval {
namespace {

using nlohmann::json;

std::string Joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    if (!out.empty()) out += ' ';
    out += w;
  }
  return out;
}

// The landmarks of a row's props: each id's words and its names.
std::vector<translate::Landmark> LandmarksOf(const json& props) {
  std::vector<translate::Landmark> out;
  for (const json& p : props) {
    const std::string id =
        p.is_string() ? p.get<std::string>() : p.value("id", std::string());
    std::vector<std::string> ids{id};
    translate::Landmark lm = translate::LandmarksFromProps(ids).front();
    if (p.is_object() && p.contains("names") && p["names"].is_array()) {
      for (const json& n : p["names"]) {
        if (!n.is_string()) continue;
        std::string phrase =
            Joined(translate::NormalizeWords(n.get<std::string>()));
        if (!phrase.empty() && std::find(lm.phrases.begin(), lm.phrases.end(),
                                         phrase) == lm.phrases.end()) {
          lm.phrases.push_back(phrase);
        }
      }
    }
    out.push_back(std::move(lm));
  }
  return out;
}

bool Equivalent(ltl::FormulaFactory& factory, const std::string& a,
                const std::string& b, voting::Semantics semantics) {
  auto fa = ltl::ParseFormula(factory, a);
  auto fb = ltl::ParseFormula(factory, b);
  if (!fa || !fb) return false;
  if (semantics == voting::Semantics::kLtl) {
    auto eq = automata::CheckLtlEquivalence(*fa, *fb);
    return eq && eq->equivalent;
  }
  auto eq = automata::CheckLtlfEquivalence(*fa, *fb);
  return eq && eq->equivalent;
}

struct Tally {
  int n{0};
  int voted{0};
  int single{0};
  int top1{0};

  json ToJson() const {
    auto pct = [&](int k) { return n == 0 ? 0.0 : 100.0 * k / n; };
    return {{"n", n},
            {"voted", pct(voted)},
            {"single", pct(single)},
            {"top1", pct(top1)}};
  }
};

}  // namespace

Result<std::vector<TranslationRow>> ReadTranslationRows(const std::string& path,
                                                        const json* names) {
  std::ifstream in(path);
  if (!in) {
    return MakeError(ErrorCode::kNotFound, "eval.no_dataset",
                     "cannot read " + path);
  }
  std::vector<TranslationRow> rows;
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto bad = [&](const std::string& why) {
      return MakeError(ErrorCode::kInvalidArgument, "eval.bad_row",
                       path + ":" + std::to_string(lineno) + ": " + why);
    };
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return bad("not a JSON object");
    if (!j.contains("utterance") || !j["utterance"].is_string() ||
        !j.contains("ltl") || !j["ltl"].is_string() || !j.contains("props") ||
        !j["props"].is_array()) {
      return bad("needs string 'utterance', string 'ltl' and array 'props'");
    }
    TranslationRow row;
    row.id = j.value("id", std::to_string(lineno));
    row.utterance = j["utterance"];
    row.ltl = j["ltl"];
    row.props = j["props"];
    for (const json& p : row.props) {
      if (!p.is_string() &&
          !(p.is_object() && p.contains("id") && p["id"].is_string())) {
        return bad("each prop is an id or an {id, names} object");
      }
    }
    row.pattern = j.value("pattern", "unknown");
    if (j.contains("weight")) {
      if (!j["weight"].is_number() || j["weight"].get<double>() <= 0 ||
          j["weight"].get<double>() > 100) {
        return bad("'weight' is a number in (0, 100]");
      }
      row.weight = j["weight"].get<double>();
    }
    if (names != nullptr && j.contains("env") && j["env"].is_string() &&
        names->contains(j["env"].get<std::string>())) {
      const json& env = (*names)[j["env"].get<std::string>()];
      for (json& p : row.props) {
        const std::string id =
            p.is_string() ? p.get<std::string>() : p["id"].get<std::string>();
        for (const json& e : env) {
          if (e.value("id", std::string()) == id && e.contains("names")) {
            p = {{"id", id}, {"names", e["names"]}};
          }
        }
      }
    }
    row.lifted_text =
        translate::Lift(row.utterance, LandmarksOf(row.props)).text;
    row.failure_class = j.value("class", FailureClassOf(row.lifted_text));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::optional<translate::TranslatorExample> ToExample(
    const TranslationRow& row) {
  translate::LiftedCommand lifted =
      translate::Lift(row.utterance, LandmarksOf(row.props));
  ltl::FormulaFactory factory;
  auto truth = ltl::ParseFormula(factory, row.ltl);
  if (!truth) return std::nullopt;
  std::vector<std::pair<std::string, std::string>> inverse;
  for (const auto& [placeholder, id] : lifted.mapping) {
    inverse.emplace_back(id, placeholder);
  }
  ltl::Formula lifted_truth = translate::Ground(factory, *truth, inverse);
  const std::vector<std::string> placeholders = lifted.placeholders();
  bool complete = true;
  ltl::ForEachNode(lifted_truth, [&](ltl::Formula n) {
    if (n.op() == ltl::Op::kAtom &&
        std::find(placeholders.begin(), placeholders.end(), n.name()) ==
            placeholders.end()) {
      complete = false;
    }
  });
  if (!complete) return std::nullopt;
  return translate::TranslatorExample{lifted.text, placeholders,
                                      ltl::ToString(lifted_truth), row.weight};
}

std::string FailureClassOf(const std::string& lifted_text) {
  std::vector<std::string> w;
  std::istringstream in(lifted_text);
  for (std::string x; in >> x;) w.push_back(x);
  auto has = [&](std::initializer_list<std::string_view> ws) {
    return std::any_of(w.begin(), w.end(), [&](const std::string& x) {
      return std::find(ws.begin(), ws.end(), x) != ws.end();
    });
  };
  int connectives = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] == "then" || w[i] == "finally" || w[i] == "afterwards" ||
        (w[i] == "after" && i + 1 < w.size() && w[i + 1] == "that")) {
      ++connectives;
    }
  }
  if (connectives >= 2) return "long_command";
  if (has({"through", "via", "past", "passing"}) ||
      (has({"from"}) && has({"to"}))) {
    return "routes";
  }
  const bool neg =
      has({"never", "not", "avoid", "avoiding", "without", "dont", "leave"});
  const bool goal = has({"go", "reach", "visit", "navigate", "head", "move"});
  if (neg && goal) return "avoidance_scope";
  if (has({"holds", "true", "happens", "occurs", "whenever"})) {
    return "general_spec";
  }
  return "mission_pattern";
}

Result<CrossTraining> TrainExcluding(
    const std::vector<TranslationRow>& train,
    const std::vector<TranslationRow>& test,
    const translate::TranslatorTrainingOptions& options) {
  std::set<std::string> held_out;
  for (const TranslationRow& r : test) held_out.insert(r.lifted_text);
  CrossTraining out;
  std::vector<translate::TranslatorExample> examples;
  for (const TranslationRow& r : train) {
    if (held_out.count(r.lifted_text) > 0) {
      ++out.dropped_overlap;
      continue;
    }
    if (auto ex = ToExample(r)) examples.push_back(std::move(*ex));
  }
  auto report = translate::TrainTranslatorScorer(examples, options);
  if (!report) return Unexpected(report.error());
  out.report = std::move(*report);
  return out;
}

json EvaluateTranslation(const std::vector<TranslationRow>& rows,
                         const TranslationEvalOptions& options) {
  service::TranslateLimits limits;
  limits.weights = options.weights;
  Tally total;
  std::map<std::string, Tally> by_pattern;
  std::map<std::string, Tally> by_class;
  double voted_ms = 0;
  int index = 0;
  json misses = json::array();
  for (const TranslationRow& row : rows) {
    ltl::FormulaFactory factory;
    // The props as given: ids, or {id, names} objects to ground names by.
    json body = {{"text", row.utterance},
                 {"props", row.props},
                 {"samples", options.samples},
                 {"seed", ++index},
                 {"semantics", service::SemanticsName(options.semantics)}};
    const auto start = std::chrono::steady_clock::now();
    auto voted = service::TranslateJson(body, limits);
    voted_ms += std::chrono::duration<double, std::milli>(
                    std::chrono::steady_clock::now() - start)
                    .count();
    body["samples"] = 1;
    auto single = service::TranslateJson(body, limits);
    body["temperature"] = 0;
    auto top1 = service::TranslateJson(body, limits);
    auto ok = [&](const Result<json>& r) {
      return r.has_value() &&
             Equivalent(factory, (*r)["formula"].get<std::string>(), row.ltl,
                        options.semantics);
    };
    const bool v = ok(voted);
    const bool s = ok(single);
    const bool t = ok(top1);
    for (Tally* tally :
         {&total, &by_pattern[row.pattern], &by_class[row.failure_class]}) {
      ++tally->n;
      tally->voted += v;
      tally->single += s;
      tally->top1 += t;
    }
    if (!v && std::ssize(misses) < options.max_misses) {
      misses.push_back({{"id", row.id},
                        {"utterance", row.utterance},
                        {"want", row.ltl},
                        {"got", voted ? (*voted)["formula"].get<std::string>()
                                      : "error: " + voted.error().reason}});
    }
  }
  json report = total.ToJson();
  report["ms_per_command"] = total.n == 0 ? 0.0 : voted_ms / total.n;
  report["samples"] = options.samples;
  report["semantics"] = service::SemanticsName(options.semantics);
  report["by_pattern"] = json::object();
  for (const auto& [k, t] : by_pattern) report["by_pattern"][k] = t.ToJson();
  report["by_class"] = json::object();
  for (const auto& [k, t] : by_class) report["by_class"][k] = t.ToJson();
  report["misses"] = std::move(misses);
  return report;
}

std::string TranslationReportText(const json& report) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1);
  auto line = [&](const std::string& name, const json& t) {
    out << "  " << std::left << std::setw(34) << name << std::right
        << std::setw(6) << t["n"].get<int>() << std::setw(9)
        << t["voted"].get<double>() << std::setw(9) << t["single"].get<double>()
        << std::setw(9) << t["top1"].get<double>() << "\n";
  };
  out << "  " << std::left << std::setw(34) << "" << std::right << std::setw(6)
      << "n" << std::setw(9) << "voted%" << std::setw(9) << "single%"
      << std::setw(9) << "top1%"
      << "\n";
  line("all", report);
  out << " by pattern\n";
  for (const auto& [k, t] : report["by_pattern"].items()) line(k, t);
  out << " by failure class\n";
  for (const auto& [k, t] : report["by_class"].items()) line(k, t);
  out << std::setprecision(3) << " time per command ("
      << report["samples"].get<int>()
      << " samples + vote): " << report["ms_per_command"].get<double>()
      << " ms\n";
  return out.str();
}

}  // namespace selp::eval
