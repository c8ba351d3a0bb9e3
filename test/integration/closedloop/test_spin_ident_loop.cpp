// Closed loop with a truth whose principal axes are not the prior's (REF-13 in
// docs/sdd/reference.md): flight task + FULL truth plant, the prior of reference.cfg.
#include <gtest/gtest.h>

#include <cstdio>

#include "test/integration/closedloop/harness.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"

namespace spinhold::testing {
namespace {

struct Result {
  double peak_rel_error{0.0};
  reference::SpinVerdict verdict{reference::SpinVerdict::kUndecided};
  double separation{0.0};
  modes::Mode mode{modes::Mode::kStandby};
};

// R2 at 0.7 and R3 at 1.3 of the prior's densities: the drill column crosses both, so the
// load cells see nearly the prior's mass while I_G0's principal axes turn. The truth spins
// about its own maximum-inertia axis: its torque-free motion is a constant rate.
Result run(double spin_test_sigmas) {
  task::FswConfig cfg = reference_fsw_config();
  cfg.estimator.spin_test_sigmas = spin_test_sigmas;
  LoopOptions opt;
  opt.truth.body.boxes[1].density_kgpm3 *= 0.7;
  opt.truth.body.boxes[2].density_kgpm3 *= 1.3;
  ClosedLoop loop(opt, cfg, hinf::generated::kReference);
  loop.run_until(1500.0);
  Result r;
  r.peak_rel_error = loop.peak_rel_error();
  r.verdict = loop.fsw().capture.ident.verdict;
  r.separation = loop.fsw().capture.ident.separation;
  r.mode = loop.last().mode;
  return r;
}

// REF-13: the standby spin is identified steady and the reference is built and re-based with
// P_u(I_G0): the error against the true torque-free motion is at most a tenth of the
// error with the prior kept (identification off) and <= 2e-3, and both loops stay active.
TEST(ClosedLoopIdent, SteadySpinKeepsTheTruePrincipalAxis) {
  const Result with = run(3.5);
  const Result without = run(0.0);
  std::printf("peak |w - w_ref,true|/|w0|: identified %.3e (verdict %d, d %.1f), prior kept %.3e\n",
              with.peak_rel_error, static_cast<int>(with.verdict), with.separation,
              without.peak_rel_error);
  EXPECT_EQ(with.verdict, reference::SpinVerdict::kSteady);
  EXPECT_EQ(without.verdict, reference::SpinVerdict::kUndecided);
  EXPECT_EQ(with.mode, modes::Mode::kActive);
  EXPECT_EQ(without.mode, modes::Mode::kActive);
  EXPECT_LE(with.peak_rel_error, 0.1 * without.peak_rel_error);
  EXPECT_LE(with.peak_rel_error, 2e-3);
}

}  // namespace
}  // namespace spinhold::testing
