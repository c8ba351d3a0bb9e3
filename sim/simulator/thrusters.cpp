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

Vec3 Thrusters::step(const Vec3& command_Nm) {
  Vec3 due = command_Nm;
  if (!pipeline_.empty()) {
    std::swap(due, pipeline_[next_]);  // the oldest goes out, this command takes its place
    next_ = next_ + 1 == pipeline_.size() ? 0 : next_ + 1;
  }
  Vec3 limited;
  saturated_ = false;
  for (int i = 0; i < 3; ++i) {
    limited[i] = std::clamp(due[i], -p_.limit_Nm[i], p_.limit_Nm[i]);
    if (limited[i] != due[i]) saturated_ = true;
  }
  return gain_ * limited;
}

}  // namespace spinhold::simulator
