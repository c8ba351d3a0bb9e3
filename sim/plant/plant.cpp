#include "sim/plant/plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace spinhold::plant {

using massprops::MassProperties;
using massprops::Side;

const char* variant_name(const Variant v) {
  switch (v) {
    case Variant::kFull: return "FULL";
    case Variant::kQuasiStatic: return "QS";
    case Variant::kThesis: return "THESIS";
  }
  return "?";
}

MassPropsSource profile_source(const massprops::Model& model,
                               const massprops::Profiles& profiles) {
  return [model, profiles](const double t, const Side side) {
    MassProperties mp;
    const massprops::Status st = profiles.evaluate(model, t, side, mp);
    if (st != massprops::Status::kOk) {
      throw std::runtime_error("mass-property evaluation failed at t = " + std::to_string(t) +
                               " s: " + massprops::status_text(st));
    }
    return mp;
  };
}

MassPropsSource constant_source(const MassProperties& mp) {
  return [mp](double, Side) { return mp; };
}

std::vector<double> profile_breakpoints(const massprops::Profiles& profiles) {
  std::vector<double> b;
  for (int i = 0; i < profiles.breakpoint_count(); ++i) b.push_back(profiles.breakpoint_s(i));
  return b;
}

Plant::Plant(PlantOptions options, MassPropsSource source, const double t0_s,
             const Vec3& omega0_radps, const Eigen::Quaterniond& q0)
    : opt_(std::move(options)), source_(std::move(source)), t_s_(t0_s), q_(q0.normalized()) {
  if (!(opt_.max_step_s > 0.0) || !std::isfinite(opt_.max_step_s)) {
    throw std::invalid_argument("plant: max_step_s must be a finite number > 0");
  }
  if (!std::isfinite(t0_s) || !omega0_radps.allFinite() || !q0.coeffs().allFinite() ||
      !(q0.norm() > 0.0)) {
    throw std::invalid_argument("plant: initial time, rate and attitude must be finite");
  }
  std::sort(opt_.breakpoints.begin(), opt_.breakpoints.end());
  const MassProperties mp = source_(t0_s, Side::kAfter);
  h_body_ = variant_inertia(mp) * omega0_radps + variant_h(mp);
}

const Mat3& Plant::variant_inertia(const MassProperties& mp) const {
  return opt_.variant == Variant::kThesis ? mp.inertia_D_kgm2 : mp.inertia_G_kgm2;
}

Vec3 Plant::variant_h(const MassProperties& mp) const {
  return opt_.variant == Variant::kFull ? mp.h_rel_Nms : Vec3::Zero();
}

MassProperties Plant::mass_properties() const { return source_(t_s_, Side::kAfter); }

Vec3 Plant::omega_radps() const {
  const MassProperties mp = mass_properties();
  return variant_inertia(mp).ldlt().solve(h_body_ - variant_h(mp));
}

double Plant::kinetic_energy_J() const {
  const MassProperties mp = mass_properties();
  const Vec3 w = variant_inertia(mp).ldlt().solve(h_body_ - variant_h(mp));
  return 0.5 * w.dot(variant_inertia(mp) * w);
}

Plant::Derivative Plant::rate(const double t, const Side side, const Vec3& h,
                              const Eigen::Vector4d& q, const TorqueFn& torque) const {
  const MassProperties mp = source_(t, side);
  const Vec3 w = variant_inertia(mp).ldlt().solve(h - variant_h(mp));
  const Eigen::Quaterniond qq(q(0), q(1), q(2), q(3));
  const Vec3 tau = torque ? torque(Stage{t, side, h, qq, w, mp}) : Vec3::Zero();
  Derivative d;
  d.dh = -w.cross(h) + tau;
  // dq/dt = 1/2 q (x) (0, w), components (w, x, y, z).
  const Vec3 qv(q(1), q(2), q(3));
  d.dq(0) = -0.5 * qv.dot(w);
  d.dq.tail<3>() = 0.5 * (q(0) * w + qv.cross(w));
  return d;
}

void Plant::substep(const double t_end, const TorqueFn& torque) {
  const double t = t_s_;
  const double dt = t_end - t;
  const Eigen::Vector4d q0(q_.w(), q_.x(), q_.y(), q_.z());
  const Vec3 h0 = h_body_;
  const Derivative k1 = rate(t, Side::kAfter, h0, q0, torque);
  const Derivative k2 =
      rate(t + 0.5 * dt, Side::kAfter, h0 + 0.5 * dt * k1.dh, q0 + 0.5 * dt * k1.dq, torque);
  const Derivative k3 =
      rate(t + 0.5 * dt, Side::kAfter, h0 + 0.5 * dt * k2.dh, q0 + 0.5 * dt * k2.dq, torque);
  const Derivative k4 = rate(t_end, Side::kBefore, h0 + dt * k3.dh, q0 + dt * k3.dq, torque);
  h_body_ = h0 + dt / 6.0 * (k1.dh + 2.0 * k2.dh + 2.0 * k3.dh + k4.dh);
  const Eigen::Vector4d q1 = q0 + dt / 6.0 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
  q_ = Eigen::Quaterniond(q1(0), q1(1), q1(2), q1(3)).normalized();
  t_s_ = t_end;
}

void Plant::apply_impulse(const Vec3& impulse_Nms) {
  if (!impulse_Nms.allFinite()) throw std::invalid_argument("plant: impulse must be finite");
  h_body_ += impulse_Nms;
}

void Plant::step(const double dt_s, const Vec3& torque_Nm) {
  if (!torque_Nm.allFinite()) throw std::invalid_argument("plant: torque must be finite");
  const Vec3 tau = torque_Nm;
  step_with(dt_s, TorqueFn([tau](const Stage&) { return tau; }));
}

void Plant::step_with(const double dt_s, const TorqueFn& torque) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("plant: step dt must be a finite number > 0");
  }
  double t_end = t_s_ + dt_s;
  // Breakpoints closer than eps to a step end are taken as that end (snapping the end onto
  // the breakpoint), so no sub-step of rounding size is ever taken.
  const double eps = 1e-9 * std::max(1.0, std::fabs(t_end));
  std::vector<double> cuts;
  for (const double b : opt_.breakpoints) {
    if (std::fabs(b - t_end) <= eps) {
      t_end = b;
    } else if (b > t_s_ + eps && b < t_end) {
      cuts.push_back(b);
    }
  }
  cuts.push_back(t_end);
  for (const double c : cuts) {
    const double t0 = t_s_;
    const double span = c - t0;
    const int n = std::max(1, static_cast<int>(std::ceil(span / opt_.max_step_s - 1e-9)));
    for (int i = 1; i <= n; ++i) {
      // The last sub-step ends exactly on the cut (no accumulated rounding).
      substep(i == n ? c : t0 + span * i / n, torque);
    }
  }
}

}  // namespace spinhold::plant
