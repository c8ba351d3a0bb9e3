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
