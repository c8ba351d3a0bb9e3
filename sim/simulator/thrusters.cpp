#include "sim/simulator/thrusters.hpp"

#include <algorithm>
#include <cmath>

namespace spinhold::simulator {

Thrusters::Thrusters(const ThrusterParams& p) : p_(p) {
  Mat3 rot = Mat3::Identity();
  const double angle = p.misalignment_rad.norm();
  if (angle > 0.0) rot = Eigen::AngleAxisd(angle, p.misalignment_rad / angle).toRotationMatrix();
  gain_ = rot * (Vec3::Ones() + p.scale_error).asDiagonal();
  for (int i = 0; i < p.latency_cycles; ++i) pipeline_.push_back(Vec3::Zero());
}

Vec3 Thrusters::step(const Vec3& command_Nm) {
  pipeline_.push_back(command_Nm);
  const Vec3 due = pipeline_.front();
  pipeline_.pop_front();
  Vec3 limited;
  saturated_ = false;
  for (int i = 0; i < 3; ++i) {
    limited[i] = std::clamp(due[i], -p_.limit_Nm[i], p_.limit_Nm[i]);
    if (limited[i] != due[i]) saturated_ = true;
  }
  return gain_ * limited;
}

}  // namespace spinhold::simulator
