// Actuator monitor (MOD-3x, docs/sdd/modes.md) against a rigid body integrated exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "fsw/modes/actuator.hpp"

namespace spinhold::modes {
namespace {

// A rigid body about a principal-axis spin, torqued by gain * command; Euler's equations
// integrated with small RK4 substeps (an independent route to the monitor's trapezoid sums).
struct Body {
  Mat3 inertia{Vec3(4.0e8, 5.0e8, 6.0e8).asDiagonal()};
  Vec3 omega{0.0, 0.0, 1.0e-3};
  void step(const Vec3& torque, double dt) {
    const Mat3 inv = inertia.inverse();
    auto f = [&](const Vec3& w) { return Vec3(inv * (torque - w.cross(inertia * w))); };
    const int n = 20;
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
      const Vec3 k1 = f(omega), k2 = f(omega + 0.5 * h * k1), k3 = f(omega + 0.5 * h * k2),
                 k4 = f(omega + h * k3);
      omega += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
};

std::uint8_t run(const Vec3& gain, int cycles, ActuatorMonitor& m) {
  Body b;
  ActuatorConfig cfg;
  std::uint8_t faulty = 0;
  for (int k = 0; k < cycles; ++k) {
    const double t = 0.1 * k;
    const Vec3 command(60.0 * std::sin(0.01 * t), -200.0, 40.0 + 10.0 * std::cos(0.02 * t));
    actuator_update(m, cfg, BodyState{b.inertia, Mat3::Zero(), Vec3::Zero(), Vec3::Zero()}, b.omega, command, 0.1);
    faulty = m.faulty_axes;
    b.step(gain.cwiseProduct(command), 0.1);
  }
  return faulty;
}

// MOD-30: healthy thrusters (and the tolerated +-5 % scale) give no fault over many windows;
// the observed impulse equals the commanded one to the integration's accuracy.
TEST(Actuator, HealthyThrustersPass) {
  for (const Vec3& gain : {Vec3(1.0, 1.0, 1.0), Vec3(1.05, 0.95, 1.05)}) {
    ActuatorMonitor m;
    EXPECT_EQ(run(gain, 4001, m), 0u);
    EXPECT_EQ(m.windows, 20u);
  }
  ActuatorMonitor m;
  ActuatorConfig cfg;
  cfg.window_cycles = 10000;
  Body b;
  const Vec3 command(50.0, -30.0, 20.0);
  for (int k = 0; k <= 100; ++k) {
    actuator_update(m, cfg, BodyState{b.inertia, Mat3::Zero(), Vec3::Zero(), Vec3::Zero()}, b.omega, command, 0.1);
    b.step(command, 0.1);
  }
  EXPECT_LT((m.observed_Nms - m.commanded_Nms).norm(), 1e-6 * m.commanded_Nms.norm());
}

// MOD-31: an axis at 10 % of its gain, or one stuck at zero, is flagged on that axis alone at
// the end of the first window.
TEST(Actuator, DegradedAxisIsFlagged) {
  ActuatorMonitor m;
  EXPECT_EQ(run(Vec3(1.0, 0.1, 1.0), 201, m), 0b010u);
  ActuatorMonitor z;
  EXPECT_EQ(run(Vec3(1.0, 1.0, 0.0), 201, z), 0b100u);
}

// MOD-32: reset forgets the window but not the verdict; non-finite inputs reset; a bad
// configuration is refused.
TEST(Actuator, ResetAndValidation) {
  ActuatorMonitor m;
  ASSERT_EQ(run(Vec3(1.0, 0.1, 1.0), 201, m), 0b010u);
  actuator_reset(m);
  EXPECT_EQ(m.faulty_axes, 0b010u);
  EXPECT_EQ(m.cycles, 0);
  const Vec3 nan(std::nan(""), 0.0, 0.0);
  actuator_update(m, ActuatorConfig{}, BodyState{}, nan, Vec3::Zero(), 0.1);
  EXPECT_FALSE(m.have_previous);
  ActuatorConfig c;
  EXPECT_TRUE(valid(c));
  c.window_cycles = 5;
  EXPECT_FALSE(valid(c));
  c = ActuatorConfig{};
  c.gain_tolerance = 1.0;
  EXPECT_FALSE(valid(c));
  c = ActuatorConfig{};
  c.floor_Nms = 0.0;
  EXPECT_FALSE(valid(c));
}

}  // namespace
}  // namespace spinhold::modes
