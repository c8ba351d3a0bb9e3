#include "fsw/modes/modes.hpp"

namespace spinhold::modes {
namespace {

void enter(ModeState& s, Mode m) {
  if (s.mode != m) {
    s.mode = m;
    s.transitions = s.transitions < 0xFFFFFFFFu ? s.transitions + 1u : s.transitions;
  }
  s.good_cycles = 0;
}

}  // namespace

bool valid(const ModeConfig& cfg) { return cfg.recovery_cycles >= 1 && cfg.recovery_cycles <= 10; }

ModeEvents update(ModeState& s, const ModeConfig& cfg, const ModeInputs& in) {
  ModeEvents ev;
  if (in.command == Command::kDisarm) {
    ev.disarmed = s.mode != Mode::kStandby;
    ev.calibration_stopped = s.mode == Mode::kCalibrate;
    s.engage_requested = false;
    enter(s, Mode::kStandby);
    return ev;
  }
  switch (s.mode) {
    case Mode::kStandby:
      if (in.extraction_started || in.command == Command::kArm) s.engage_requested = true;
      if (s.engage_requested && in.capture_ready) {
        s.engage_requested = false;
        ev.engaged = true;
        enter(s, in.untrustworthy ? Mode::kSafe : Mode::kActive);
      } else if (in.calibrate && in.capture_ready && !in.untrustworthy) {
        ev.calibration_started = true;
        enter(s, Mode::kCalibrate);
      }
      break;
    case Mode::kCalibrate:
      // The drill (or the ground) does not wait: engage as from standby (MOD-41).
      if (in.extraction_started || in.command == Command::kArm) {
        ev.calibration_stopped = !in.calibration_done;
        ev.engaged = true;
        enter(s, in.untrustworthy ? Mode::kSafe : Mode::kActive);
      } else if (in.untrustworthy || in.calibration_done) {
        ev.calibration_stopped = !in.calibration_done;
        enter(s, Mode::kStandby);
      }
      break;
    case Mode::kActive:
      if (in.untrustworthy) enter(s, Mode::kSafe);
      break;
    case Mode::kSafe:
      if (in.untrustworthy) {
        s.good_cycles = 0;
      } else {
        if (s.good_cycles < 0xFFFFu) ++s.good_cycles;
        if (s.good_cycles >= cfg.recovery_cycles) {
          ev.resumed = true;
          enter(s, Mode::kActive);
        }
      }
      break;
  }
  return ev;
}

}  // namespace spinhold::modes
