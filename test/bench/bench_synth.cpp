// Synthesis and verification of the reference design (SYN-15, docs/design/benchmark.md).
//   build/host-release/test/bench/bench_synth --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "sim/synth/design.hpp"
#include "sim/synth/output.hpp"

namespace {

const spinhold::synth::DesignSpec& spec() {
  static const spinhold::synth::DesignSpec s =
      spinhold::synth::parse_design_file(std::string(SPINHOLD_SOURCE_DIR) + "/sim/design/reference.toml");
  return s;
}

// Continuous and discrete designs with every built-in check (Riccati residuals, ‖N‖∞ by
// Bruinsma–Steinbuch, pole checks, SB10ID/SB10ZD, flight-data loop equality).
void BM_Synthesize(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(spinhold::synth::synthesize(spec()));
  }
}
BENCHMARK(BM_Synthesize)->Unit(benchmark::kMillisecond);

// Plus the report's verification: transfer-function comparisons, loop-at-a-time and disk
// margins, and 1000 inertia dispersions (everything but the plots and file writing).
void BM_SynthesizeAndVerify(benchmark::State& state) {
  for (auto _ : state) {
    const auto r = spinhold::synth::synthesize(spec());
    benchmark::DoNotOptimize(spinhold::synth::report_json(r));
  }
}
BENCHMARK(BM_SynthesizeAndVerify)->Unit(benchmark::kMillisecond);

}  // namespace
