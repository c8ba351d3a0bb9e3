#pragma once
// Fault manager: turns what the task observed this cycle into fault bits. Never asserts on
// input data; every anomaly becomes a bit, telemetry and (if it makes the command
// untrustworthy) a demand for safe mode.
#include <cstdint>

namespace spinhold::modes {

/// Fault bits (FSW status frame). "Active" bits describe this cycle; "latched" bits stay set
/// until a ground reset-faults command.
enum FaultBit : std::uint32_t {
  kFaultRateStale = 1u << 0,             ///< no new valid rate sample for rate_stale_cycles
                                         ///< beyond the gyro's own gap (detection only)
  kFaultDrillStale = 1u << 1,            ///< the same for the drill sample (detection only)
  kFaultRateE2e = 1u << 2,               ///< rate frame failed the E2E check this cycle
  kFaultDrillE2e = 1u << 3,              ///< drill frame failed the E2E check this cycle
  kFaultRateRange = 1u << 4,             ///< rate sample non-finite or beyond its range
  kFaultDrillRange = 1u << 5,            ///< drill sample non-finite or beyond its range
  kFaultEstimateInconsistent = 1u << 6,  ///< estimated out-flow disagrees with the load cells
  kFaultBusOff = 1u << 7,                ///< CAN controller bus-off
  kFaultOverrun = 1u << 8,               ///< the rate group missed a deadline this cycle
  kFaultOverrunPersistent = 1u << 9,     ///< overruns in overrun_cycles_to_safe cycles in a row
  kFaultCommandInvalid = 1u << 10,       ///< the computed command was non-finite
  kFaultGroundE2e = 1u << 11,            ///< a ground command failed its E2E check (ignored)
  kFaultRateSequence = 1u << 12,         ///< a rate frame carried an old or far-off sample number
  kFaultDrillSequence = 1u << 13,        ///< a drill frame carried an old or far-off sample number
  kFaultActuator = 1u << 14,             ///< an axis gave an impulse unlike the commanded one
                                         ///< (actuator.hpp); stands until a ground reset.
                                         ///< Reported, not acted on: its false-alarm rate over
                                         ///< the robust campaign is not yet zero
  kFaultSensorDataOld = 1u << 15,        ///< the newest valid rate sample is older than
                                         ///< rate_max_age_s, or the drill's than
                                         ///< drill_max_age_s: too old to control on
};

/// Faults that make the torque command untrustworthy: any of them puts the task in safe mode
/// in the same cycle.
/// Staleness is detected (bits 0, 1) apart from acted on (bit 15): the loop rides through a
/// short gap on the last sample and the estimator's dead reckoning.
inline constexpr std::uint32_t kUntrustworthyMask =
    kFaultSensorDataOld | kFaultEstimateInconsistent | kFaultBusOff | kFaultOverrunPersistent |
    kFaultCommandInvalid;

/// What the task saw this cycle, before fault logic.
struct Observations {
  double elapsed_s{0.0};           ///< time since the previous cycle (missed releases included)
  int rate_gap_cycles{0};          ///< cycles the gyro goes without a new sample between two
                                   ///< (expected_gap_cycles, freshness.hpp)
  int drill_gap_cycles{0};         ///< the same for the drill sensors
  bool rate_valid{false};          ///< a new rate sample (sample number advanced) that passed
                                   ///< E2E and range checks
  bool rate_e2e_error{false};
  bool rate_range_error{false};
  bool drill_valid{false};         ///< a new drill sample that passed E2E and range checks
  bool drill_e2e_error{false};
  bool drill_range_error{false};
  bool rate_sequence_error{false};   ///< a rate frame's sample number was out of sequence
  bool drill_sequence_error{false};
  bool actuator_fault{false};      ///< the actuator monitor found a faulty axis
  bool estimate_inconsistent{false};
  bool bus_off{false};
  bool overrun{false};             ///< the rate group skipped at least one cycle before this one
  bool command_invalid{false};
  bool ground_e2e_error{false};
};

struct FaultConfig {
  int rate_stale_cycles{2};       ///< cycles without a new rate sample, beyond the gyro's own
                                  ///< gap, before kFaultRateStale
  int drill_stale_cycles{2};      ///< the same for kFaultDrillStale
  int overrun_cycles_to_safe{3};  ///< consecutive overrun cycles before kFaultOverrunPersistent
  double rate_max_age_s{2.5};     ///< age of the newest valid rate sample beyond which the loop
                                  ///< is not trusted (kFaultSensorDataOld): a 1 Hz gyro that
                                  ///< lost one sample, delayed by 2 cycles, is still below
  double drill_max_age_s{3.5};    ///< the same for the drill sample (dead-reckoned meanwhile):
                                  ///< a 1 Hz drill sensor that lost two samples is below
};

struct FaultState {
  std::uint16_t rate_missing{0};   ///< consecutive cycles without a valid rate sample
  std::uint16_t drill_missing{0};
  double rate_age_s{0.0};          ///< time since the last valid rate sample (saturates)
  double drill_age_s{0.0};
  std::uint16_t overrun_run{0};
  std::uint32_t active{0};
  std::uint32_t latched{0};
};

/// True if the configuration is usable (all counts in [1, 1000], ages in (0, 60] s).
bool valid(const FaultConfig& cfg);

/// Updates counters and returns this cycle's active fault bits (also stored in state.active,
/// and or-ed into state.latched). Counters saturate, they never wrap.
std::uint32_t update(FaultState& state, const FaultConfig& cfg, const Observations& obs);

/// Clears the latched bits (ground reset-faults command); active conditions re-latch next cycle.
void reset_latched(FaultState& state);

}  // namespace spinhold::modes
