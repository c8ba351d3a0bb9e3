#include "fsw/feedforward/feedforward.hpp"

namespace spinhold::feedforward {

Vec3 momentum_ref_Nms(const MassState& mass, const Vec3& rate_ref_radps) {
  return mass.inertia_kgm2 * rate_ref_radps + mass.h_Nms;
}

Vec3 torque_Nm(const Mat3& inertia_kgm2, const Mat3& inertia_rate_kgm2ps, const Vec3& h_Nms,
               const Vec3& h_rate_Nm, const Vec3& rate_ref_radps, const Vec3& accel_ref_radps2) {
  const Vec3 h_ref = inertia_kgm2 * rate_ref_radps + h_Nms;  // momentum_ref_Nms
  return inertia_rate_kgm2ps * rate_ref_radps + inertia_kgm2 * accel_ref_radps2 + h_rate_Nm +
         rate_ref_radps.cross(h_ref);
}

Vec3 torque_Nm(const MassState& mass, const Vec3& rate_ref_radps, const Vec3& accel_ref_radps2) {
  return torque_Nm(mass.inertia_kgm2, mass.inertia_rate_kgm2ps, mass.h_Nms, mass.h_rate_Nm,
                   rate_ref_radps, accel_ref_radps2);
}

}  // namespace spinhold::feedforward
