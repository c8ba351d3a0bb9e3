// Theory checks on every design (docs/sdd/synth.md SYN-02, SYN-05, SYN-07..SYN-12), run on
// the committed reference design and variants (SVD diagonaliser, computation delay, other
// crossovers and γ factors).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "sim/synth/design.hpp"
#include "sim/synth/output.hpp"
#include "sim/synth/robustness.hpp"
#include "sim/synth/slicot.hpp"

namespace spinhold::synth {
namespace {

using Eigen::MatrixXd;

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

DesignSpec reference() { return parse_design_file(std::string(SPINHOLD_SOURCE_DIR) + "/sim/design/reference.toml"); }

std::vector<DesignSpec> variants() {
  std::vector<DesignSpec> v;
  v.push_back(reference());
  DesignSpec s = reference();
  s.diagonalizer = Diagonalizer::kSvd;
  v.push_back(s);
  s = reference();
  s.computation_delay = true;
  v.push_back(s);
  s = reference();
  s.crossover_radps = 0.2;
  s.integral_corner_radps = 0.05;
  s.gamma_factor = 1.3;
  v.push_back(s);
  s = reference();
  s.weight_discretisation = WeightDiscretisation::kTustin;
  v.push_back(s);
  s = reference();
  s.crossover_radps = 0.005;
  s.integral_corner_radps = 0.0002;
  s.gamma_factor = 1.02;
  v.push_back(s);
  return v;
}

double tf_diff(const StateSpace& a, const StateSpace& b, double w0, double w1) {
  double worst = 0.0;
  for (const double w : log_grid(w0, w1, 300)) {
    const Eigen::MatrixXcd fa = freq(a, w);
    worst = std::max(worst, (fa - freq(b, w)).norm() / fa.norm());
  }
  return worst;
}

Eigen::VectorXcd join(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  Eigen::VectorXcd u(a.size() + b.size());
  u << a, b;
  return u;
}

void theory_checks(const LoopShaping& d, const std::string& what) {
  SCOPED_TRACE(what);
  // SYN-05: X, Z symmetric PSD, relative residuals ≤ 1e-12.
  EXPECT_EQ((d.x - d.x.transpose()).norm(), 0.0);
  EXPECT_EQ((d.z - d.z.transpose()).norm(), 0.0);
  EXPECT_GE(d.min_eig_x, -1e-12 * d.x.norm());
  EXPECT_GE(d.min_eig_z, -1e-12 * d.z.norm());
  EXPECT_LE(d.residual_x, 1e-12);
  EXPECT_LE(d.residual_z, 1e-12);
  // SYN-08: γ_min ≤ ‖N‖∞ ≤ γ, and the Hamiltonian norm agrees with SLICOT AB13DD and with a grid.
  const StateSpace n = ncf_closed_loop(d.gs, d.ks);
  EXPECT_GE(d.n_norm.norm, d.gamma_min);
  EXPECT_LE(d.n_norm.norm, d.gamma);
  EXPECT_NEAR(d.n_norm.norm, slicot::ab13dd(n, 1e-10), 1e-8 * d.n_norm.norm);
  double grid_max = 0.0;
  const double w1 = d.gs.discrete() ? M_PI / d.gs.ts : 1e3;
  for (const double w : log_grid(1e-7, w1, 2000)) {
    grid_max = std::max(grid_max, sigma_max(n, w));
  }
  EXPECT_LE(grid_max, d.n_norm.norm * (1.0 + 1e-9));
  EXPECT_GE(grid_max, d.n_norm.norm * (1.0 - 1e-3));
  // SYN-09: closed-loop poles = observer poles ∪ state-feedback poles, all stable. The
  // tolerance allows for the sensitivity of clustered eigenvalues (three near-equal slow poles
  // per mode, and the deadbeat cluster at z = 0 of the delay states): measured ≤ 2e-7.
  EXPECT_LT(pole_set_distance(d.cl_poles, join(d.observer_poles, d.feedback_poles)), 1e-6);
  // SYN-07: observer form = closed-form realisation = SLICOT, as transfer functions.
  EXPECT_LT(tf_diff(d.ks, d.ks_closed_form, 1e-6, w1 * 0.999), 1e-9);
  EXPECT_LT(tf_diff(d.ks, d.ks_slicot, 1e-6, w1 * 0.999), 1e-9);
}

// SYN-02: the angular-momentum-state plant equals the ω-state plant as a transfer function.
TEST(SynthPlant, MomentumAndRateFormsAgree) {
  const DesignSpec s = reference();
  const StateSpace gh = plant_momentum_form(s.inertia_kgm2, s.omega0_radps);
  const StateSpace gw = plant_rate_form(s.inertia_kgm2, s.omega0_radps);
  EXPECT_LT(tf_diff(gh, gw, 1e-6, 10.0), 1e-12);
  // Frozen principal-axis spin: eigenvalues {0, ±iν}, ν = Ω √((I3−I1)(I3−I2)/(I1 I2)).
  const Eigen::Vector3d m(1.5e8, 5.5e8, 5.8e8);
  const double om = 8.7e-4;
  const StateSpace gp = plant_momentum_form(m.asDiagonal(), Eigen::Vector3d(0, 0, om));
  const double nu = om * std::sqrt((m(2) - m(0)) * (m(2) - m(1)) / (m(0) * m(1)));
  const Eigen::VectorXcd p = poles(gp);
  double maxim = 0.0;
  for (int i = 0; i < 3; ++i) {
    maxim = std::max(maxim, std::abs(p(i).imag()));
    EXPECT_NEAR(p(i).real(), 0.0, 1e-15);
  }
  EXPECT_NEAR(maxim, nu, 1e-12 * nu);
}

// SYN-02: the reference design takes its plant from the reference scenario through the
// mass-property model: I_G0 principal moments 1.496e8, 5.518e8, 5.757e8 kg m² (physics note §9),
// principal-axis spin, hence open-loop poles {0, ±iν} with ν ≈ 3.07e-4 rad/s.
TEST(SynthPlant, ReferenceScenarioPlant) {
  const DesignSpec s = reference();
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(s.inertia_kgm2).eigenvalues();
  EXPECT_NEAR(ev(0), 1.496e8, 0.001e8);
  EXPECT_NEAR(ev(1), 5.518e8, 0.004e8);
  EXPECT_NEAR(ev(2), 5.757e8, 0.001e8);
  const Eigen::VectorXcd p = poles(plant_momentum_form(s.inertia_kgm2, s.omega0_radps));
  double nu = 0.0;
  for (int i = 0; i < 3; ++i) {
    nu = std::max(nu, std::abs(p(i).imag()));
  }
  EXPECT_NEAR(nu, 3.07e-4, 0.01e-4);
}

// SYN-03: the inertia diagonaliser puts every singular value of Gs(jωc) at about 1; the SVD
// diagonaliser does too.
TEST(SynthWeights, ShapedPlantCrossesOverAtOmegaC) {
  for (const Diagonalizer dz : {Diagonalizer::kInertia, Diagonalizer::kSvd}) {
    DesignSpec s = reference();
    s.diagonalizer = dz;
    const SynthResult r = synthesize(s);
    const Eigen::VectorXd sv = singular_values(r.cont.gs, s.crossover_radps);
    EXPECT_NEAR(sv(0), 1.0, 0.05);
    EXPECT_NEAR(sv(2), 1.0, 0.05);
  }
}

TEST(SynthDesign, TheoryChecksOnEveryVariant) {
  for (const DesignSpec& s : variants()) {
    const SynthResult r = synthesize(s);
    const std::string tag = "wc=" + std::to_string(s.crossover_radps) + (s.computation_delay ? " delay" : "") +
                            (s.diagonalizer == Diagonalizer::kSvd ? " svd" : "");
    theory_checks(r.cont, "continuous " + tag);
    theory_checks(r.disc, "discrete " + tag);
    EXPECT_EQ(r.k_disc.order(), r.disc.gs.order() + 3);   // order(Ks) + integrators of W1
    EXPECT_EQ(r.k_cont.order(), 9);
  }
}

// SYN-11: the reference design meets its numbers (ε_max ≥ 0.5, continuous and discrete close).
TEST(SynthDesign, ReferenceDesignNumbers) {
  const SynthResult r = synthesize(reference());
  EXPECT_GE(r.cont.eps_max, 0.5);
  EXPECT_GE(r.disc.eps_max, 0.5);
  EXPECT_NEAR(r.disc.gamma_min, r.cont.gamma_min, 0.01 * r.cont.gamma_min);   // ωc·T = 0.002
  EXPECT_NEAR(r.disc.gamma, 1.1 * r.disc.gamma_min, 1e-15);
}

// SYN-12: 1000 random inertia dispersions of ±20 % (physically valid, fixed seed) keep the
// sampled loop with the flight controller stable.
TEST(SynthDesign, RobustToInertiaDispersion) {
  const SynthResult r = synthesize(reference());
  const RobustnessResult rb = disperse_inertia(r, 1000, 12345u, 0.2);
  EXPECT_EQ(rb.samples, 1000);
  EXPECT_EQ(rb.stable, 1000);
  EXPECT_LT(rb.worst_spectral_radius, 1.0);
  // The dispersions are real: valid tensors that differ from the nominal by up to ~20 %.
  std::uint64_t st = 7;
  double biggest = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Matrix3d in = disperse(r.spec.inertia_kgm2, 0.2, st);
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(in).eigenvalues();
    ASSERT_GT(ev(0), 0.0);
    ASSERT_GE(ev(0) + ev(1), ev(2));
    biggest = std::max(biggest, (in - r.spec.inertia_kgm2).norm() / r.spec.inertia_kgm2.norm());
  }
  EXPECT_GT(biggest, 0.1);
  EXPECT_LT(biggest, 0.3);
}

// SYN-10: regenerating the header from the committed design reproduces the committed header
// byte for byte.
TEST(SynthHeader, CommittedHeaderIsReproduced) {
  const SynthResult r = synthesize(reference());
  const std::string committed =
      slurp(std::string(SPINHOLD_SOURCE_DIR) + "/fsw/hinf/generated/" + header_file_name(r));
  ASSERT_FALSE(committed.empty());
  EXPECT_EQ(generate_header(r), committed);
}

}  // namespace
}  // namespace spinhold::synth
