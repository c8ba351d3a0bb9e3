#include "sim/simulator/reference.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace spinhold::simulator {

TruthReference::TruthReference(const Mat3& inertia0_kgm2, const Vec3& omega0_radps)
    : inv_(inertia0_kgm2.inverse()), h_(inertia0_kgm2 * omega0_radps) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(inertia0_kgm2, Eigen::EigenvaluesOnly);
  // 1 % above the bound: RK4 keeps |H| only to truncation and rounding.
  rate_bound_radps_ = 1.01 * h_.norm() / es.eigenvalues()(0);
}

Eigen::Vector4d quaternion_rate(const Eigen::Vector4d& q, const Vec3& w) {
  // q = (w, x, y, z); q (x) (0, w) / 2
  return 0.5 * Eigen::Vector4d(-q[1] * w[0] - q[2] * w[1] - q[3] * w[2],
                               q[0] * w[0] + q[2] * w[2] - q[3] * w[1],
                               q[0] * w[1] + q[3] * w[0] - q[1] * w[2],
                               q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
}

void TruthReference::advance(double dt_s) {
  if (dt_s != last_dt_s_) {
    const double turn = rate_bound_radps_ * dt_s;
    last_n_ = std::max(1, static_cast<int>(std::ceil(turn / 1e-3)));
    last_dt_s_ = dt_s;
  }
  const int n = last_n_;
  const double h = dt_s / n;
  Eigen::Vector4d q(q_.w(), q_.x(), q_.y(), q_.z());
  for (int i = 0; i < n; ++i) {
    auto f = [this](const Vec3& H, const Eigen::Vector4d& Q, Vec3& dH, Eigen::Vector4d& dQ) {
      const Vec3 w = inv_ * H;
      dH = -w.cross(H);
      dQ = quaternion_rate(Q, w);
    };
    Vec3 k1, k2, k3, k4;
    Eigen::Vector4d l1, l2, l3, l4;
    f(h_, q, k1, l1);
    f(h_ + 0.5 * h * k1, q + 0.5 * h * l1, k2, l2);
    f(h_ + 0.5 * h * k2, q + 0.5 * h * l2, k3, l3);
    f(h_ + h * k3, q + h * l3, k4, l4);
    h_ += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    q += h / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
    q.normalize();
  }
  q_ = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

double attitude_angle_rad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // atan2 of the relative rotation keeps small angles accurate (acos of the dot does not).
  const Eigen::Quaterniond d = a.conjugate() * b;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

}  // namespace spinhold::simulator
