#include "sim/simulator/reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace spinhold::simulator {
namespace {

// Largest turn of one RK4 step: its local error is ~turn^5 / 120 (1e-17), and the cubic
// Hermite interpolant between nodes is within ~turn^4 / 384 (3e-15) of the motion.
constexpr double kMaxTurn_rad = 1e-3;
// Longest node step, for a body at rest or nearly so.
constexpr double kMaxNodeStep_s = 60.0;

}  // namespace

TruthReference::TruthReference(const Mat3& inertia0_kgm2, const Vec3& omega0_radps)
    : inv_(inertia0_kgm2.inverse()), h_(inertia0_kgm2 * omega0_radps) {
  a_.h = h_;
  rates(a_);
  b_ = next(a_);
}

Eigen::Vector4d quaternion_rate(const Eigen::Vector4d& q, const Vec3& w) {
  // q = (w, x, y, z); q (x) (0, w) / 2
  return 0.5 * Eigen::Vector4d(-q[1] * w[0] - q[2] * w[1] - q[3] * w[2],
                               q[0] * w[0] + q[2] * w[2] - q[3] * w[1],
                               q[0] * w[1] + q[3] * w[0] - q[1] * w[2],
                               q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
}

void TruthReference::rates(Node& n) const {
  const Vec3 w = inv_ * n.h;
  n.dh = -w.cross(n.h);
  n.dq = quaternion_rate(n.q, w);
}

TruthReference::Node TruthReference::next(const Node& a) const {
  const double rate = (inv_ * a.h).norm();
  const double h = rate * kMaxNodeStep_s > kMaxTurn_rad ? kMaxTurn_rad / rate : kMaxNodeStep_s;
  auto f = [this](const Vec3& H, const Eigen::Vector4d& Q, Vec3& dH, Eigen::Vector4d& dQ) {
    const Vec3 w = inv_ * H;
    dH = -w.cross(H);
    dQ = quaternion_rate(Q, w);
  };
  Vec3 k2, k3, k4;
  Eigen::Vector4d l2, l3, l4;
  f(a.h + 0.5 * h * a.dh, a.q + 0.5 * h * a.dq, k2, l2);
  f(a.h + 0.5 * h * k2, a.q + 0.5 * h * l2, k3, l3);
  f(a.h + h * k3, a.q + h * l3, k4, l4);
  Node b;
  b.step_s = h;
  b.h = a.h + h / 6.0 * (a.dh + 2.0 * k2 + 2.0 * k3 + k4);
  b.q = (a.q + h / 6.0 * (a.dq + 2.0 * l2 + 2.0 * l3 + l4)).normalized();
  rates(b);
  return b;
}

void TruthReference::advance(double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw std::invalid_argument("truth reference: step must be a finite number > 0");
  // Time is kept from the last node, not from the start: an absolute time would carry the
  // rounding of thousands of additions (1e-11 s after an hour) into the phase.
  since_a_s_ += dt_s;
  while (since_a_s_ > b_.step_s) {
    since_a_s_ -= b_.step_s;  // exact (Sterbenz) while since_a_s_ <= 2 step
    a_ = b_;
    b_ = next(a_);
  }
  const double span = b_.step_s;
  const double f = since_a_s_ / span;
  const double g = 1.0 - f;
  const double h00 = (1.0 + 2.0 * f) * g * g, h10 = span * f * g * g;
  const double h01 = f * f * (3.0 - 2.0 * f), h11 = -span * f * f * g;
  h_ = h00 * a_.h + h10 * a_.dh + h01 * b_.h + h11 * b_.dh;
  const Eigen::Vector4d q = (h00 * a_.q + h10 * a_.dq + h01 * b_.q + h11 * b_.dq).normalized();
  q_ = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

AttitudeOffset attitude_offset(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.conjugate() * b;
  return {d.vec().norm(), std::abs(d.w())};
}

double angle_rad(const AttitudeOffset& d) {
  // atan2 of the relative rotation keeps small angles accurate (acos of the dot does not).
  return 2.0 * std::atan2(d.vec_norm, d.w_abs);
}

double attitude_angle_rad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return angle_rad(attitude_offset(a, b));
}

}  // namespace spinhold::simulator
