// Tests for fsw/reference (requirements REF-xx in docs/sdd/reference.md).
#include <gtest/gtest.h>

#include <cmath>

#include "fsw/reference/torque_free.hpp"

namespace spinhold::reference {
namespace {

Mat3 triaxial_inertia() {
  // A rotated, non-diagonal, triaxial inertia of the size of the reference body.
  Mat3 d = Vec3{1.5e8, 5.5e8, 5.8e8}.asDiagonal();
  const Mat3 r = Eigen::AngleAxisd(0.4, Vec3{0.3, -0.5, 0.8}.normalized()).toRotationMatrix();
  return r * d * r.transpose();
}

const Vec3 kThesisRate{6.114e-4, 4.442e-4, 4.363e-4};

// Independent route: classical RK4 on the rate form I w' = -w x I w.
Vec3 rk4_rate(const Mat3& inertia, Vec3 w, double dt, int steps) {
  const Mat3 inv = inertia.inverse();
  auto f = [&](const Vec3& x) -> Vec3 { return -(inv * x.cross(inertia * x)); };
  for (int i = 0; i < steps; ++i) {
    const Vec3 k1 = f(w);
    const Vec3 k2 = f(w + 0.5 * dt * k1);
    const Vec3 k3 = f(w + 0.5 * dt * k2);
    const Vec3 k4 = f(w + dt * k3);
    w += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return w;
}

// REF-01: |H_r| and energy are conserved over a day at the task rate.
TEST(TorqueFree, ConservesMomentumAndEnergyOverADay) {
  TorqueFree ref = make_reference(triaxial_inertia(), kThesisRate);
  ASSERT_TRUE(ref.valid);
  const double h0 = ref.momentum_Nms.norm();
  const double e0 = kinetic_energy_J(ref);
  for (int i = 0; i < 864000; ++i) ASSERT_TRUE(propagate(ref, 0.1));
  EXPECT_LT(std::abs(ref.momentum_Nms.norm() - h0) / h0, 1e-12);
  EXPECT_LT(std::abs(kinetic_energy_J(ref) - e0) / e0, 1e-12);
}

// REF-02: axisymmetric body against the closed form (w1 + i w2 turns at lambda).
TEST(TorqueFree, AxisymmetricMatchesClosedFormAfterADay) {
  const double a = 3.0e8, c = 5.0e8;
  const Mat3 inertia = Vec3{a, a, c}.asDiagonal();
  const Vec3 w0{3.0e-4, 0.0, 8.0e-4};
  TorqueFree ref = make_reference(inertia, w0);
  const double dt = 0.1;
  const int steps = 864000;
  for (int i = 0; i < steps; ++i) ASSERT_TRUE(propagate(ref, dt));
  const double lambda = (c - a) / a * w0.z();
  const double t = dt * steps;
  const Vec3 expected{w0.x() * std::cos(lambda * t), w0.x() * std::sin(lambda * t), w0.z()};
  EXPECT_LT((rate_radps(ref) - expected).norm() / w0.norm(), 1e-9);
}

// REF-03: nutating triaxial reference against fine-step RK4 over 6 h.
TEST(TorqueFree, TriaxialMatchesFineRk4) {
  const Mat3 inertia = triaxial_inertia();
  TorqueFree ref = make_reference(inertia, kThesisRate);
  for (int i = 0; i < 216000; ++i) ASSERT_TRUE(propagate(ref, 0.1));
  const Vec3 expected = rk4_rate(inertia, kThesisRate, 0.5, 43200);
  const Vec3 got = rate_radps(ref);
  EXPECT_LT((got - expected).norm() / kThesisRate.norm(), 1e-9);
  // And the motion really nutates: the rate changed by much more than the tolerance.
  EXPECT_GT((got - kThesisRate).norm() / kThesisRate.norm(), 1e-2);
}

// REF-04: fourth order: halving the step shrinks the error about 16x.
TEST(TorqueFree, IsFourthOrder) {
  const Mat3 inertia = triaxial_inertia();
  const Vec3 w0 = 50.0 * kThesisRate;  // fast, so that truncation dominates rounding
  const Vec3 truth = rk4_rate(inertia, w0, 0.01, 20000);
  auto run = [&](double dt, int n) {
    TorqueFree ref = make_reference(inertia, w0);
    for (int i = 0; i < n; ++i) EXPECT_TRUE(propagate(ref, dt));
    return (rate_radps(ref) - truth).norm();
  };
  const double e1 = run(2.0, 100);
  const double e2 = run(1.0, 200);
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
}

// REF-05: the acceleration is the Euler right-hand side (finite difference of the rate).
TEST(TorqueFree, AccelerationMatchesFiniteDifference) {
  TorqueFree ref = make_reference(triaxial_inertia(), kThesisRate);
  TorqueFree fwd = ref, bwd = ref;
  ASSERT_TRUE(propagate(fwd, 1.0));
  ASSERT_TRUE(propagate(bwd, -1.0));
  const Vec3 fd = (rate_radps(fwd) - rate_radps(bwd)) / 2.0;
  const Vec3 a = acceleration_radps2(ref);
  EXPECT_LT((fd - a).norm() / a.norm(), 1e-6);
}

// REF-07: each propagate() is the Yoshida composition of implicit-midpoint steps solved to
// rounding level: the iteration's early acceptance leaves no more than rounding behind.
// Independent route: the same composition in long double, each implicit equation iterated
// 60 times (far past convergence), from slow (task rate) to the fastest allowed step.
TEST(TorqueFree, StepIsTheConvergedImplicitMidpointComposition) {
  using LVec = Eigen::Matrix<long double, 3, 1>;
  using LMat = Eigen::Matrix<long double, 3, 3>;
  const Mat3 inertia = triaxial_inertia();
  for (const double scale : {1.0, 30.0, 300.0}) {
    for (const double dt : {0.1, 1.0}) {
      const Vec3 w0 = scale * kThesisRate;
      if (dt * w0.norm() > 0.1) continue;
      TorqueFree ref = make_reference(inertia, w0);
      const LMat inv = ref.inertia_inv_perkgm2.cast<long double>();
      LVec h = ref.momentum_Nms.cast<long double>();
      ASSERT_TRUE(propagate(ref, dt));
      const long double c = std::cbrt(2.0L), w1 = 1.0L / (2.0L - c), wm = -c * w1;
      for (const long double w : {w1, wm, w1}) {
        const long double step = w * static_cast<long double>(dt);
        LVec h1 = h;
        for (int i = 0; i < 60; ++i) {
          const LVec hm = 0.5L * (h + h1);
          h1 = h - step * (inv * hm).cross(hm);
        }
        h = h1;
      }
      const Vec3 exact = h.cast<double>();
      // A few roundings of the double evaluation, nothing from the iteration.
      EXPECT_LT((ref.momentum_Nms - exact).cwiseAbs().maxCoeff(),
                8e-16 * exact.cwiseAbs().maxCoeff())
          << "rate x" << scale << ", dt " << dt;
    }
  }
}

// REF-06: invalid inputs give an invalid reference that refuses to move.
TEST(TorqueFree, RejectsInvalidInputs) {
  Mat3 not_pd = Vec3{1.0, 1.0, -1.0}.asDiagonal();
  EXPECT_FALSE(make_reference(not_pd, kThesisRate).valid);
  Mat3 asym = triaxial_inertia();
  asym(0, 1) += 1e6;
  EXPECT_FALSE(make_reference(asym, kThesisRate).valid);
  EXPECT_FALSE(make_reference(triaxial_inertia(), Vec3{std::nan(""), 0.0, 0.0}).valid);
  TorqueFree invalid;
  EXPECT_FALSE(propagate(invalid, 0.1));
  TorqueFree ref = make_reference(triaxial_inertia(), kThesisRate);
  const Vec3 before = ref.momentum_Nms;
  EXPECT_FALSE(propagate(ref, 1e6));   // step far too long for the rate
  EXPECT_FALSE(propagate(ref, std::nan("")));
  EXPECT_EQ(ref.momentum_Nms, before);
}

}  // namespace
}  // namespace spinhold::reference
