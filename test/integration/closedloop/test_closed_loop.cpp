// In-process closed loop on the reference scenario (requirements TSK-2x in docs/sdd/task.md):
// flight task + FULL truth plant + truth mass model, torque command through the codec.
#include <gtest/gtest.h>

#include <cstdio>

#include "test/integration/closedloop/harness.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"

namespace spinhold::testing {
namespace {

// TSK-20: reference scenario, correct prior: peak |w - w_ref| / |w0| <= 1e-3 over the
// extraction and 5 min after, with every torque axis within +-1000 N m.
TEST(ClosedLoop, ReferenceScenarioMeetsTrackingTarget) {
  const task::FswConfig cfg = reference_fsw_config();
  ClosedLoop loop(LoopOptions{}, cfg, hinf::generated::kReference);
  loop.run_until(0.0);
  // Not engaged before the drill starts (the 15 s standby ends in the calibration's first
  // quiet window: no pulse yet).
  EXPECT_TRUE(loop.last().mode == modes::Mode::kStandby ||
              loop.last().mode == modes::Mode::kCalibrate);
  EXPECT_TRUE(loop.last().torque_Nm.isZero());
  loop.run_until(1500.0);
  std::printf("peak |w - w_ref|/|w0| = %.3e, peak |torque axis| = %.1f N m, mode %d, faults %x\n",
              loop.peak_rel_error(), loop.peak_torque_Nm(), static_cast<int>(loop.last().mode),
              loop.last().faults_latched);
  EXPECT_EQ(loop.last().mode, modes::Mode::kActive);
  EXPECT_EQ(loop.last().faults_latched, 0u);
  EXPECT_LE(loop.peak_rel_error(), 1e-3);
  EXPECT_LE(loop.peak_torque_Nm(), 1000.0);
  EXPECT_GT(loop.peak_torque_Nm(), 10.0);  // the loop really worked for it
}

}  // namespace
}  // namespace spinhold::testing
