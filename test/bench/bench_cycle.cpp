// One full flight-task cycle (decode, E2E, estimate, reference, feed-forward, controller,
// encode) on the reference scenario's recorded inputs. Figures in docs/performance.md.
//
//   build/host-release/test/bench/bench_cycle --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true
//
// Built a second time with SPINHOLD_CYCLE_DRIVER as bench_cycle_driver: a plain program that
// replays N cycles, for instruction counts under callgrind:
//   valgrind --tool=callgrind --toggle-collect='measured_cycles*'
//       build/host-release/test/bench/bench_cycle_driver 5000   (one command line)
// Only the replayed cycles are collected (not the recording run); Ir / N = instructions per
// cycle.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "fsw/hinf/generated/reference_controller.hpp"
#include "test/integration/closedloop/harness.hpp"

#ifndef SPINHOLD_CYCLE_DRIVER
#include <benchmark/benchmark.h>
#endif

namespace {

using namespace spinhold;

struct Replay {
  std::vector<testing::ClosedLoop::Recorded> rec;
  std::unique_ptr<task::State> at_engage;  // state after the standby cycles
  std::size_t first{0};                     // index of the first active cycle
};

// Records the reference scenario's inputs from a closed-loop run and the state at engagement.
const Replay& replay(double until_s) {
  static Replay r;
  if (!r.rec.empty()) return r;
  testing::ClosedLoop loop(testing::LoopOptions{}, testing::reference_fsw_config(),
                           hinf::generated::kReference);
  loop.record(true);
  loop.run_until(until_s);
  r.rec = loop.recorded();
  r.at_engage = std::make_unique<task::State>();
  if (task::init(*r.at_engage, testing::reference_fsw_config(), hinf::generated::kReference).status !=
      task::InitStatus::kOk)
    std::abort();
  std::array<can::CanFrame, task::kTxFrames> tx{};
  int ntx = 0;
  for (std::size_t k = 0; k < r.rec.size(); ++k) {
    const auto& c = r.rec[k];
    const task::Outputs o = task::cycle(*r.at_engage, c.frames.data(), static_cast<int>(c.frames.size()),
                                        static_cast<std::uint32_t>(k), c.missed, c.bus_off, tx, ntx);
    if (o.mode == modes::Mode::kActive) {
      r.first = k + 1;
      break;
    }
  }
  return r;
}

}  // namespace

#ifndef SPINHOLD_CYCLE_DRIVER

static void BM_FullCycle(benchmark::State& bs) {
  const Replay& r = replay(1300.0);
  auto s = std::make_unique<task::State>(*r.at_engage);
  std::array<can::CanFrame, task::kTxFrames> tx{};
  int ntx = 0;
  std::size_t k = r.first;
  for (auto _ : bs) {
    if (k == r.rec.size()) {
      bs.PauseTiming();
      *s = *r.at_engage;
      k = r.first;
      bs.ResumeTiming();
    }
    const auto& c = r.rec[k];
    task::Outputs o = task::cycle(*s, c.frames.data(), static_cast<int>(c.frames.size()),
                                  static_cast<std::uint32_t>(k), c.missed, c.bus_off, tx, ntx);
    benchmark::DoNotOptimize(o);
    benchmark::DoNotOptimize(tx);
    ++k;
  }
}
BENCHMARK(BM_FullCycle);

// The algorithm alone (faults, modes, estimator, reference, feed-forward, controller) on
// inputs decoded beforehand.
static void BM_StepOnly(benchmark::State& bs) {
  const Replay& r = replay(1300.0);
  static std::vector<task::Inputs> inputs;
  if (inputs.empty()) {
    auto rx = std::make_unique<task::State>(*r.at_engage);
    for (std::size_t k = r.first; k < r.rec.size(); ++k) {
      const auto& c = r.rec[k];
      inputs.push_back(task::receive(*rx, c.frames.data(), static_cast<int>(c.frames.size()),
                                     static_cast<std::uint32_t>(k), c.missed, c.bus_off));
    }
  }
  auto s = std::make_unique<task::State>(*r.at_engage);
  std::size_t k = 0;
  for (auto _ : bs) {
    if (k == inputs.size()) {
      bs.PauseTiming();
      *s = *r.at_engage;
      k = 0;
      bs.ResumeTiming();
    }
    task::Outputs o = task::step(*s, inputs[k]);
    benchmark::DoNotOptimize(o);
    ++k;
  }
}
BENCHMARK(BM_StepOnly);

#else

// The measured part, kept out of line so that callgrind can collect exactly this.
__attribute__((noinline)) long measured_cycles(const Replay& r, task::State& s, long n,
                                               double& check) {
  std::array<can::CanFrame, task::kTxFrames> tx{};
  int ntx = 0;
  long done = 0;
  for (std::size_t k = r.first; k < r.rec.size() && done < n; ++k, ++done) {
    const auto& c = r.rec[k];
    const task::Outputs o = task::cycle(s, c.frames.data(), static_cast<int>(c.frames.size()),
                                        static_cast<std::uint32_t>(k), c.missed, c.bus_off, tx, ntx);
    check += o.torque_Nm.norm();
  }
  return done;
}

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 5000;
  const Replay& r = replay(0.1 * static_cast<double>(n) + 20.0);
  auto s = std::make_unique<task::State>(*r.at_engage);
  double check = 0.0;
  const long done = measured_cycles(r, *s, n, check);
  std::printf("%ld active cycles replayed (checksum %.6e)\n", done, check);
  return done == n ? 0 : 1;
}

#endif
