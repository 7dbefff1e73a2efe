#include "eval_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "selp/client/client.h"
#include "selp/common/json_request.h"
#include "selp/eval/dataset.h"
#include "selp/eval/metrics.h"
#include "selp/eval/report.h"
#include "selp/eval/runner.h"
#include "selp/service/endpoints.h"

#include "jsonl.h"
#include "remote.h"

namespace selp::cli {
namespace {

using nlohmann::json;

struct EvalFlags {
  std::string dataset;
  std::string planner;
  std::vector<std::string> compare;
  std::string backend;
  ServerFlags server;
  int concurrency{1};
  std::string from{"text"};
  bool json_output{false};
  std::string out;
  std::string shard;
  int samples{0};
  double temperature{-1};
  bool no_progress{false};
  std::vector<std::string> reports;  // merge
  bool allow_partial{false};         // merge
};

// The endpoints of one worker: the table's routes over the in-process
// context all workers share (thread-safe), or selpd at `server.url`.
eval::Endpoints MakeEndpoints(
    const ServerFlags& server,
    const std::shared_ptr<const service::EndpointContext>& local) {
  eval::Endpoints ep;
  ep.translate = LocalOrRemote(server, "/translate", local);
  ep.equivalent = LocalOrRemote(server, "/equivalent", local);
  ep.plan = LocalOrRemote(server, "/plan", local);
  ep.check = LocalOrRemote(server, "/check", local);
  ep.simulate = LocalOrRemote(server, "/simulate", local);
  return ep;
}

// "i/n" -> (i, n).
bool ParseShard(const std::string& text, int* index, int* count) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  try {
    std::size_t used = 0;
    *index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) return false;
    const std::string rest = text.substr(slash + 1);
    *count = std::stoi(rest, &used);
    if (used != rest.size()) return false;
  } catch (const std::exception&) {
    return false;
  }
  return *count >= 1 && *index >= 0 && *index < *count;
}

// A progress bar on stderr, redrawn at most ten times a second.
class ProgressBar {
 public:
  ProgressBar() : start_(std::chrono::steady_clock::now()) {}
  void operator()(std::size_t done, std::size_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - start_).count();
    const int width = 30;
    const int filled =
        total == 0 ? width : static_cast<int>(width * done / total);
    const double rate = s > 0 ? done / s : 0;
    const double eta = rate > 0 ? (total - done) / rate : 0;
    std::fprintf(stderr, "\r[%s%s] %zu/%zu tasks  %.1f/s  ETA %.0fs ",
                 std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done, total, rate,
                 eta);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::chrono::steady_clock::time_point start_, last_;
};

// Prints the summaries (--json) or the Markdown table, writes --out.
int Output(const json& report, bool json_output, bool as_array,
           const std::string& out_dir) {
  if (!out_dir.empty()) {
    if (auto ok = eval::WriteReportFiles(out_dir, report); !ok) {
      std::cerr << "selp: " << ok.error().message << "\n";
      return 2;
    }
  }
  if (json_output) {
    const json& summaries = report["summaries"];
    std::cout << DumpJson(as_array || summaries.size() != 1 ? summaries
                                                            : summaries[0],
                          2)
              << "\n";
  } else {
    std::cout << eval::MarkdownReport(report);
  }
  return 0;
}

int RunEval(const EvalFlags& flags) {
  if (flags.dataset.empty()) {
    std::cerr << "selp: eval: --dataset FILE is required\n";
    return 2;
  }
  if (!flags.planner.empty() && !flags.compare.empty()) {
    std::cerr << "selp: eval: give --planner or --compare, not both\n";
    return 2;
  }
  if (!CheckServerUrl(flags.server.url)) return 2;
  eval::RunOptions options;
  options.source =
      flags.from == "text" ? eval::Source::kText : eval::Source::kFormula;
  options.backend = flags.backend;
  options.concurrency = flags.concurrency;
  options.samples = flags.samples;
  if (flags.temperature >= 0) options.temperature = flags.temperature;
  if (!flags.shard.empty() &&
      !ParseShard(flags.shard, &options.shard_index, &options.shard_count)) {
    std::cerr << "selp: eval: --shard must be i/n with 0 <= i < n, not '"
              << flags.shard << "'\n";
    return 2;
  }
  std::vector<std::string> specs = flags.compare;
  if (specs.empty())
    specs.push_back(flags.planner.empty() ? "selp" : flags.planner);
  for (const std::string& spec : specs) {
    auto v = eval::ParseVariant(spec);
    if (!v) {
      std::cerr << "selp: eval: " << v.error().message << "\n";
      return 2;
    }
    options.variants.push_back(*v);
  }
  if (auto ok = options.Validate(); !ok) {
    std::cerr << "selp: eval: " << ok.error().message << "\n";
    return 2;
  }

  std::ifstream in(flags.dataset, std::ios::binary);
  if (!in) {
    std::cerr << "selp: eval: cannot read the dataset " << flags.dataset
              << "\n";
    return 2;
  }
  auto rows = eval::ReadDataset(in, flags.dataset,
                                options.source == eval::Source::kText);
  if (!rows) {
    std::cerr << "selp: eval: " << rows.error().message << "\n";
    return 2;
  }

  if (!flags.server.url.empty()) {
    // Fail fast, and clearly, when nothing answers at the URL.
    ClientOptions probe;
    probe.connect_timeout = std::chrono::seconds(5);
    probe.read_timeout = std::chrono::seconds(10);
    probe.max_retries = 0;
    auto health = Client(flags.server.url, probe).Healthz();
    if (!health) {
      std::cerr << "selp: eval: selpd at " << flags.server.url
                << " is not reachable: " << health.error().message << "\n";
      return 1;
    }
  }
  // In-process: one context (and so one automaton cache) for all workers.
  const auto local =
      flags.server.url.empty() ? LocalContext(flags.server) : nullptr;
  eval::Progress progress;
  if (!flags.no_progress && isatty(STDERR_FILENO) != 0) {
    progress = ProgressBar();
  }
  auto tasks = eval::RunEvaluation(
      *rows, options, [&] { return MakeEndpoints(flags.server, local); },
      progress);
  if (!tasks) {
    std::cerr << "\nselp: eval: " << tasks.error().ToString() << "\n";
    return tasks.error().reason.rfind("eval.", 0) == 0 ? 2 : 1;
  }
  json report = eval::MakeReport(*tasks, options, eval::DatasetInfo(*rows));
  return Output(report, flags.json_output, !flags.compare.empty(), flags.out);
}

int RunMerge(const EvalFlags& flags) {
  std::vector<json> reports;
  for (const std::string& path : flags.reports) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) {
      std::cerr << "selp: eval merge: cannot read " << path << "\n";
      return 2;
    }
    auto parsed = ParseJsonBody(text.str());
    if (!parsed) {
      std::cerr << "selp: eval merge: " << path << ": "
                << parsed.error().message << "\n";
      return 2;
    }
    reports.push_back(std::move(*parsed));
  }
  auto merged = eval::MergeReports(reports);
  if (!merged) {
    std::cerr << "selp: eval merge: " << merged.error().message << "\n";
    return 2;
  }
  if (!(*merged)["complete_merge"].get<bool>()) {
    // A missing shard would silently shrink the test set: refuse unless the
    // caller asked for a partial merge.
    std::cerr << "selp: eval merge: "
              << (flags.allow_partial ? "warning: " : "") << "only "
              << (*merged)["merged_shards"] << " shards of "
              << reports.front()["shard"].value("count", 1)
              << (flags.allow_partial ? ""
                                      : " (--allow-partial merges them anyway)")
              << "\n";
    if (!flags.allow_partial) return 2;
  }
  const bool as_array = (*merged)["variants"].size() != 1;
  return Output(*merged, flags.json_output, as_array, flags.out);
}

}  // namespace

void AddEvalCommand(CLI::App& app, int& exit_code) {
  auto flags = std::make_shared<EvalFlags>();
  auto* cmd = app.add_subcommand(
      "eval",
      "Evaluate planners over a dataset: SF, CP, ET, PT and translation "
      "accuracy, overall and by number of constraints (docs/eval.md)");
  cmd->add_option("--dataset", flags->dataset,
                  "JSONL dataset (selp dataset generate)");
  cmd->add_option("--planner", flags->planner,
                  "planner to evaluate: PLANNER[:BACKEND[:MASK_MODE]] "
                  "(default selp)");
  cmd->add_option("--compare", flags->compare,
                  "several planners, comma-separated (--json prints an "
                  "array)")
      ->delimiter(',');
  cmd->add_option("--backend", flags->backend,
                  "model backend for planners that do not name one");
  AddServerOption(cmd, flags->server);
  cmd->add_option("--concurrency", flags->concurrency,
                  "tasks evaluated at once")
      ->default_val(1);
  cmd->add_option("--from", flags->from,
                  "text: translate the language first; formula: plan from "
                  "the ground-truth formulas")
      ->check(CLI::IsMember({"text", "formula"}))
      ->default_val("text");
  cmd->add_flag("--json", flags->json_output,
                "print the summary as JSON (an array with --compare)");
  cmd->add_option("--out", flags->out,
                  "write report.json, report.md and SVG plots here");
  cmd->add_option("--shard", flags->shard,
                  "i/n: evaluate only the rows with index % n == i");
  cmd->add_option("--samples", flags->samples,
                  "translation samples to vote over (default: /translate's)");
  cmd->add_option("--temperature", flags->temperature,
                  "planning temperature (default: /plan's)");
  cmd->add_flag("--no-progress", flags->no_progress,
                "no progress bar even on a terminal");
  auto* merge = cmd->add_subcommand(
      "merge", "Combine shard reports (report.json files) exactly");
  merge->add_option("reports", flags->reports, "report.json files")->required();
  merge->add_flag("--json", flags->json_output, "print the summary as JSON");
  merge->add_option("--out", flags->out, "write the merged report files here");
  merge->add_flag("--allow-partial", flags->allow_partial,
                  "merge even when some shards are missing");
  merge->callback([flags, &exit_code] { exit_code = RunMerge(*flags); });
  cmd->callback([cmd, &exit_code, flags] {
    if (!cmd->get_subcommands().empty()) return;  // merge, translate
    exit_code = RunEval(*flags);
  });
}

}  // namespace selp::cli
