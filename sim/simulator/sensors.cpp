#include "sim/simulator/sensors.hpp"

#include <algorithm>
#include <cmath>

namespace spinhold::simulator {

double round_half_even(double y) {
  // Below 2^52, adding 2^52 lands in [2^52, 2^53) where the spacing is 1: the addition itself
  // rounds |y| to an integer, ties to even (round-to-nearest, the default mode, as
  // std::nearbyint uses it), and taking 2^52 off again is exact. The sign goes back on with
  // copysign, so -0.3 gives -0.0 as nearbyint does. From 2^52 on (and for inf and NaN) y is
  // its own result. The same values as std::nearbyint without a library call per sample.
  constexpr double kTwo52 = 0x1.0p52;
  const double a = std::fabs(y);
  if (!(a < kTwo52)) return y;
  return std::copysign((a + kTwo52) - kTwo52, y);
}

double quantise(double x, double quantum) {
  if (quantum <= 0.0) return x;
  return quantum * round_half_even(x / quantum);
}

Vec3 Gyro::sample(const Vec3& omega_true_radps, double dt_s) {
  if (p_.bias_walk_radps_per_sqrts > 0.0 && dt_s > 0.0) {
    const double step = p_.bias_walk_radps_per_sqrts * std::sqrt(dt_s);
    for (int i = 0; i < 3; ++i) bias_[i] += step * rng_.normal();
  }
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    double v = omega_true_radps[i] + bias_[i];
    if (p_.noise_sigma_radps > 0.0) v += p_.noise_sigma_radps * rng_.normal();
    v = quantise(v, p_.quantum_radps);
    if (p_.range_radps > 0.0) v = std::clamp(v, -p_.range_radps, p_.range_radps);
    out[i] = v;
  }
  return out;
}

DrillTruth DrillSensors::sample(const DrillTruth& t) {
  auto noisy = [this](double v, double sigma, double quantum) {
    if (sigma > 0.0) v += sigma * rng_.normal();
    return quantise(v, quantum);
  };
  DrillTruth m;
  m.bottom_z_m = noisy(t.bottom_z_m, p_.position_sigma_m, p_.position_quantum_m);
  m.bottom_rate_mps = noisy(t.bottom_rate_mps, p_.velocity_sigma_mps, p_.velocity_quantum_mps);
  // A load cell under a bin reads its net weight: never below empty.
  m.stored_kg = std::max(0.0, noisy(t.stored_kg, p_.mass_sigma_kg, p_.mass_quantum_kg));
  m.discarded_kg = std::max(0.0, noisy(t.discarded_kg, p_.mass_sigma_kg, p_.mass_quantum_kg));
  return m;
}

}  // namespace spinhold::simulator
