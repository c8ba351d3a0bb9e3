// SIM-11: the truth reference (torque-free motion) and the attitude error it measures.
#include <gtest/gtest.h>

#include <cmath>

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

TEST(AttitudeAngle, SmallAnglesStayAccurate) {
  const Eigen::Quaterniond a = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond b(Eigen::AngleAxisd(1e-9, Vec3(1, 2, 3).normalized()));
  EXPECT_NEAR(sim::attitude_angle_rad(a, b), 1e-9, 1e-20);
  const Eigen::Quaterniond c(Eigen::AngleAxisd(3.0, Vec3::UnitX()));
  EXPECT_NEAR(sim::attitude_angle_rad(a, c), 3.0, 1e-12);
}
