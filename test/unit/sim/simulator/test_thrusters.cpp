// SIM-08: thruster latency, saturation, misalignment and scale error.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulator/thrusters.hpp"

namespace sim = spinhold::simulator;
using spinhold::Vec3;

TEST(Thrusters, OneCycleLatencyDelaysEachCommandByOneCycle) {
  sim::ThrusterParams p;
  sim::Thrusters t(p);
  EXPECT_EQ(t.step(Vec3(1, 2, 3)), Vec3::Zero());
  EXPECT_EQ(t.step(Vec3(4, 5, 6)), Vec3(1, 2, 3));
  EXPECT_EQ(t.step(Vec3::Zero()), Vec3(4, 5, 6));
}

TEST(Thrusters, LongerLatencyKeepsOrderOverManyCycles) {
  sim::ThrusterParams p;
  p.latency_cycles = 3;
  sim::Thrusters t(p);
  for (int k = 0; k < 20; ++k) {
    const Vec3 out = t.step(Vec3(k + 1.0, 0, 0));
    EXPECT_EQ(out, k < 3 ? Vec3::Zero() : Vec3(k - 2.0, 0, 0)) << k;
  }
}

TEST(Thrusters, ZeroLatencyAppliesAtOnce) {
  sim::ThrusterParams p;
  p.latency_cycles = 0;
  sim::Thrusters t(p);
  EXPECT_EQ(t.step(Vec3(1, 2, 3)), Vec3(1, 2, 3));
}

TEST(Thrusters, SaturatesPerAxisAndSaysSo) {
  sim::ThrusterParams p;
  p.latency_cycles = 0;
  p.limit_Nm = Vec3(1000, 500, 1000);
  sim::Thrusters t(p);
  EXPECT_EQ(t.step(Vec3(1500, -600, 10)), Vec3(1000, -500, 10));
  EXPECT_TRUE(t.saturated());
  EXPECT_EQ(t.step(Vec3(999, -500, 0)), Vec3(999, -500, 0));
  EXPECT_FALSE(t.saturated());
}

TEST(Thrusters, MisalignmentRotatesWithoutChangingMagnitude) {
  sim::ThrusterParams p;
  p.latency_cycles = 0;
  p.misalignment_rad = Vec3(0, 0, 0.01);  // 10 mrad about z
  sim::Thrusters t(p);
  const Vec3 a = t.step(Vec3(100, 0, 0));
  EXPECT_NEAR(a.norm(), 100.0, 1e-12);
  EXPECT_NEAR(a.x(), 100 * std::cos(0.01), 1e-12);
  EXPECT_NEAR(a.y(), 100 * std::sin(0.01), 1e-12);
  EXPECT_NEAR(a.z(), 0.0, 1e-15);
}

TEST(Thrusters, ScaleErrorScalesEachAxis) {
  sim::ThrusterParams p;
  p.latency_cycles = 0;
  p.scale_error = Vec3(0.02, -0.05, 0.0);
  sim::Thrusters t(p);
  const Vec3 a = t.step(Vec3(100, 100, 100));
  EXPECT_NEAR(a.x(), 102, 1e-12);
  EXPECT_NEAR(a.y(), 95, 1e-12);
  EXPECT_NEAR(a.z(), 100, 1e-12);
}
