// Tests for the standby spin identification (requirements REF-1x in docs/sdd/reference.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>

#include "fsw/reference/spin_ident.hpp"
#include "fsw/reference/torque_free.hpp"

namespace spinhold::reference {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Mat3 random_spd(std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Mat3 r =
      Eigen::AngleAxisd(3.0 * u(g), Vec3{u(g), u(g), u(g)}.normalized()).toRotationMatrix();
  const Vec3 d{1e8 * (1.5 + u(g)), 1e8 * (5.0 + u(g)), 1e8 * (6.0 + u(g))};
  return r * d.asDiagonal() * r.transpose();
}

Vec3 random_axis(std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Vec3{u(g), u(g), u(g)};
}

// REF-10: P_u(I) has u as an eigenvector with eigenvalue u'Iu, keeps the perpendicular block,
// is the nearest such matrix (I - P_u(I) is Frobenius-orthogonal to every symmetric matrix
// with u as an eigenvector), stays SPD, is idempotent, and leaves a principal axis alone.
TEST(SpinIdent, ProjectionMakesTheAxisPrincipalWithTheLeastChange) {
  std::mt19937_64 g(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Mat3 inertia = random_spd(g);
    const Vec3 axis = random_axis(g);
    Mat3 p;
    ASSERT_TRUE(principal_projection(inertia, axis, p));
    const double scale = inertia.norm();
    const Vec3 u = axis.normalized();
    const double lambda = u.dot(inertia * u);
    EXPECT_LE((p * u - lambda * u).norm(), 1e-14 * scale);
    EXPECT_LE((p - p.transpose()).norm(), 1e-14 * scale);
    // Perpendicular block: an orthonormal basis e1, e2 of the plane normal to u.
    const Vec3 e1 = u.unitOrthogonal();
    const Vec3 e2 = u.cross(e1);
    EXPECT_NEAR(e1.dot(p * e1), e1.dot(inertia * e1), 1e-14 * scale);
    EXPECT_NEAR(e1.dot(p * e2), e1.dot(inertia * e2), 1e-14 * scale);
    EXPECT_NEAR(e2.dot(p * e2), e2.dot(inertia * e2), 1e-14 * scale);
    // Minimal change: orthogonal to the admissible set {a uu' + Q S Q}, Q = 1 - uu'.
    const Mat3 q = Mat3::Identity() - u * u.transpose();
    const Mat3 s = random_spd(g);
    const Mat3 admissible = 2e8 * u * u.transpose() + q * s * q;
    EXPECT_LE(std::abs(((inertia - p).transpose() * admissible).trace()),
              1e-13 * scale * admissible.norm());
    EXPECT_LT((inertia - p).norm(), (inertia - (p + 1e-3 * admissible)).norm());
    // SPD by an independent route (eigenvalues), and idempotent.
    Eigen::SelfAdjointEigenSolver<Mat3> es(p);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    Mat3 pp;
    ASSERT_TRUE(principal_projection(p, axis, pp));
    EXPECT_LE((pp - p).norm(), 1e-14 * scale);
  }
  // A principal axis is left alone.
  const Mat3 diag = Vec3{2e8, 5e8, 6e8}.asDiagonal();
  Mat3 p;
  ASSERT_TRUE(principal_projection(diag, Vec3{0.0, 0.0, -3.0}, p));
  EXPECT_EQ(p, diag);
  EXPECT_FALSE(principal_projection(diag, Vec3::Zero(), p));
  EXPECT_FALSE(principal_projection(diag, Vec3{kNaN, 0.0, 1.0}, p));
}

constexpr double kRate_radps = 8.726289532212416e-4;
constexpr double kDt_s = 0.1;
constexpr int kSamples = 150;  // 15 s of standby at 10 Hz

const Mat3 kTruth = Vec3{1.5e8, 5.5e8, 5.8e8}.asDiagonal();

// The prior: the truth's principal axes turned by theta about x (the spin axis z is then
// not principal for it).
Mat3 prior_turned(double theta_rad) {
  const Mat3 r = Eigen::AngleAxisd(theta_rad, Vec3::UnitX()).toRotationMatrix();
  return r * kTruth * r.transpose();
}

// Standby record: the truth's rate (steady, or the torque-free motion of `nutating_inertia`
// from the same start) plus white noise and a bias random walk of walk [rad/s/sqrt(s)].
SpinSamples record(const Mat3* nutating_inertia, double sigma, std::mt19937_64& g,
                   double walk = 0.0) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 w0 = kRate_radps * Vec3::UnitZ();
  TorqueFree truth = make_reference(nutating_inertia ? *nutating_inertia : kTruth, w0);
  SpinSamples s;
  Vec3 bias = Vec3::Zero();
  for (int k = 0; k < kSamples; ++k) {
    if (k > 0) {
      if (nutating_inertia) {
        EXPECT_TRUE(propagate(truth, kDt_s));
      }
      bias += walk * std::sqrt(kDt_s) * Vec3{n(g), n(g), n(g)};
    }
    const Vec3 w = nutating_inertia ? rate_radps(truth) : w0;
    EXPECT_TRUE(add_sample(s, k * kDt_s, w + bias + sigma * Vec3{n(g), n(g), n(g)}));
  }
  return s;
}

double normal_tail(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }

// REF-11: noise-free records are decided exactly: a constant rate is steady (slope 0, the
// mean is the rate); the prior's own torque-free motion is nutating with the predicted
// slope. Too few samples, a prior that predicts no nutation, or a slope across the
// prediction leave it undecided.
TEST(SpinIdent, NoiseFreeRecordsAreDecidedExactly) {
  std::mt19937_64 g(1);
  const Mat3 prior = prior_turned(0.03);
  const SpinSamples steady = record(nullptr, 0.0, g);
  const SpinTest a = test_spin(steady, prior, 3.5, 0.0);
  EXPECT_EQ(a.verdict, SpinVerdict::kSteady);
  EXPECT_EQ(a.slope_radps2, Vec3::Zero());
  EXPECT_EQ(a.mean_rate_radps, (kRate_radps * Vec3::UnitZ()).eval());
  EXPECT_GT(a.separation, 1e6);

  const SpinSamples nut = record(&prior, 0.0, g);
  const SpinTest b = test_spin(nut, prior, 3.5, 0.0);
  EXPECT_EQ(b.verdict, SpinVerdict::kNutating);
  EXPECT_LE((b.slope_radps2 - b.predicted_slope_radps2).norm(),
            1e-6 * b.predicted_slope_radps2.norm());
  EXPECT_NEAR(b.predicted_slope_radps2.norm(),
              kRate_radps * kRate_radps * (5.8e8 - 5.5e8) * std::sin(0.03) * std::cos(0.03) / 1.5e8,
              1e-3 * b.predicted_slope_radps2.norm());  // |w|^2 I_yz / I_xx

  EXPECT_EQ(test_spin(steady, kTruth, 3.5, 0.0).verdict, SpinVerdict::kUndecided);  // s_p = 0
  SpinSamples few;
  for (int k = 0; k < static_cast<int>(kMinSamples) - 1; ++k)
    ASSERT_TRUE(add_sample(few, k * kDt_s, kRate_radps * Vec3::UnitZ()));
  EXPECT_EQ(test_spin(few, prior, 3.5, 0.0).verdict, SpinVerdict::kUndecided);
  // A drift across the prediction fits neither hypothesis.
  SpinSamples across;
  const Vec3 drift = a.predicted_slope_radps2.cross(Vec3::UnitZ()).normalized() *
                     a.predicted_slope_radps2.norm();
  for (int k = 0; k < kSamples; ++k)
    ASSERT_TRUE(add_sample(across, k * kDt_s, kRate_radps * Vec3::UnitZ() + k * kDt_s * drift));
  EXPECT_EQ(test_spin(across, prior, 3.5, 0.0).verdict, SpinVerdict::kUndecided);
  // Inputs outside the window or non-finite are refused.
  EXPECT_FALSE(add_sample(few, kMaxWindowSeconds + 1.0, Vec3::UnitZ()));
  EXPECT_FALSE(add_sample(few, -1.0, Vec3::UnitZ()));
  EXPECT_FALSE(add_sample(few, 1.0, Vec3{0.0, kNaN, 0.0}));
  EXPECT_EQ(few.count, kMinSamples - 1);
}

struct Rates {
  double steady{0}, nutating{0}, z_mean{0}, z_var{0}, q2_mean{0}, separation{0};
};

Rates decide_many(const Mat3* nutating_inertia, const Mat3& prior, double sigma, double k,
                  int seeds, double walk = 0.0, double walk_told = 0.0) {
  std::mt19937_64 g(2026);
  Rates r;
  double z_sq = 0.0;
  for (int i = 0; i < seeds; ++i) {
    const SpinTest t = test_spin(record(nutating_inertia, sigma, g, walk), prior, k, walk_told);
    r.steady += t.verdict == SpinVerdict::kSteady;
    r.nutating += t.verdict == SpinVerdict::kNutating;
    const double z = nutating_inertia ? t.z - t.separation : t.z;  // N(0, 1) either way
    r.z_mean += z;
    z_sq += z * z;
    r.q2_mean += t.across * t.across;
    r.separation += t.separation;
  }
  const double n = seeds;
  r.steady /= n;
  r.nutating /= n;
  r.z_mean /= n;
  r.z_var = z_sq / n - r.z_mean * r.z_mean;
  r.q2_mean /= n;
  r.separation /= n;
  return r;
}

// REF-12: with white gyro noise (sigma estimated from the residuals) z is N(0, 1) about its
// hypothesis and q^2 is chi-square with 2 degrees of freedom. A steady spin is called steady
// with probability (1 - Phi(-k)) A and nutating with at most Phi(-k); the prior's nutation is
// called steady with probability Phi(k - d) A (the price of preferring a principal spin when
// d < 2k) and nutating with (Phi(k) - Phi(max(k, d - k) - d)) A, A = 1 - exp(-(k + 2)^2 / 2)
// the across test's pass rate. 2000 seeds.
TEST(SpinIdent, NoisyDecisionsHaveTheStatedRates) {
  const int seeds = 2000;
  const double sigma = 3e-8, k = 3.5;
  const double bound = 4.0 * std::sqrt(0.25 / seeds);  // 4 binomial sigma at worst
  const double false_max = seeds * normal_tail(k) + 4.0;  // counts: mean 0.47, 4 above
  for (const double theta : {0.037, 0.019}) {  // separation about 10 and 5
    const Mat3 prior = prior_turned(theta);
    const Rates st = decide_many(nullptr, prior, sigma, k, seeds);
    const Rates nu = decide_many(&prior, prior, sigma, k, seeds);
    std::printf("theta %.3f: d %.2f; steady truth: steady %.4f nutating %.4f (z %.3f, var %.3f, "
                "q2 %.3f); nutating truth: steady %.4f nutating %.4f (z %.3f, var %.3f)\n",
                theta, st.separation, st.steady, st.nutating, st.z_mean, st.z_var, st.q2_mean,
                nu.steady, nu.nutating, nu.z_mean, nu.z_var);
    for (const Rates& r : {st, nu}) {
      EXPECT_NEAR(r.z_mean, 0.0, 4.0 / std::sqrt(seeds));
      EXPECT_NEAR(r.z_var, 1.0, 4.0 * std::sqrt(2.0 / seeds));
      EXPECT_NEAR(r.q2_mean, 2.0, 4.0 * std::sqrt(4.0 / seeds));
    }
    EXPECT_LE(st.nutating * seeds, false_max);
    const double d = st.separation;
    const double ka = k + kAcrossMarginSigmas;
    const double across_ok = 1.0 - std::exp(-0.5 * ka * ka);  // P(p <= k + 2), chi with 2 dof
    EXPECT_NEAR(st.steady, (1.0 - normal_tail(k)) * across_ok, bound);
    EXPECT_NEAR(nu.steady, normal_tail(d - k) * across_ok, bound);
    EXPECT_NEAR(nu.nutating,
                (normal_tail(std::max(k, d - k) - d) - normal_tail(k)) * across_ok, bound);
    if (d > 2.0 * k + 3.0) {
      EXPECT_LE(nu.steady * seeds, false_max);  // resolved: a false steady verdict is rare
    }
  }
}

// REF-12: a bias random walk q adds 1.2 q^2 / T to the slope's variance; told q, the test's
// z stays N(0, 1) where the walk's slope is 1.5x the white noise's (told nothing: ~3.2x var).
TEST(SpinIdent, BiasWalkEntersTheSlopeSigma) {
  const int seeds = 2000;
  const Mat3 prior = prior_turned(0.037);
  const double sigma = 1e-8, walk = 1e-9;
  const Rates told = decide_many(nullptr, prior, sigma, 3.5, seeds, walk, walk);
  const Rates untold = decide_many(nullptr, prior, sigma, 3.5, seeds, walk, 0.0);
  std::printf("walk told: z var %.3f, q2 %.3f, steady %.4f; untold: z var %.3f, steady %.4f\n",
              told.z_var, told.q2_mean, told.steady, untold.z_var, untold.steady);
  EXPECT_NEAR(told.z_var, 1.0, 4.0 * std::sqrt(2.0 / seeds));
  EXPECT_NEAR(told.q2_mean, 2.0, 4.0 * std::sqrt(4.0 / seeds));
  EXPECT_GT(untold.z_var, 2.0);
  EXPECT_EQ(told.nutating, 0.0);
}

// REF-10 (use): identified_inertia projects only for a steady verdict.
TEST(SpinIdent, IdentifiedInertiaProjectsOnlyASteadySpin) {
  const Mat3 prior = prior_turned(0.03);
  SpinTest t;
  t.mean_rate_radps = kRate_radps * Vec3{0.0, 0.1, 1.0};
  EXPECT_EQ(identified_inertia(t, prior), prior);
  t.verdict = SpinVerdict::kNutating;
  EXPECT_EQ(identified_inertia(t, prior), prior);
  t.verdict = SpinVerdict::kSteady;
  Mat3 p;
  ASSERT_TRUE(principal_projection(prior, t.mean_rate_radps, p));
  EXPECT_EQ(identified_inertia(t, prior), p);
}

}  // namespace
}  // namespace spinhold::reference
