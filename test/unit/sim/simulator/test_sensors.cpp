// SIM-06 (gyro) and SIM-07 (drill sensors).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "sim/simulator/sensors.hpp"

namespace sim = spinhold::simulator;
using spinhold::Vec3;

TEST(Quantise, RoundsToNearestMultipleTiesToEven) {
  EXPECT_EQ(sim::quantise(0.26, 0.5), 0.5);
  EXPECT_EQ(sim::quantise(-0.26, 0.5), -0.5);
  EXPECT_EQ(sim::quantise(0.25, 0.5), 0.0);  // tie -> even multiple
  EXPECT_EQ(sim::quantise(0.75, 0.5), 1.0);
  EXPECT_EQ(sim::quantise(1.234, 0.0), 1.234);
}

// SIM-06: quantise's rounding is std::nearbyint's, bit for bit (an independent route: the
// library's rounding instruction), over ties, both signs, zeros, the 2^52 edge and non-finite
// values, and over a million random magnitudes from 1e-3 to 1e17.
TEST(Quantise, RoundHalfEvenIsNearbyintBitForBit) {
  auto same = [](double y) {
    const double want = std::nearbyint(y);
    const double got = sim::round_half_even(y);
    return std::memcmp(&want, &got, sizeof want) == 0 || (std::isnan(want) && std::isnan(got));
  };
  const double edge = 0x1.0p52;
  for (double y : {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994,
                   -0.49999999999999994, 0.3, -0.3, 1e-300, -1e-300, edge - 0.5, edge - 1.5,
                   -(edge - 0.5), edge, edge + 1.0, -edge, 0x1.0p53 + 2.0, 1e300,
                   std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::denorm_min()}) {
    EXPECT_TRUE(same(y)) << y;
  }
  for (int k = -1000; k <= 1000; ++k) EXPECT_TRUE(same(0.5 * k)) << 0.5 * k;  // all ties
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> expo(-3.0, 17.0);
  int bad = 0;
  for (int i = 0; i < 1000000; ++i) {
    const double y = std::pow(10.0, expo(gen)) * ((gen() & 1u) != 0 ? -1.0 : 1.0);
    if (!same(y)) ++bad;
  }
  EXPECT_EQ(bad, 0);
}

TEST(Gyro, NoiselessGyroAddsBiasAndQuantises) {
  sim::GyroParams p;
  p.bias_radps = Vec3(1e-6, -2e-6, 0.0);
  p.quantum_radps = 1e-7;
  sim::Gyro g(p, 1);
  const Vec3 w(5.0000004e-4, 1.23456e-4, -3.33333e-4);
  const Vec3 m = g.sample(w, 0.1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m[i], w[i] + p.bias_radps[i], 0.5e-7 + 1e-18);
    EXPECT_NEAR(std::remainder(m[i], 1e-7), 0.0, 1e-18);
  }
}

TEST(Gyro, WhiteNoiseHasTheConfiguredSigmaAndNoMean) {
  sim::GyroParams p;
  p.noise_sigma_radps = 2e-7;
  sim::Gyro g(p, 42);
  const Vec3 w(1e-4, 2e-4, 3e-4);
  const int n = 20000;
  Vec3 s1 = Vec3::Zero(), s2 = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 e = g.sample(w, 0.1) - w;
    s1 += e;
    s2 += e.cwiseProduct(e);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s1[i] / n, 0.0, 5 * 2e-7 / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(s2[i] / n), 2e-7, 2e-7 * 5 * std::sqrt(0.5 / n));
  }
}

TEST(Gyro, BiasRandomWalkGrowsWithSquareRootOfTime) {
  // Var(bias(T)) = q^2 T: over many independent gyros, the spread of the final bias.
  sim::GyroParams p;
  p.bias_walk_radps_per_sqrts = 1e-8;
  const int gyros = 2000, steps = 100;
  const double dt = 0.5;
  double s2 = 0;
  for (int k = 0; k < gyros; ++k) {
    sim::Gyro g(p, sim::stream_seed(7, static_cast<std::uint64_t>(k)));
    for (int i = 0; i < steps; ++i) g.sample(Vec3::Zero(), dt);
    s2 += g.bias().squaredNorm() / 3.0;
  }
  const double expected = 1e-16 * steps * dt;
  EXPECT_NEAR(s2 / gyros / expected, 1.0, 5 * std::sqrt(2.0 / (3 * gyros)));
}

TEST(Gyro, SaturatesAtRange) {
  sim::GyroParams p;
  p.range_radps = 0.01;
  sim::Gyro g(p, 1);
  const Vec3 m = g.sample(Vec3(0.02, -0.03, 0.005), 0.1);
  EXPECT_EQ(m, Vec3(0.01, -0.01, 0.005));
}

TEST(DrillSensors, NoiseAndQuantisationPerChannel) {
  sim::DrillSensorParams p;
  p.position_quantum_m = 1e-4;
  p.mass_sigma_kg = 0.5;
  sim::DrillSensors d(p, 3);
  sim::DrillTruth t{-12.34567, 0.01, 1000.0, 2000.0};
  const int n = 10000;
  double s_store = 0, s2_store = 0;
  for (int i = 0; i < n; ++i) {
    const auto m = d.sample(t);
    EXPECT_NEAR(m.bottom_z_m, -12.3457, 1e-12);
    EXPECT_EQ(m.bottom_rate_mps, 0.01);
    s_store += m.stored_kg - 1000.0;
    s2_store += (m.stored_kg - 1000.0) * (m.stored_kg - 1000.0);
  }
  EXPECT_NEAR(s_store / n, 0.0, 5 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(s2_store / n), 0.5, 0.5 * 5 * std::sqrt(0.5 / n));
}

// SIM-06: scale factor and misalignment, against Rodrigues' formula written out (an
// independent route to the rotation): m = diag(1 + s) (cos a I + sin a [k]x + (1 - cos a) k k^T) w.
TEST(Gyro, ScaleFactorAndMisalignmentMapTheBodyRateToTheSensorAxes) {
  sim::GyroParams p;
  p.scale_error = Vec3(0.01, -0.02, 0.005);
  p.misalignment_rad = Vec3(0.003, -0.004, 0.012);
  sim::Gyro g(p, 1);
  const Vec3 w(6.114e-4, 4.442e-4, 4.363e-4);
  const double a = p.misalignment_rad.norm();
  const Vec3 k = p.misalignment_rad / a;
  const spinhold::Mat3 R = std::cos(a) * spinhold::Mat3::Identity() +
                           std::sin(a) * spinhold::skew(k) + (1.0 - std::cos(a)) * k * k.transpose();
  const Vec3 want = (Vec3::Ones() + p.scale_error).asDiagonal() * (R * w);
  const Vec3 got = g.sample(w, 0.1);
  EXPECT_LT((got - want).norm(), 1e-18);
  // The misalignment turns the rate (a rotation keeps its length); the scale stretches each axis.
  sim::GyroParams turn_only;
  turn_only.misalignment_rad = p.misalignment_rad;
  sim::Gyro t(turn_only, 1);
  EXPECT_NEAR(t.sample(w, 0.1).norm(), w.norm(), 1e-18);
  EXPECT_NEAR(std::acos(t.sample(w, 0.1).normalized().dot(w.normalized())), 0.0, a);
}

// SIM-07: biases add to each channel; a load cell still never reads below empty.
TEST(DrillSensors, BiasesAddAndLoadCellsStayNonNegative) {
  sim::DrillSensorParams p;
  p.position_bias_m = 2e-3;
  p.velocity_bias_mps = -1e-5;
  p.mass_bias_kg = -3.0;
  sim::DrillSensors d(p, 3);
  const auto m = d.sample(sim::DrillTruth{-12.0, 0.01, 1000.0, 2.0});
  EXPECT_EQ(m.bottom_z_m, -12.0 + 2e-3);
  EXPECT_EQ(m.bottom_rate_mps, 0.01 - 1e-5);
  EXPECT_EQ(m.stored_kg, 997.0);
  EXPECT_EQ(m.discarded_kg, 0.0);  // 2 kg - 3 kg: an empty bin reads zero, not -1 kg
}
