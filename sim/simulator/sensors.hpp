#pragma once
// Sensor models of the simulator: what the flight software would measure on the lander.
// Each model owns its random stream, so a run is reproducible from the scenario seed.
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

class Gyro {
 public:
  Gyro(const GyroParams& p, std::uint64_t seed) : p_(p), bias_(p.bias_radps), rng_(seed) {}
  /// One sample of the true body rate; dt_s is the time since the previous sample (bias walk).
  Vec3 sample(const Vec3& omega_true_radps, double dt_s);
  const Vec3& bias() const { return bias_; }
  const GyroParams& params() const { return p_; }

 private:
  GyroParams p_;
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
  DrillTruth sample(const DrillTruth& truth);
  const DrillSensorParams& params() const { return p_; }

 private:
  DrillSensorParams p_;
  Rng rng_;
};

}  // namespace spinhold::simulator
