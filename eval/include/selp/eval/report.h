/// @file
/// Writing evaluation reports (docs/eval.md): report.json (the report
/// itself), report.md (the paper's Table I layout, plus the metrics by
/// number of constraints and translation accuracy) and SVG line plots of SF
/// and ET by number of constraints, one line per planner (the paper's
/// Fig. 4). Plain text generation; no plotting library.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "selp/common/error.h"

namespace selp::eval {

/// Markdown tables of a report's summaries.
std::string MarkdownReport(const nlohmann::json& report);

/// An SVG line plot of `metric` ("sf", "cp", "et" or "pt") by number of
/// constraints, one line per summary.
std::string SvgByConstraints(const nlohmann::json& summaries,
                             const std::string& metric,
                             const std::string& title,
                             const std::string& y_label);

/// Writes report.json, report.md, sf_by_constraints.svg and
/// et_by_constraints.svg into `dir` (created if missing).
[[nodiscard]] Result<void> WriteReportFiles(const std::string& dir,
                                            const nlohmann::json& report);

}  // namespace selp::eval
