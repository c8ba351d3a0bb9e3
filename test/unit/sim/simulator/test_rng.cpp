// SIM-05: deterministic random numbers with library-independent distributions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

// SIM-05: the ziggurat's deviates follow the normal law as a whole (Kolmogorov-Smirnov
// against the exact CDF) and in each of its regions: boxes, wedges and the tail beyond
// r = 3.4426, which only 0.06 % of draws reach (binned counts against the exact
// probabilities).
TEST(Rng, NormalPassesKolmogorovSmirnovAgainstTheNormalCdf) {
  sim::Rng r(2024);
  const int n = 200000;
  std::vector<double> x(n);
  for (double& v : x) v = r.normal();
  std::sort(x.begin(), x.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double cdf = 0.5 * std::erfc(-x[static_cast<std::size_t>(i)] / std::sqrt(2.0));
    d = std::max({d, cdf - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - cdf});
  }
  // Critical value of the KS statistic at significance 0.001: 1.95 / sqrt(n) = 0.0044.
  EXPECT_LT(d, 1.95 / std::sqrt(static_cast<double>(n)));
}

TEST(Rng, NormalBinCountsMatchTheExactProbabilitiesIncludingTheTail) {
  sim::Rng r(77);
  const int n = 2000000;
  // Bin edges in |x|: inside the top layers, across the wedges, around r and deep in the tail.
  const std::vector<double> edges{0.0, 0.1, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.3, 3.4426, 3.6, 4.0, 4.5, 1e300};
  std::vector<long> pos(edges.size() - 1, 0), neg(edges.size() - 1, 0);
  for (int i = 0; i < n; ++i) {
    const double v = r.normal();
    const double a = std::abs(v);
    const auto k = static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), a) -
                                            edges.begin() - 1);
    (v < 0.0 ? neg : pos)[k]++;
  }
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    const double p = 0.5 * (std::erfc(edges[k] / std::sqrt(2.0)) -
                            std::erfc(edges[k + 1] / std::sqrt(2.0)));  // one side
    const double expected = p * n;
    const double sigma = std::sqrt(expected * (1.0 - p));
    // Five standard deviations per bin (26 bins: a false alarm has probability ~1e-5).
    EXPECT_NEAR(static_cast<double>(pos[k]), expected, 5.0 * sigma) << "bin " << edges[k] << "+";
    EXPECT_NEAR(static_cast<double>(neg[k]), expected, 5.0 * sigma) << "bin " << edges[k] << "-";
  }
  EXPECT_GT(pos[pos.size() - 2] + neg[neg.size() - 2], 0);  // the tail beyond 4 was sampled
}
