#include "selp/eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "selp/common/text.h"
#include "selp/common/xml.h"

namespace selp::eval {
namespace {

using nlohmann::json;

std::string Fixed(const json& v, int digits) {
  if (!v.is_number()) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v.get<double>());
  return buf;
}

// The constraint counts present in any summary, ascending.
std::vector<int> Counts(const json& summaries) {
  std::set<int> counts;
  for (const json& s : summaries) {
    for (const auto& [key, value] : s["by_constraints"].items()) {
      counts.insert(std::stoi(key));
    }
  }
  return {counts.begin(), counts.end()};
}

const json& ByCount(const json& summary, int n) {
  static const json kNull;
  const json& by = summary["by_constraints"];
  auto it = by.find(std::to_string(n));
  return it == by.end() ? kNull : *it;
}

bool WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  return static_cast<bool>(out);
}

}  // namespace

std::string MarkdownReport(const json& report) {
  const json& summaries = report["summaries"];
  std::ostringstream md;
  const std::string source = report.value("from", "");
  int tasks = 0;
  if (!summaries.empty()) tasks = summaries[0].value("tasks", 0);
  md << "# Evaluation: " << tasks << " tasks, from " << source << "\n\n";
  md << "SF: % of plans satisfying the whole ground-truth specification; "
        "CP: % completing the main task; ET: mean simulated execution "
        "time of safe plans (48 Hz control steps); PT: mean planning time "
        "(ms).\n\n";
  md << "| Planner | SF (%) | CP (%) | ET (steps) | PT (ms) |\n";
  md << "|---|---:|---:|---:|---:|\n";
  for (const json& s : summaries) {
    md << "| " << s.value("planner", "") << " | " << Fixed(s["sf"], 1) << " | "
       << Fixed(s["cp"], 1) << " | " << Fixed(s["et"], 1) << " | "
       << Fixed(s["pt"], 2) << " |\n";
  }
  const std::vector<int> counts = Counts(summaries);
  for (const auto& [metric, name, digits] :
       {std::tuple<const char*, const char*, int>{"sf", "SF (%)", 1},
        {"cp", "CP (%)", 1},
        {"et", "ET (steps)", 1},
        {"pt", "PT (ms)", 2}}) {
    md << "\n" << name << " by number of constraints:\n\n| Planner |";
    for (int n : counts) md << " " << n << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < counts.size(); ++i) md << "---:|";
    md << "\n";
    for (const json& s : summaries) {
      md << "| " << s.value("planner", "") << " |";
      for (int n : counts) {
        const json& b = ByCount(s, n);
        md << " " << (b.is_object() ? Fixed(b[metric], digits) : "–") << " |";
      }
      md << "\n";
    }
  }
  if (!summaries.empty() && summaries[0]["translation"].is_object()) {
    const json& t = summaries[0]["translation"];
    md << "\nTranslation (LTLf-equivalent to the ground truth; a constraint "
          "is judged together with the ground-truth main task):\n\n";
    md << "| | with voting (%) | without voting (%) | with voting, in the "
          "domain (%) |\n|---|---:|---:|---:|\n";
    md << "| whole specification | " << Fixed(t["accuracy"], 1) << " | "
       << Fixed(t["accuracy_no_voting"], 1) << " | "
       << Fixed(t["accuracy_in_domain"], 1) << " |\n";
    md << "| single commands | " << Fixed(t["command_accuracy"], 1) << " | "
       << Fixed(t["command_accuracy_no_voting"], 1) << " | "
       << Fixed(t["command_accuracy_in_domain"], 1) << " |\n";
    for (const auto& [pattern, p] : t["by_pattern"].items()) {
      md << "| " << pattern << " (" << p.value("commands", 0) << ") | "
         << Fixed(p["accuracy"], 1) << " | "
         << Fixed(p["accuracy_no_voting"], 1) << " | "
         << Fixed(p["accuracy_in_domain"], 1) << " |\n";
    }
    md << "\nWhole-specification accuracy by number of constraints:\n\n"
          "| |";
    for (int n : counts) md << " " << n << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < counts.size(); ++i) md << "---:|";
    md << "\n";
    for (const auto& [key, label] :
         {std::pair<const char*, const char*>{"accuracy", "with voting"},
          {"accuracy_no_voting", "without voting"}}) {
      md << "| " << label << " |";
      for (int n : counts) {
        const json& b = ByCount(summaries[0], n);
        md << " "
           << (b.is_object() && b["translation"].is_object()
                   ? Fixed(b["translation"][key], 1)
                   : "–")
           << " |";
      }
      md << "\n";
    }
  }
  return md.str();
}

std::string SvgByConstraints(const json& summaries, const std::string& metric,
                             const std::string& title,
                             const std::string& y_label) {
  constexpr double kW = 640, kH = 400, kLeft = 70, kRight = 170, kTop = 40,
                   kBottom = 60;
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  static const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                  "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                  "#bcbd22", "#17becf"};
  const std::vector<int> counts = Counts(summaries);
  double lo = 0, hi = metric == "sf" || metric == "cp" ? 100 : 0;
  for (const json& s : summaries) {
    for (int n : counts) {
      const json& b = ByCount(s, n);
      if (b.is_object() && b[metric].is_number()) {
        hi = std::max(hi, b[metric].get<double>());
      }
    }
  }
  if (hi <= lo) hi = lo + 1;
  if (metric != "sf" && metric != "cp") {
    // A round upper bound: 1, 2 or 5 times a power of ten.
    const double p = std::pow(10, std::floor(std::log10(hi)));
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
      if (m * p >= hi) {
        hi = m * p;
        break;
      }
    }
  }
  const int n_min = counts.empty() ? 1 : counts.front();
  const int n_max = counts.empty() ? 1 : counts.back();
  auto x_of = [&](int n) {
    return n_max == n_min
               ? kLeft + pw / 2
               : kLeft + pw * (n - n_min) / static_cast<double>(n_max - n_min);
  };
  auto y_of = [&](double v) { return kTop + ph * (1 - (v - lo) / (hi - lo)); };
  std::ostringstream svg;
  char buf[256];
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW
      << "\" height=\"" << kH << "\" viewBox=\"0 0 " << kW << " " << kH
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << kLeft + pw / 2 << "\" y=\"22\" text-anchor=\"middle\" "
      << "font-size=\"15\">" << EscapeXml(title) << "</text>\n";
  // Axes, grid and ticks.
  std::snprintf(buf, sizeof buf,
                "<path d=\"M%.1f %.1f V%.1f H%.1f\" stroke=\"black\" "
                "fill=\"none\"/>\n",
                kLeft, kTop, kTop + ph, kLeft + pw);
  svg << buf;
  for (int k = 0; k <= 5; ++k) {
    const double v = lo + (hi - lo) * k / 5;
    const double y = y_of(v);
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                  "stroke=\"#ddd\"/>\n<text x=\"%.1f\" y=\"%.1f\" "
                  "text-anchor=\"end\">%g</text>\n",
                  kLeft, y, kLeft + pw, y, kLeft - 6, y + 4, v);
    svg << buf;
  }
  for (int n : counts) {
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                  "stroke=\"black\"/>\n<text x=\"%.1f\" y=\"%.1f\" "
                  "text-anchor=\"middle\">%d</text>\n",
                  x_of(n), kTop + ph, x_of(n), kTop + ph + 5, x_of(n),
                  kTop + ph + 20, n);
    svg << buf;
  }
  svg << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kH - 15
      << "\" text-anchor=\"middle\">number of constraints</text>\n";
  std::snprintf(buf, sizeof buf,
                "<text transform=\"translate(18 %.1f) rotate(-90)\" "
                "text-anchor=\"middle\">",
                kTop + ph / 2);
  svg << buf << EscapeXml(y_label) << "</text>\n";
  // One line per planner, and the legend.
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const json& s = summaries[i];
    const char* color = kColors[i % std::size(kColors)];
    std::string points;
    std::string marks;
    for (int n : counts) {
      const json& b = ByCount(s, n);
      if (!b.is_object() || !b[metric].is_number()) continue;
      std::snprintf(buf, sizeof buf, "%.1f,%.1f ", x_of(n),
                    y_of(b[metric].get<double>()));
      points += buf;
      std::snprintf(buf, sizeof buf,
                    "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n",
                    x_of(n), y_of(b[metric].get<double>()), color);
      marks += buf;
    }
    svg << "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" << color
        << "\" points=\"" << points << "\"/>\n"
        << marks;
    const double ly = kTop + 10 + 20.0 * static_cast<double>(i);
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                  "stroke=\"%s\" stroke-width=\"2\"/>\n<text x=\"%.1f\" "
                  "y=\"%.1f\">",
                  kLeft + pw + 15, ly, kLeft + pw + 40, ly, color,
                  kLeft + pw + 46, ly + 4);
    svg << buf << EscapeXml(s.value("planner", "")) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

Result<void> WriteReportFiles(const std::string& dir, const json& report) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    return MakeError(ErrorCode::kInvalidArgument, "eval.output",
                     "cannot create " + dir + ": " + ec.message());
  }
  const json& summaries = report["summaries"];
  const fs::path base(dir);
  const bool ok =
      WriteFile(base / "report.json", DumpJson(report, 2) + "\n") &&
      WriteFile(base / "report.md", MarkdownReport(report)) &&
      WriteFile(
          base / "sf_by_constraints.svg",
          SvgByConstraints(summaries, "sf",
                           "Safety rate by number of constraints", "SF (%)")) &&
      WriteFile(
          base / "et_by_constraints.svg",
          SvgByConstraints(summaries, "et", "Execution time of safe plans",
                           "ET (control steps)"));
  if (!ok) {
    return MakeError(ErrorCode::kInvalidArgument, "eval.output",
                     "cannot write the report files in " + dir);
  }
  return {};
}

}  // namespace selp::eval
