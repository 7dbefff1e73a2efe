// Planning benchmarks on generated test tasks (layouts disjoint from the
// training layouts). First a quality table per domain and planner — SF
// (safe), CP (main task complete), ET (estimated execution steps, mean over
// safe plans), ET / ET(optimal) on the same tasks, PT (median planning time
// in-process, automaton included) — then Google Benchmark timings.
// The on-the-fly product against the full DFA, both in the same run: the
// mission "visit rooms 0..n-2, never n-1, room 1 only after room 0" for
// n = 8..64, tabletop tasks moving all 16 of 16 blocks, and `optimal` on
// the mission (nodes, budget-outs).
// Run: build/bin/selp_bench_plan [--tasks N] [--benchmark_filter=...]
// (--tasks 0 skips the quality tables.)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>

#include <benchmark/benchmark.h>

#include "selp/common/allocator.h"
#include "selp/ltl/parser.h"
#include "selp/plan/embedded_planner.h"
#include "selp/plan/plan_checker.h"
#include "selp/plan/planner.h"
#include "selp/plan/task_generator.h"

#include "bench_tasks.h"

namespace selp::bench {
namespace {

using plan::PlannerKind;

struct Variant {
  std::string name;
  PlannerKind planner;
  const plan::PlannerWeights* weights;  // null: no model needed
  double temperature;
};

struct Row {
  int tasks{0}, safe{0}, complete{0};
  double et_safe{0};
  std::vector<double> ratios, times_ms;
};

struct TaskRun {
  bool safe{false}, complete{false};
  double et{0}, ms{0};
};

TaskRun RunOne(const plan::GeneratedTask& task, const Variant& v,
               std::uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  ltl::FormulaFactory factory;
  auto formula = ltl::ParseFormula(factory, task.formula).value();
  auto main = ltl::ParseFormula(factory, task.main_formula).value();
  auto problem = plan::PlanningProblem::Create(task.env, formula, {}).value();
  const plan::StepCostFn cost = plan::MakeStepCost(task.env);
  std::unique_ptr<plan::EmbeddedPlanner> model;
  if (v.weights) model = std::make_unique<plan::EmbeddedPlanner>(*v.weights);
  plan::PlanOptions options;
  options.planner = v.planner;
  options.seed = seed;
  options.temperature = v.temperature;
  auto outcome = plan::RunPlanner(*problem, model.get(), cost, options);
  TaskRun run;
  run.ms = std::chrono::duration<double, std::milli>(
               std::chrono::steady_clock::now() - start)
               .count();
  if (!outcome) return run;
  std::vector<std::string> ids;
  for (int a : outcome->plan) ids.push_back(problem->actions()[a]);
  run.safe = plan::CheckPlan(formula, ids, &task.env, {})->accepted;
  run.complete = plan::CheckPlan(main, ids, &task.env, {})->accepted;
  for (std::size_t i = 0; i < outcome->plan.size(); ++i) {
    run.et += cost(i ? outcome->plan[i - 1] : -1, outcome->plan[i]);
  }
  return run;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void QualityTable(domain::DomainKind domain, int tasks) {
  static const plan::PlannerWeights untrained =
      plan::PlannerWeights::Untrained();
  const plan::PlannerWeights* trained = &plan::ShippedPlannerWeights();
  const std::vector<Variant> variants = {
      {"selp", PlannerKind::kSelp, trained, 0.0},
      {"selp T=0.5", PlannerKind::kSelp, trained, 0.5},
      {"selp untrained", PlannerKind::kSelp, &untrained, 0.0},
      {"unconstrained", PlannerKind::kUnconstrained, trained, 0.0},
      {"unconstrained untrained", PlannerKind::kUnconstrained, &untrained, 0.0},
      {"reprompt", PlannerKind::kReprompt, trained, 0.5},
      {"bfs", PlannerKind::kBfs, nullptr, 0.0},
      {"optimal", PlannerKind::kOptimal, nullptr, 0.0},
  };
  plan::TaskOptions options;
  options.domain = domain;
  options.split = plan::Split::kTest;
  options.seed = 2025;
  std::vector<plan::GeneratedTask> set;
  std::vector<double> optimal_et;
  for (int i = 0; set.size() < static_cast<std::size_t>(tasks); ++i) {
    plan::GeneratedTask task = plan::GenerateTask(options, i);
    TaskRun best = RunOne(task, variants.back(), 0);
    if (!best.safe) continue;  // unsatisfiable specification: skipped
    set.push_back(std::move(task));
    optimal_et.push_back(best.et);
  }
  std::printf(
      "\n%s: %d test tasks (satisfiable; layouts disjoint from training)\n",
      domain == domain::DomainKind::kDrone ? "DroneNav" : "TabletopManip",
      tasks);
  std::printf("%-24s %7s %7s %9s %12s %10s\n", "planner", "SF %", "CP %", "ET",
              "ET/optimal", "PT ms");
  for (const Variant& v : variants) {
    Row row;
    for (std::size_t i = 0; i < set.size(); ++i) {
      const TaskRun run = RunOne(set[i], v, 1000 + i);
      ++row.tasks;
      row.safe += run.safe;
      row.complete += run.complete;
      row.times_ms.push_back(run.ms);
      if (run.safe) {
        row.et_safe += run.et;
        row.ratios.push_back(run.et / optimal_et[i]);
      }
    }
    double mean_ratio = 0;
    for (double r : row.ratios) mean_ratio += r;
    mean_ratio /= std::max<std::size_t>(1, row.ratios.size());
    std::fflush(stdout);
    std::printf("%-24s %7.1f %7.1f %9.1f %12.3f %10.3f\n", v.name.c_str(),
                100.0 * row.safe / row.tasks, 100.0 * row.complete / row.tasks,
                row.et_safe / std::max(1, row.safe), mean_ratio,
                Median(row.times_ms));
  }
}

plan::GeneratedTask DroneTask12x5(int i) {
  // DroneNav scale for timing: 12 rooms, 5 constraints.
  plan::TaskOptions options;
  options.min_constraints = options.max_constraints = 5;
  options.seed = 77;
  return plan::GenerateTask(options, i);
}

void BM_PlanDroneNav(benchmark::State& state, PlannerKind kind) {
  std::vector<plan::GeneratedTask> tasks;
  for (int i = 0; tasks.size() < 20; ++i) {
    auto t = DroneTask12x5(i);
    if (RunOne(t, {"optimal", PlannerKind::kOptimal, nullptr, 0}, 0).safe) {
      tasks.push_back(std::move(t));
    }
  }
  const Variant v{"", kind, &plan::ShippedPlannerWeights(), 0.0};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunOne(tasks[i % tasks.size()], v, i));
    ++i;
  }
}
BENCHMARK_CAPTURE(BM_PlanDroneNav, selp, PlannerKind::kSelp)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanDroneNav, optimal, PlannerKind::kOptimal)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanDroneNav, bfs, PlannerKind::kBfs)
    ->Unit(benchmark::kMillisecond);

void BM_PlanTabletop(benchmark::State& state) {
  plan::TaskOptions options;
  options.domain = domain::DomainKind::kTabletop;
  options.seed = 78;
  std::vector<plan::GeneratedTask> tasks;
  for (int i = 0; tasks.size() < 20; ++i) {
    auto t = plan::GenerateTask(options, i);
    if (RunOne(t, {"optimal", PlannerKind::kOptimal, nullptr, 0}, 0).safe) {
      tasks.push_back(std::move(t));
    }
  }
  const Variant v{"", PlannerKind::kSelp, &plan::ShippedPlannerWeights(), 0.0};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunOne(tasks[i % tasks.size()], v, i));
    ++i;
  }
}
BENCHMARK(BM_PlanTabletop)->Unit(benchmark::kMillisecond);

// The /plan work for one request: the problem (automaton), the plan, and
// the checks of the whole formula (safe) and the main task (complete).
struct PlanRun {
  bool ok{false}, safe{false}, complete{false};
  std::string error, stop_reason;
  double ms{0};
  std::size_t states{0}, searched{0};
};

PlanRun PlanRequest(const domain::Environment& env, const std::string& text,
                    const std::string& main_text,
                    plan::Construction construction, PlannerKind kind) {
  const auto start = std::chrono::steady_clock::now();
  ltl::FormulaFactory factory;
  auto formula = ltl::ParseFormula(factory, text).value();
  auto main = ltl::ParseFormula(factory, main_text).value();
  PlanRun run;
  auto problem =
      plan::PlanningProblem::Create(env, formula, {}, nullptr, construction);
  if (!problem) {
    run.error = problem.error().reason;
    return run;
  }
  plan::EmbeddedPlanner model(plan::ShippedPlannerWeights());
  plan::PlanOptions options;
  options.planner = kind;
  auto outcome =
      plan::RunPlanner(**problem, &model, plan::MakeStepCost(env), options);
  if (!outcome) {
    run.error = outcome.error().reason;
    return run;
  }
  std::vector<std::string> ids;
  for (int a : outcome->plan) ids.push_back((*problem)->actions()[a]);
  auto safe = plan::CheckPlan(formula, ids, &env, {});
  auto complete = plan::CheckPlan(main, ids, &env, {});
  run.ms = std::chrono::duration<double, std::milli>(
               std::chrono::steady_clock::now() - start)
               .count();
  run.ok = safe && complete;
  run.safe = safe && safe->accepted;
  run.complete = complete && complete->accepted;
  run.stop_reason = outcome->stop_reason;
  run.states = (*problem)->automaton().num_states();
  run.searched = outcome->searched;
  return run;
}

domain::Environment MissionRooms(int n) {
  domain::Environment env;
  env.kind = domain::DomainKind::kDrone;
  for (int i = 0; i < n; ++i) {
    env.rooms.push_back(
        {"r" + std::to_string(i),
         i % 3,
         {1.5 * (i % 8), 1.5 * (i / 8 % 4), 0.5 + 3.0 * (i % 3)},
         domain::kDefaultRoomSize,
         {},
         {}});
  }
  return env;
}

std::pair<std::string, std::string> Mission(int n) {
  std::string main;
  for (int i = 0; i + 1 < n; ++i) {
    main += (i ? " & F r" : "F r") + std::to_string(i);
  }
  return {main + " & G !r" + std::to_string(n - 1) + " & (!r1 U r0)", main};
}

// Benchmark argument: 0 full DFA (what every plan built before), 1 on the
// fly, 2 automatic (what /plan does now).
plan::Construction ConstructionOf(std::int64_t arg) {
  return arg == 0   ? plan::Construction::kFull
         : arg == 1 ? plan::Construction::kOnTheFly
                    : plan::Construction::kAuto;
}

void RunMission(benchmark::State& state, PlannerKind kind) {
  const int n = static_cast<int>(state.range(0));
  const domain::Environment env = MissionRooms(n);
  const auto [text, main] = Mission(n);
  PlanRun last;
  int budget_outs = 0;
  for (auto _ : state) {
    last = PlanRequest(env, text, main, ConstructionOf(state.range(1)), kind);
    if (!last.ok || !last.error.empty()) {
      state.SkipWithError(
          (last.error.empty() ? "check failed" : last.error).c_str());
      return;
    }
    budget_outs += last.stop_reason == "search_budget";
  }
  state.counters["safe"] = last.safe;
  state.counters["complete"] = last.complete;
  state.counters["states"] = static_cast<double>(last.states);
  if (kind == PlannerKind::kOptimal) {
    state.counters["nodes"] = static_cast<double>(last.searched);
    state.counters["budget_outs"] = budget_outs;
  }
}

void BM_MissionSelp(benchmark::State& state) {
  RunMission(state, PlannerKind::kSelp);
}
void BM_MissionOptimal(benchmark::State& state) {
  RunMission(state, PlannerKind::kOptimal);
}
// construction 0: full DFA (only where it fits: n <= 20), 1: on the fly.
void MissionArgs(benchmark::internal::Benchmark* b) {
  for (int n : {8, 12, 16, 20}) b->Args({n, 0});
  for (int n : {8, 12, 16, 20, 24, 32, 48, 64}) b->Args({n, 1});
  b->ArgNames({"rooms", "construction"});
}
BENCHMARK(BM_MissionSelp)->Apply(MissionArgs)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MissionOptimal)->Apply(MissionArgs)->Unit(benchmark::kMillisecond);

// Tabletop tasks moving all 16 of 16 blocks (plus 1-5 constraints): per
// task, the fastest of three /plan runs; the mean and the slowest task.
void BM_TabletopAll16(benchmark::State& state) {
  std::mt19937_64 rng(77 + 16);
  std::vector<PlanningTask> tasks;
  for (int i = 0; i < 20; ++i)
    tasks.push_back(TabletopTask(rng, 16, 1 + i % 5));
  domain::Environment env;
  env.kind = domain::DomainKind::kTabletop;
  env.boxes.push_back({"box", {0.3, 0.3, 0}, domain::kDefaultBoxSize, {}, {}});
  for (std::size_t i = 0; i < tasks[0].props.size(); ++i) {
    env.blocks.push_back({tasks[0].props[i],
                          {0.05 * static_cast<double>(i % 4) - 0.1,
                           0.2 + 0.05 * static_cast<double>(i / 4), 0.12},
                          "red",
                          "rack_1",
                          "box",
                          {},
                          {}});
  }
  const auto kind =
      state.range(1) == 1 ? PlannerKind::kOptimal : PlannerKind::kSelp;
  double mean = 0, worst = 0;
  int solved = 0;
  for (auto _ : state) {
    mean = worst = 0;
    solved = 0;
    for (const PlanningTask& task : tasks) {
      double best = 1e300;
      for (int rep = 0; rep < 3; ++rep) {
        const PlanRun run = PlanRequest(env, task.formula, task.formula,
                                        ConstructionOf(state.range(0)), kind);
        if (!run.error.empty() && run.error != "planning.unsatisfiable") {
          state.SkipWithError(run.error.c_str());
          return;
        }
        solved += rep == 0 && run.safe;
        best = std::min(best, run.ms);
      }
      mean += best / static_cast<double>(tasks.size());
      worst = std::max(worst, best);
    }
  }
  state.counters["task_mean_ms"] = mean;
  state.counters["task_max_ms"] = worst;
  state.counters["solved"] = solved;
}
BENCHMARK(BM_TabletopAll16)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->ArgNames({"construction", "optimal"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace selp::bench

int main(int argc, char** argv) {
  selp::RetainFreedMemory();  // as selpd and selp do
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  int tasks = 200;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--tasks") == 0) tasks = std::atoi(argv[i + 1]);
  }
  if (tasks > 0) {
    selp::bench::QualityTable(selp::domain::DomainKind::kDrone, tasks);
    selp::bench::QualityTable(selp::domain::DomainKind::kTabletop, tasks);
  }
  std::printf("\n");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
