// LTL core benchmarks. Each figure is reported beside a baseline measured in
// the same run (these machines are shared and noisy):
//   - the DroneNav planning automaton vs MONA building its DFA of the same
//     formula (a subprocess, timed end to end);
//   - tabletop-scale automata (16 propositions);
//   - voting over 200 candidates;
//   - equivalence throughput on the shared LTLf pairs.
// Run: build/bin/selp_bench_ltl [--benchmark_filter=...]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>

#include <benchmark/benchmark.h>

#include "selp/automata/buchi.h"
#include "selp/automata/equivalence.h"
#include "selp/automata/ltlf_to_dfa.h"
#include "selp/common/allocator.h"
#include "selp/ltl/parser.h"
#include "selp/voting/equivalence_vote.h"

#include "bench_tasks.h"
#include "support/mona_oracle.h"
#include "support/test_data.h"

namespace selp::bench {
namespace {

constexpr int kTasksPerSet = 20;

std::vector<PlanningTask> DroneTasks(int constraints) {
  std::mt19937_64 rng(1000 + constraints);
  std::vector<PlanningTask> tasks;
  for (int i = 0; i < kTasksPerSet; ++i) {
    tasks.push_back(DroneTask(rng, 12, constraints));
  }
  return tasks;
}

double ThreadCpuMs() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 +
         static_cast<double>(ts.tv_nsec) * 1e-6;
}

// Builds the minimal one-hot DFA of each task in turn; time is per task
// (the mean over the tasks). The counters give the distribution over tasks:
// each task's fastest build in thread CPU time (robust on a shared
// machine), then the median and the slowest of those.
void RunPlanningAutomata(benchmark::State& state,
                         const std::vector<PlanningTask>& tasks) {
  std::size_t i = 0, states = 0;
  std::vector<double> best_ms(tasks.size(), 1e300);
  for (auto _ : state) {
    const std::size_t t = i++ % tasks.size();
    const PlanningTask& task = tasks[t];
    const double start = ThreadCpuMs();
    ltl::FormulaFactory factory;
    auto f = ltl::ParseFormula(factory, task.formula).value();
    auto dfa =
        automata::LtlfToDfa(f, automata::Alphabet::OneHot(task.props).value());
    if (!dfa) state.SkipWithError(dfa.error().ToString().c_str());
    best_ms[t] = std::min(best_ms[t], ThreadCpuMs() - start);
    states += dfa->num_states();
    benchmark::DoNotOptimize(dfa);
  }
  state.counters["states"] = benchmark::Counter(
      static_cast<double>(states), benchmark::Counter::kAvgIterations);
  std::erase(best_ms, 1e300);  // tasks that did not run
  if (best_ms.empty()) return;
  std::sort(best_ms.begin(), best_ms.end());
  state.counters["task_median_ms"] = best_ms[best_ms.size() / 2];
  state.counters["task_max_ms"] = best_ms.back();
}

void BM_DroneNavAutomaton(benchmark::State& state) {
  RunPlanningAutomata(state, DroneTasks(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_DroneNavAutomaton)
    ->DenseRange(1, 5)
    ->ArgName("constraints")
    ->Unit(benchmark::kMillisecond);

// MONA on the same formulas: writes the program once per task (not timed)
// and times the mona process building its DFA.
void BM_DroneNavMona(benchmark::State& state) {
  if (!testing::HaveMona()) {
    state.SkipWithError("mona is not installed");
    return;
  }
  const auto tasks = DroneTasks(static_cast<int>(state.range(0)));
  std::vector<std::string> files;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    ltl::FormulaFactory factory;
    auto f = ltl::ParseFormula(factory, tasks[i].formula).value();
    files.push_back((std::filesystem::temp_directory_path() /
                     ("selp_bench_" + std::to_string(::getpid()) + "_" +
                      std::to_string(i) + ".mona"))
                        .string());
    std::ofstream(files.back()) << testing::MonaProgram(f);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    auto r =
        testing::RunCommand({"mona", "-q", files[i++ % files.size()]}, "", 60);
    if (r.exit_code != 0) state.SkipWithError("mona failed");
  }
  for (const auto& file : files) std::filesystem::remove(file);
}
BENCHMARK(BM_DroneNavMona)
    ->Arg(1)
    ->Arg(5)
    ->ArgName("constraints")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(kTasksPerSet);

void BM_TabletopAutomaton(benchmark::State& state) {
  std::mt19937_64 rng(77 + state.range(0));
  std::vector<PlanningTask> tasks;
  for (int i = 0; i < kTasksPerSet; ++i) {
    tasks.push_back(
        TabletopTask(rng, static_cast<int>(state.range(0)), 1 + i % 5));
  }
  RunPlanningAutomata(state, tasks);
}
// Moving 4, 8 or all 16 of the 16 blocks (2^16 subsets: the stress case).
BENCHMARK(BM_TabletopAutomaton)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->ArgName("moved")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3);  // every task several times, also with 16 moved

// The parser on inputs that a recursive-descent parser with naive
// flattening makes quadratic: 900 kB of `&`, and 9000 nested `a & (...)`.
void BM_ParseLongFlatFormula(benchmark::State& state) {
  std::string text;
  for (int i = 0; text.size() < 900000; ++i) {
    text += (i ? " & a" : "a") + std::to_string(i);
  }
  for (auto _ : state) {
    ltl::FormulaFactory factory;
    benchmark::DoNotOptimize(ltl::ParseFormula(factory, text));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_ParseLongFlatFormula)->Unit(benchmark::kMillisecond);

void BM_ParseNestedConjunctions(benchmark::State& state) {
  std::string text;
  for (int i = 0; i < 9000; ++i) text += "a" + std::to_string(i) + " & (";
  text += "z" + std::string(9000, ')');
  for (auto _ : state) {
    ltl::FormulaFactory factory;
    benchmark::DoNotOptimize(ltl::ParseFormula(factory, text));
  }
}
BENCHMARK(BM_ParseNestedConjunctions)->Unit(benchmark::kMillisecond);

void BM_Vote200Candidates(benchmark::State& state) {
  std::mt19937_64 rng(5);
  std::vector<std::vector<std::string>> sets;
  for (int i = 0; i < 10; ++i) sets.push_back(VoteCandidates(rng));
  std::size_t i = 0;
  for (auto _ : state) {
    ltl::FormulaFactory factory;
    auto vote = voting::EquivalenceVote(factory, sets[i++ % sets.size()]);
    if (!vote) state.SkipWithError(vote.error().ToString().c_str());
    benchmark::DoNotOptimize(vote);
  }
}
BENCHMARK(BM_Vote200Candidates)->Unit(benchmark::kMillisecond);

void BM_RecordedLtlfPairs(benchmark::State& state) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& row : testing::ReadJsonl(testing::DataDir() / "ltl" /
                                            "ltlf_equiv_pairs.jsonl")) {
    pairs.emplace_back(row["a"], row["b"]);
  }
  for (auto _ : state) {
    ltl::FormulaFactory factory;
    for (const auto& [a, b] : pairs) {
      auto r =
          automata::CheckLtlfEquivalence(ltl::ParseFormula(factory, a).value(),
                                         ltl::ParseFormula(factory, b).value());
      benchmark::DoNotOptimize(r);
    }
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(pairs.size() * state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RecordedLtlfPairs)->Unit(benchmark::kMillisecond);

// Infinite-trace (LTL) equivalence, one pair per iteration, cycling through
// a pair file: the time per pair is directly comparable with Spot's
// are_equivalent (~2 ms per pair on Spot's test pairs, docs/ltl.md §6). Parsing
// is outside the timed loop.
void RunLtlPairs(benchmark::State& state, const std::string& file,
                 const char* a_key, const char* b_key,
                 bool (*keep)(const nlohmann::json&)) {
  ltl::FormulaFactory factory;
  std::vector<std::pair<ltl::Formula, ltl::Formula>> pairs;
  for (const auto& row : testing::ReadJsonl(testing::DataDir() / file)) {
    if (!keep(row)) continue;
    auto a = ltl::ParseFormula(factory, row[a_key].get<std::string>());
    auto b = ltl::ParseFormula(factory, row[b_key].get<std::string>());
    if (a && b) pairs.emplace_back(*a, *b);
  }
  std::size_t i = 0, different = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ % pairs.size()];
    auto r = automata::CheckLtlEquivalence(a, b);
    if (!r) {
      state.SkipWithError(r.error().ToString().c_str());
      break;
    }
    different += !r->equivalent;
  }
  state.counters["pairs"] = static_cast<double>(pairs.size());
  state.counters["different"] = benchmark::Counter(
      static_cast<double>(different), benchmark::Counter::kAvgIterations);
}

void BM_LtlEquivalenceSpotPairs(benchmark::State& state) {
  RunLtlPairs(state, "ltl/spot_equiv_pairs.jsonl", "a", "b",
              [](const nlohmann::json& row) {
                return row.value("fragment", "") == "ltl";
              });
}
BENCHMARK(BM_LtlEquivalenceSpotPairs)->Unit(benchmark::kMicrosecond);

void BM_LtlEquivalenceLang2Ltl(benchmark::State& state) {
  RunLtlPairs(state, "nl2ltl/lang2ltl_lifted_verdicts.jsonl", "pred", "truth",
              [](const nlohmann::json& row) {
                const std::string v = row.value("verdict_orig", "");
                return v == "True" || v == "False";
              });
}
BENCHMARK(BM_LtlEquivalenceLang2Ltl)->Unit(benchmark::kMicrosecond);

// Prints "ours / MONA" ratios from the same run after the table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      times_[run.benchmark_name()] = run.GetAdjustedRealTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const char* c : {"1", "5"}) {
      const std::string ours =
          std::string("BM_DroneNavAutomaton/constraints:") + c;
      const std::string mona = std::string("BM_DroneNavMona/constraints:") + c +
                               "/iterations:20/real_time";
      if (times_.count(ours) && times_.count(mona) && times_[ours] > 0) {
        std::printf("DroneNav, %s constraint(s): MONA / selp = %.0fx\n", c,
                    times_[mona] / times_[ours]);
      }
    }
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace
}  // namespace selp::bench

int main(int argc, char** argv) {
  selp::RetainFreedMemory();  // as selpd and selp do
  benchmark::Initialize(&argc, argv);
  selp::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
