#pragma once
// Mode manager: standby -> active at extraction start or on an arm command; active -> safe
// (zero torque) in the cycle an untrustworthy fault is active; safe -> active again after
// recovery_cycles consecutive fault-free cycles. Disarm returns to standby from any mode.
// Calibration (docs/sdd/modes.md, MOD-40..43): standby -> calibrate once the capture is ready
// and a calibration is wanted; calibrate -> standby when it ends or on an untrustworthy fault;
// calibrate -> active (as from standby) at extraction start or on an arm command, which
// abandons the calibration. A failed calibration never leads to SAFE by itself.
#include <cstdint>

namespace spinhold::modes {

enum class Mode : std::uint8_t { kStandby = 0, kActive = 1, kSafe = 2, kCalibrate = 3 };

/// Ground commands (ground command frame).
enum class Command : std::uint8_t { kNone = 0, kArm = 1, kDisarm = 2, kResetFaults = 3 };

struct ModeConfig {
  int recovery_cycles{5};  ///< fault-free cycles in safe mode before returning to active
};

struct ModeInputs {
  bool untrustworthy{false};       ///< an untrustworthy fault is active this cycle
  bool extraction_started{false};  ///< the drill reports the core moving out
  bool capture_ready{false};       ///< the spin capture has converged (reference can start)
  bool calibrate{false};           ///< a calibration is wanted (enabled, not yet run)
  bool calibration_done{false};    ///< the calibration has ended (any outcome)
  Command command{Command::kNone};
};

/// What happened this cycle; the task acts on these.
struct ModeEvents {
  bool engaged{false};   ///< standby -> active/safe: start the reference, reset the controller
  bool resumed{false};   ///< safe -> active (bumpless: the controller kept tracking in safe)
  bool disarmed{false};  ///< -> standby: drop the reference, capture again
  bool calibration_started{false};  ///< standby -> calibrate: start the manoeuvre
  bool calibration_stopped{false};  ///< calibrate -> another mode before the manoeuvre ended
};

struct ModeState {
  Mode mode{Mode::kStandby};
  bool engage_requested{false};  ///< extraction start or arm seen, waiting for capture_ready
  std::uint16_t good_cycles{0};  ///< consecutive fault-free cycles while safe
  std::uint32_t transitions{0};
};

/// True if the configuration is usable (recovery_cycles in [1, 10]: the task promises to
/// recover within 10 cycles of good data).
bool valid(const ModeConfig& cfg);

/// Advances the mode by one cycle. Torque may be non-zero only if the returned mode is kActive
/// or kCalibrate (the manoeuvre's pulses).
ModeEvents update(ModeState& state, const ModeConfig& cfg, const ModeInputs& in);

}  // namespace spinhold::modes
