// SIM-05: deterministic random numbers with library-independent distributions.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulator/rng.hpp"

namespace sim = spinhold::simulator;

TEST(Rng, EngineIsTheStandardMt19937_64) {
  // The standard fixes the 10000th output of a default-seeded mt19937_64 ([rand.predef]).
  sim::Rng r(5489);
  for (int i = 0; i < 9999; ++i) r.next_u64();
  EXPECT_EQ(r.next_u64(), 9981545732273789042ull);
}

TEST(Rng, UniformIsInUnitIntervalAndUsesTop53Bits) {
  sim::Rng a(7), b(7);
  for (int i = 0; i < 1000; ++i) {
    const double u = a.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    EXPECT_EQ(u, std::ldexp(static_cast<double>(b.next_u64() >> 11), -53));
  }
}

TEST(Rng, NormalHasUnitMomentsAndGaussianTails) {
  sim::Rng r(12345);
  const int n = 200000;
  double s1 = 0, s2 = 0, s4 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
    if (std::abs(x) > 2.0) ++beyond2;
  }
  const double mean = s1 / n, var = s2 / n - mean * mean;
  // Standard errors: mean 1/sqrt(n) = 0.0022, variance sqrt(2/n) = 0.0032. Five of them.
  EXPECT_NEAR(mean, 0.0, 0.011);
  EXPECT_NEAR(var, 1.0, 0.016);
  EXPECT_NEAR(s4 / n, 3.0, 0.06);                      // kurtosis of a Gaussian
  EXPECT_NEAR(static_cast<double>(beyond2) / n, 0.0455, 0.0025);  // P(|x| > 2)
}

TEST(Rng, SameSeedSameSequenceAndStreamsDiffer) {
  sim::Rng a(99), b(99);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.normal(), b.normal());
  EXPECT_NE(sim::stream_seed(1, 0), sim::stream_seed(1, 1));
  EXPECT_NE(sim::stream_seed(1, 0), sim::stream_seed(2, 0));
  EXPECT_EQ(sim::stream_seed(3, 4), sim::stream_seed(3, 4));
}
