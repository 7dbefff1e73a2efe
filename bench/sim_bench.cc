// Simulation benchmarks (issue 5):
//   - DroneNav real-time factor on a 12 s flight (target >= 1000x);
//   - TabletopManip real-time factor on a 3-move plan (target >= 50x);
//   - the ET distribution of random 4-7-room DroneNav plans (and of 3-5-move
//     TabletopManip plans), printed before the benchmarks run;
//   - the cost model: construction and lookups.
// Counter "rtf" = simulated seconds per wall-clock second (real time).
// Run: build/bin/selp_bench_sim [--benchmark_filter=...]
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "selp/domain/cost_model.h"
#include "selp/sim/scenarios.h"
#include "selp/sim/simulate.h"

namespace selp::bench {
namespace {

void BM_DroneFlight12s(benchmark::State& state) {
  // A 12-room plan takes well over 12 s; the 12 s budget stops it there.
  const domain::Environment env = sim::GenerateAtriumBuilding(1, 3);
  const std::vector<std::string> plan = sim::RandomPlan(env, 2, 12);
  sim::SimulationOptions options;
  options.max_sim_time_s = 12.0;
  double simulated = 0;
  for (auto _ : state) {
    auto result = sim::Simulate(env, plan, options);
    benchmark::DoNotOptimize(result);
    simulated += result->sim_time_s;
  }
  state.counters["sim_s"] = simulated / double(state.iterations());
  state.counters["rtf"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DroneFlight12s)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TabletopThreeMoves(benchmark::State& state) {
  const domain::Environment env = sim::GenerateTabletopScene(1);
  const std::vector<std::string> plan = sim::RandomPlan(env, 2, 3);
  double simulated = 0;
  for (auto _ : state) {
    auto result = sim::Simulate(env, plan);
    benchmark::DoNotOptimize(result);
    simulated += result->sim_time_s;
  }
  state.counters["sim_s"] = simulated / double(state.iterations());
  state.counters["rtf"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TabletopThreeMoves)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CostModelBuild(benchmark::State& state) {
  const domain::Environment env = state.range(0) == 0
                                      ? sim::GenerateAtriumBuilding(1, 3)
                                      : sim::GenerateTabletopScene(1);
  for (auto _ : state) {
    domain::CostModel model(env);
    benchmark::DoNotOptimize(model);
  }
  state.SetLabel(state.range(0) == 0 ? "drone" : "tabletop");
}
BENCHMARK(BM_CostModelBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_CostModelStepCost(benchmark::State& state) {
  const domain::CostModel model(sim::GenerateTabletopScene(1));
  int a = 0;
  double sum = 0;
  for (auto _ : state) {
    sum += model.StepCost(a % 17 - 1, (a * 7) % 16);
    ++a;
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_CostModelStepCost);

struct Distribution {
  int min{0}, median{0}, max{0};
  double mean{0};
  int failures{0};
};

Distribution EtDistribution(bool drone, int plans) {
  std::vector<int> et;
  Distribution d;
  for (int i = 0; i < plans; ++i) {
    const domain::Environment env =
        drone ? sim::GenerateAtriumBuilding(1000 + i, 3 + i % 2)
              : sim::GenerateTabletopScene(1000 + i);
    const int length = drone ? 4 + i % 4 : 3 + i % 3;
    auto result = sim::Simulate(env, sim::RandomPlan(env, 2000 + i, length));
    if (!result || !result->success) {
      ++d.failures;
      continue;
    }
    et.push_back(result->execution_steps);
  }
  std::sort(et.begin(), et.end());
  if (et.empty()) return d;
  d.min = et.front();
  d.max = et.back();
  d.median = et[et.size() / 2];
  for (int x : et) d.mean += x;
  d.mean /= double(et.size());
  return d;
}

void PrintDistributions() {
  const Distribution drone = EtDistribution(true, 200);
  std::printf(
      "DroneNav ET over 200 random 4-7-room plans (3-4 floors): min %d, "
      "median %d, mean %.1f, max %d control steps (48 Hz); %d failures\n",
      drone.min, drone.median, drone.mean, drone.max, drone.failures);
  const Distribution arm = EtDistribution(false, 20);
  std::printf(
      "TabletopManip ET over 20 random 3-5-move plans: min %d, median %d, "
      "mean %.1f, max %d control steps (48 Hz); %d failures\n",
      arm.min, arm.median, arm.mean, arm.max, arm.failures);
  std::fflush(stdout);
}

}  // namespace
}  // namespace selp::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  selp::bench::PrintDistributions();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
