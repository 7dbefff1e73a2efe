#include "selp/eval/dataset.h"

#include <cstdio>
#include <istream>
#include <set>

#include "selp/common/json_request.h"
#include "selp/ltl/parser.h"
#include "selp/plan/planning_problem.h"

namespace selp::eval {
namespace {

using nlohmann::json;

// The members of a /plan request (schemas/plan.request.schema.json).
const std::set<std::string>& PlanFields() {
  static const std::set<std::string> fields = {
      "env",          "task",      "constraints", "formula",
      "main_formula", "seed",      "temperature", "planner",
      "backend",      "max_steps", "mask_mode"};
  return fields;
}

// Per-task seed: a function of the dataset seed and the task's index in
// the generator stream, so that rows are independent of each other.
std::uint64_t TaskSeed(std::uint64_t seed, int index) {
  std::uint64_t h = (seed + 1) * 0x9e3779b97f4a7c15ULL + index;
  h ^= h >> 29;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 32;
  return h & 0x7fffffffULL;
}

Result<bool> Satisfiable(const plan::GeneratedTask& task) {
  ltl::FormulaFactory factory;
  auto formula = ltl::ParseFormula(factory, task.formula);
  if (!formula) return Unexpected(formula.error());
  auto problem = plan::PlanningProblem::Create(task.env, *formula, {});
  if (!problem) return Unexpected(problem.error());
  return (*problem)->LiveGivenDomain((*problem)->automaton().initial(),
                                     (*problem)->InitialDomainState());
}

json RowOf(const plan::GeneratedTask& task, std::uint64_t seed) {
  json constraints = json::array();
  json truth = json::array();
  for (const plan::GeneratedConstraint& c : task.constraints) {
    constraints.push_back(c.text);
    truth.push_back({{"pattern", c.pattern},
                     {"formula", c.formula},
                     {"text", c.text},
                     {"phrasing", c.phrasing}});
  }
  return json{
      {"id", task.id},
      {"layout_id", task.layout_id},
      {"domain", std::string(domain::DomainName(task.env.kind))},
      {"num_constraints", task.constraints.size()},
      {"env", domain::EnvironmentToJson(task.env)},
      {"task", task.main_text},
      {"constraints", std::move(constraints)},
      {"formula", task.formula},
      {"main_formula", task.main_formula},
      {"seed", seed},
      {"ground_truth",
       {{"task", task.main_formula},
        {"task_phrasing", task.main_phrasing},
        {"goals", task.goals},
        {"constraints", std::move(truth)}}},
  };
}

Error RowError(const std::string& name, int line, const std::string& what) {
  return MakeError(ErrorCode::kInvalidArgument, "eval.dataset_invalid",
                   name + ":" + std::to_string(line) + ": " + what)
      .value();
}

}  // namespace

Result<void> DatasetOptions::Validate() const {
  auto fail = [](const std::string& what) {
    return MakeError(ErrorCode::kInvalidArgument, "eval.invalid_option", what);
  };
  if (tasks < 1) return fail("--tasks must be at least 1");
  if (layouts < 1) return fail("--layouts must be at least 1");
  if (min_constraints < 1 || max_constraints < min_constraints ||
      max_constraints > 10) {
    return fail("constraint counts must satisfy 1 <= min <= max <= 10");
  }
  return {};
}

Result<std::vector<json>> GenerateDataset(const DatasetOptions& options) {
  if (auto ok = options.Validate(); !ok) return Unexpected(ok.error());
  plan::TaskOptions task_options;
  task_options.domain = options.domain;
  task_options.split = options.split;
  task_options.seed = options.seed;
  task_options.layouts = options.layouts;
  task_options.min_constraints = options.min_constraints;
  task_options.max_constraints = options.max_constraints;
  std::vector<json> rows;
  // Unsatisfiable tasks are rare; the bound only stops a pathological
  // option set from looping forever.
  const int max_index = 100 * options.tasks + 1000;
  for (int i = 0; static_cast<int>(rows.size()) < options.tasks; ++i) {
    if (i >= max_index) {
      return MakeError(
          ErrorCode::kFailedPrecondition, "eval.too_few_satisfiable",
          "the generator found only " + std::to_string(rows.size()) +
              " satisfiable tasks in " + std::to_string(max_index) +
              " attempts");
    }
    const plan::GeneratedTask task = plan::GenerateTask(task_options, i);
    auto ok = Satisfiable(task);
    if (!ok) return Unexpected(ok.error());
    if (*ok) rows.push_back(RowOf(task, TaskSeed(options.seed, i)));
  }
  return rows;
}

Result<std::vector<DatasetRow>> ReadDataset(std::istream& in,
                                            const std::string& name,
                                            bool need_text) {
  std::vector<DatasetRow> rows;
  std::set<std::string> ids;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto parsed = ParseJsonBody(text);
    if (!parsed) {
      return Unexpected(RowError(name, line, parsed.error().message));
    }
    const json& j = *parsed;
    if (!j.is_object())
      return Unexpected(RowError(name, line, "not an object"));
    DatasetRow row;
    row.index = static_cast<int>(rows.size());
    row.line = line;
    row.raw = j;
    auto string_of = [&](const char* key, bool required,
                         std::string* out) -> Result<void> {
      auto it = j.find(key);
      if (it == j.end()) {
        if (!required) return {};
        return Unexpected(
            RowError(name, line, std::string("missing \"") + key + "\""));
      }
      if (!it->is_string()) {
        return Unexpected(RowError(
            name, line, std::string("\"") + key + "\" must be a string"));
      }
      *out = it->get<std::string>();
      return {};
    };
    if (auto ok = string_of("id", true, &row.id); !ok)
      return Unexpected(ok.error());
    if (!ids.insert(row.id).second) {
      return Unexpected(
          RowError(name, line, "duplicate id \"" + row.id + "\""));
    }
    if (auto ok = string_of("formula", true, &row.formula); !ok) {
      return Unexpected(ok.error());
    }
    row.main_formula = row.formula;
    if (auto ok = string_of("main_formula", false, &row.main_formula); !ok) {
      return Unexpected(ok.error());
    }
    if (auto ok = string_of("task", need_text, &row.task); !ok) {
      return Unexpected(ok.error());
    }
    auto env = j.find("env");
    if (env == j.end() || !env->is_object()) {
      return Unexpected(RowError(name, line, "\"env\" must be an object"));
    }
    row.env = *env;
    if (auto seed = j.find("seed"); seed != j.end()) {
      if (!seed->is_number_unsigned()) {
        return Unexpected(
            RowError(name, line, "\"seed\" must be a non-negative integer"));
      }
      row.seed = seed->get<std::uint64_t>();
    }
    if (auto c = j.find("constraints"); c != j.end()) {
      if (!c->is_array()) {
        return Unexpected(
            RowError(name, line, "\"constraints\" must be an array"));
      }
      for (const json& t : *c) {
        if (!t.is_string()) {
          return Unexpected(
              RowError(name, line, "\"constraints\" must hold strings"));
        }
        row.constraints.push_back(t.get<std::string>());
      }
    } else if (need_text) {
      return Unexpected(RowError(name, line, "missing \"constraints\""));
    }
    auto truth = j.find("ground_truth");
    if (truth != j.end()) {
      if (!truth->is_object()) {
        return Unexpected(
            RowError(name, line, "\"ground_truth\" must be an object"));
      }
      auto tc = truth->find("constraints");
      if (tc != truth->end()) {
        if (!tc->is_array()) {
          return Unexpected(RowError(
              name, line, "\"ground_truth.constraints\" must be an array"));
        }
        for (const json& c : *tc) {
          if (!c.is_object() || !c.contains("formula") ||
              !c["formula"].is_string()) {
            return Unexpected(RowError(
                name, line,
                "each ground_truth constraint needs a \"formula\" string"));
          }
          TruthConstraint t;
          t.formula = c["formula"].get<std::string>();
          if (c.contains("pattern") && c["pattern"].is_string()) {
            t.pattern = c["pattern"].get<std::string>();
          }
          if (c.contains("text") && c["text"].is_string()) {
            t.text = c["text"].get<std::string>();
          }
          row.truth.push_back(std::move(t));
        }
      }
    }
    if (need_text && row.truth.size() != row.constraints.size()) {
      return Unexpected(RowError(
          name, line,
          "\"ground_truth.constraints\" must have one entry per constraint"));
    }
    row.num_constraints = static_cast<int>(
        row.truth.empty() ? row.constraints.size() : row.truth.size());
    if (auto n = j.find("num_constraints"); n != j.end()) {
      if (!n->is_number_integer() || n->get<int>() < 0) {
        return Unexpected(RowError(
            name, line, "\"num_constraints\" must be a non-negative integer"));
      }
      row.num_constraints = n->get<int>();
    }
    rows.push_back(std::move(row));
  }
  if (in.bad()) {
    return MakeError(ErrorCode::kInvalidArgument, "eval.dataset_invalid",
                     name + ": read error");
  }
  if (rows.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "eval.dataset_invalid",
                     name + ": no rows");
  }
  return rows;
}

json DatasetInfo(const std::vector<DatasetRow>& rows) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a
  auto mix = [&h](const std::string& s) {
    for (char c : s) {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001b3ULL;
    }
    h ^= 0xff;
    h *= 0x100000001b3ULL;
  };
  for (const DatasetRow& row : rows) {
    mix(row.id);
    mix(row.formula);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return {{"rows", rows.size()}, {"fingerprint", hex}};
}

json PlanRequestOf(const json& row) {
  json out = json::object();
  for (const auto& [key, value] : row.items()) {
    if (PlanFields().count(key) > 0) out[key] = value;
  }
  return out;
}

}  // namespace selp::eval
