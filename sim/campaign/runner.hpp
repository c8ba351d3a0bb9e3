#pragma once
// Running a campaign's runs: one run in process with its figures (CMP-10), and many
// on a thread pool, the results in run order whatever the number of threads (CMP-08).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/campaign/resolve.hpp"
#include "sim/campaign/spec.hpp"
#include "sim/simulator/simulator.hpp"

namespace spinhold::campaign {

/// The figures of one run, in the order of metric_names().
enum Metric : int {
  kPeakErrorRel,      ///< peak |omega - omega_ref| / |omega0| (true body's torque-free motion)
  kRmsErrorRel,       ///< RMS of the same
  kPeakTorqueNm,      ///< peak |applied torque| on any axis
  kImpulseRatio,      ///< applied angular impulse / the ideal feed-forward's
  kLimitedS,          ///< time at the torque limit: the FSW clipped or the thrusters did
  kSafeS,             ///< time in SAFE
  kTransitions,       ///< mode transitions
  kFaultBits,         ///< every FSW fault bit raised during the run (OR)
  kFramesLost,        ///< FSW frames the ground missed (alive-counter gaps, queue drops)
  kFramesRejected,    ///< FSW frames the ground refused (E2E, decode)
  kNonFiniteCmds,     ///< cycles with a non-finite torque command
  kOutOfLimitCmds,    ///< cycles with a command beyond the thrusters' limit on some axis
  kOutsideActiveCmds, ///< cycles with a non-zero command outside ACTIVE
  // Against the scenario's fault window (from the earliest start to the latest end of its
  // [bus] window and its [[event]]s; without any: the whole run):
  kDetectedBits,      ///< fault bits raised from the window's start on
  kCyclesToSafe,      ///< cycles from the window's start to the first in SAFE (-1: never)
  kCyclesToRecover,   ///< cycles from the window's end to the first in ACTIVE (-1: never;
                      ///< NaN: the window does not end within the run)
  kCyclesToDetect,    ///< cycles from the window's start to the first cycle with a fault bit
                      ///< not set in the cycle before it, or in SAFE (-1: never)
  kMetricCount
};
const std::vector<std::string>& metric_names();

struct RunResult {
  int index{0};
  std::uint64_t seed{0};
  std::vector<double> drawn;
  bool ok{false};         ///< the run completed (else error says why)
  std::string error;
  bool stable{false};     ///< ok, every command finite and peak error < stable_peak_rel
  std::vector<double> metrics = std::vector<double>(kMetricCount, 0.0);
};

/// Runs run k of c in process. `sinks` (time series, bus log) are for a run re-run alone; the
/// campaign's figures are computed either way. A run that fails (the FSW refuses its
/// configuration, a drawn scenario is invalid) gives ok = false and the reason.
RunResult run_one(const Campaign& c, const ResolvedRun& run,
                  const simulator::RunSinks& sinks = {});
RunResult run_one(const Campaign& c, int k);

/// Called after each run with (runs done, runs in all); from the worker threads, serialised.
using ProgressFn = std::function<void(std::size_t, std::size_t)>;

/// Runs the given run indices on `jobs` threads (>= 1) and returns their results in the order
/// of `indices`. Each run depends only on (c, its index), so the results are the same bit for
/// bit for any jobs.
std::vector<RunResult> run_many(const Campaign& c, const std::vector<int>& indices, int jobs,
                                const ProgressFn& progress = {});

/// One result as a JSON object (one line of runs.jsonl), and back; doubles round-trip exactly.
nlohmann::json to_json(const RunResult& r, const std::vector<std::string>& drawn_names);
RunResult result_from_json(const nlohmann::json& j, const std::vector<std::string>& drawn_names);

}  // namespace spinhold::campaign
