/// @file
/// The paper's metrics from evaluation task rows (runner.h): SF (% safe),
/// CP (% complete), ET (mean simulated execution steps over safe plans),
/// PT (mean planning time, ms), translation accuracy with and without
/// voting; overall and by number of constraints. Reports hold the task rows,
/// so shard reports merge exactly: the summary is always recomputed from
/// the rows, in dataset order.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"
#include "selp/eval/runner.h"

namespace selp::eval {

/// The summary of one variant over `tasks` (docs/eval.md): {planner,
/// planner_kind, backend, mask_mode, from, tasks, errors, safe, complete,
/// sf, cp, et, pt, sim_failures, by_constraints: {"<n>": {...}},
/// translation}.
nlohmann::json Summarise(const nlohmann::json& tasks,
                         const nlohmann::json& variant,
                         const std::string& source);

/// A whole report: {version, from, backend, dataset, shard, variants,
/// summaries, tasks}.
nlohmann::json MakeReport(const nlohmann::json& tasks,
                          const RunOptions& options,
                          const nlohmann::json& dataset);

/// Combines shard reports of one dataset and one configuration: task rows
/// by index, summaries recomputed. Fails (eval.merge_mismatch) when the
/// reports disagree on variants, source or dataset, or overlap.
[[nodiscard]] Result<nlohmann::json> MergeReports(
    const std::vector<nlohmann::json>& reports);

nlohmann::json VariantJson(const Variant& v);

}  // namespace selp::eval
