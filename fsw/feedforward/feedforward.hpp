#pragma once
// Exact feed-forward torque: the torque about G that keeps the body on the reference rate
// w_r(t) while its mass properties change. With H_ref = I_G w_r + h (body frame),
//   tau_ff = dH_ref/dt + w_r x H_ref = I_G' w_r + I_G w_r' + h' + w_r x (I_G w_r + h).
#include "fsw/common/linalg.hpp"

namespace spinhold::feedforward {

/// Mass properties the feed-forward needs, about the barycentre G, body frame, SI.
struct MassState {
  Mat3 inertia_kgm2{Mat3::Identity()};        ///< I_G
  Mat3 inertia_rate_kgm2ps{Mat3::Zero()};     ///< dI_G/dt
  Vec3 h_Nms{Vec3::Zero()};                   ///< relative angular momentum of moving mass
  Vec3 h_rate_Nm{Vec3::Zero()};               ///< dh/dt
};

/// Feed-forward torque [N m] for the reference rate w_r [rad/s] and its body-frame
/// derivative w_r' [rad/s^2]. Pure; finite whenever its inputs are finite.
Vec3 torque_Nm(const MassState& mass, const Vec3& rate_ref_radps, const Vec3& accel_ref_radps2);
/// The same (bit for bit) from the four quantities where they are kept, e.g. in the
/// estimator's massprops::MassProperties: I_G, dI_G/dt, h, dh/dt.
Vec3 torque_Nm(const Mat3& inertia_kgm2, const Mat3& inertia_rate_kgm2ps, const Vec3& h_Nms,
               const Vec3& h_rate_Nm, const Vec3& rate_ref_radps, const Vec3& accel_ref_radps2);

/// The angular momentum the body must carry to be on the reference, H_ref = I_G w_r + h.
Vec3 momentum_ref_Nms(const MassState& mass, const Vec3& rate_ref_radps);

}  // namespace spinhold::feedforward
