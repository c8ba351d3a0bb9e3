#include "sim/simulator/thrusters.hpp"

#include <algorithm>
#include <cmath>

namespace spinhold::simulator {

Thrusters::Thrusters(const ThrusterParams& p) : p_(p) {
  Mat3 rot = Mat3::Identity();
  const double angle = p.misalignment_rad.norm();
  if (angle > 0.0) rot = Eigen::AngleAxisd(angle, p.misalignment_rad / angle).toRotationMatrix();
  gain_ = rot * (Vec3::Ones() + p.scale_error).asDiagonal();
  pipeline_.assign(static_cast<std::size_t>(std::max(0, p.latency_cycles)), Vec3::Zero());
}

Vec3 Thrusters::step(const Vec3& command_Nm, const ThrusterEffects& fx) {
  const Vec3 before = last_axis_Nm_;  // the outputs of the previous cycle
  (void)step(command_Nm);
  Vec3 axis = last_axis_Nm_.cwiseProduct(fx.gain);
  // A stuck axis repeats its last output, so it holds what it gave before it stuck.
  for (int i = 0; i < 3; ++i)
    if ((fx.stuck_axes >> i & 1u) != 0) axis[i] = before[i];
  last_axis_Nm_ = axis;
  Vec3 out = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    out[i] += std::cos(fx.tilt_rad[i]) * axis[i];
    out[(i + 1) % 3] += std::sin(fx.tilt_rad[i]) * axis[i];
  }
  return gain_ * out;
}

}  // namespace spinhold::simulator
