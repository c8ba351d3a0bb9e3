#pragma once
// The closed loop: truth plant, sensors and thrusters on this side, the flight software on the
// other side of a FswLink (SIM-01..SIM-04, SIM-09..SIM-14).
//
// Lockstep, cycle k (t_k = k * cycle):
//   1. send the sensor frames of the samples taken in (t_{k-1}, t_k] (all at t = 0 for k = 0),
//   2. send the tick frame with step k,
//   3. wait for the FSW's four frames of cycle k (torque command, status, mass properties A and
//      B); the tick-to-command time is the round trip,
//   4. record the row of t_k, pass the command to the thrusters, and advance the truth to
//      t_{k+1}, stopping at every sensor sample instant (and, inside the plant, at every
//      profile breakpoint).
// Nothing depends on wall time, so two runs are identical bit for bit, and the in-process link
// (which runs the same task::cycle on the same frames) gives the same trajectory as CAN.
//
// Real time: the same schedule paced by the monotonic clock at `speed` simulated seconds per
// wall second, no tick frames; the FSW free-runs on its own clock and the thrusters take, at
// each t_k, the last command received before it.
#include <cstdint>
#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/scenario/scenario.hpp"
#include "sim/simulator/link.hpp"
#include "fsw/common/linalg.hpp"
#include "sim/simulator/params.hpp"

namespace spinhold::simulator {

enum class TimeMode { kLockstep, kRealtime };

struct RunOptions {
  TimeMode time{TimeMode::kLockstep};
  double speed{1.0};               ///< real time only: simulated seconds per wall second
  double cycle_s{0.1};             ///< FSW cycle period (the FSW configuration's sample time)
  double duration_s{0.0};          ///< simulated time; <= 0: the scenario's [run] duration
  std::int64_t timeout_ns{2'000'000'000};  ///< lockstep: longest wait for a cycle's frames
  std::string iface{"vcan0"};      ///< interface name written in the candump log
  /// Added to every bus-log timestamp (ns since the Unix epoch of the log's time 0). With 0
  /// the log starts at (0000000000.000000), which log2asc before can-utils 2025.01 takes as
  /// "no start time yet" and answers with a header per line of the first second.
  std::int64_t log_epoch_ns{0};
  /// Open loop (SIM-15): the FSW runs and estimates as always, the thrusters get zero, so the
  /// summary shows the perturbation the controller would remove.
  bool open_loop{false};
};

/// What one cycle's row holds, for an observer that computes its own figures (the campaign
/// engine, sim/campaign). References are valid during the call only.
struct CycleView {
  std::int64_t cycle{0};
  double t_s{0.0};
  const Vec3* command_Nm{nullptr};    ///< as decoded from the FSW's torque frame
  const Vec3* applied_Nm{nullptr};    ///< what the thrusters put on the body
  const Vec3* feedforward_ideal_Nm{nullptr};
  double rate_error_radps{0.0};       ///< |omega - omega_ref| against the true body's reference
  std::uint8_t fsw_saturated_axes{0}; ///< the FSW's own clipping, from the torque frame
  bool thruster_saturated{false};     ///< the thrusters' limit
  int mode{0};                        ///< FSW mode in the torque frame
  std::uint32_t fault_bits{0};        ///< FSW status
};

class CycleObserver {
 public:
  virtual ~CycleObserver() = default;
  virtual void on_cycle(const CycleView& view) = 0;
};

struct RunSinks {
  std::ostream* csv{nullptr};      ///< time series (SIM-10), or none
  std::ostream* candump{nullptr};  ///< bus log (SIM-12), or none
  CycleObserver* observer{nullptr};  ///< told every cycle's row, or none
};

/// Most cycles one run can have: the lockstep tick's step and the command's cycle number are
/// 32-bit counters (docs/icd.md), so a longer run would repeat them.
inline constexpr std::int64_t kMaxRunCycles = 4294967295;

/// Cycles of a run that lasts duration_s after standby_s of standby, at cycle_s a cycle.
/// Throws std::invalid_argument when duration_s is not a finite number > 0 or the count
/// exceeds kMaxRunCycles (the message gives the count and the limit).
std::int64_t run_cycles(double duration_s, double standby_s, double cycle_s);

/// Runs the closed loop and returns the JSON summary (SIM-11). Throws std::runtime_error
/// when the FSW stops answering in lockstep (which cycle, how long it waited).
nlohmann::json run_closed_loop(const scenario::Scenario& scenario, const SimParams& params,
                               FswLink& link, const RunOptions& options, const RunSinks& sinks);

}  // namespace spinhold::simulator
