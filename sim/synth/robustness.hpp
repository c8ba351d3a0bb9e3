#pragma once
// Robust-stability check of the flight controller against inertia dispersions (SYN-12).
#include <cstdint>

#include "sim/synth/design.hpp"
#include "sim/synth/parallel.hpp"

namespace spinhold::synth {

struct RobustnessResult {
  int samples{0};
  int stable{0};
  double worst_spectral_radius{0.0};
};

/// A random, physically valid inertia near `nominal`: principal moments scaled by independent
/// factors in [1 − frac, 1 + frac] and principal axes turned by up to frac/2 rad about a random
/// axis; resampled until positive definite and satisfying the triangle inequality.
/// `state` is a 64-bit generator state (std::mt19937_64 seed), advanced in place.
Eigen::Matrix3d disperse(const Eigen::Matrix3d& nominal, double frac, std::uint64_t& state);

/// Closes the loop of the sampled plant with dispersed inertia (same ω0) and the flight
/// controller `r.k_disc`, `samples` times with a fixed seed; counts the stable loops. The
/// loops are evaluated on `threads` threads; the result does not depend on their number.
RobustnessResult disperse_inertia(const SynthResult& r, int samples, std::uint64_t seed, double frac,
                                  unsigned threads = default_threads());

}  // namespace spinhold::synth
