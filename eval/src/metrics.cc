#include "selp/eval/metrics.h"

#include <map>
#include <set>

namespace selp::eval {
namespace {

using nlohmann::json;

// Running sums of one group of tasks.
struct Tally {
  int tasks{0}, safe{0}, complete{0}, errors{0}, sim_failures{0};
  int et_count{0}, pt_count{0};
  double et_sum{0}, pt_sum{0};
  // Translation: whole specifications and single commands.
  int specs{0}, specs_correct{0}, specs_correct_single{0};
  int specs_in_domain{0};
  int commands{0}, commands_correct{0}, commands_correct_single{0};
  int commands_in_domain{0};

  void Add(const json& result) {
    ++tasks;
    const bool ok = result.value("ok", false);
    if (!ok) ++errors;
    const bool is_safe = result.value("safe", false);
    safe += is_safe;
    complete += result.value("complete", false);
    if (auto ms = result.find("planning_ms");
        ms != result.end() && ms->is_number()) {
      pt_sum += ms->get<double>();
      ++pt_count;
    }
    if (is_safe) {
      const bool sim_ok = result.value("sim_success", false);
      auto et = result.find("execution_steps");
      if (sim_ok && et != result.end() && et->is_number()) {
        et_sum += et->get<double>();
        ++et_count;
      } else {
        ++sim_failures;
      }
    }
  }

  void AddTranslation(const json& t) {
    ++specs;
    specs_correct += t.value("correct", false);
    specs_correct_single += t.value("correct_single", false);
    specs_in_domain += t.value("correct_in_domain", false);
    for (const json& c : t["commands"]) {
      ++commands;
      commands_correct += c.value("correct", false);
      commands_correct_single += c.value("correct_single", false);
      commands_in_domain += c.value("correct_in_domain", false);
    }
  }
};

json Percent(int part, int whole) {
  if (whole == 0) return nullptr;
  return 100.0 * part / whole;
}

json Mean(double sum, int count) {
  if (count == 0) return nullptr;
  return sum / count;
}

json TranslationJson(const Tally& t) {
  return {{"tasks", t.specs},
          {"accuracy", Percent(t.specs_correct, t.specs)},
          {"accuracy_no_voting", Percent(t.specs_correct_single, t.specs)},
          {"accuracy_in_domain", Percent(t.specs_in_domain, t.specs)},
          {"commands", t.commands},
          {"command_accuracy", Percent(t.commands_correct, t.commands)},
          {"command_accuracy_no_voting",
           Percent(t.commands_correct_single, t.commands)},
          {"command_accuracy_in_domain",
           Percent(t.commands_in_domain, t.commands)}};
}

json MetricsJson(const Tally& t, bool with_translation) {
  json out = {{"tasks", t.tasks},
              {"errors", t.errors},
              {"safe", t.safe},
              {"complete", t.complete},
              {"sf", Percent(t.safe, t.tasks)},
              {"cp", Percent(t.complete, t.tasks)},
              {"et", Mean(t.et_sum, t.et_count)},
              {"pt", Mean(t.pt_sum, t.pt_count)},
              {"sim_failures", t.sim_failures}};
  out["translation"] = with_translation ? TranslationJson(t) : json(nullptr);
  return out;
}

tl::unexpected<Error> Mismatch(const std::string& what) {
  return MakeError(ErrorCode::kInvalidArgument, "eval.merge_mismatch", what);
}

}  // namespace

json VariantJson(const Variant& v) {
  return {{"label", v.label},
          {"planner", v.planner},
          {"backend", v.backend},
          {"mask_mode", v.mask_mode}};
}

json Summarise(const json& tasks, const json& variant,
               const std::string& source) {
  const std::string label = variant.value("label", "");
  const bool text = source == "text";
  Tally all;
  std::map<int, Tally> by_n;
  // Command accuracy by pattern ("task" for the main task).
  struct PatternTally {
    int commands{0}, correct{0}, single{0}, in_domain{0};
  };
  std::map<std::string, PatternTally> by_pattern;
  for (const json& task : tasks) {
    const int n = task.value("num_constraints", 0);
    const json& results = task["results"];
    auto it = results.find(label);
    if (it == results.end()) continue;
    all.Add(*it);
    by_n[n].Add(*it);
    if (text && task.contains("translation")) {
      const json& t = task["translation"];
      all.AddTranslation(t);
      by_n[n].AddTranslation(t);
      for (const json& c : t["commands"]) {
        const std::string key =
            c.value("kind", "") == "task" ? "task" : c.value("pattern", "");
        PatternTally& p = by_pattern[key];
        ++p.commands;
        p.correct += c.value("correct", false);
        p.single += c.value("correct_single", false);
        p.in_domain += c.value("correct_in_domain", false);
      }
    }
  }
  json out = MetricsJson(all, text);
  out["planner"] = label;
  out["planner_kind"] = variant.value("planner", "");
  out["backend"] = variant.value("backend", "");
  out["mask_mode"] = variant.value("mask_mode", "");
  out["from"] = source;
  json by = json::object();
  for (const auto& [n, t] : by_n) by[std::to_string(n)] = MetricsJson(t, text);
  out["by_constraints"] = std::move(by);
  if (text) {
    json patterns = json::object();
    for (const auto& [p, v] : by_pattern) {
      patterns[p] = {{"commands", v.commands},
                     {"accuracy", Percent(v.correct, v.commands)},
                     {"accuracy_no_voting", Percent(v.single, v.commands)},
                     {"accuracy_in_domain", Percent(v.in_domain, v.commands)}};
    }
    out["translation"]["by_pattern"] = std::move(patterns);
  }
  return out;
}

json MakeReport(const json& tasks, const RunOptions& options,
                const json& dataset) {
  json variants = json::array();
  for (const Variant& v : options.variants) {
    json vj = VariantJson(v);
    if (vj["backend"] == "") vj["backend"] = options.backend;
    variants.push_back(std::move(vj));
  }
  const std::string source(SourceName(options.source));
  json summaries = json::array();
  for (const json& v : variants)
    summaries.push_back(Summarise(tasks, v, source));
  return {{"version", 1},
          {"from", source},
          {"dataset", dataset},
          {"shard",
           {{"index", options.shard_index}, {"count", options.shard_count}}},
          {"variants", std::move(variants)},
          {"summaries", std::move(summaries)},
          {"tasks", tasks}};
}

Result<json> MergeReports(const std::vector<json>& reports) {
  if (reports.empty()) return Mismatch("no reports to merge");
  const json& first = reports.front();
  for (const char* key : {"version", "from", "variants", "dataset", "tasks"}) {
    for (const json& r : reports) {
      if (!r.is_object() || !r.contains(key)) {
        return Mismatch(std::string("a report lacks \"") + key + "\"");
      }
    }
  }
  std::map<int, json> by_index;
  std::set<int> shards;
  int shard_count = -1;
  for (const json& r : reports) {
    for (const char* key : {"version", "from", "variants", "dataset"}) {
      if (r[key] != first[key]) {
        return Mismatch(std::string("the reports differ in \"") + key + "\"");
      }
    }
    if (r.contains("shard") && r["shard"].is_object()) {
      const int count = r["shard"].value("count", 1);
      if (shard_count >= 0 && count != shard_count) {
        return Mismatch("the reports come from different shard counts");
      }
      shard_count = count;
      shards.insert(r["shard"].value("index", 0));
    }
    for (const json& t : r["tasks"]) {
      const int index = t.value("index", -1);
      if (!by_index.emplace(index, t).second) {
        return Mismatch("task " + std::to_string(index) +
                        " is in more than one report");
      }
    }
  }
  json tasks = json::array();
  for (auto& [index, t] : by_index) tasks.push_back(std::move(t));
  json summaries = json::array();
  const std::string source = first["from"].get<std::string>();
  for (const json& v : first["variants"]) {
    summaries.push_back(Summarise(tasks, v, source));
  }
  json merged = first;
  merged["shard"] = {{"index", 0}, {"count", 1}};
  merged["merged_shards"] = static_cast<int>(shards.size());
  merged["complete_merge"] =
      shard_count < 0 || static_cast<int>(shards.size()) == shard_count;
  merged["summaries"] = std::move(summaries);
  merged["tasks"] = std::move(tasks);
  return merged;
}

}  // namespace selp::eval
