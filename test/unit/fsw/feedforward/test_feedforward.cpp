// Tests for fsw/feedforward (requirements FF-xx in docs/sdd/feedforward.md).
#include <gtest/gtest.h>

#include "fsw/feedforward/feedforward.hpp"
#include "fsw/reference/torque_free.hpp"

namespace spinhold::feedforward {
namespace {

const Mat3 kI0 = (Mat3() << 1.9e8, 1.2e7, -3.0e7, 1.2e7, 5.4e8, 8.0e6, -3.0e7, 8.0e6, 5.6e8)
                     .finished();
const Vec3 kW0{6.114e-4, 4.442e-4, 4.363e-4};

// A smooth synthetic extraction: I_G grows by ~15 % over 1200 s, h rises and falls.
MassState synthetic_mass(double t) {
  const double u = t / 1200.0;
  const Mat3 a = (Mat3() << 2.5e7, 1.0e6, 2.0e6, 1.0e6, 8.0e7, -3.0e6, 2.0e6, -3.0e6, 1.0e6)
                     .finished();
  MassState m;
  const double s = 3.0 * u * u - 2.0 * u * u * u, ds = (6.0 * u - 6.0 * u * u) / 1200.0;
  m.inertia_kgm2 = kI0 + s * a;
  m.inertia_rate_kgm2ps = ds * a;
  const Vec3 hv{2.0e4, -4.0e4, 1.0e4};
  const double g = std::sin(3.14159265358979 * u), dg = std::cos(3.14159265358979 * u) *
                                                         3.14159265358979 / 1200.0;
  m.h_Nms = g * hv;
  m.h_rate_Nm = dg * hv;
  return m;
}

// FF-01: the formula equals d/dt(H_ref) + w_r x H_ref computed by central differences of
// H_ref along the propagated reference (an independent route).
TEST(FeedForward, EqualsMomentumBalanceByFiniteDifferences) {
  reference::TorqueFree ref = reference::make_reference(kI0, kW0);
  for (int i = 0; i < 3000; ++i) ASSERT_TRUE(reference::propagate(ref, 0.1));  // t = 300 s
  const double t = 300.0, d = 0.5;
  reference::TorqueFree fwd = ref, bwd = ref;
  ASSERT_TRUE(reference::propagate(fwd, d));
  ASSERT_TRUE(reference::propagate(bwd, -d));
  const Vec3 hp = momentum_ref_Nms(synthetic_mass(t + d), reference::rate_radps(fwd));
  const Vec3 hm = momentum_ref_Nms(synthetic_mass(t - d), reference::rate_radps(bwd));
  const Vec3 w = reference::rate_radps(ref);
  const Vec3 expected = (hp - hm) / (2.0 * d) + w.cross(momentum_ref_Nms(synthetic_mass(t), w));
  const Vec3 got = torque_Nm(synthetic_mass(t), w, reference::acceleration_radps2(ref));
  EXPECT_LT((got - expected).norm() / expected.norm(), 1e-6);
  EXPECT_GT(expected.norm(), 10.0);  // a real torque, not a trivially small one
}

// FF-02: no extraction (I_G = I_G0, h = 0): the torque-free reference needs no torque.
TEST(FeedForward, IsZeroWithoutExtraction) {
  MassState m;
  m.inertia_kgm2 = kI0;
  reference::TorqueFree ref = reference::make_reference(kI0, kW0);
  const Vec3 w = reference::rate_radps(ref);
  const Vec3 tau = torque_Nm(m, w, reference::acceleration_radps2(ref));
  const double gyro = w.cross(kI0 * w).norm();  // each term alone is this large
  EXPECT_GT(gyro, 10.0);
  EXPECT_LT(tau.norm(), 1e-12 * gyro);
}

// FF-03: applying tau_ff to the momentum plant H' = -w x H + tau, w = I_G^-1 (H - h),
// integrated by RK4 together with the reference, keeps w on w_r (reference note 6).
TEST(FeedForward, KeepsPlantOnReference) {
  const Mat3 inv0 = kI0.inverse();
  struct X { Vec3 h; Vec3 hr; };
  auto deriv = [&](double t, const X& x) -> X {
    const MassState m = synthetic_mass(t);
    const Vec3 wr = inv0 * x.hr;
    const Vec3 wr_dot = -(inv0 * wr.cross(x.hr));
    const Vec3 w = m.inertia_kgm2.inverse() * (x.h - m.h_Nms);
    return {-w.cross(x.h) + torque_Nm(m, wr, wr_dot), -wr.cross(x.hr)};
  };
  X x{synthetic_mass(0.0).inertia_kgm2 * kW0 + synthetic_mass(0.0).h_Nms, kI0 * kW0};
  const double dt = 0.5;
  double worst = 0.0;
  for (int i = 0; i < 2400; ++i) {
    const double t = i * dt;
    const X k1 = deriv(t, x);
    const X k2 = deriv(t + dt / 2, {x.h + dt / 2 * k1.h, x.hr + dt / 2 * k1.hr});
    const X k3 = deriv(t + dt / 2, {x.h + dt / 2 * k2.h, x.hr + dt / 2 * k2.hr});
    const X k4 = deriv(t + dt, {x.h + dt * k3.h, x.hr + dt * k3.hr});
    x.h += dt / 6 * (k1.h + 2 * k2.h + 2 * k3.h + k4.h);
    x.hr += dt / 6 * (k1.hr + 2 * k2.hr + 2 * k3.hr + k4.hr);
    const MassState m = synthetic_mass(t + dt);
    const Vec3 w = m.inertia_kgm2.inverse() * (x.h - m.h_Nms);
    worst = std::max(worst, (w - inv0 * x.hr).norm() / kW0.norm());
  }
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace spinhold::feedforward
