#pragma once
// Parameters of the simulator read from a scenario file ([sim], [sensors.gyro],
// [sensors.drill], [thrusters]; docs/scenario.md). Plain data, header only, so the scenario
// parser can fill them without linking the simulator.
#include <cstdint>
#include <vector>

#include "fsw/common/linalg.hpp"

namespace spinhold::simulator {

/// Rate gyro (SIM-06): measured = quantise(diag(1 + scale_error) R(misalignment) omega + bias +
/// white noise). The bias is constant plus an optional random walk; noise is independent per
/// sample and per axis.
struct GyroParams {
  double rate_hz{10.0};                    ///< sample rate, its own (not the FSW's)
  double noise_sigma_radps{0.0};           ///< white noise, standard deviation per sample
  Vec3 bias_radps{Vec3::Zero()};           ///< initial bias
  Vec3 scale_error{Vec3::Zero()};          ///< fractional scale-factor error per sensor axis
  Vec3 misalignment_rad{Vec3::Zero()};     ///< rotation vector from body to sensor axes
  double bias_walk_radps_per_sqrts{0.0};   ///< bias random walk density
  double quantum_radps{0.0};               ///< output resolution (0: none)
  double range_radps{0.0};                 ///< |output| limit per axis, saturating (0: none)
};

/// Drill sensors (SIM-07): encoder on the core-bottom position and its rate, and the load
/// cells under the store and the discard bin. A constant bias, white noise and quantisation on
/// each; a load cell never reads below empty. The frame's sample number counts encoder samples;
/// load cells with their own rate put their newest reading into the next frame (SIM-19).
struct DrillSensorParams {
  double rate_hz{10.0};             ///< encoder sample rate (and the load cells' by default)
  double load_cell_rate_hz{0.0};    ///< the load cells' own sample rate (0: with the encoder)
  double position_sigma_m{0.0};
  double position_bias_m{0.0};
  double position_quantum_m{0.0};
  double velocity_sigma_mps{0.0};
  double velocity_bias_mps{0.0};
  double velocity_quantum_mps{0.0};
  double mass_sigma_kg{0.0};
  double mass_bias_kg{0.0};         ///< added to both load cells' readings (any sign)
  double mass_quantum_kg{0.0};
};

struct ThrusterParams {
  Vec3 limit_Nm{Vec3::Constant(1000.0)};  ///< per-axis |torque| limit, > 0
  int latency_cycles{1};                  ///< >= 0; commands before the first are zero
  Vec3 misalignment_rad{Vec3::Zero()};    ///< rotation vector of the thrust frame error
  Vec3 scale_error{Vec3::Zero()};         ///< fractional gain error per axis
};

/// Bus faults on the frames the simulator sends to the FSW (SIM-17, sim/simulator/faults.hpp;
/// the scenario's [bus] section). Probabilities are per frame; all zero: no fault model.
struct BusFaultParams {
  double loss_p{0.0};              ///< independent loss
  double burst_p{0.0};             ///< Gilbert–Elliott: good -> bad, per frame
  double burst_mean_frames{0.0};   ///< mean frames lost per bad state (> 0 enables bursts)
  int delay_cycles{0};             ///< every frame arrives this many cycles late ...
  int jitter_cycles{0};            ///< ... plus a uniform 0..jitter more
  double duplicate_p{0.0};
  double reorder_p{0.0};           ///< swapped with the frame after it
  double corrupt_p{0.0};           ///< one payload bit flipped (the E2E CRC sees it)
  double wrong_length_p{0.0};      ///< the next shorter CAN FD length
  int flood_frames_per_cycle{0};   ///< foreign-identifier frames before each tick (over CAN the
                                   ///< FSW's acceptance filter may drop them before the task)
  std::uint32_t flood_id{0x7f0};
  double bus_off_start_s{0.0};     ///< scenario time of a window where no frame passes
  double bus_off_s{0.0};           ///< its length (0: none)
  double start_s{-1e300};          ///< faults apply in [start_s, end_s) (scenario time)
  double end_s{1e300};
  bool any() const {
    return loss_p > 0.0 || burst_mean_frames > 0.0 || delay_cycles > 0 || jitter_cycles > 0 ||
           duplicate_p > 0.0 || reorder_p > 0.0 || corrupt_p > 0.0 || wrong_length_p > 0.0 ||
           flood_frames_per_cycle > 0 || bus_off_s > 0.0;
  }
};

/// Simulator events (SIM-18, the scenario's [[event]] list; sim/simulator/events.hpp): a fault
/// of a sensor, a thruster axis or the flight task over [start_s, end_s) of scenario time.
enum class EventKind {
  kGyroFrozen,        ///< the gyro stops sampling: its frames repeat the last sample number
  kGyroSaturated,     ///< gyro driven to full scale: each axis reads +-value (its reading's sign)
  kDrillStuck,        ///< the drill sensors stop sampling
  kLoadCellStep,      ///< value kg added to the stored-mass reading
  kThrusterDegraded,  ///< axis gain x value (0: dead)
  kThrusterStuck,     ///< axis holds the torque it applied in the cycle before start_s
  kThrusterMisaligned,  ///< axis's torque tilted by value rad towards the next axis (x->y->z->x)
  kFswRestart,        ///< in process only: task re-initialised at start_s, silent until end_s
};

/// What an fsw_restart offers the re-initialised task: the checkpoint kept in memory across
/// the restart, none, or the kept one with a byte flipped (rejected: telemetry warm start).
enum class RestartCheckpoint { kKept, kNone, kCorrupted };

struct Event {
  EventKind kind{EventKind::kGyroFrozen};
  RestartCheckpoint checkpoint{RestartCheckpoint::kKept};  ///< fsw_restart only
  double start_s{0.0};
  double end_s{1e300};  ///< default: to the end of the run
  int axis{0};          ///< thruster events: 0, 1, 2 = x, y, z
  double value{0.0};    ///< saturation limit (rad/s), step (kg), gain factor or tilt (rad)
  bool active(double t_s) const { return t_s >= start_s && t_s < end_s; }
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
  BusFaultParams bus{};
  std::vector<Event> events{};  ///< in file order; empty: none
};

}  // namespace spinhold::simulator
