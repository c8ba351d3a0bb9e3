#pragma once
// Sensor models of the simulator: what the flight software would measure on the lander.
// Each model owns its random stream, so a run is reproducible from the scenario seed.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fsw/common/linalg.hpp"
#include "sim/simulator/params.hpp"
#include "sim/simulator/rng.hpp"

namespace spinhold::simulator {

/// Rounds x to the nearest multiple of quantum (ties to even); quantum 0 leaves x as it is.
double quantise(double x, double quantum);
/// std::nearbyint in the default rounding mode (to nearest, ties to even), bit for bit,
/// signed zeros, infinities and NaN included; inline arithmetic instead of a libm call.
double round_half_even(double y);
// (All defined inline below: a sample is a few dozen instructions, as many as the calls of
// the simulator's loop into another unit would add.)

class Gyro {
 public:
  Gyro(const GyroParams& p, std::uint64_t seed);
  /// One sample of the true body rate; dt_s is the time since the previous sample (bias walk).
  Vec3 sample(const Vec3& omega_true_radps, double dt_s);
  const Vec3& bias() const { return bias_; }
  const GyroParams& params() const { return p_; }

 private:
  GyroParams p_;
  Mat3 axes_;  // diag(1 + scale_error) R(misalignment): body rate to the sensor's axes
  bool ideal_axes_;
  Vec3 bias_;
  Rng rng_;
};

struct DrillTruth {
  double bottom_z_m{0.0};
  double bottom_rate_mps{0.0};
  double stored_kg{0.0};
  double discarded_kg{0.0};
};

class DrillSensors {
 public:
  DrillSensors(const DrillSensorParams& p, std::uint64_t seed) : p_(p), rng_(seed) {}
  /// Encoder and load cells sampled at one instant (load_cell_rate_hz == 0).
  DrillTruth sample(const DrillTruth& truth);
  /// The encoder alone (position and rate of `truth`; the masses are left at zero).
  DrillTruth sample_encoder(const DrillTruth& truth);
  /// The load cells alone, on their own stream: stored_kg and discarded_kg of the result.
  DrillTruth sample_load_cells(const DrillTruth& truth, Rng& cells_rng) const;
  const DrillSensorParams& params() const { return p_; }

 private:
  double noisy(double v, double sigma, double bias, double quantum, Rng& rng) const {
    v += bias;
    if (sigma > 0.0) v += sigma * rng.normal();
    return quantise(v, quantum);
  }
  DrillSensorParams p_;
  Rng rng_;
};

inline double round_half_even(double y) {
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

inline double quantise(double x, double quantum) {
  if (quantum <= 0.0) return x;
  return quantum * round_half_even(x / quantum);
}

inline Gyro::Gyro(const GyroParams& p, std::uint64_t seed)
    : p_(p),
      axes_(Mat3::Identity()),
      ideal_axes_(p.scale_error.isZero(0.0) && p.misalignment_rad.isZero(0.0)),
      bias_(p.bias_radps),
      rng_(seed) {
  const double angle = p.misalignment_rad.norm();
  if (angle > 0.0)
    axes_ = Eigen::AngleAxisd(angle, p.misalignment_rad / angle).toRotationMatrix();
  axes_ = (Vec3::Ones() + p.scale_error).asDiagonal() * axes_;
}

inline Vec3 Gyro::sample(const Vec3& omega_true_radps, double dt_s) {
  if (p_.bias_walk_radps_per_sqrts > 0.0 && dt_s > 0.0) {
    const double step = p_.bias_walk_radps_per_sqrts * std::sqrt(dt_s);
    for (int i = 0; i < 3; ++i) bias_[i] += step * rng_.normal();
  }
  // The parameters in locals: the stores of the loop might alias them, so the compiler would
  // load and test them again on every axis.
  const double sigma = p_.noise_sigma_radps, quantum = p_.quantum_radps, range = p_.range_radps;
  // An ideal sensor frame skips the product, so that its samples stay bit for bit those of a
  // gyro without axis errors.
  const Vec3 sensed = ideal_axes_ ? omega_true_radps : Vec3(axes_ * omega_true_radps);
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    double v = sensed[i] + bias_[i];
    if (sigma > 0.0) v += sigma * rng_.normal();
    v = quantise(v, quantum);
    if (range > 0.0) v = std::clamp(v, -range, range);
    out[i] = v;
  }
  return out;
}

inline DrillTruth DrillSensors::sample_encoder(const DrillTruth& t) {
  DrillTruth m;
  m.bottom_z_m = noisy(t.bottom_z_m, p_.position_sigma_m, p_.position_bias_m,
                       p_.position_quantum_m, rng_);
  m.bottom_rate_mps = noisy(t.bottom_rate_mps, p_.velocity_sigma_mps, p_.velocity_bias_mps,
                            p_.velocity_quantum_mps, rng_);
  return m;
}

inline DrillTruth DrillSensors::sample_load_cells(const DrillTruth& t, Rng& rng) const {
  // A load cell under a bin reads its net weight: never below empty.
  DrillTruth m;
  m.stored_kg =
      std::max(0.0, noisy(t.stored_kg, p_.mass_sigma_kg, p_.mass_bias_kg, p_.mass_quantum_kg, rng));
  m.discarded_kg = std::max(
      0.0, noisy(t.discarded_kg, p_.mass_sigma_kg, p_.mass_bias_kg, p_.mass_quantum_kg, rng));
  return m;
}

inline DrillTruth DrillSensors::sample(const DrillTruth& t) {
  // One stream in the order position, rate, stored, discarded.
  DrillTruth m = sample_encoder(t);
  const DrillTruth cells = sample_load_cells(t, rng_);
  m.stored_kg = cells.stored_kg;
  m.discarded_kg = cells.discarded_kg;
  return m;
}

}  // namespace spinhold::simulator
