// The calibration manoeuvre in the closed loop (TSK-41..45 in docs/sdd/task.md,
// docs/sdd/calibration.md): flight task + FULL truth plant, the prior of reference.cfg.
#include <gtest/gtest.h>

#include <cstdio>

#include "fsw/hinf/generated/reference_controller.hpp"
#include "test/integration/closedloop/harness.hpp"

namespace spinhold::testing {
namespace {

// Issue 15's case: R2 at 0.7 of the prior's density. The load cells see it only as the drill
// crosses R2; I_G0 (moments and principal axes) differs from the prior's from the start.
TEST(TaskCalibration, IdentifiesTheBodyTheDensityPriorCannotSee) {
  task::FswConfig cfg = reference_fsw_config();
  cfg.calibration.enabled = true;  // reference.cfg keeps it off (its scenario's 15 s standby)
  cfg.calibration.thruster_scale_sigma = 0.0;  // the harness's thrusters are exact (CAL-12)
  cfg.calibration.thruster_misalignment_sigma_rad = 0.0;
  LoopOptions opt;
  opt.truth.body.boxes[1].density_kgpm3 *= 0.7;
  opt.start_s = -250.0;
  massprops::Model truth, prior;
  ASSERT_TRUE(truth.init(opt.truth).ok());
  ASSERT_TRUE(prior.init(cfg.prior).ok());
  const Mat3 i_true = truth.initial().inertia_G_kgm2;
  const Mat3 i_prior = prior.initial().inertia_G_kgm2;
  ClosedLoop loop(opt, cfg, hinf::generated::kReference);
  loop.run_until(-1.0);
  const task::State& s = loop.fsw();
  ASSERT_EQ(s.calibration.outcome, calibration::Outcome::kIdentified);
  EXPECT_EQ(loop.last().calibration, calibration::Outcome::kIdentified);
  EXPECT_EQ(loop.last().mode, modes::Mode::kStandby);
  EXPECT_TRUE(loop.last().torque_Nm.isZero());
  const calibration::Result& r = s.calibration.result;
  // Each element within 4 sigma of its own covariance; closer than the prior.
  const calibration::Theta err = calibration::theta_of(r.inertia_kgm2) - calibration::theta_of(i_true);
  for (int i = 0; i < 6; ++i)
    EXPECT_LE(std::abs(err(i)), 4.0 * std::sqrt(r.covariance(i, i))) << "element " << i;
  const double id_err = (r.inertia_kgm2 - i_true).norm() / i_true.norm();
  const double prior_err = (i_prior - i_true).norm() / i_true.norm();
  std::printf("|I - I_true|/|I_true|: identified %.2e (sigma(Ixx)/Ixx %.2e), prior %.2e; "
              "chi2 %.1f (dof %d), noise %.2e rad/s\n",
              id_err, std::sqrt(r.covariance(0, 0)) / i_true(0, 0), prior_err, r.chi2, r.dof,
              r.noise_sigma_radps);
  // R2 x 0.7 moves I_G0 by 1.7 %; the identification's 1 sigma is ~0.6 % per moment here.
  EXPECT_LT(id_err, 0.5 * prior_err);
  // The spin went back where it was: the excursion is gone before the drill starts.
  EXPECT_LT(loop.rel_error_now(), 0.1 * cfg.calibration.excursion_fraction);
  // The extraction: the reference follows the true torque-free motion.
  loop.run_until(1200.0);
  EXPECT_EQ(loop.last().mode, modes::Mode::kActive);
  std::printf("peak |w - w_ref,true|/|w0| over the extraction: %.3e\n", loop.peak_rel_error());
  EXPECT_LE(loop.peak_rel_error(), 1e-3);
  // The estimator's inertia is offset by the identified I_G0's difference from the prior's.
  const Mat3 est = loop.last().telemetry.inertia_G_kgm2;
  const Mat3 model = s.estimator.properties().inertia_G_kgm2;
  EXPECT_LT((est - model - (r.inertia_kgm2 - s.estimator.initial_inertia_kgm2())).norm(),
            1e-9 * i_true.norm());
}

// TSK-41/TSK-42: a nutating spin (0.05 rad off the principal axis of a body whose R2 the prior
// has wrong): after the manoeuvre the capture starts again with the identified inertia, the
// standby test calls the spin nutating against it, and the reference follows the true
// torque-free nutation. (Capturing through the manoeuvre with the prior's inertia started the
// reference 2.9e-3 of |w0| off, growing to 5.5e-3 over the extraction: campaign run 48.)
TEST(TaskCalibration, NutatingSpinIsFollowedWithTheIdentifiedInertia) {
  task::FswConfig cfg = reference_fsw_config();
  cfg.calibration.enabled = true;
  LoopOptions opt;
  opt.truth.body.boxes[1].density_kgpm3 *= 0.7;
  opt.start_s = -250.0;
  opt.nutation_rad = 0.05;
  ClosedLoop loop(opt, cfg, hinf::generated::kReference);
  loop.run_until(-1.0);
  ASSERT_EQ(loop.fsw().calibration.outcome, calibration::Outcome::kIdentified);
  loop.run_until(1200.0);
  EXPECT_EQ(loop.last().mode, modes::Mode::kActive);
  EXPECT_EQ(loop.fsw().capture.ident.verdict, reference::SpinVerdict::kNutating);
  std::printf("nutating 0.05 rad: peak |w - w_ref,true|/|w0| over the extraction %.3e\n",
              loop.peak_rel_error());
  EXPECT_LE(loop.peak_rel_error(), 1e-3);
}

// MOD-41/TSK-45: the drill starts while the first pulse is held: the calibration stops
// (DRILL_MOVED), the task engages at once on the prior, and the reference, started from the
// spin captured before the pulse, brings the body back; never SAFE.
TEST(TaskCalibration, DrillDuringCalibrationEngagesOnThePrior) {
  task::FswConfig cfg = reference_fsw_config();
  cfg.calibration.enabled = true;
  LoopOptions opt;
  opt.start_s = -60.0;  // capture to -50 s, W0 to -20 s, +x pulse, then the plateau W1
  ClosedLoop loop(opt, cfg, hinf::generated::kReference);
  loop.run_until(-1.0);
  EXPECT_EQ(loop.last().mode, modes::Mode::kCalibrate);
  EXPECT_EQ(loop.last().calibration, calibration::Outcome::kRunning);
  const double displaced = loop.rel_error_now();
  EXPECT_GT(displaced, 0.5 * cfg.calibration.excursion_fraction);
  bool safe = false;
  loop.run_until(200.0, [&](int, double, CycleTamper&) {
    safe = safe || loop.last().mode == modes::Mode::kSafe;
  });
  EXPECT_FALSE(safe);
  EXPECT_EQ(loop.last().mode, modes::Mode::kActive);
  EXPECT_EQ(loop.last().calibration, calibration::Outcome::kDrillMoved);
  EXPECT_FALSE(calibration::identified(loop.fsw().calibration));
  std::printf("displaced %.2e of |w0| at the drill's start, %.2e 200 s later\n", displaced,
              loop.rel_error_now());
  EXPECT_LT(loop.rel_error_now(), 0.2 * displaced);
}

}  // namespace
}  // namespace spinhold::testing
