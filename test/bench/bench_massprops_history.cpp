// The history behind `spinhold massprops`: the reference scenario's 20-minute extraction at
// 1 s steps (1201 records) must take <= 10 ms of compute (CLI-20 in docs/sdd/cli.md).
//   build/host-release/test/bench/bench_massprops_history
// Figures: docs/scenario.md, "Speed".
#include <benchmark/benchmark.h>

#include "sim/scenario/history.hpp"
#include "sim/scenario/scenario.hpp"

namespace {

const spinhold::scenario::Scenario& reference() {
  static const auto s =
      spinhold::scenario::load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
  return s;
}

// The whole computation the command does before formatting: model and profile set-up plus
// one evaluation per step.
void BM_MasspropsHistoryReference20min1s(benchmark::State& state) {
  const auto& s = reference();
  for (auto _ : state) {
    auto h = spinhold::scenario::massprops_history(s, 1.0);
    benchmark::DoNotOptimize(h.data());
    benchmark::ClobberMemory();
  }
  state.counters["records"] = static_cast<double>(
      spinhold::scenario::output_count(s.run.duration_s, 1.0));
}
BENCHMARK(BM_MasspropsHistoryReference20min1s)->Unit(benchmark::kMillisecond);

// Reading and validating the scenario file (TOML parse, model and profile checks).
void BM_LoadReferenceScenario(benchmark::State& state) {
  for (auto _ : state) {
    auto s = spinhold::scenario::load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
    benchmark::DoNotOptimize(s.spin.omega0_radps.data());
  }
}
BENCHMARK(BM_LoadReferenceScenario)->Unit(benchmark::kMicrosecond);

}  // namespace
