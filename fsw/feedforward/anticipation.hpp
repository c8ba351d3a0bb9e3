#pragma once
// Anticipation of the jump of h at a density interface with zero transit time
// (docs/sdd/feedforward.md, "Anticipation"; docs/model.md §3).
//
// With tau = 0 the transport part of h = Pi x d_G, Pi = sum_k mdot_k d_k, jumps when the
// line density lambda at the mouth jumps:
//   dh = (lambda_after - lambda_before) zdot (alpha d_store + (1 - alpha) d_discard) x d_G.
// No finite torque gives H the jump, so the spin jumps by -I_G^-1 dh. The plan spreads the
// impulse: a momentum offset c(t) ramps linearly from 0 to dh/2 over the ramp time T before
// the jump, steps by -dh with it and ramps back to 0 over T after it. The reference the
// feedback tracks becomes w_r + d, d = I_G^-1 c, so the body deviates by +d/2 before and
// -d/2 after, |d|max = |I_G^-1 dh|/2: the floor no finite torque can beat. The feed-forward
// evaluated on (w_r + d, w_r' + d') gives the impulse c' = dh/(2T) and the gyroscopic terms
// of the offset. T = max(min_ramp_s, max_i |dh_i| / (2 torque_fraction L_i)).
#include "fsw/common/linalg.hpp"
#include "fsw/massprops/model.hpp"

namespace spinhold::feedforward {

/// FSW configuration keys anticipation.* (docs/fsw.md).
struct AnticipationConfig {
  double torque_fraction{0.25};  ///< share of each axis's torque limit the ramp may take, (0, 1]
  double min_ramp_s{5.0};        ///< shortest ramp T [s], [0.1, 600]
  double jump_window_s{0.5};     ///< the jump's instant is uncertain by this much [s], [0, 10]
};

/// True if every value is in its documented range.
bool valid(const AnticipationConfig& c);

/// What the estimator knows this cycle (its model's frame and densities).
struct MouthState {
  double core_bottom_z_m{0.0};
  double core_bottom_rate_mps{0.0};
  double core_bottom_accel_mps2{0.0};
  double stored_fraction{0.0};            ///< alpha at the mouth
  Vec3 barycenter_m{Vec3::Zero()};        ///< d_G
  Mat3 inertia_kgm2{Mat3::Identity()};    ///< I_G the feed-forward uses
  Mat3 inertia_rate_kgm2ps{Mat3::Zero()}; ///< its rate
};

/// The next interface the mouth will reach and the jump of h it brings.
struct Jump {
  bool ahead{false};          ///< an interface lies ahead and the core is moving towards it
  double time_to_go_s{0.0};   ///< predicted time until it reaches the mouth, >= 0
  Vec3 dh_Nms{Vec3::Zero()};  ///< h(after) - h(before), at the predicted rate there
  double ramp_s{0.0};         ///< T for this jump
};

/// The momentum offset of a jump already passed, ramping back to zero (the only state).
struct Anticipation {
  int mouth_segment{-1};          ///< model segment at the mouth last cycle (-1: none yet)
  Vec3 passed_dh_Nms{Vec3::Zero()};
  double passed_ramp_s{0.0};
  double since_passed_s{0.0};     ///< time since that jump; the ramp is over at passed_ramp_s
};

/// The planned reference offset this cycle.
struct Offset {
  Vec3 momentum_Nms{Vec3::Zero()};   ///< c
  Vec3 rate_radps{Vec3::Zero()};     ///< d = I_G^-1 c
  Vec3 accel_radps2{Vec3::Zero()};   ///< d' = I_G^-1 (c' - I_G' d)
  bool near_jump{false};  ///< within jump_window_s of a planned jump (the actuator FDI skips)
};

/// The jump of h when the mouth passes from segment `from` to segment `to` of the model at
/// this state (the rate and split as given).
Vec3 jump_of_h_Nms(const massprops::Model& model, int from, int to, const MouthState& s);

/// The ramp T [s] of a jump for the per-axis torque limit.
double ramp_s(const AnticipationConfig& cfg, const Vec3& dh_Nms, const Vec3& torque_limit_Nm);

/// Predicts the next interface from the mouth's segment, the core's rate and acceleration
/// (the rate there from the acceleration over the time to go; nothing ahead when the core
/// does not reach it at this rate and acceleration, or when tau > 0). O(1).
Jump next_jump(const massprops::Model& model, const MouthState& s, const AnticipationConfig& cfg,
               const Vec3& torque_limit_Nm);

/// One cycle of the plan after the estimator's update: detects a jump the model has just
/// made (the mouth's segment changed), and returns the offset of the jump passed plus that of
/// the next one. The first call recomputes a ramp back still under way from the state (the
/// face above the mouth, the time since it passed at the present rate): a restart needs no
/// stored plan. Zero with tau > 0 (h is continuous there). A state with a non-finite or
/// singular inertia gives a zero offset. dt_s: time since the previous call.
Offset plan(Anticipation& a, const massprops::Model& model, const MouthState& s,
            const AnticipationConfig& cfg, const Vec3& torque_limit_Nm, double dt_s);

}  // namespace spinhold::feedforward
