#include "fsw/feedforward/feedforward.hpp"

namespace spinhold::feedforward {

Vec3 momentum_ref_Nms(const MassState& mass, const Vec3& rate_ref_radps) {
  return mass.inertia_kgm2 * rate_ref_radps + mass.h_Nms;
}

Vec3 torque_Nm(const MassState& mass, const Vec3& rate_ref_radps, const Vec3& accel_ref_radps2) {
  const Vec3 h_ref = momentum_ref_Nms(mass, rate_ref_radps);
  return mass.inertia_rate_kgm2ps * rate_ref_radps + mass.inertia_kgm2 * accel_ref_radps2 +
         mass.h_rate_Nm + rate_ref_radps.cross(h_ref);
}

}  // namespace spinhold::feedforward
