#pragma once
// Actuator monitor: compares the angular impulse the thrusters were commanded to give with
// the impulse the observed motion needed. Euler's equation about G in the body frame for a
// body with changing mass properties (docs/model.md §3, the feed-forward's equation):
//   tau = I_G domega/dt + dI_G/dt omega + dh/dt + omega x (I_G omega + h),
// summed over a window of W cycles with the trapezoidal rule:
//   J_obs = sum [ I_mid (omega_k - omega_k-1) + dt (T_k + T_k-1) / 2 ],
//   T = dI_G/dt omega + dh/dt + omega x (I_G omega + h),     J_cmd = dt sum tau_cmd.
// I_G and h are never differenced, so a re-estimated density (which moves the estimate of
// I_G, not the body) does not enter as an impulse. An axis whose observed impulse differs from
// the commanded one by more than gain_tolerance |J_cmd,i| + floor_Nms is degraded, stuck or
// misaligned beyond what the estimate's uncertainty explains. Requirements MOD-3x in
// docs/sdd/modes.md.
#include <cstdint>

#include "fsw/common/linalg.hpp"

namespace spinhold::modes {

struct ActuatorConfig {
  int window_cycles{200};        ///< impulse window W [cycles], in [10, 10000]
  double gain_tolerance{0.5};    ///< |J_obs,i - J_cmd,i| allowed per |J_cmd,i|, in (0, 1)
  double floor_Nms{200.0};       ///< impulse difference always allowed (noise, model) [N m s], > 0
};

/// True if the configuration is usable.
bool valid(const ActuatorConfig& cfg);

/// What the estimator knows of the body this cycle.
struct BodyState {
  Mat3 inertia_kgm2{Mat3::Zero()};        ///< I_G
  Mat3 inertia_rate_kgm2ps{Mat3::Zero()}; ///< dI_G/dt
  Vec3 h_Nms{Vec3::Zero()};               ///< relative angular momentum of moving mass
  Vec3 h_rate_Nm{Vec3::Zero()};           ///< dh/dt
};

struct ActuatorMonitor {
  bool have_previous{false};     ///< the previous cycle was monitored
  Mat3 previous_inertia_kgm2{Mat3::Zero()};
  Vec3 previous_rate_radps{Vec3::Zero()};
  Vec3 previous_terms_Nm{Vec3::Zero()};    ///< T of the previous cycle
  Vec3 previous_command_Nm{Vec3::Zero()};  ///< acting from the previous cycle to this one
  int cycles{0};                 ///< cycles summed in the current window
  Vec3 observed_Nms{Vec3::Zero()};   ///< J_obs so far
  Vec3 commanded_Nms{Vec3::Zero()};  ///< J_cmd so far
  std::uint8_t faulty_axes{0};   ///< bit i: axis i failed the last complete window
  std::uint32_t windows{0};      ///< complete windows judged
};

/// Forgets the window (after a cycle that could not be monitored: not active, no usable rate).
void actuator_reset(ActuatorMonitor& m);

/// One monitored cycle: the body as estimated, the measured rate, and the command sent this
/// cycle (which acts until the next). At the end of each window the axes are judged into
/// m.faulty_axes.
void actuator_update(ActuatorMonitor& m, const ActuatorConfig& cfg, const BodyState& body,
                             const Vec3& rate_radps, const Vec3& command_Nm, double dt_s);

}  // namespace spinhold::modes
