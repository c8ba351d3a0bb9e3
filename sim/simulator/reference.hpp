#pragma once
// The truth side's reference motion: what the body would have done had nothing been drilled,
// the torque-free motion with the true initial inertia about G and the true initial spin
// (physics note §5). Independent of the FSW's own reference, which uses its estimates.
#include <Eigen/Geometry>

#include "fsw/common/linalg.hpp"

namespace spinhold::simulator {

class TruthReference {
 public:
  TruthReference(const Mat3& inertia0_kgm2, const Vec3& omega0_radps);
  /// Advances by dt_s with classical RK4 on (H, q); dt_s is split so that no step turns the
  /// body by more than 1e-3 rad (by the bound |w| <= |H| / I_min, |H| being conserved).
  void advance(double dt_s);
  Vec3 omega_radps() const { return inv_ * h_; }
  const Eigen::Quaterniond& attitude() const { return q_; }

 private:
  Mat3 inv_;
  Vec3 h_;
  double rate_bound_radps_;  // |H0| / smallest principal inertia >= |w| at all times
  double last_dt_s_{0.0};    // the split of the last step length (runs use one length)
  int last_n_{1};
  Eigen::Quaterniond q_{Eigen::Quaterniond::Identity()};
};

/// Angle of the rotation between two attitudes, in [0, pi].
double attitude_angle_rad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

/// q' = 0.5 q (0, w), as a 4-vector (w, x, y, z).
Eigen::Vector4d quaternion_rate(const Eigen::Vector4d& q, const Vec3& omega);

}  // namespace spinhold::simulator
