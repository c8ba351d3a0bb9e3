// The report's gain margins (signed, two-sided) and the discrete weight's discretisation key
// (docs/sdd/synth.md SYN-16, SYN-17), against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <array>
#include <complex>

#include "sim/synth/design.hpp"
#include "sim/synth/output.hpp"
#include "sim/synth/robustness.hpp"

namespace spinhold::synth {
namespace {

using Eigen::MatrixXd;
using cd = std::complex<double>;

DesignSpec reference() {
  return parse_design_file(std::string(SPINHOLD_SOURCE_DIR) + "/sim/design/reference.toml");
}

// SYN-17: L = k/((s − 1)(s + 2)(s + 3)) is open-loop unstable; its closed loop
// s³ + 4s² + s − 6 + k is stable exactly for 6 < k < 10 (Routh). With k = 8 the gain may fall
// by 20 log10(6/8) dB (lower margin, negative: L(0) = −8/6) or rise by 20 log10(10/8) dB (upper,
// at ω = 1 where L = −8/10). Three such decoupled loops, loop-at-a-time margins on each.
TEST(SynthMargins, SignedTwoSidedGainMarginsOfAnUnstableLoop) {
  StateSpace g1;  // 1/(s³ + 4s² + s − 6), controllable canonical form
  g1.a = MatrixXd(3, 3);
  g1.a << 0, 1, 0, 0, 0, 1, 6, -1, -4;
  g1.b = MatrixXd::Zero(3, 1);
  g1.b(2, 0) = 1.0;
  g1.c = MatrixXd::Zero(1, 3);
  g1.c(0, 0) = 1.0;
  g1.d = MatrixXd::Zero(1, 1);
  StateSpace g;
  g.a = MatrixXd::Zero(9, 9);
  g.b = MatrixXd::Zero(9, 3);
  g.c = MatrixXd::Zero(3, 9);
  g.d = MatrixXd::Zero(3, 3);
  for (int i = 0; i < 3; ++i) {
    g.a.block(3 * i, 3 * i, 3, 3) = g1.a;
    g.b.block(3 * i, i, 3, 1) = g1.b;
    g.c.block(i, 3 * i, 1, 3) = g1.c;
  }
  StateSpace k;  // positive-feedback convention u = K y: K = −8 is the negative-feedback gain 8
  k.a = MatrixXd::Zero(0, 0);
  k.b = MatrixXd::Zero(0, 3);
  k.c = MatrixXd::Zero(3, 0);
  k.d = -8.0 * MatrixXd::Identity(3, 3);
  const MarginReport m = margins(g, k);
  for (const LoopMargins& l : {m.input[0], m.input[1], m.input[2], m.output[0], m.output[1], m.output[2]}) {
    EXPECT_NEAR(l.gain_margin_lower_db, 20.0 * std::log10(6.0 / 8.0), 1e-9);
    EXPECT_NEAR(l.gain_margin_upper_db, 20.0 * std::log10(10.0 / 8.0), 1e-9);
  }
}

Eigen::Matrix3d mat3(const std::array<double, 9>& a) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(a.data());
}

// SYN-16: with weight_discretisation = "tustin" the flight W1 is the bilinear transform of
// W·(s + a)/s: at z = e^{jωT} it equals W·(1 + a/(jΩ)), Ω = (2/T) tan(ωT/2), in closed form.
// The runtime's weight is x_w⁺ = x_w + T u_s, τ = W1c x_w + W1d u_s, and on the unit circle
// T/(z − 1) = −T/2 − j (T/2) cot(ωT/2) exactly (evaluated so, not as z − 1, which cancels).
TEST(SynthDiscretisation, TustinWeightIsTheWarpedContinuousWeight) {
  DesignSpec s = reference();
  s.weight_discretisation = WeightDiscretisation::kTustin;
  const SynthResult r = synthesize(s);
  const double t = s.sample_time_s;
  const Eigen::Matrix3d w1c = mat3(r.runtime.w1_c);
  const Eigen::Matrix3d w1d = mat3(r.runtime.w1_d);
  const Eigen::Matrix3d& w = r.weights.w_static;
  const double a = r.weights.a;
  double worst = 0.0;
  for (const double om : log_grid(1e-3 * a, 0.99 * M_PI / t, 200)) {
    const double cot = 1.0 / std::tan(om * t / 2.0);
    const cd t_over_zm1(-t / 2.0, -t / 2.0 * cot);
    const Eigen::Matrix3cd flight = w1c.cast<cd>() * t_over_zm1 + w1d.cast<cd>();
    const double big_omega = 2.0 / t * std::tan(om * t / 2.0);
    const Eigen::Matrix3cd warped = w.cast<cd>() * (1.0 + a / cd(0.0, big_omega));
    worst = std::max(worst, (flight - warped).norm() / warped.norm());
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(r.flight_loop_difference, 1e-8);
}

// SYN-16: without spin (ω0 = 0, G = I⁻¹/s) the ZOH of the whole shaped plant holds the torque
// aW x_w + W(1 + aT/2) u_s over each period: the same weight as Tustin's, in closed form. With
// the reference spin the two differ through the plant's gyroscopic terms only.
TEST(SynthDiscretisation, ZohOfTheShapedPlantIsTustinForAnIntegratorPlant) {
  DesignSpec s = reference();
  s.omega0_radps = Eigen::Vector3d::Zero();
  const SynthResult zoh = synthesize(s);
  const Eigen::Matrix3d& w = zoh.weights.w_static;
  const double a = zoh.weights.a;
  const Eigen::Matrix3d w1c = a * w;
  const Eigen::Matrix3d w1d = (1.0 + 0.5 * a * s.sample_time_s) * w;
  EXPECT_LT((mat3(zoh.runtime.w1_c) - w1c).norm(), 1e-12 * w1c.norm());
  EXPECT_LT((mat3(zoh.runtime.w1_d) - w1d).norm(), 1e-12 * w1d.norm());
  s.weight_discretisation = WeightDiscretisation::kTustin;
  const SynthResult tustin = synthesize(s);
  EXPECT_LT((mat3(tustin.runtime.w1_c) - w1c).norm(), 1e-12 * w1c.norm());
  EXPECT_LT((mat3(tustin.runtime.w1_d) - w1d).norm(), 1e-12 * w1d.norm());
}

TEST(SynthDiscretisation, KeyIsParsedAndChecked) {
  const std::string base =
      "[plant]\ninertia_kgm2 = [[5.5e8, 0, 0], [0, 5.75e8, 0], [0, 0, 1.5e8]]\n"
      "omega0_radps = [0, 0, 0.01]\n[weights]\ncrossover_radps = 0.02\nintegral_corner_ratio = 0.1\n"
      "[discrete]\n";
  EXPECT_EQ(parse_design_text(base, "t").weight_discretisation, WeightDiscretisation::kZohShapedPlant);
  EXPECT_EQ(parse_design_text(base + "weight_discretisation = \"tustin\"\n", "t").weight_discretisation,
            WeightDiscretisation::kTustin);
  EXPECT_EQ(parse_design_text(base + "weight_discretisation = \"zoh_shaped_plant\"\n", "t").weight_discretisation,
            WeightDiscretisation::kZohShapedPlant);
  try {
    (void)parse_design_text(base + "weight_discretisation = \"bilinear\"\n", "t");
    FAIL() << "accepted an unknown discretisation";
  } catch (const SynthError& e) {
    EXPECT_NE(std::string(e.what()).find("discrete.weight_discretisation"), std::string::npos) << e.what();
  }
}

// SYN-19: the Hessenberg frequency responses (TB05AD, one reduction per system) agree with an
// LU of sI − A per frequency (freq), continuous and discrete (z − 1 near 1), and are NaN exactly
// at a pole. Away from the poles the two agree to 3e-15; at ω = 1e-4 next to the controllers'
// integrators the rounding is amplified to 2e-11 (measured), hence 1e-10.
TEST(SynthFrequencyResponse, HessenbergEqualsLuAndIsNanAtAPole) {
  const SynthResult r = synthesize(reference());
  for (const StateSpace* g : {&r.plant, &r.k_cont, &r.k_disc, &r.cont.gs, &r.disc.gs}) {
    FrequencyResponse h(*g);
    const double w_hi = g->discrete() ? 0.999 * M_PI / g->ts : 10.0;
    for (const double w : log_grid(1e-4, w_hi, 50)) {
      const Eigen::MatrixXcd lu = freq(*g, w);
      EXPECT_LT((h(w) - lu).norm() / lu.norm(), 1e-10) << "order " << g->order() << ", w = " << w;
    }
  }
  StateSpace integrator;  // 1/s: the pole at ω = 0
  integrator.a = MatrixXd::Zero(1, 1);
  integrator.b = MatrixXd::Ones(1, 1);
  integrator.c = MatrixXd::Ones(1, 1);
  integrator.d = MatrixXd::Zero(1, 1);
  FrequencyResponse h(integrator);
  EXPECT_TRUE(std::isnan(h(0.0)(0, 0).real()));
  EXPECT_NEAR(std::abs(h(2.0)(0, 0) - cd(0.0, -0.5)), 0.0, 1e-16);
}

// SYN-19: the margins and the dispersion check give the same numbers, bit for bit, on one
// thread and on several (blocks of the grid and of the samples, reduced in index order).
TEST(SynthParallel, ResultsDoNotDependOnTheThreadCount) {
  const SynthResult r = synthesize(reference());
  const StateSpace pd = sampled_plant(r.plant, r.balance, r.spec.sample_time_s, r.spec.computation_delay);
  const MarginReport one = margins(pd, r.k_disc, 1);
  const MarginReport many = margins(pd, r.k_disc, 5);
  for (int i = 0; i < 3; ++i) {
    for (const auto& [a, b] : {std::pair{one.input[i], many.input[i]}, std::pair{one.output[i], many.output[i]}}) {
      EXPECT_EQ(a.gain_margin_lower_db, b.gain_margin_lower_db);
      EXPECT_EQ(a.gain_margin_upper_db, b.gain_margin_upper_db);
      EXPECT_EQ(a.phase_margin_deg, b.phase_margin_deg);
      EXPECT_EQ(a.crossover_radps, b.crossover_radps);
      EXPECT_EQ(a.disk_alpha, b.disk_alpha);
    }
  }
  EXPECT_EQ(one.multiloop_disk_alpha_input, many.multiloop_disk_alpha_input);
  EXPECT_EQ(one.multiloop_disk_alpha_output, many.multiloop_disk_alpha_output);
  const RobustnessResult r1 = disperse_inertia(r, 200, 99u, 0.2, 1);
  const RobustnessResult r3 = disperse_inertia(r, 200, 99u, 0.2, 3);
  EXPECT_EQ(r1.samples, r3.samples);
  EXPECT_EQ(r1.stable, r3.stable);
  EXPECT_EQ(r1.worst_spectral_radius, r3.worst_spectral_radius);
}

}  // namespace
}  // namespace spinhold::synth
