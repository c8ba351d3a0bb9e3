#include "sim/synth/robustness.hpp"

#include <cmath>
#include <random>

namespace spinhold::synth {
namespace {

// Uniform in [0, 1) from the raw 64-bit Mersenne twister output: the engine is specified
// exactly by the standard, std::uniform_real_distribution is not.
double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

}  // namespace

Eigen::Matrix3d disperse(const Eigen::Matrix3d& nominal, double frac, std::uint64_t& state) {
  std::mt19937_64 gen(state);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(nominal);
  Eigen::Matrix3d out = nominal;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    Eigen::Vector3d m = es.eigenvalues();
    for (int i = 0; i < 3; ++i) {
      m(i) *= 1.0 + frac * (2.0 * uniform(gen) - 1.0);
    }
    Eigen::Vector3d axis(2.0 * uniform(gen) - 1.0, 2.0 * uniform(gen) - 1.0, 2.0 * uniform(gen) - 1.0);
    const double angle = 0.5 * frac * uniform(gen);
    if (axis.norm() < 1e-6) {
      continue;
    }
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    const Eigen::Matrix3d axes = rot * es.eigenvectors();
    const bool ok = m.minCoeff() > 0.0 && m(0) + m(1) >= m(2) && m(1) + m(2) >= m(0) && m(0) + m(2) >= m(1);
    if (ok) {
      out = axes * m.asDiagonal() * axes.transpose();
      out = 0.5 * (out + out.transpose());
      break;
    }
  }
  state = gen();
  return out;
}

RobustnessResult disperse_inertia(const SynthResult& r, int samples, std::uint64_t seed, double frac) {
  RobustnessResult res;
  std::uint64_t state = seed;
  for (int k = 0; k < samples; ++k) {
    const Eigen::Matrix3d in = disperse(r.spec.inertia_kgm2, frac, state);
    const StateSpace g = plant_momentum_form(in, r.spec.omega0_radps);
    const StateSpace pd = sampled_plant(g, r.balance, r.spec.sample_time_s, r.spec.computation_delay);
    const Eigen::VectorXcd p = Eigen::EigenSolver<Eigen::MatrixXd>(closed_loop_a(pd, r.k_disc), false).eigenvalues();
    const double rad = p.cwiseAbs().maxCoeff();
    res.worst_spectral_radius = std::max(res.worst_spectral_radius, rad);
    res.samples++;
    if (rad < 1.0) {
      res.stable++;
    }
  }
  return res;
}

}  // namespace spinhold::synth
