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

}  // namespace spinhold::simulator
