#include "plan_commands.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "selp/common/json_request.h"
#include "selp/plan/embedded_planner.h"

#include "backends_option.h"
#include "jsonl.h"
#include "remote.h"

namespace selp::cli {
namespace {

using nlohmann::json;

// One request body from a file ("-" = stdin) or, with --jsonl, many.
int RunRequests(bool jsonl, const std::string& path, const Handler& handler) {
  if (jsonl) return RunJsonl(std::cin, std::cout, handler);
  std::stringstream text;
  if (path == "-") {
    text << std::cin.rdbuf();
  } else {
    std::ifstream in(path);
    if (!in) {
      std::cerr << "selp: cannot read " << path << "\n";
      return 2;
    }
    text << in.rdbuf();
  }
  auto body = ParseJsonBody(text.str());
  if (!body) {
    std::cerr << "selp: " << body.error().ToString() << "\n";
    return 2;
  }
  return RunOnce(*body, handler);
}

}  // namespace

void AddPlanCommands(CLI::App& app, int& exit_code) {
  struct Flags {
    bool jsonl{false};
    std::string request{"-"};
    std::uint64_t seed{1};
    int tasks{200};
    std::string out;
    ServerFlags server;
    std::string backends_file;
  };
  auto flags = std::make_shared<Flags>();

  auto* plan = app.add_subcommand(
      "plan", "Plan: a /plan request body -> a /plan response");
  plan->add_flag("--jsonl", flags->jsonl, "one JSON body per stdin line");
  plan->add_option("request", flags->request,
                   "file with one request body ('-' = stdin)");
  AddServerOption(plan, flags->server);
  AddBackendsFileOption(plan, flags->backends_file);
  plan->callback([flags, &exit_code] {
    auto handler =
        HandlerWithBackends(flags->server, flags->backends_file, "/plan");
    exit_code =
        handler ? RunRequests(flags->jsonl, flags->request, *handler) : 2;
  });

  auto* check = app.add_subcommand(
      "check", "Check a plan: {formula, plan, env?|props?} -> {accepted, ...}");
  check->add_flag("--jsonl", flags->jsonl, "one JSON body per stdin line");
  check->add_option("request", flags->request,
                    "file with one request body ('-' = stdin)");
  AddServerOption(check, flags->server);
  check->callback([flags, &exit_code] {
    if (!CheckServerUrl(flags->server.url)) {
      exit_code = 2;
      return;
    }
    exit_code = RunRequests(flags->jsonl, flags->request,
                            LocalOrRemote(flags->server, "/check"));
  });

  auto* train = app.add_subcommand("train", "Train the embedded models");
  train->require_subcommand(1);
  auto* planner = train->add_subcommand(
      "planner",
      "Fit the embedded planner on optimal plans of generated "
      "training tasks (prints the weights file)");
  planner->add_option("--seed", flags->seed, "training data seed")
      ->default_val(1);
  planner->add_option("--tasks", flags->tasks, "tasks per domain")
      ->default_val(200);
  planner->add_option(
      "--out", flags->out,
      "write the weights here (e.g. data/planner_weights.json)");
  planner->callback([flags, &exit_code] {
    plan::TrainingOptions options;
    options.seed = flags->seed;
    options.tasks_per_domain = flags->tasks;
    auto report = plan::TrainPlanner(options);
    if (!report) {
      std::cerr << "selp: " << report.error().ToString() << "\n";
      exit_code = 2;
      return;
    }
    const std::string text = plan::PlannerWeightsToJson(report->weights);
    std::cerr << "trained on " << report->tasks << " tasks, "
              << report->examples << " steps; mean log-likelihood "
              << report->mean_log_likelihood << ", top-1 accuracy "
              << report->top1_accuracy << "\n";
    if (flags->out.empty()) {
      std::cout << text;
    } else {
      std::ofstream(flags->out) << text;
    }
    exit_code = 0;
  });
}

}  // namespace selp::cli
