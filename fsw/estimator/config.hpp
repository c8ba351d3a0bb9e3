#pragma once
// Tuning of the mass-property estimator and of the spin capture (FSW configuration keys
// estimator.*, docs/fsw.md).
#include "fsw/common/linalg.hpp"

namespace spinhold::estimator {

/// Most cycles of history the estimator keeps (transit window, rate baselines).
inline constexpr int kMaxHistory = 1024;

struct Config {
  double density_common_sigma{0.3};   ///< prior 1-sigma density error common to all zones [-]
  double density_zone_sigma{0.1};     ///< prior 1-sigma error of each zone on its own [-]
  double load_cell_sigma_kg{1.0};     ///< 1-sigma noise of one load-cell reading
  double model_sigma_fraction{0.01};  ///< 1-sigma out-flow model error, fraction of out-flow
  double consistency_sigmas{6.0};     ///< innovation beyond this: estimate inconsistent
  double stored_fraction0{0.1};       ///< diverter split assumed before material arrives
  int accel_baseline_cycles{5};       ///< core acceleration from the rate over this many cycles
  int split_baseline_cycles{50};      ///< stored fraction from load-cell increments, cycles
  double capture_gain{0.05};          ///< spin-capture correction gain per cycle, (0, 1]
  int capture_cycles{100};            ///< capture cycles before the reference may start
  Vec3 gyro_bias_radps{Vec3::Zero()}; ///< ground-calibrated gyro bias, subtracted
  double spin_test_sigmas{3.5};       ///< standby spin test threshold k, [0, 10]; 0: off
  double gyro_bias_walk_radps_per_sqrts{0.0};  ///< the gyro's bias random walk, >= 0
};

/// True if every tuning value is in its documented range (the configuration parser reports
/// which key is not; this is the check for programmatic callers).
inline bool valid(const Config& c) {
  return c.density_common_sigma >= 0.0 && c.density_zone_sigma > 0.0 &&
         c.load_cell_sigma_kg > 0.0 && c.model_sigma_fraction >= 0.0 &&
         c.consistency_sigmas > 0.0 && c.stored_fraction0 >= 0.0 && c.stored_fraction0 <= 1.0 &&
         c.accel_baseline_cycles >= 1 && c.accel_baseline_cycles < kMaxHistory / 2 &&
         c.split_baseline_cycles >= 1 && c.split_baseline_cycles < kMaxHistory / 2 &&
         c.capture_gain > 0.0 && c.capture_gain <= 1.0 && c.capture_cycles >= 1 &&
         c.gyro_bias_radps.allFinite() && c.spin_test_sigmas >= 0.0 && c.spin_test_sigmas <= 10.0 &&
         c.gyro_bias_walk_radps_per_sqrts >= 0.0 && c.gyro_bias_walk_radps_per_sqrts < 1e-3;
}

}  // namespace spinhold::estimator
