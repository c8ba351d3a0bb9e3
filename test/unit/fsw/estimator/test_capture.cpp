// Tests for the spin capture (requirements EST-1x in docs/sdd/estimator.md).
#include <gtest/gtest.h>

#include <cmath>

#include "fsw/estimator/capture.hpp"
#include "test/unit/fsw/estimator/truth.hpp"

namespace spinhold::estimator {
namespace {

// EST-10: a nutating torque-free spin measured with noise is captured with the noise
// reduced by about sqrt(g / (2 - g)), and without lag (the model follows the nutation).
TEST(SpinCapture, FollowsNutationAndAveragesNoise) {
  const Mat3 inertia = (Mat3() << 1.9e8, 1.2e7, -3.0e7, 1.2e7, 5.4e8, 8.0e6, -3.0e7, 8.0e6, 5.6e8)
                           .finished();
  reference::TorqueFree truth = reference::make_reference(inertia, massprops::thesis_spin_radps());
  SpinCapture c;
  testing::Noise noise;
  const double sigma = 1e-6, gain = 0.05, dt = 0.1;
  double sq = 0.0;
  int n = 0;
  for (int k = 0; k < 3000; ++k) {
    if (k > 0) {
      ASSERT_TRUE(reference::propagate(truth, dt));
    }
    const Vec3 w = reference::rate_radps(truth);
    const Vec3 meas = w + sigma * Vec3{noise.normal(), noise.normal(), noise.normal()};
    ASSERT_TRUE(capture_update(c, inertia, &meas, true, gain, dt));
    if (k >= 500) {
      sq += (captured_rate_radps(c) - w).squaredNorm() / 3.0;
      ++n;
    }
  }
  const double rms = std::sqrt(sq / n);
  const double expected = sigma * std::sqrt(gain / (2.0 - gain));
  EXPECT_LT(rms, 1.5 * expected);
  EXPECT_GT(rms, 0.5 * expected);
  EXPECT_EQ(c.cycles, 3000u);
}

// EST-11: missing samples only propagate; a reset forgets everything.
TEST(SpinCapture, PropagatesWithoutSamplesAndResets) {
  const Mat3 inertia = Vec3{2e8, 5e8, 6e8}.asDiagonal();
  SpinCapture c;
  EXPECT_TRUE(capture_update(c, inertia, nullptr, false, 0.05, 0.1));
  EXPECT_EQ(c.cycles, 0u);
  const Vec3 w{1e-4, 2e-4, 8e-4};
  ASSERT_TRUE(capture_update(c, inertia, &w, true, 0.05, 0.1));
  ASSERT_TRUE(capture_update(c, inertia, nullptr, false, 0.05, 0.1));
  EXPECT_EQ(c.cycles, 1u);
  EXPECT_LT((captured_rate_radps(c) - w).norm(), 1e-3 * w.norm());
  capture_reset(c);
  EXPECT_EQ(captured_rate_radps(c), Vec3::Zero());
}

// EST-12: the capture keeps its fresh samples (a repeat is filtered, not counted) for the
// identification; a steady verdict makes the samples' mean the captured rate, threshold 0
// switches the identification off, and a reset forgets the verdict.
TEST(SpinCapture, IdentifiesASteadySpinFromFreshSamples) {
  const Mat3 truth = Vec3{1.5e8, 5.5e8, 5.8e8}.asDiagonal();
  const Mat3 r = Eigen::AngleAxisd(0.03, Vec3::UnitX()).toRotationMatrix();
  const Mat3 prior = r * truth * r.transpose();
  const Vec3 w = 8.7e-4 * Vec3::UnitZ();
  SpinCapture c;
  testing::Noise noise;
  for (int k = 0; k < 300; ++k) {
    const Vec3 meas = w + 1e-8 * Vec3{noise.normal(), noise.normal(), noise.normal()};
    const bool fresh = k % 3 != 2;  // a slower sensor: every third cycle repeats
    ASSERT_TRUE(capture_update(c, prior, &meas, fresh, 0.05, 0.1));
  }
  EXPECT_EQ(c.cycles, 300u);
  EXPECT_EQ(c.samples.count, 200u);
  capture_identify(c, prior, 0.0, 0.0);
  EXPECT_EQ(c.ident.verdict, reference::SpinVerdict::kUndecided);
  const Vec3 filtered = captured_rate_radps(c);
  capture_identify(c, prior, 3.5, 0.0);
  ASSERT_EQ(c.ident.verdict, reference::SpinVerdict::kSteady);
  EXPECT_EQ(captured_rate_radps(c), c.ident.mean_rate_radps);
  EXPECT_NE(captured_rate_radps(c), filtered);
  // Independent: the mean of 200 samples is within 4 sigma / sqrt(200) of the rate per axis.
  EXPECT_LE((c.ident.mean_rate_radps - w).cwiseAbs().maxCoeff(), 4.0 * 1e-8 / std::sqrt(200.0));
  capture_reset(c);
  EXPECT_EQ(c.ident.verdict, reference::SpinVerdict::kUndecided);
  EXPECT_EQ(c.samples.count, 0u);
}

}  // namespace
}  // namespace spinhold::estimator
