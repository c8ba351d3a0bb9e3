#pragma once
// Reference motion: the torque-free rotation the body would have had if no core had been
// drilled out, H_r' = -w_r x H_r with w_r = I0^-1 H_r (body-frame components, about G).
#include "fsw/common/linalg.hpp"

namespace spinhold::reference {

/// Torque-free reference state. Built by make_reference(); advanced by propagate().
struct TorqueFree {
  Mat3 inertia_kgm2{Mat3::Identity()};      ///< I_G0, symmetric positive definite
  Mat3 inertia_inv_perkgm2{Mat3::Identity()};
  Vec3 momentum_Nms{Vec3::Zero()};          ///< H_r, body frame
  bool valid{false};
};

/// Builds the reference from the initial inertia I_G0 and the initial rate w0.
/// Promises: valid == true iff I_G0 is finite, symmetric to 1e-9 relative and positive
/// definite, and w0 is finite; otherwise the result is invalid and must not be propagated.
TorqueFree make_reference(const Mat3& inertia_kgm2, const Vec3& rate_radps);

/// Advances the reference by dt_s (any sign, |dt_s| * |w_r| <= 0.1) with a fourth-order
/// composition (Yoshida) of implicit-midpoint steps. Every substep conserves |H_r|^2 and the
/// kinetic energy H_r.I0^-1.H_r exactly up to the fixed-point tolerance (rounding level);
/// the scheme is symplectic, so neither drifts over days. Bounded work: 3 substeps of at most
/// kMaxIterations fixed-point iterations. Returns false (reference unchanged) if the step is
/// outside that range or the reference is invalid.
bool propagate(TorqueFree& ref, double dt_s);

/// Reference rate w_r = I0^-1 H_r [rad/s].
inline Vec3 rate_radps(const TorqueFree& ref) {
  return ref.inertia_inv_perkgm2 * ref.momentum_Nms;
}

/// Reference angular acceleration w_r' = -I0^-1 (w_r x I0 w_r) [rad/s^2].
inline Vec3 acceleration_radps2(const TorqueFree& ref) {
  const Vec3 w = rate_radps(ref);
  return -(ref.inertia_inv_perkgm2 * w.cross(ref.momentum_Nms));
}

/// Kinetic energy 1/2 H_r.I0^-1.H_r [J] (a conserved quantity, for tests and telemetry).
double kinetic_energy_J(const TorqueFree& ref);

inline constexpr int kMaxIterations = 12;

}  // namespace spinhold::reference
