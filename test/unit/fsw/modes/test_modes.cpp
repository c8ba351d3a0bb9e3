// Tests for fsw/modes mode manager (requirements MOD-xx in docs/sdd/modes.md).
#include <gtest/gtest.h>

#include "fsw/modes/modes.hpp"

namespace spinhold::modes {
namespace {

ModeInputs ready() {
  ModeInputs in;
  in.capture_ready = true;
  return in;
}

// MOD-01: standby stays standby until extraction starts or arm, then engages.
TEST(Modes, EngagesAtExtractionStart) {
  ModeState s;
  ModeConfig c;
  EXPECT_FALSE(update(s, c, ready()).engaged);
  EXPECT_EQ(s.mode, Mode::kStandby);
  ModeInputs in = ready();
  in.extraction_started = true;
  EXPECT_TRUE(update(s, c, in).engaged);
  EXPECT_EQ(s.mode, Mode::kActive);
}

TEST(Modes, EngagesOnArmCommand) {
  ModeState s;
  ModeInputs in = ready();
  in.command = Command::kArm;
  EXPECT_TRUE(update(s, ModeConfig{}, in).engaged);
  EXPECT_EQ(s.mode, Mode::kActive);
}

// MOD-02: an engage request waits for the spin capture.
TEST(Modes, EngageWaitsForCapture) {
  ModeState s;
  ModeInputs in;
  in.extraction_started = true;
  in.capture_ready = false;
  EXPECT_FALSE(update(s, ModeConfig{}, in).engaged);
  EXPECT_EQ(s.mode, Mode::kStandby);
  EXPECT_TRUE(update(s, ModeConfig{}, ready()).engaged);  // request was remembered
  EXPECT_EQ(s.mode, Mode::kActive);
}

// MOD-03: untrustworthy -> safe in the same cycle; recovery after recovery_cycles good ones.
TEST(Modes, SafeAndRecovery) {
  ModeState s;
  ModeConfig c;
  c.recovery_cycles = 5;
  ModeInputs arm = ready();
  arm.command = Command::kArm;
  update(s, c, arm);
  ModeInputs bad = ready();
  bad.untrustworthy = true;
  update(s, c, bad);
  EXPECT_EQ(s.mode, Mode::kSafe);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FALSE(update(s, c, ready()).resumed);
    EXPECT_EQ(s.mode, Mode::kSafe);
  }
  update(s, c, bad);  // a relapse restarts the count
  for (int i = 0; i < 4; ++i) update(s, c, ready());
  EXPECT_EQ(s.mode, Mode::kSafe);
  EXPECT_TRUE(update(s, c, ready()).resumed);
  EXPECT_EQ(s.mode, Mode::kActive);
}

// MOD-04: engaging while faulty goes straight to safe.
TEST(Modes, EngageWhileFaultyGoesSafe) {
  ModeState s;
  ModeInputs in = ready();
  in.extraction_started = true;
  in.untrustworthy = true;
  EXPECT_TRUE(update(s, ModeConfig{}, in).engaged);
  EXPECT_EQ(s.mode, Mode::kSafe);
}

// MOD-05: disarm returns to standby from any mode.
TEST(Modes, DisarmFromAnyMode) {
  ModeState s;
  ModeInputs arm = ready();
  arm.command = Command::kArm;
  update(s, ModeConfig{}, arm);
  ModeInputs dis;
  dis.command = Command::kDisarm;
  EXPECT_TRUE(update(s, ModeConfig{}, dis).disarmed);
  EXPECT_EQ(s.mode, Mode::kStandby);
  EXPECT_EQ(s.transitions, 2u);
}

// MOD-40: with a calibration wanted, a ready capture goes to CALIBRATE (not while faulty),
// and the end of the calibration returns to STANDBY; an engage request then engages.
TEST(Modes, CalibrateBetweenCaptureAndActive) {
  ModeState s;
  ModeInputs in;
  in.calibrate = true;
  EXPECT_FALSE(update(s, ModeConfig{}, in).calibration_started);  // capture not ready
  EXPECT_EQ(s.mode, Mode::kStandby);
  in.capture_ready = true;
  in.untrustworthy = true;
  EXPECT_FALSE(update(s, ModeConfig{}, in).calibration_started);  // faulty: wait
  in.untrustworthy = false;
  EXPECT_TRUE(update(s, ModeConfig{}, in).calibration_started);
  EXPECT_EQ(s.mode, Mode::kCalibrate);
  EXPECT_FALSE(update(s, ModeConfig{}, in).calibration_started);  // once
  EXPECT_EQ(s.mode, Mode::kCalibrate);
  in.calibrate = false;
  in.calibration_done = true;
  const ModeEvents ev = update(s, ModeConfig{}, in);
  EXPECT_FALSE(ev.calibration_stopped);
  EXPECT_EQ(s.mode, Mode::kStandby);
  in.extraction_started = true;
  EXPECT_TRUE(update(s, ModeConfig{}, in).engaged);
  EXPECT_EQ(s.mode, Mode::kActive);
}

// MOD-41: extraction start or ARM during CALIBRATE engages at once (the calibration is
// stopped); MOD-42: an untrustworthy fault returns to STANDBY, never SAFE; DISARM stops it.
TEST(Modes, CalibrationIsStoppedByDrillFaultOrDisarm) {
  ModeInputs cal;
  cal.calibrate = true;
  cal.capture_ready = true;
  for (int how = 0; how < 4; ++how) {
    ModeState s;
    update(s, ModeConfig{}, cal);
    ASSERT_EQ(s.mode, Mode::kCalibrate);
    ModeInputs in = cal;
    if (how == 0) in.extraction_started = true;
    if (how == 1) in.command = Command::kArm;
    if (how == 2) in.untrustworthy = true;
    if (how == 3) in.command = Command::kDisarm;
    const ModeEvents ev = update(s, ModeConfig{}, in);
    EXPECT_TRUE(ev.calibration_stopped) << how;
    EXPECT_EQ(ev.engaged, how < 2) << how;
    EXPECT_EQ(s.mode, how < 2 ? Mode::kActive : Mode::kStandby) << how;
  }
  // Drill start while faulty engages into SAFE, as from standby (MOD-04).
  ModeState s;
  update(s, ModeConfig{}, cal);
  ModeInputs in = cal;
  in.extraction_started = true;
  in.untrustworthy = true;
  EXPECT_TRUE(update(s, ModeConfig{}, in).engaged);
  EXPECT_EQ(s.mode, Mode::kSafe);
}

TEST(Modes, ConfigValidation) {
  ModeConfig c;
  EXPECT_TRUE(valid(c));
  c.recovery_cycles = 11;
  EXPECT_FALSE(valid(c));
  c.recovery_cycles = 0;
  EXPECT_FALSE(valid(c));
}

}  // namespace
}  // namespace spinhold::modes
