// Automaton pictures (selp::draw): Graphviz layout + SVG time for DroneNav
// automata of growing size, drawn with the size budget lifted, and the
// refusal of the 12-room automaton under the default budget.
// Run: build/bin/selp_bench_draw [--benchmark_filter=...]
#include <random>

#include <benchmark/benchmark.h>

#include "selp/automata/export.h"
#include "selp/automata/ltlf_to_dfa.h"
#include "selp/draw/automaton_svg.h"
#include "selp/ltl/parser.h"

#include "bench_tasks.h"

namespace selp::bench {
namespace {

automata::Dfa DroneDfa(int rooms, int constraints) {
  std::mt19937_64 rng(1000 + constraints);
  const PlanningTask task = DroneTask(rng, rooms, constraints);
  ltl::FormulaFactory factory;
  auto f = ltl::ParseFormula(factory, task.formula).value();
  return automata::LtlfToDfa(f, automata::Alphabet::OneHot(task.props).value())
      .value();
}

void Report(benchmark::State& state, const automata::Dfa& dfa) {
  state.counters["states"] = static_cast<double>(dfa.num_states());
  state.counters["edges"] = static_cast<double>(automata::NumDrawnEdges(dfa));
}

void BM_DrawDroneNav(benchmark::State& state) {
  const automata::Dfa dfa = DroneDfa(static_cast<int>(state.range(0)), 1);
  const draw::DrawBudget unlimited{1u << 20, 1u << 20};
  for (auto _ : state) {
    auto svg = draw::AutomatonSvg(dfa, "bench", unlimited);
    if (!svg) state.SkipWithError(svg.error().ToString().c_str());
    benchmark::DoNotOptimize(svg);
  }
  Report(state, dfa);
}
BENCHMARK(BM_DrawDroneNav)
    ->DenseRange(3, 8)
    ->ArgName("rooms")
    ->Unit(benchmark::kMillisecond);

// 12 rooms, 5 constraints: thousands of states, refused before layout.
void BM_RefuseDroneNav12(benchmark::State& state) {
  const automata::Dfa dfa = DroneDfa(12, 5);
  for (auto _ : state) {
    auto svg = draw::AutomatonSvg(dfa, "bench");
    if (svg) state.SkipWithError("the 12-room automaton was drawn");
    benchmark::DoNotOptimize(svg);
  }
  Report(state, dfa);
}
BENCHMARK(BM_RefuseDroneNav12)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace selp::bench

BENCHMARK_MAIN();
