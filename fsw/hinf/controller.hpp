#pragma once
// Flight runtime of the discrete H∞ loop-shaping controller (requirements HINF-xx in
// docs/sdd/hinf.md). Pure, fixed-size, no heap, no exceptions: every function returns a
// Status and leaves its outputs untouched (state) or zeroed (torque) on a fault.
//
// Use, once per sample period Design::sample_time_s:
//   State s = reset();                                  // or bumpless_init(...)
//   Output o; State next;
//   if (step(kDesign, s, omega_meas - omega_ref, limit, next, o) == Status::kOk) s = next;
//   torque_total = torque_ff + o.torque_Nm;             // o.torque_Nm is ADDED to the ff
//
// The saturated torque is fed back into the observer and into W1's Hanus form, so the
// integrator does not wind up when an axis sits at its limit.
#include <array>
#include <cstdint>

#include "fsw/common/linalg.hpp"
#include "fsw/hinf/design.hpp"

namespace spinhold::hinf {

enum class Status : std::uint8_t {
  kOk = 0,
  kNonFiniteInput,   ///< δω or the state contains NaN/Inf
  kBadLimit,         ///< a torque limit is negative or not finite
  kBadDesign,        ///< order out of range, sample time ≤ 0 or non-finite coefficients
};

/// Controller memory: observer estimate (scaled shaped-plant coordinates) and W1 state.
struct State {
  std::array<double, kMaxOrder> observer{};
  Vec3 w1{Vec3::Zero()};
};

struct Output {
  Vec3 torque_Nm{Vec3::Zero()};              ///< saturated feedback torque, add to the ff
  Vec3 unsaturated_torque_Nm{Vec3::Zero()};  ///< what the linear controller asked for
  std::uint8_t saturated_axes{0};            ///< bit i set: axis i was clipped
};

/// Checks a design's consistency (order, period, finiteness). Promise: kOk means `step`
/// can only fail on its own inputs.
[[nodiscard]] Status check_design(const Design& design);

/// The zero state: no estimate, no integral action.
[[nodiscard]] State reset();

/// Bumpless start: a state such that a step with δω = 0 (and no saturation) outputs
/// exactly `torque_Nm` (up to rounding), with the observer consistent with that W1 state.
[[nodiscard]] Status bumpless_init(const Design& design, const Vec3& torque_Nm, State& state);

/// One sample. Inputs: δω = ω − ω_ref [rad/s], per-axis torque limit [N·m] (≥ 0; the
/// output on axis i is clamped to ±limit_i). On kOk, `next` holds the new state and `out`
/// the torque to add to the feed-forward. On a fault, `next` = `state` and `out` is zero.
/// `next` may be `state` itself (updated in place): the state is read before next is written.
[[nodiscard]] Status step(const Design& design, const State& state, const Vec3& rate_error_radps,
                          const Vec3& torque_limit_Nm, State& next, Output& out);

}  // namespace spinhold::hinf
