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

namespace {
// symmetric_inverse() from the six elements of the lower triangle.
bool symmetric_inverse_lower(const double a00, const double a10, const double a20,
                             const double a11, const double a21, const double a22, Mat3& inv) {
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

[[noreturn]] void not_positive_definite(const double t) {
  throw std::runtime_error("plant: the inertia at t = " + std::to_string(t) +
                           " s is not positive definite");
}
}  // namespace

bool symmetric_inverse(const Mat3& a, Mat3& inv) {
  return symmetric_inverse_lower(a(0, 0), a(1, 0), a(2, 0), a(1, 1), a(2, 1), a(2, 2), inv);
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

void Plant::evaluate(const double t, const Side side, Point& out) const {
  source_(t, side, out.mp);
  invert(variant_inertia(out.mp), t, out);
  out.h_rel = variant_h(out.mp);
}

void Plant::invert(const Mat3& inertia, const double t, Point& out) {
  if (!symmetric_inverse(inertia, out.inertia_inv)) not_positive_definite(t);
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
  // Only the lower triangle, which is all the inverse reads; element by element as the matrix
  // expression 0.5 (i0 + i1) + c (r0 - r1) would give it.
  const auto at = [&](int i, int j) {
    return 0.5 * (i0(i, j) + i1(i, j)) + c * (r0(i, j) - r1(i, j));
  };
  if (!symmetric_inverse_lower(at(0, 0), at(1, 0), at(2, 0), at(1, 1), at(2, 1), at(2, 2),
                               out.inertia_inv))
    not_positive_definite(t_mid);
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

namespace {
// The stages' values as plain scalars: a 3-vector and a quaternion (w, x, y, z), so that the
// stages are straight-line scalar code (Eigen's two-element packets on three-element vectors
// cost more in shuffles than they save). Every operation is the one the Eigen expressions
// this replaced performed, in the same order: the trajectory is the same bit for bit.
struct S3 {
  double x, y, z;
};
struct S4 {
  double w, x, y, z;
};
struct Rates {
  S3 dh;
  S4 dq;
};

// times() on scalars.
inline S3 times(const Mat3& m, const S3& v) {
  return {(m(0, 0) * v.x + m(0, 1) * v.y) + m(0, 2) * v.z,
          (m(1, 0) * v.x + m(1, 1) * v.y) + m(1, 2) * v.z,
          m(2, 0) * v.x + (m(2, 1) * v.y + m(2, 2) * v.z)};
}

// dh = tau - w x h, dq = 1/2 q (x) (0, w); the dot product summed as Eigen's reduction of
// three elements does it.
inline Rates rates(const S3& h, const S4& q, const S3& w, const S3& tau) {
  Rates d;
  d.dh.x = tau.x - (w.y * h.z - w.z * h.y);
  d.dh.y = tau.y - (w.z * h.x - w.x * h.z);
  d.dh.z = tau.z - (w.x * h.y - w.y * h.x);
  d.dq.w = -0.5 * ((q.x * w.x + q.y * w.y) + q.z * w.z);
  d.dq.x = 0.5 * (q.w * w.x + (q.y * w.z - q.z * w.y));
  d.dq.y = 0.5 * (q.w * w.y + (q.z * w.x - q.x * w.z));
  d.dq.z = 0.5 * (q.w * w.z + (q.x * w.y - q.y * w.x));
  return d;
}

// y + c k.
inline S3 along(const S3& y, double c, const S3& k) {
  return {y.x + c * k.x, y.y + c * k.y, y.z + c * k.z};
}
inline S4 along(const S4& y, double c, const S4& k) {
  return {y.w + c * k.w, y.x + c * k.x, y.y + c * k.y, y.z + c * k.z};
}
// ((a + 2 b) + 2 c) + d: RK4's weights, summed left to right.
inline double weigh(double a, double b, double c, double d) {
  return ((a + 2.0 * b) + 2.0 * c) + d;
}
inline S3 minus(const S3& a, const Vec3& b) { return {a.x - b(0), a.y - b(1), a.z - b(2)}; }
inline S3 scalars(const Vec3& v) { return {v(0), v(1), v(2)}; }
}  // namespace

template <class StageTorque>
void Plant::rk4(const Point& mid, const double t_mid, const Point& end, const double t_end,
                const double dt, const StageTorque& torque) {
  const S4 q0{q_.w(), q_.x(), q_.y(), q_.z()};
  const S3 h0 = scalars(h_body_);
  const S3 w1 = scalars(omega_);
  const Rates k1 = rates(h0, q0, w1, torque(now(), t_s_, Side::kAfter, h0, q0, w1));
  const double half = 0.5 * dt;
  const S3 h2 = along(h0, half, k1.dh);
  const S4 q2 = along(q0, half, k1.dq);
  const S3 w2 = times(mid.inertia_inv, minus(h2, mid.h_rel));
  const Rates k2 = rates(h2, q2, w2, torque(mid, t_mid, Side::kAfter, h2, q2, w2));
  const S3 h3 = along(h0, half, k2.dh);
  const S4 q3 = along(q0, half, k2.dq);
  const S3 w3 = times(mid.inertia_inv, minus(h3, mid.h_rel));
  const Rates k3 = rates(h3, q3, w3, torque(mid, t_mid, Side::kAfter, h3, q3, w3));
  const S3 h4 = along(h0, dt, k3.dh);
  const S4 q4 = along(q0, dt, k3.dq);
  const S3 w4 = times(end.inertia_inv, minus(h4, end.h_rel));
  const Rates k4 = rates(h4, q4, w4, torque(end, t_end, Side::kBefore, h4, q4, w4));
  const double sixth = dt / 6.0;
  h_body_ = Vec3(h0.x + sixth * weigh(k1.dh.x, k2.dh.x, k3.dh.x, k4.dh.x),
                 h0.y + sixth * weigh(k1.dh.y, k2.dh.y, k3.dh.y, k4.dh.y),
                 h0.z + sixth * weigh(k1.dh.z, k2.dh.z, k3.dh.z, k4.dh.z));
  const double w = q0.w + sixth * weigh(k1.dq.w, k2.dq.w, k3.dq.w, k4.dq.w);
  const double x = q0.x + sixth * weigh(k1.dq.x, k2.dq.x, k3.dq.x, k4.dq.x);
  const double y = q0.y + sixth * weigh(k1.dq.y, k2.dq.y, k3.dq.y, k4.dq.y);
  const double z = q0.z + sixth * weigh(k1.dq.z, k2.dq.z, k3.dq.z, k4.dq.z);
  // Quaterniond::normalized(): the squared norm of the coefficients (x, y, z, w) summed as
  // two packets, then each divided by the root (> 0: a unit quaternion plus a small step).
  const double n = std::sqrt((x * x + z * z) + (y * y + w * w));
  q_ = Eigen::Quaterniond(w / n, x / n, y / n, z / n);
}

void Plant::substep(const double t_end, const bool end_is_breakpoint, const TorqueFn* torque,
                    const Vec3& hold) {
  const double dt = t_end - t_s_;
  const double t_mid = t_s_ + 0.5 * dt;
  // Both middle stages are at the same instant and side: one evaluation (or interpolation)
  // serves them. The source is called for the middle before the end.
  Point& mid = mid_;
  Point& end = points_[1 - now_];
  if (opt_.midpoint == Midpoint::kHermite && torque == nullptr) {
    evaluate(t_end, Side::kBefore, end);
    interpolate_middle(now(), end, t_mid, dt, mid);
  } else {
    evaluate(t_mid, Side::kAfter, mid);
    evaluate(t_end, Side::kBefore, end);
  }
  if (torque == nullptr) {
    const S3 tau = scalars(hold);
    rk4(mid, t_mid, end, t_end, dt,
        [&tau](const Point&, double, Side, const S3&, const S4&, const S3&) { return tau; });
  } else {
    // The callback sees the stage as Eigen objects; an empty one is no torque.
    rk4(mid, t_mid, end, t_end, dt,
        [torque](const Point& p, double t, Side side, const S3& h, const S4& q, const S3& w) {
          if (!*torque) return S3{0.0, 0.0, 0.0};
          const Vec3 hv(h.x, h.y, h.z), wv(w.x, w.y, w.z);
          const Eigen::Quaterniond qq(q.w, q.x, q.y, q.z);
          return scalars((*torque)(Stage{t, side, hv, qq, wv, p.mp}));
        });
  }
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
  // The interior cuts (breakpoints), then the end.
  for (std::size_t k = 0; k <= cuts_.size(); ++k) {
    const bool last = k == cuts_.size();
    const double c = last ? t_end : cuts_[k];
    const bool c_is_breakpoint = !last || end_is_breakpoint;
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
