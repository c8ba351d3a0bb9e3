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
  /// Advances by dt_s > 0. The motion is integrated by classical RK4 on (H, q) from node to
  /// node, each step turning the body by at most 1e-3 rad (at the rate of its start); between
  /// nodes H and q are the cubic Hermite interpolants of the nodes' values and rates (q then
  /// normalised), which is within ~1e-15 of the motion for such turns (SIM-11).
  void advance(double dt_s);
  Vec3 omega_radps() const { return inv_ * h_; }
  const Eigen::Quaterniond& attitude() const { return q_; }

 private:
  struct Node {
    double step_s{0.0};  // time from the previous node
    Vec3 h{Vec3::Zero()};
    Vec3 dh{Vec3::Zero()};
    Eigen::Vector4d q{1.0, 0.0, 0.0, 0.0};  // (w, x, y, z), unit
    Eigen::Vector4d dq{Eigen::Vector4d::Zero()};
  };
  /// Fills n.dh, n.dq from n.h, n.q.
  void rates(Node& n) const;
  /// The next node after a (RK4 over the step a's rate allows), its rates filled.
  Node next(const Node& a) const;

  Mat3 inv_;
  double since_a_s_{0.0};  // time since node a_, in [0, b_.step_s]
  Node a_, b_;             // the nodes around the current time
  Vec3 h_;
  Eigen::Quaterniond q_{Eigen::Quaterniond::Identity()};
};

/// The rotation from attitude a to attitude b, as the norm of the vector part and the absolute
/// scalar part of a^-1 b (sine and cosine of half its angle).
struct AttitudeOffset {
  double vec_norm{0.0};
  double w_abs{1.0};
};
AttitudeOffset attitude_offset(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
/// Angle of such a rotation, in [0, pi]: 2 atan2(vec_norm, w_abs).
double angle_rad(const AttitudeOffset& d);
/// An upper bound of angle_rad(d) without the atan2: atan z <= z for z >= 0, so 2 vec_norm /
/// w_abs with a margin (1e-12 relative) for the rounding of the quotient and of atan2 itself.
/// NaN when w_abs is 0 or an input is NaN.
inline double angle_bound_rad(const AttitudeOffset& d) {
  return 2.0 * (d.vec_norm / d.w_abs) * (1.0 + 1e-12);
}
/// Angle of the rotation between two attitudes, in [0, pi].
double attitude_angle_rad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

/// q' = 0.5 q (0, w), as a 4-vector (w, x, y, z).
Eigen::Vector4d quaternion_rate(const Eigen::Vector4d& q, const Vec3& omega);

}  // namespace spinhold::simulator
