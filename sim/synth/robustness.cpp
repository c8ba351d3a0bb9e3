#include "sim/synth/robustness.hpp"

#include <cmath>
#include <random>
#include <vector>

#include "sim/synth/parallel.hpp"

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

RobustnessResult disperse_inertia(const SynthResult& r, int samples, std::uint64_t seed, double frac,
                                  unsigned threads) {
  // The inertias one after the other (one generator stream), the loops' spectral radii on the
  // cores; the reduction (max, count) runs in sample order afterwards.
  const auto n = static_cast<std::size_t>(std::max(samples, 0));
  std::vector<Eigen::Matrix3d> inertia(n);
  std::uint64_t state = seed;
  for (Eigen::Matrix3d& in : inertia) {
    in = disperse(r.spec.inertia_kgm2, frac, state);
  }
  std::vector<double> radius(n);
  parallel_for(n, [&](std::size_t k) {
    const StateSpace g = plant_momentum_form(inertia[k], r.spec.omega0_radps);
    const StateSpace pd = sampled_plant(g, r.balance, r.spec.sample_time_s, r.spec.computation_delay);
    const Eigen::VectorXcd p = Eigen::EigenSolver<Eigen::MatrixXd>(closed_loop_a(pd, r.k_disc), false).eigenvalues();
    radius[k] = p.cwiseAbs().maxCoeff();
  }, threads);
  RobustnessResult res;
  for (const double rad : radius) {
    res.worst_spectral_radius = std::max(res.worst_spectral_radius, rad);
    res.samples++;
    if (rad < 1.0) {
      res.stable++;
    }
  }
  return res;
}

}  // namespace spinhold::synth
