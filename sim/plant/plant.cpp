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

bool symmetric_inverse(const Mat3& a, Mat3& inv) {
  const double a00 = a(0, 0), a10 = a(1, 0), a20 = a(2, 0);
  const double a11 = a(1, 1), a21 = a(2, 1), a22 = a(2, 2);
  const double c00 = a11 * a22 - a21 * a21;
  const double c10 = a21 * a20 - a10 * a22;
  const double c20 = a10 * a21 - a11 * a20;
  const double c11 = a00 * a22 - a20 * a20;
  const double c21 = a10 * a20 - a00 * a21;
  const double c22 = a00 * a11 - a10 * a10;
  const double det = a00 * c00 + a10 * c10 + a20 * c20;
  // Written so that NaN fails too.
  if (!(a00 > 0.0 && c22 > 0.0 && det > 0.0 && det < HUGE_VAL)) return false;
  const double s = 1.0 / det;
  inv << c00 * s, c10 * s, c20 * s,
         c10 * s, c11 * s, c21 * s,
         c20 * s, c21 * s, c22 * s;
  return true;
}

std::vector<double> profile_breakpoints(const massprops::Profiles& profiles) {
  std::vector<double> b;
  for (int i = 0; i < profiles.breakpoint_count(); ++i) b.push_back(profiles.breakpoint_s(i));
  return b;
}

Plant::Plant(PlantOptions options, MassPropsSource source, const double t0_s,
             const Vec3& omega0_radps, const Eigen::Quaterniond& q0)
    : Plant(std::move(options),
            MassPropsInto([s = std::move(source)](double t, Side side, MassProperties& out) {
              out = s(t, side);
            }),
            t0_s, omega0_radps, q0) {}

Plant::Plant(PlantOptions options, MassPropsInto source, const double t0_s,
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
  evaluate(t0_s, Side::kAfter, points_[now_]);
  const Point& p = now();
  h_body_ = variant_inertia(p.mp) * omega0_radps + p.h_rel;
  omega_ = p.inertia_inv * (h_body_ - p.h_rel);
}

const Mat3& Plant::variant_inertia(const MassProperties& mp) const {
  return opt_.variant == Variant::kThesis ? mp.inertia_D_kgm2 : mp.inertia_G_kgm2;
}

Vec3 Plant::variant_h(const MassProperties& mp) const {
  return opt_.variant == Variant::kFull ? mp.h_rel_Nms : Vec3::Zero();
}

void Plant::evaluate(const double t, const Side side, Point& out) const {
  source_(t, side, out.mp);
  invert(variant_inertia(out.mp), t, out);
  out.h_rel = variant_h(out.mp);
}

void Plant::invert(const Mat3& inertia, const double t, Point& out) {
  if (!symmetric_inverse(inertia, out.inertia_inv)) {
    throw std::runtime_error("plant: the inertia at t = " + std::to_string(t) +
                             " s is not positive definite");
  }
}

void Plant::interpolate_middle(const Point& a, const Point& b, const double t_mid,
                               const double dt, Point& out) const {
  // Cubic Hermite at the middle: (f0 + f1) / 2 + dt / 8 (f0' - f1').
  const bool thesis = opt_.variant == Variant::kThesis;
  const Mat3& i0 = variant_inertia(a.mp);
  const Mat3& i1 = variant_inertia(b.mp);
  const Mat3& r0 = thesis ? a.mp.inertia_D_rate_kgm2ps : a.mp.inertia_G_rate_kgm2ps;
  const Mat3& r1 = thesis ? b.mp.inertia_D_rate_kgm2ps : b.mp.inertia_G_rate_kgm2ps;
  const double c = 0.125 * dt;
  invert(0.5 * (i0 + i1) + c * (r0 - r1), t_mid, out);
  out.h_rel = opt_.variant == Variant::kFull
                  ? Vec3(0.5 * (a.h_rel + b.h_rel) + c * (a.mp.h_rel_rate_Nm - b.mp.h_rel_rate_Nm))
                  : Vec3::Zero();
}

double Plant::kinetic_energy_J() const {
  return 0.5 * omega_.dot(variant_inertia(now().mp) * omega_);
}

namespace {
// m v with scalar loads, each row summed in the order Eigen 3.4's SSE2 product used before
// (rows 0 and 1 as one packet, (m0 v0 + m1 v1) + m2 v2; row 2 by its scalar reduction,
// m0 v0 + (m1 v1 + m2 v2)), so the trajectory is the same bit for bit. The inverses it
// multiplies were just written element by element (symmetric_inverse); Eigen's product reads
// them back as two-element packets, which the store buffer cannot forward from two scalar
// stores (a stall on every load).
Vec3 times(const Mat3& m, const Vec3& v) {
  const double v0 = v(0), v1 = v(1), v2 = v(2);
  const double r0 = (m(0, 0) * v0 + m(0, 1) * v1) + m(0, 2) * v2;
  const double r1 = (m(1, 0) * v0 + m(1, 1) * v1) + m(1, 2) * v2;
  const double r2 = m(2, 0) * v0 + (m(2, 1) * v1 + m(2, 2) * v2);
  return Vec3(r0, r1, r2);
}
}  // namespace

// Inline: four calls per sub-step, and the call costs as much as the arithmetic.
inline Plant::Derivative Plant::rate(const Point& p, const double t, const Side side,
                                     const Vec3& h, const Eigen::Vector4d& q, const Vec3& w,
                                     const TorqueFn* torque, const Vec3& hold) const {
  Vec3 tau = hold;
  if (torque != nullptr) {
    const Eigen::Quaterniond qq(q(0), q(1), q(2), q(3));
    tau = *torque ? (*torque)(Stage{t, side, h, qq, w, p.mp}) : Vec3::Zero();
  }
  Derivative d;
  d.dh = -w.cross(h) + tau;
  // dq/dt = 1/2 q (x) (0, w), components (w, x, y, z).
  const Vec3 qv(q(1), q(2), q(3));
  d.dq(0) = -0.5 * qv.dot(w);
  d.dq.tail<3>() = 0.5 * (q(0) * w + qv.cross(w));
  return d;
}

void Plant::substep(const double t_end, const bool end_is_breakpoint, const TorqueFn* torque,
                    const Vec3& hold) {
  const double t = t_s_;
  const double dt = t_end - t;
  const double t_mid = t + 0.5 * dt;
  const Eigen::Vector4d q0(q_.w(), q_.x(), q_.y(), q_.z());
  const Vec3 h0 = h_body_;
  const Derivative k1 = rate(now(), t, Side::kAfter, h0, q0, omega_, torque, hold);
  // Both middle stages are at the same instant and side: one evaluation (or interpolation)
  // serves them.
  Point& mid = mid_;
  Point& end = points_[1 - now_];
  const bool hermite = opt_.midpoint == Midpoint::kHermite && torque == nullptr;
  if (hermite) {
    evaluate(t_end, Side::kBefore, end);
    interpolate_middle(now(), end, t_mid, dt, mid);
  } else {
    evaluate(t_mid, Side::kAfter, mid);
  }
  const Vec3 h2 = h0 + 0.5 * dt * k1.dh;
  const Derivative k2 = rate(mid, t_mid, Side::kAfter, h2, q0 + 0.5 * dt * k1.dq,
                             times(mid.inertia_inv, h2 - mid.h_rel), torque, hold);
  const Vec3 h3 = h0 + 0.5 * dt * k2.dh;
  const Derivative k3 = rate(mid, t_mid, Side::kAfter, h3, q0 + 0.5 * dt * k2.dq,
                             times(mid.inertia_inv, h3 - mid.h_rel), torque, hold);
  if (!hermite) evaluate(t_end, Side::kBefore, end);
  const Vec3 h4 = h0 + dt * k3.dh;
  const Derivative k4 = rate(end, t_end, Side::kBefore, h4, q0 + dt * k3.dq,
                             times(end.inertia_inv, h4 - end.h_rel), torque, hold);
  h_body_ = h0 + dt / 6.0 * (k1.dh + 2.0 * k2.dh + 2.0 * k3.dh + k4.dh);
  const Eigen::Vector4d q1 = q0 + dt / 6.0 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
  q_ = Eigen::Quaterniond(q1(0), q1(1), q1(2), q1(3)).normalized();
  t_s_ = t_end;
  // Away from a breakpoint the limit from before is the value from after.
  if (end_is_breakpoint) evaluate(t_end, Side::kAfter, end);
  now_ = 1 - now_;
  omega_ = times(now().inertia_inv, h_body_ - now().h_rel);
}

void Plant::apply_impulse(const Vec3& impulse_Nms) {
  if (!impulse_Nms.allFinite()) throw std::invalid_argument("plant: impulse must be finite");
  h_body_ += impulse_Nms;
  omega_ = now().inertia_inv * (h_body_ - now().h_rel);
}

void Plant::step(const double dt_s, const Vec3& torque_Nm) {
  if (!torque_Nm.allFinite()) throw std::invalid_argument("plant: torque must be finite");
  advance(dt_s, nullptr, torque_Nm);
}

void Plant::step_with(const double dt_s, const TorqueFn& torque) {
  advance(dt_s, &torque, Vec3::Zero());
}

void Plant::advance(const double dt_s, const TorqueFn* torque, const Vec3& hold) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("plant: step dt must be a finite number > 0");
  }
  double t_end = t_s_ + dt_s;
  // Breakpoints closer than eps to a step end are taken as that end (snapping the end onto
  // the breakpoint), so no sub-step of rounding size is ever taken.
  const double eps = 1e-9 * std::max(1.0, std::fabs(t_end));
  bool end_is_breakpoint = false;
  cuts_.clear();
  // The list is sorted: breakpoints below lo can neither snap nor cut, nor can any from the
  // first one beyond t_end + 2 eps on (the margins keep rounding out of the comparisons).
  const double lo = std::min(t_s_, t_end - 2.0 * eps);
  // The first breakpoint not below lo (std::lower_bound's answer), found by moving the last
  // step's answer: time advances, so it stays or moves on by a few places.
  const std::vector<double>& bps = opt_.breakpoints;
  std::size_t first = bp_first_;
  while (first > 0 && bps[first - 1] >= lo) --first;
  while (first < bps.size() && bps[first] < lo) ++first;
  bp_first_ = first;
  for (auto it = bps.begin() + static_cast<std::ptrdiff_t>(first); it != bps.end(); ++it) {
    const double b = *it;
    if (b > t_end + 2.0 * eps) break;
    if (std::fabs(b - t_end) <= eps) {
      t_end = b;
      end_is_breakpoint = true;
    } else if (b > t_s_ + eps && b < t_end) {
      cuts_.push_back(b);
    }
  }
  cuts_.push_back(t_end);
  for (std::size_t k = 0; k < cuts_.size(); ++k) {
    const double c = cuts_[k];
    const bool c_is_breakpoint = k + 1 < cuts_.size() || end_is_breakpoint;
    const double t0 = t_s_;
    const double span = c - t0;
    // One sub-step when the span fits (ceil of at most 1 gives at most 1): no ceil call then.
    const double steps = span / opt_.max_step_s - 1e-9;
    const int n = steps <= 1.0 ? 1 : std::max(1, static_cast<int>(std::ceil(steps)));
    for (int i = 1; i <= n; ++i) {
      // The last sub-step ends exactly on the cut (no accumulated rounding).
      substep(i == n ? c : t0 + span * i / n, i == n && c_is_breakpoint, torque, hold);
    }
  }
}

}  // namespace spinhold::plant
