// Translation benchmarks: the embedded translator end to end (lifting,
// n-best, 20 seeded samples, equivalence voting, grounding) through the
// /translate body, and the grammar alone. Target: <= 5 ms per command with
// voting over 20 samples. Accuracy on the Lang2LTL sets is measured by
// selp_translate_tests (TranslateAccuracyTest), which prints it by pattern.
// Run: build/bin/selp_bench_translate [--benchmark_filter=...]
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include "selp/service/translate_service.h"
#include "selp/translate/embedded_translator.h"
#include "selp/translate/lifting.h"

namespace selp::bench {
namespace {

using nlohmann::json;

// Hand-written commands covering the pattern families.
const std::vector<std::string>& Commands() {
  static const std::vector<std::string> kCommands = {
      "fly to the kitchen, then the lab and finally the office",
      "visit the lab and the office in any order",
      "never enter the hall",
      "do not go to the office until you have seen the lab",
      "whenever you reach the kitchen, go to the lab right after",
      "stay in the hall until you reach the office",
      "visit the kitchen at most twice",
      "keep visiting the lab and the kitchen",
      "go to the lab exactly once, then the office, without returning",
      "go to the kitchen then the office but always avoid the hall",
  };
  return kCommands;
}

const std::vector<std::string> kProps = {"kitchen", "lab", "office", "hall"};

void BM_TranslateVoted(benchmark::State& state) {
  const auto samples = state.range(0);
  service::TranslateLimits limits;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::string& text = Commands()[i++ % Commands().size()];
    json body = {{"text", text},
                 {"props", kProps},
                 {"samples", samples},
                 {"seed", static_cast<std::int64_t>(i)}};
    auto r = service::TranslateJson(body, limits);
    if (!r) state.SkipWithError(r.error().ToString().c_str());
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel("per command, " + std::to_string(samples) + " samples");
}
BENCHMARK(BM_TranslateVoted)->Arg(1)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_GrammarOnly(benchmark::State& state) {
  auto landmarks = translate::LandmarksFromProps(kProps);
  std::size_t i = 0;
  for (auto _ : state) {
    auto lifted =
        translate::Lift(Commands()[i++ % Commands().size()], landmarks);
    auto nbest = translate::TranslateLifted(lifted.text, lifted.placeholders());
    benchmark::DoNotOptimize(nbest);
  }
}
BENCHMARK(BM_GrammarOnly)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace selp::bench

BENCHMARK_MAIN();
