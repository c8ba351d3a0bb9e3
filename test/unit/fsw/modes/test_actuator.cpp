// Actuator FDI (MOD-3x, docs/sdd/modes.md) against a rigid body integrated exactly (RK4), a
// seeded Gaussian gyro noise, and the closed forms of the residual's statistics and of the
// detection time.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fsw/modes/actuator.hpp"

namespace spinhold::modes {
namespace {

constexpr double kDt = 0.1;

// A rigid body about a principal-axis spin, torqued by what the thrusters give; Euler's
// equations integrated with small RK4 substeps (an independent route to the trapezoid sums).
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

// The closed loop's stand-in: a command, thrusters with a per-axis gain (after `fault_at`
// cycles), a gyro with noise; the monitor judges every cycle.
struct Rig {
  ActuatorConfig cfg{.settle_cycles = 0};  // judged from the second cycle
  ActuatorMonitor m;
  Body body;
  std::mt19937_64 rng{20261220};
  double noise_radps{0.0};
  Vec3 gain{Vec3::Ones()};
  Vec3 fault_gain{Vec3::Ones()};
  int fault_at{1 << 30};
  int k{0};
  /// One cycle with this command (before the monitor's scaling); returns what was sent.
  Vec3 cycle(const Vec3& wanted_Nm) {
    std::normal_distribution<double> n(0.0, noise_radps);
    const Vec3 rate = body.omega + Vec3(n(rng), n(rng), n(rng));
    const Vec3 sent = actuator_command(m, wanted_Nm);
    actuator_update(m, cfg, BodyState{body.inertia, Mat3::Zero(), Vec3::Zero(), Vec3::Zero()},
                    &rate, sent, kDt);
    const Vec3 g = k >= fault_at ? fault_gain : gain;
    body.step(g.cwiseProduct(sent), kDt);
    ++k;
    return sent;
  }
};

Vec3 wavy_command(int k) {
  const double t = kDt * k;
  return {60.0 * std::sin(0.01 * t), -200.0, 40.0 + 10.0 * std::cos(0.02 * t)};
}

double stddev(const std::vector<double>& v) {
  double mean = 0.0, sq = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  for (double x : v) sq += (x - mean) * (x - mean);
  return std::sqrt(sq / static_cast<double>(v.size() - 1));
}

// MOD-30: on an exactly integrated body the residual is zero to the integration's accuracy
// (no noise): the trapezoid sums of the monitor equal the applied impulse; healthy thrusters
// within the allowance (+-5 % scale) never alarm at the gyro's noise bound over 20 000 cycles.
TEST(Actuator, HealthyThrustersPass) {
  Rig exact;
  for (int k = 0; k < 200; ++k) exact.cycle(wavy_command(k));
  EXPECT_LT(exact.m.filtered_Nms.norm(), 1e-6 * 20.0);  // of a 20 N m s impulse per cycle
  EXPECT_EQ(exact.m.cusum_high_Nms.maxCoeff() + exact.m.cusum_low_Nms.maxCoeff(), 0.0);

  for (const Vec3& gain : {Vec3(1.0, 1.0, 1.0), Vec3(1.05, 0.95, 1.05)}) {
    Rig r;
    r.noise_radps = r.cfg.gyro_noise_radps;
    r.gain = gain;
    for (int k = 0; k < 20000; ++k) r.cycle(wavy_command(k));
    EXPECT_EQ(r.m.isolated_axes, 0u) << gain.transpose();
    EXPECT_EQ(r.m.action, ActuatorAction::kNone);
    EXPECT_GT(r.m.residuals, 19990u);
  }
}

// MOD-33: the residual's statistics under gyro noise against their closed forms. With the
// rate noise n (sigma per sample), e_k = I (n_k - n_k-1): std sqrt(2) sigma I; the filtered
// residual f = alpha/(1 - (1-alpha) z^-1) e has std sigma I alpha sqrt(2 / (2 - alpha)); the
// sum of f over a long span is the difference of two filtered noises, std sqrt(2) sigma_f with
// sigma_f = sigma I sqrt(alpha / (2 - alpha)), the same for 50 or 500 cycles (it telescopes).
TEST(Actuator, ResidualStatisticsMatchTheClosedForms) {
  Rig r;
  r.noise_radps = 1e-7;
  r.cfg.threshold_sigmas = 100.0;  // measure, never alarm
  const double I = r.body.inertia(0, 0);
  const double a = 1.0 / r.cfg.filter_cycles;
  const double sigma_e = std::sqrt(2.0) * r.noise_radps * I;
  const double sigma_f = r.noise_radps * I * std::sqrt(a / (2.0 - a));
  std::vector<double> f, sum50, sum500, raw;
  double running = 0.0;
  std::vector<double> history;
  Vec3 last_filtered = Vec3::Zero();
  for (int k = 0; k < 60000; ++k) {
    r.cycle(Vec3::Zero());
    if (k < 100) continue;
    const double fk = r.m.filtered_Nms(0);
    // Recover e_k from the filter's recursion: e = f_k-1 + (f_k - f_k-1) / alpha.
    raw.push_back(last_filtered(0) + (fk - last_filtered(0)) / a);
    last_filtered = r.m.filtered_Nms;
    f.push_back(fk);
    running += fk;
    history.push_back(running);
    const std::size_t n = history.size();
    if (n > 500 && n % 50 == 0) sum50.push_back(history[n - 1] - history[n - 51]);
    if (n > 500 && n % 500 == 0) sum500.push_back(history[n - 1] - history[n - 501]);
  }
  EXPECT_NEAR(stddev(raw), sigma_e, 0.03 * sigma_e);
  EXPECT_NEAR(stddev(f), sigma_e * a / std::sqrt(2.0 - a), 0.03 * sigma_e * a);
  EXPECT_NEAR(stddev(sum50), std::sqrt(2.0) * sigma_f, 0.08 * sigma_f);
  EXPECT_NEAR(stddev(sum500), std::sqrt(2.0) * sigma_f, 0.2 * sigma_f);
  const Vec3 h = actuator_threshold_Nms(r.cfg, r.body.inertia);
  EXPECT_NEAR(h(0), r.cfg.threshold_sigmas * sigma_f * (r.cfg.gyro_noise_radps / r.noise_radps),
              1e-9 * h(0));
}

// The closed form of the detection time (MOD-34) for a step loss of D N m on an axis, with
// no noise: the filtered residual rises as f_i = D dt (1 - beta^i), beta = 1 - alpha; the CUSUM
// leaves zero at the first i0 with f_i0 > nu, i0 = ceil(ln(1 - nu / (D dt)) / ln beta), and
// after n more residuals holds n (D dt - nu) - D dt beta^i0 (1 - beta^n) / alpha; the alarm is
// at i0 + n - 1 for the first n where that exceeds h.
int predicted_detection(double D_Nm, double nu_Nms, double h_Nms, const ActuatorConfig& cfg) {
  const double a = 1.0 / cfg.filter_cycles, b = 1.0 - a, d = D_Nm * kDt;
  if (d <= nu_Nms) return -1;  // below the allowance: never
  const int i0 = static_cast<int>(std::ceil(std::log(1.0 - nu_Nms / d) / std::log(b)));
  for (int n = 1; n < 100000; ++n) {
    const double g = n * (d - nu_Nms) - d * std::pow(b, i0) * (1.0 - std::pow(b, n)) / a;
    if (g > h_Nms) return i0 + n - 1;
  }
  return -1;
}

// MOD-34: a step loss is found at the cycle the closed form gives (exact without noise,
// within a few cycles at the gyro's noise bound), on that axis alone.
TEST(Actuator, StepLossDetectionTimeMatchesTheClosedForm) {
  const Vec3 command(700.0, -100.0, 50.0);  // a loss above the default allowance
  for (const double g : {0.0, 0.25}) {
    for (const double noise : {0.0, 1e-7}) {
      Rig r;
      r.noise_radps = noise;
      r.fault_at = 100;
      r.fault_gain = Vec3(g, 1.0, 1.0);
      int detected = -1;
      for (int k = 0; k < 2000 && detected < 0; ++k) {
        r.cycle(command);
        if (r.m.isolated_axes != 0) detected = k - r.fault_at;
      }
      const double D = (1.0 - g) * command.x();
      const double nu = kDt * (r.cfg.gain_tolerance * command.norm() + r.cfg.floor_Nm);
      const int want = predicted_detection(D, nu, actuator_threshold_Nms(r.cfg, r.body.inertia)(0), r.cfg);
      ASSERT_GT(want, 0) << "gain " << g;
      // The residual that first sees the loss is judged the cycle after it acts.
      EXPECT_NEAR(detected, want, noise == 0.0 ? 1.0 : 0.25 * want) << "gain " << g << " noise " << noise;
      EXPECT_EQ(r.m.isolated_axes, 0b001u);
    }
  }
}

// MOD-35: what the FDI does per fault class. A degraded axis (50 %, found with an allowance
// below half its command) is reconfigured: its estimated gain is within the allowance of the
// true one, the command is divided by it, and the axis then passes; a dead axis (below
// usable_gain_min), a stuck axis (it gives a torque unlike any gain times the command) and an
// axis giving more than commanded are unusable: SAFE.
TEST(Actuator, IsolationReconfiguresOrGoesSafe) {
  {
    Rig r;
    r.cfg.gain_tolerance = 0.1;
    r.cfg.floor_Nm = 10.0;
    r.noise_radps = 1e-7;
    r.fault_at = 100;
    r.fault_gain = Vec3(1.0, 0.5, 1.0);
    for (int k = 0; k < 3000; ++k) r.cycle(wavy_command(k));
    EXPECT_EQ(r.m.isolated_axes, 0b010u);
    EXPECT_EQ(r.m.action, ActuatorAction::kReconfigured);
    EXPECT_NEAR(r.m.gain(1), 0.5, r.cfg.gain_tolerance * 0.5);
    EXPECT_DOUBLE_EQ(actuator_command(r.m, Vec3(0.0, 100.0, 0.0))(1), 100.0 / r.m.gain(1));
    EXPECT_FALSE(actuator_unusable(r.m));
  }
  {
    Rig r;
    r.fault_at = 100;
    r.fault_gain = Vec3(1.0, 1.0, 0.0);  // dead
    for (int k = 0; k < 3000; ++k) r.cycle(wavy_command(k) + Vec3(0.0, 0.0, 600.0));
    EXPECT_EQ(r.m.isolated_axes, 0b100u);
    EXPECT_TRUE(actuator_unusable(r.m));
  }
  {
    Rig r;  // stuck: the axis gives a constant torque whatever is sent
    Body& b = r.body;
    const Vec3 held(0.0, -200.0, 0.0);
    for (int k = 0; k < 3000; ++k) {
      const Vec3 rate = b.omega;
      const Vec3 sent = actuator_command(r.m, wavy_command(k) + Vec3(0.0, 0.3 * k, 0.0));
      actuator_update(r.m, r.cfg, BodyState{b.inertia, Mat3::Zero(), Vec3::Zero(), Vec3::Zero()},
                      &rate, sent, kDt);
      b.step(k < 100 ? sent : Vec3(sent.x(), held.y(), sent.z()), kDt);
    }
    EXPECT_EQ(r.m.isolated_axes, 0b010u);
    EXPECT_TRUE(actuator_unusable(r.m));
  }
  {
    Rig r;  // more torque than commanded: not a degradation
    r.fault_at = 100;
    r.fault_gain = Vec3(2.0, 1.0, 1.0);
    for (int k = 0; k < 3000; ++k) r.cycle(Vec3(300.0, 10.0, 10.0));
    EXPECT_EQ(r.m.isolated_axes, 0b001u);
    EXPECT_TRUE(actuator_unusable(r.m));
  }
}

// MOD-32: a rate gap is bridged by the next residual (the same sums as without the gap on an
// exact body); reset forgets the sums, not the verdict; non-finite inputs reset; a bad
// configuration is refused.
TEST(Actuator, GapsResetAndValidation) {
  Rig gap;
  for (int k = 0; k < 300; ++k) {
    const Vec3 sent = wavy_command(k);
    if (k % 7 == 3) {
      actuator_update(gap.m, gap.cfg, BodyState{gap.body.inertia, Mat3::Zero(), Vec3::Zero(), Vec3::Zero()},
                      nullptr, sent, kDt);
      gap.body.step(sent, kDt);
    } else {
      gap.cycle(sent);
    }
  }
  EXPECT_LT(gap.m.filtered_Nms.norm(), 1e-5);
  EXPECT_GT(gap.m.residuals, 250u);

  Rig settling;  // the first settle_cycles after a reset are not judged
  settling.cfg.settle_cycles = 150;
  for (int k = 0; k < 150; ++k) settling.cycle(wavy_command(k));
  EXPECT_EQ(settling.m.residuals, 0u);
  settling.cycle(wavy_command(150));
  EXPECT_EQ(settling.m.residuals, 1u);

  Rig r;
  r.fault_at = 10;
  r.fault_gain = Vec3(0.25, 1.0, 1.0);
  for (int k = 0; k < 2000; ++k) r.cycle(Vec3(600.0, 0.0, 0.0));
  ASSERT_EQ(r.m.isolated_axes, 0b001u);
  const Vec3 gain = r.m.gain;
  actuator_reset(r.m);
  EXPECT_EQ(r.m.isolated_axes, 0b001u);
  EXPECT_EQ(r.m.gain, gain);
  EXPECT_FALSE(r.m.have_anchor);
  EXPECT_EQ(r.m.cusum_high_Nms.norm() + r.m.cusum_low_Nms.norm(), 0.0);
  const Vec3 nan(std::nan(""), 0.0, 0.0);
  actuator_update(r.m, ActuatorConfig{}, BodyState{}, &nan, Vec3::Zero(), kDt);
  actuator_update(r.m, ActuatorConfig{}, BodyState{}, &nan, Vec3::Zero(), kDt);
  EXPECT_FALSE(r.m.have_anchor);
  actuator_update(r.m, ActuatorConfig{}, BodyState{}, nullptr, nan, kDt);
  EXPECT_FALSE(r.m.have_previous);

  ActuatorConfig c;
  EXPECT_TRUE(valid(c));
  for (auto bad : {+[](ActuatorConfig& x) { x.gyro_noise_radps = 0.0; },
                   +[](ActuatorConfig& x) { x.filter_cycles = 0; },
                   +[](ActuatorConfig& x) { x.threshold_sigmas = 2.0; },
                   +[](ActuatorConfig& x) { x.gain_tolerance = 1.0; },
                   +[](ActuatorConfig& x) { x.floor_Nm = -1.0; },
                   +[](ActuatorConfig& x) { x.usable_gain_min = 1.0; },
                   +[](ActuatorConfig& x) { x.settle_cycles = -1; }}) {
    c = ActuatorConfig{};
    bad(c);
    EXPECT_FALSE(valid(c));
  }
}

}  // namespace
}  // namespace spinhold::modes
