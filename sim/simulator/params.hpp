#pragma once
// Parameters of the simulator read from a scenario file ([sim], [sensors.gyro],
// [sensors.drill], [thrusters]; docs/scenario.md). Plain data, header only, so the scenario
// parser can fill them without linking the simulator.
#include <cstdint>

#include "fsw/common/linalg.hpp"

namespace spinhold::simulator {

/// Rate gyro (SIM-06): measured = quantise(omega + bias + white noise). The bias is constant
/// plus an optional random walk; noise is independent per sample and per axis.
struct GyroParams {
  double rate_hz{10.0};                    ///< sample rate, its own (not the FSW's)
  double noise_sigma_radps{0.0};           ///< white noise, standard deviation per sample
  Vec3 bias_radps{Vec3::Zero()};           ///< initial bias
  double bias_walk_radps_per_sqrts{0.0};   ///< bias random walk density
  double quantum_radps{0.0};               ///< output resolution (0: none)
  double range_radps{0.0};                 ///< |output| limit per axis, saturating (0: none)
};

/// Drill sensors (SIM-07): encoder on the core-bottom position and its rate, and the load
/// cells under the store and the discard bin. White noise and quantisation on each.
struct DrillSensorParams {
  double rate_hz{10.0};
  double position_sigma_m{0.0};
  double position_quantum_m{0.0};
  double velocity_sigma_mps{0.0};
  double velocity_quantum_mps{0.0};
  double mass_sigma_kg{0.0};
  double mass_quantum_kg{0.0};
};

struct ThrusterParams {
  Vec3 limit_Nm{Vec3::Constant(1000.0)};  ///< per-axis |torque| limit, > 0
  int latency_cycles{1};                  ///< >= 0; commands before the first are zero
  Vec3 misalignment_rad{Vec3::Zero()};    ///< rotation vector of the thrust frame error
  Vec3 scale_error{Vec3::Zero()};         ///< fractional gain error per axis
};

/// Truth-plant model level (physics note §4).
enum class PlantVariant { kFull, kQuasiStatic, kThesis };

struct SimParams {
  PlantVariant plant{PlantVariant::kFull};
  std::uint64_t seed{1};       ///< all noise streams derive from it
  double standby_s{0.0};       ///< simulated time before the scenario's t = 0 (FSW capture)
  GyroParams gyro{};
  DrillSensorParams drill{};
  ThrusterParams thrusters{};
};

}  // namespace spinhold::simulator
