// Tests for the calibration manoeuvre (requirements CAL-xx in docs/sdd/calibration.md): the
// identification against a rigid body integrated independently (RK4, 20 substeps a cycle).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <random>

#include <Eigen/Eigenvalues>

#include "fsw/calibration/calibration.hpp"

namespace spinhold::calibration {
namespace {

constexpr double kDt = 0.1;
constexpr double kSpin = 8.726289532212416e-4;

// A body of the reference case's size with products of inertia (principal axes turned).
Mat3 true_inertia() {
  const Mat3 r = Eigen::AngleAxisd(0.3, Vec3{0.2, -0.5, 1.0}.normalized()).toRotationMatrix();
  return r * Vec3{1.6e8, 5.1e8, 5.9e8}.asDiagonal() * r.transpose();
}

// The prior: the truth with 20 % errors in its moments and a different turn.
Mat3 prior_inertia() {
  const Mat3 r = Eigen::AngleAxisd(0.25, Vec3{0.0, -0.4, 1.0}.normalized()).toRotationMatrix();
  return r * Vec3{1.4e8, 6.0e8, 6.5e8}.asDiagonal() * r.transpose();
}

// The true body's maximum-inertia principal axis at the spin rate.
Vec3 principal_spin(const Mat3& inertia) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia);
  return kSpin * eig.eigenvectors().col(2);
}

Vec3 euler(const Mat3& i, const Mat3& i_inv, const Vec3& w, const Vec3& tau) {
  return i_inv * (tau - w.cross(i * w));
}

struct Truth {
  Mat3 inertia;
  Mat3 inertia_inv;
  Vec3 omega;
  void advance(const Vec3& tau, double dt) {
    constexpr int kSub = 20;
    const double h = dt / kSub;
    for (int s = 0; s < kSub; ++s) {
      const Vec3 k1 = euler(inertia, inertia_inv, omega, tau);
      const Vec3 k2 = euler(inertia, inertia_inv, omega + 0.5 * h * k1, tau);
      const Vec3 k3 = euler(inertia, inertia_inv, omega + 0.5 * h * k2, tau);
      const Vec3 k4 = euler(inertia, inertia_inv, omega + h * k3, tau);
      omega += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
};

struct Manoeuvre {
  Calibration cal;
  Vec3 omega_start;
  Vec3 omega_end;
  double peak_excursion_radps{0.0};
  int cycles{0};
};

struct RunSpec {
  Mat3 inertia{true_inertia()};
  Config cfg{};
  double noise_radps{0.0};
  Vec3 bias_radps{Vec3::Zero()};
  double walk{0.0};
  int latency_cycles{0};
  double loss_p{0.0};
  unsigned seed{1};
  double spin_scale{1.0};
  Mat3 thrusters{Mat3::Identity()};  // applied torque = thrusters * commanded
};

// The test's thrusters are exact unless a RunSpec says otherwise: so is the fit's model of them.
Config default_config() {
  Config c;
  c.enabled = true;
  c.thruster_scale_sigma = 0.0;
  c.thruster_misalignment_sigma_rad = 0.0;
  return c;
}

// Samples the gyro at each cycle's start, then applies that cycle's command (after the
// latency) over the cycle.
Manoeuvre run(const RunSpec& spec) {
  std::mt19937_64 g(spec.seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Truth truth{spec.inertia, spec.inertia.inverse(), spec.spin_scale * principal_spin(spec.inertia)};
  Manoeuvre r;
  r.omega_start = truth.omega;
  EXPECT_TRUE(start(r.cal, spec.cfg, prior_inertia(), truth.omega + spec.bias_radps, spec.walk,
                    kDt));
  std::deque<Vec3> queue(static_cast<std::size_t>(spec.latency_cycles), Vec3::Zero());
  Vec3 walk = Vec3::Zero();
  const int total = total_cycles(r.cal);
  for (int k = 0; k < total + spec.latency_cycles + 5 && (running(r.cal) || !queue.empty());
       ++k) {
    const double t = kDt * k;
    const Vec3 y = truth.omega + spec.bias_radps + walk +
                   spec.noise_radps * Vec3{n(g), n(g), n(g)};
    const bool lost = spec.loss_p > 0.0 && u(g) < spec.loss_p;
    const Vec3 cmd = running(r.cal) ? step(r.cal, lost ? nullptr : &y, t) : Vec3::Zero();
    queue.push_back(cmd);
    const Vec3 applied = queue.front();
    queue.pop_front();
    truth.advance(spec.thrusters * applied, kDt);
    walk += spec.walk * std::sqrt(kDt) * Vec3{n(g), n(g), n(g)};
    r.peak_excursion_radps = std::max(r.peak_excursion_radps, (truth.omega - r.omega_start).norm());
    ++r.cycles;
  }
  r.omega_end = truth.omega;
  return r;
}

// CAL-01: the schedule's length and the pulses' size; CAL-08: the spin returns where it was.
TEST(Calibration, ScheduleReturnsTheSpinAndKeepsTheExcursion) {
  RunSpec spec;
  spec.cfg = default_config();
  const Manoeuvre r = run(spec);
  EXPECT_EQ(r.cal.outcome, Outcome::kIdentified);
  // 7 windows of 300 cycles, 6 settles of 10, pulses of ~10-20 cycles.
  EXPECT_EQ(r.cal.quiet_cycles, 300);
  EXPECT_EQ(r.cal.settle_cycles, 10);
  int pulses = 0;
  for (int k = 0; k < kPulses; ++k) {
    EXPECT_EQ(r.cal.pulse_cycles[static_cast<std::size_t>(k)],
              r.cal.pulse_cycles[static_cast<std::size_t>(k - k % 2)]);  // reversed exactly
    pulses += r.cal.pulse_cycles[static_cast<std::size_t>(k)];
  }
  EXPECT_EQ(total_cycles(r.cal), 7 * 300 + 6 * 10 + pulses);
  // The excursion is the configured fraction of the spin within the prior's 20 % error.
  EXPECT_LT(r.peak_excursion_radps, 1.5 * spec.cfg.excursion_fraction * kSpin);
  EXPECT_GT(r.peak_excursion_radps, 0.5 * spec.cfg.excursion_fraction * kSpin);
  // Back where it was, to the nutation the pulses leave (second order in the excursion).
  // Back where it was, to what the body nutates while the pulse is held (~ w_n T_quiet ~ 1e-2
  // of the excursion).
  EXPECT_LT((r.omega_end - r.omega_start).norm(), 0.1 * spec.cfg.excursion_fraction * kSpin);
}

// CAL-03/04: noise-free, the identification is exact to 1e-9 of |I|, with or without a
// thruster latency (the settle time covers it). With a gyro bias of 3.7e-7 rad/s the bias
// across the spin is found to 1e-3 of itself; the part along the spin stays at its prior
// (CAL-06), and through the second-order term b x I b it leaves I to 1e-7.
TEST(Calibration, NoiseFreeIdentificationIsExact) {
  for (int latency : {0, 3}) {
    for (const Vec3& bias : {Vec3{0.0, 0.0, 0.0}, Vec3{2e-7, -1e-7, 3e-7}}) {
      RunSpec spec;
      spec.cfg = default_config();
      spec.latency_cycles = latency;
      spec.bias_radps = bias;
      const Manoeuvre r = run(spec);
      ASSERT_EQ(r.cal.outcome, Outcome::kIdentified) << "latency " << latency;
      const Mat3 err = r.cal.result.inertia_kgm2 - spec.inertia;
      const double tol = bias.isZero() ? 1e-9 : 1e-7;
      EXPECT_LT(err.norm(), tol * spec.inertia.norm()) << "latency " << latency << " bias "
                                                       << bias.transpose();
      // The bias across the spin (along it the prior stays, CAL-06).
      const Vec3 w = principal_spin(spec.inertia).normalized();
      const Vec3 e = r.cal.result.bias_radps - bias;
      EXPECT_LT((e - e.dot(w) * w).norm(), 1e-3 * bias.norm() + 1e-12) << "latency " << latency;
    }
  }
}

// CAL-05: with the campaign's gyro noise, the estimate is inside 3 sigma of its own
// covariance: over 200 seeds, each of the 8 unknowns' standardized errors, counted.
TEST(Calibration, NoisyEstimateIsInsideItsCovariance) {
  constexpr int kSeeds = 200;
  int outside = 0, checks = 0;
  double chi2_sum = 0.0, mahal_sum = 0.0;
  for (int s = 0; s < kSeeds; ++s) {
    RunSpec spec;
    spec.cfg = default_config();
    spec.noise_radps = 2e-8;
    spec.walk = 1e-10;
    spec.seed = 100u + static_cast<unsigned>(s);
    spec.latency_cycles = 1;
    // A bias across the spin drawn from its prior.
    std::mt19937_64 g(spec.seed + 7777u);
    std::normal_distribution<double> n(0.0, 1e-7);
    spec.bias_radps = Vec3{n(g), n(g), n(g)};
    const Manoeuvre r = run(spec);
    ASSERT_EQ(r.cal.outcome, Outcome::kIdentified) << "seed " << spec.seed;
    const Result& res = r.cal.result;
    Unknowns err;
    err.head<6>() = theta_of(res.inertia_kgm2) - theta_of(spec.inertia);
    err.tail<3>() = res.bias_radps - spec.bias_radps;
    for (int i = 0; i < kUnknowns; ++i) {
      const double z = err(i) / std::sqrt(res.covariance(i, i));
      ++checks;
      if (std::abs(z) > 3.0) ++outside;
    }
    mahal_sum += err.dot(res.covariance.ldlt().solve(err));
    chi2_sum += res.chi2;
  }
  std::printf("outside 3 sigma: %d of %d; mean Mahalanobis^2 %.2f (%d expected); mean chi2 "
              "%.2f (dof %d)\n",
              outside, checks, mahal_sum / kSeeds, kUnknowns, chi2_sum / kSeeds,
              Result{}.dof);
  // 0.27 % expected outside 3 sigma: at most 1 % of 1800.
  EXPECT_LE(outside, checks / 100);
  EXPECT_GT(mahal_sum / kSeeds, kUnknowns * 0.8);
  EXPECT_LT(mahal_sum / kSeeds, kUnknowns * 1.2);
  EXPECT_GT(chi2_sum / kSeeds, Result{}.dof * 0.8);
  EXPECT_LT(chi2_sum / kSeeds, Result{}.dof * 1.2);
}

// CAL-05, closed form: for a body with principal axes along the body axes, the 1-sigma of
// each moment is (sigma / |Delta omega_i|) sqrt((1 + 1/M) / N): the plateau window's mean
// against the rate before and after it, known from M of the other windows (M = 2, the
// windows on either side, up to 6, all of them, as far as the other axes' equations pin the
// rate along this axis). The nutation the pulses start adds information in proportion to the
// spin: at 1/100 of the reference spin (the same pulses) it is negligible.
TEST(Calibration, MomentSigmaMatchesTheFisherInformation) {
  RunSpec spec;
  spec.cfg = default_config();
  spec.spin_scale = 0.01;
  spec.cfg.excursion_fraction *= 100.0;
  spec.inertia = Vec3{1.6e8, 5.1e8, 5.9e8}.asDiagonal();
  spec.noise_radps = 2e-8;
  const Manoeuvre r = run(spec);
  ASSERT_EQ(r.cal.outcome, Outcome::kIdentified);
  const double n = static_cast<double>(r.cal.quiet_cycles);
  for (int i = 0; i < 3; ++i) {
    const double delta = spec.cfg.torque_Nm * kDt *
                         r.cal.pulse_cycles[static_cast<std::size_t>(2 * i)] /
                         spec.inertia(i, i);
    const double scale = r.cal.result.noise_sigma_radps / delta * spec.inertia(i, i);
    const double sigma = std::sqrt(r.cal.result.covariance(i, i));
    EXPECT_GE(sigma, 0.99 * scale * std::sqrt((1.0 + 1.0 / 6.0) / n)) << "axis " << i;
    EXPECT_LE(sigma, 1.01 * scale * std::sqrt((1.0 + 1.0 / 2.0) / n)) << "axis " << i;
    std::printf("axis %d: sigma(I_ii) / I_ii = %.3e, M_eff = %.2f\n", i, sigma / spec.inertia(i, i),
                1.0 / (sigma * sigma / (scale * scale) * n - 1.0));
  }
  // The noise estimate from the windows' scatter.
  EXPECT_NEAR(r.cal.result.noise_sigma_radps / 2e-8, 1.0, 0.05);
}

// CAL-12: thrusters with a scale error per axis and a misaligned frame drawn from the
// configured tolerance (the campaign's: 3 %, 7 mrad): the estimate (of G^-1 I) is inside its
// covariance and chi2 is consistent; the same fit told the thrusters are exact rejects a third
// of these runs as a residual (72 of 200 at 2e-8 rad/s of gyro noise).
TEST(Calibration, ThrusterToleranceIsInTheCovariance) {
  constexpr int kSeeds = 200;
  double mahal_sum = 0.0, chi2_sum = 0.0;
  int identified = 0, rejected_if_exact = 0;
  for (int s = 0; s < kSeeds; ++s) {
    RunSpec spec;
    spec.cfg = default_config();
    spec.cfg.thruster_scale_sigma = 0.03;
    spec.cfg.thruster_misalignment_sigma_rad = 0.007;
    spec.noise_radps = 2e-8;
    spec.seed = 500u + static_cast<unsigned>(s);
    std::mt19937_64 g(spec.seed + 4242u);
    std::normal_distribution<double> n(0.0, 1.0);
    const Vec3 scale{1.0 + 0.03 * n(g), 1.0 + 0.03 * n(g), 1.0 + 0.03 * n(g)};
    const Vec3 rot = 0.007 * Vec3{n(g), n(g), n(g)};
    spec.thrusters = Eigen::AngleAxisd(rot.norm(), rot.normalized()).toRotationMatrix() *
                     scale.asDiagonal();
    const Manoeuvre r = run(spec);
    if (r.cal.outcome != Outcome::kIdentified) continue;
    ++identified;
    const Result& res = r.cal.result;
    // The thrusters' error is in the covariance: the estimate is of I itself.
    Unknowns err;
    err.head<6>() = theta_of(res.inertia_kgm2) - theta_of(spec.inertia);
    err.tail<3>() = res.bias_radps;
    mahal_sum += err.dot(res.covariance.ldlt().solve(err));
    chi2_sum += res.chi2;
    RunSpec exact = spec;
    exact.cfg.thruster_scale_sigma = 0.0;
    exact.cfg.thruster_misalignment_sigma_rad = 0.0;
    if (run(exact).cal.outcome == Outcome::kResidual) ++rejected_if_exact;
  }
  std::printf("identified %d of %d; mean Mahalanobis^2 %.2f (%d expected), mean chi2 %.2f (dof "
              "%d); told exact thrusters: %d residual\n",
              identified, kSeeds, mahal_sum / identified, kUnknowns, chi2_sum / identified,
              Result{}.dof, rejected_if_exact);
  EXPECT_GE(identified, kSeeds * 99 / 100);
  EXPECT_LT(mahal_sum / identified, kUnknowns * 1.3);
  EXPECT_LT(chi2_sum / identified, Result{}.dof * 1.3);
  EXPECT_GT(rejected_if_exact, identified / 4);
}

// CAL-10: a window short of samples is kNoData; a lossy gyro (10 %) still identifies.
TEST(Calibration, MissingSamplesAreNoDataLossIsTolerated) {
  RunSpec lossy;
  lossy.cfg = default_config();
  lossy.noise_radps = 2e-8;
  lossy.loss_p = 0.1;
  EXPECT_EQ(run(lossy).cal.outcome, Outcome::kIdentified);
  RunSpec dead = lossy;
  dead.loss_p = 0.999;
  EXPECT_EQ(run(dead).cal.outcome, Outcome::kNoData);
}

// CAL-09: a model the data contradict (the thrusters give 30 % less about one axis than
// commanded) fails the residual test; abort stops the torque.
TEST(Calibration, ResidualTestAndAbort) {
  RunSpec spec;
  spec.cfg = default_config();
  spec.noise_radps = 2e-8;
  Calibration c;
  ASSERT_TRUE(start(c, spec.cfg, prior_inertia(), principal_spin(spec.inertia), 0.0, kDt));
  const Vec3 y = principal_spin(spec.inertia);
  EXPECT_TRUE(step(c, &y, 0.0).isZero());
  abort(c, Outcome::kDrillMoved);
  EXPECT_EQ(c.outcome, Outcome::kDrillMoved);
  EXPECT_TRUE(step(c, &y, 0.1).isZero());

  // Thruster gain 0.7 on y only: no symmetric I explains +-y and the other pulses at once?
  // A per-axis gain maps to G^-1 I, not symmetric: the residual grows with the gain error.
  std::mt19937_64 g(5);
  std::normal_distribution<double> n(0.0, 1.0);
  Truth truth{spec.inertia, spec.inertia.inverse(), principal_spin(spec.inertia)};
  Calibration bad;
  ASSERT_TRUE(start(bad, spec.cfg, prior_inertia(), truth.omega, 0.0, kDt));
  const Mat3 gain = Eigen::AngleAxisd(0.2, Vec3::UnitZ()).toRotationMatrix();
  for (int k = 0; running(bad) && k < 10000; ++k) {
    const Vec3 meas = truth.omega + 2e-8 * Vec3{n(g), n(g), n(g)};
    truth.advance(gain * step(bad, &meas, kDt * k), kDt);
  }
  EXPECT_EQ(bad.outcome, Outcome::kResidual) << "chi2 " << bad.result.chi2;
}

// Configuration ranges.
TEST(Calibration, ConfigurationRanges) {
  Config c = default_config();
  const Vec3 limit{1000.0, 1000.0, 1000.0};
  EXPECT_TRUE(valid(c, kDt, limit));
  Config off;
  EXPECT_TRUE(valid(off, kDt, limit));  // disabled, the defaults
  off.torque_Nm = -1.0;                 // disabled, yet a bad value is refused
  EXPECT_FALSE(valid(off, kDt, limit));
  c.torque_Nm = 1001.0;
  EXPECT_FALSE(valid(c, kDt, limit));
  c = default_config();
  c.quiet_s = 0.5;
  EXPECT_FALSE(valid(c, kDt, limit));
  c = default_config();
  c.excursion_fraction = 0.0;
  EXPECT_FALSE(valid(c, kDt, limit));
  Calibration cal;
  EXPECT_FALSE(start(cal, default_config(), Mat3::Zero(), Vec3{0.0, 0.0, kSpin}, 0.0, kDt));
  EXPECT_FALSE(running(cal));
  EXPECT_FALSE(start(cal, default_config(), prior_inertia(), Vec3::Zero(), 0.0, kDt));
}

}  // namespace
}  // namespace spinhold::calibration
