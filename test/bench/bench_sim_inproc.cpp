// The in-process closed loop of the 20-minute reference extraction (docs/performance.md,
// "Simulator"): the whole run, truth plant + sensors + frames + flight task cycle + thrusters,
// no outputs written. Goal: >= 1e5 x real time.
#include <benchmark/benchmark.h>

#include "sim/simulator/simulator.hpp"
#include "test/integration/sim/loop_fixture.hpp"

namespace sim = spinhold::simulator;
namespace st = spinhold::simulator::testing;

static void BM_SimInprocReferenceExtraction(benchmark::State& state) {
  const auto s = st::reference_scenario();
  const auto cfg = st::reference_fsw_config();
  sim::RunOptions o;
  o.cycle_s = cfg.sample_time_s;
  double peak = 0.0;
  for (auto _ : state) {
    sim::InprocLink link(cfg, st::reference_design());
    const auto summary = sim::run_closed_loop(s, s.sim.params, link, o, {});
    peak = summary["rate_error"]["peak_rel"].get<double>();
    benchmark::DoNotOptimize(peak);
  }
  state.counters["sim_s"] = s.run.duration_s;
  state.counters["realtime_factor"] = benchmark::Counter(
      s.run.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimInprocReferenceExtraction)->Unit(benchmark::kMillisecond)->MinTime(2.0);

