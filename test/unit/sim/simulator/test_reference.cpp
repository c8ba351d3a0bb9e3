// SIM-11: the truth reference (torque-free motion) and the attitude error it measures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/simulator/reference.hpp"

namespace sim = spinhold::simulator;
using spinhold::Mat3;
using spinhold::Vec3;

TEST(TruthReference, PrincipalSpinTurnsUniformly) {
  const Mat3 I = Vec3(1.5e8, 5.5e8, 5.8e8).asDiagonal();
  const Vec3 w0(0, 0, 8.7e-4);
  sim::TruthReference r(I, w0);
  for (int k = 0; k < 1000; ++k) r.advance(0.1);
  EXPECT_NEAR((r.omega_radps() - w0).norm(), 0.0, 1e-18);
  // Closed form: rotation about z by |w| t.
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(8.7e-4 * 100.0, Vec3::UnitZ()));
  EXPECT_NEAR(sim::attitude_angle_rad(r.attitude(), expected), 0.0, 1e-12);
}

TEST(TruthReference, NutatingSpinConservesInertialMomentumAndEnergy) {
  Mat3 I;
  I << 1.6e8, 1.0e7, -2.0e7, 1.0e7, 5.5e8, 3.0e6, -2.0e7, 3.0e6, 5.7e8;
  const Vec3 w0(6.114e-4, 4.442e-4, 4.363e-4);
  sim::TruthReference r(I, w0);
  const Vec3 H0 = I * w0;
  const double T0 = 0.5 * w0.dot(I * w0);
  for (int k = 0; k < 36000; ++k) r.advance(0.5);  // 5 h, about one polhode period
  const Vec3 w = r.omega_radps();
  const Vec3 H_inertial = r.attitude() * (I * w);
  EXPECT_LT((H_inertial - H0).norm() / H0.norm(), 1e-10);
  EXPECT_NEAR(0.5 * w.dot(I * w) / T0, 1.0, 1e-10);
  EXPECT_GT((w - w0).norm(), 1e-5);  // it did nutate
}

// SIM-11: the node-to-node RK4 with Hermite interpolation in between follows an independent
// fine-step integration (RK4 at 0.01 s on the rate form and the quaternion) of a nutating
// spin, sampled every 0.1 s over an hour: the rate to 1e-13 of |w0|, the attitude to 2e-12 rad
// (measured 3e-14 and 5e-13, which is the fine route's own rounding: the former every-0.1 s
// RK4 gave the same).
TEST(TruthReference, FollowsFineStepIntegrationBetweenNodes) {
  Mat3 I;
  I << 1.6e8, 1.0e7, -2.0e7, 1.0e7, 5.5e8, 3.0e6, -2.0e7, 3.0e6, 5.7e8;
  const Vec3 w0(6.114e-4, 4.442e-4, 4.363e-4);
  sim::TruthReference r(I, w0);
  const Mat3 inv = I.inverse();
  Vec3 w = w0;
  Eigen::Vector4d q(1.0, 0.0, 0.0, 0.0);
  auto f = [&](const Vec3& x, const Eigen::Vector4d& p, Vec3& dx, Eigen::Vector4d& dp) {
    dx = -(inv * x.cross(I * x));
    dp = sim::quaternion_rate(p, x);
  };
  double worst_rate = 0.0, worst_angle = 0.0;
  for (int k = 0; k < 36000; ++k) {
    r.advance(0.1);
    for (int j = 0; j < 10; ++j) {
      const double h = 0.01;
      Vec3 k1, k2, k3, k4;
      Eigen::Vector4d l1, l2, l3, l4;
      f(w, q, k1, l1);
      f(w + 0.5 * h * k1, q + 0.5 * h * l1, k2, l2);
      f(w + 0.5 * h * k2, q + 0.5 * h * l2, k3, l3);
      f(w + h * k3, q + h * l3, k4, l4);
      w += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      q += h / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
      q.normalize();
    }
    worst_rate = std::fmax(worst_rate, (r.omega_radps() - w).norm() / w0.norm());
    worst_angle = std::fmax(
        worst_angle, sim::attitude_angle_rad(r.attitude(), Eigen::Quaterniond(q[0], q[1], q[2], q[3])));
  }
  std::printf("VALIDATION truth_reference_vs_fine_rk4 rate_rel=%.2e angle_rad=%.2e\n",
              worst_rate, worst_angle);
  EXPECT_LT(worst_rate, 1e-13);
  EXPECT_LT(worst_angle, 2e-12);
  EXPECT_GT((w - w0).norm(), 1e-6);  // it nutated
}

TEST(AttitudeAngle, SmallAnglesStayAccurate) {
  const Eigen::Quaterniond a = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond b(Eigen::AngleAxisd(1e-9, Vec3(1, 2, 3).normalized()));
  EXPECT_NEAR(sim::attitude_angle_rad(a, b), 1e-9, 1e-20);
  const Eigen::Quaterniond c(Eigen::AngleAxisd(3.0, Vec3::UnitX()));
  EXPECT_NEAR(sim::attitude_angle_rad(a, c), 3.0, 1e-12);
}
