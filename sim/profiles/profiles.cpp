#include "sim/profiles/profiles.hpp"

#include <cmath>

#include "fsw/common/quadrature.hpp"
#include "fsw/common/small_sort.hpp"

namespace spinhold::massprops {
namespace {

using Poly5 = std::array<double, 6>;

double horner(const Poly5& c, const double u) {
  double v = 0.0;
  for (int k = 5; k >= 0; --k) v = v * u + c[static_cast<std::size_t>(k)];
  return v;
}

Poly5 derivative(const Poly5& c) {
  Poly5 d{};
  for (int k = 1; k <= 5; ++k) {
    d[static_cast<std::size_t>(k - 1)] = static_cast<double>(k) * c[static_cast<std::size_t>(k)];
  }
  return d;
}

// Bisection for a sign change of p on [a, b] (p(a) * p(b) < 0). Bounded: stops when the
// midpoint no longer differs from an end, at most 200 halvings.
double bisect(const Poly5& p, double a, double b) {
  double fa = horner(p, a);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (a + b);
    if (!(mid > a && mid < b)) break;
    const double fm = horner(p, mid);
    if ((fm < 0.0) == (fa < 0.0)) {
      a = mid;
      fa = fm;
    } else {
      b = mid;
    }
  }
  return 0.5 * (a + b);
}

// Critical points in (0, 1) of every derivative level of a quintic: crit[j] holds the roots of
// the (j+1)-th derivative, found from the top derivative down (no recursion).
struct CriticalPoints {
  std::array<std::array<double, 5>, 5> root{};
  std::array<int, 5> count{};
};

CriticalPoints critical_points(const Poly5& c) {
  std::array<Poly5, 6> d{};
  d[0] = c;
  for (std::size_t j = 1; j < 6; ++j) d[j] = derivative(d[j - 1]);
  // roots[j] = roots of d[j] in (0, 1); d[5] is constant: none.
  std::array<std::array<double, 5>, 6> roots{};
  std::array<int, 6> nroots{};
  for (int j = 4; j >= 0; --j) {
    const std::size_t ju = static_cast<std::size_t>(j);
    // Interval ends: 0, the roots of d[j+1] (ascending), 1.
    std::array<double, 7> ends{};
    int ne = 0;
    ends[static_cast<std::size_t>(ne++)] = 0.0;
    for (int i = 0; i < nroots[ju + 1]; ++i) ends[static_cast<std::size_t>(ne++)] = roots[ju + 1][static_cast<std::size_t>(i)];
    ends[static_cast<std::size_t>(ne++)] = 1.0;
    int n = 0;
    for (int i = 0; i + 1 < ne && n < 5; ++i) {
      const double a = ends[static_cast<std::size_t>(i)];
      const double b = ends[static_cast<std::size_t>(i + 1)];
      const double fa = horner(d[ju], a);
      const double fb = horner(d[ju], b);
      if ((fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0)) {
        roots[ju][static_cast<std::size_t>(n++)] = bisect(d[ju], a, b);
      }
    }
    nroots[ju] = n;
  }
  CriticalPoints cp;
  for (std::size_t j = 0; j < 5; ++j) {
    cp.root[j] = roots[j + 1];
    cp.count[j] = nroots[j + 1];
  }
  return cp;
}

// Time in [0, T] at which the monotone non-decreasing quintic reaches `target`.
double time_at(const Quintic& q, const double target) {
  double a = 0.0;
  double b = q.duration_s;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (a + b);
    if (!(mid > a && mid < b)) break;
    if (q.value(mid) < target) {
      a = mid;
    } else {
      b = mid;
    }
  }
  return 0.5 * (a + b);
}

InitResult fail(const Status s) {
  InitResult r;
  r.status = s;
  return r;
}

}  // namespace

Quintic Quintic::to_rest(const double z0_m, const double v0_mps, const double a0_mps2,
                         const double duration_s) {
  Quintic q;
  const double t = duration_s;
  q.duration_s = t;
  const double c0 = z0_m;
  const double c1 = v0_mps * t;
  const double c2 = 0.5 * a0_mps2 * t * t;
  // z(1) = z'(1) = z''(1) = 0 in u: a 3x3 system solved in closed form.
  const double r0 = -(c0 + c1 + c2);
  const double r1 = -(c1 + 2.0 * c2);
  const double r2 = -2.0 * c2;
  q.c = {c0, c1, c2, 10.0 * r0 - 4.0 * r1 + 0.5 * r2, -15.0 * r0 + 7.0 * r1 - r2,
         6.0 * r0 - 3.0 * r1 + 0.5 * r2};
  return q;
}

double Quintic::value(const double t_s) const { return horner(c, t_s / duration_s); }

double Quintic::rate(const double t_s) const {
  return horner(derivative(c), t_s / duration_s) / duration_s;
}

double Quintic::accel(const double t_s) const {
  return horner(derivative(derivative(c)), t_s / duration_s) / (duration_s * duration_s);
}

InitResult Profiles::init(const Model& model, const ProfileParams& p) {
  initialised_ = false;
  if (!model.initialised()) return fail(Status::kNotInitialised);
  if (!std::isfinite(p.duration_s) || !std::isfinite(p.start_rate_mps) ||
      !std::isfinite(p.start_accel_mps2) || !std::isfinite(p.alpha_start) ||
      !std::isfinite(p.alpha_end)) {
    return fail(Status::kNonFinite);
  }
  if (!(p.duration_s > 0.0)) return fail(Status::kBadDuration);
  if (!(p.alpha_start >= 0.0 && p.alpha_start <= 1.0 && p.alpha_end >= 0.0 && p.alpha_end <= 1.0)) {
    return fail(Status::kBadStoredFraction);
  }
  const double zb0 = model.config().drill.bottom_z_m;
  const Quintic q = Quintic::to_rest(zb0, p.start_rate_mps, p.start_accel_mps2, p.duration_s);

  // Extremes of z and zdot on [0, T] from the critical points (exact up to bisection).
  const CriticalPoints cp = critical_points(q.c);
  double zmax = q.c[0] > 0.0 ? q.c[0] : 0.0;  // z(0) = z_b0 < 0, z(1) = 0
  for (int i = 0; i < cp.count[0]; ++i) {
    const double v = horner(q.c, cp.root[0][static_cast<std::size_t>(i)]);
    if (v > zmax) zmax = v;
  }
  const Poly5 dz = derivative(q.c);
  double dzmin = horner(dz, 0.0) < 0.0 ? horner(dz, 0.0) : 0.0;  // z'(1) = 0
  double dzscale = std::fabs(zb0);
  for (int i = 0; i < cp.count[1]; ++i) {
    const double v = horner(dz, cp.root[1][static_cast<std::size_t>(i)]);
    if (v < dzmin) dzmin = v;
    if (std::fabs(v) > dzscale) dzscale = std::fabs(v);
  }
  if (zmax > 1e-12 * std::fabs(zb0)) return fail(Status::kProfileOvershoot);
  if (dzmin < -1e-12 * dzscale) return fail(Status::kProfileBackwards);

  params_ = p;
  z_ = q;
  dz_ = dz;
  ddz_ = derivative(dz);
  zb0_ = zb0;
  const double zlow = model.core_bottom_min_z_m();
  const int top = model.segment_count() - 1;
  n_flow_ = 0;
  contact_s_ = 0.0;
  flow_t_[0] = 0.0;
  flow_depth_[0] = 0.0;
  if (zb0 < zlow) {
    flow_seg_[0] = -1;
    contact_s_ = time_at(z_, zlow);
    n_flow_ = 1;
    flow_t_[1] = contact_s_;
    flow_seg_[1] = top;
    flow_depth_[1] = zlow;
    n_flow_ = 2;
  } else {
    flow_seg_[0] = top;
    n_flow_ = 1;
  }
  for (int j = top; j >= 1; --j) {
    const double zeta = model.zeta_boundary_m(j);
    const std::size_t f = static_cast<std::size_t>(n_flow_);
    flow_t_[f] = time_at(z_, zlow - zeta);
    flow_seg_[f] = j - 1;
    flow_depth_[f] = zeta;
    ++n_flow_;
  }
  flow_t_[static_cast<std::size_t>(n_flow_)] = p.duration_s;
  flow_seg_[static_cast<std::size_t>(n_flow_)] = -1;
  flow_depth_[static_cast<std::size_t>(n_flow_)] = 0.0;
  ++n_flow_;

  // Cumulative mass sent to each path at every flow break (exact per polynomial piece).
  initialised_ = true;
  cum_arrived_[0] = {0.0, 0.0};
  for (int j = 0; j + 1 < n_flow_; ++j) {
    std::array<std::array<double, 3>, 2> acc{};
    integrate_piece<false>(model, j, flow_t_[static_cast<std::size_t>(j)],
                    flow_t_[static_cast<std::size_t>(j + 1)], 0.0, 0.0, acc);
    cum_arrived_[static_cast<std::size_t>(j + 1)] = {
        cum_arrived_[static_cast<std::size_t>(j)][0] + acc[0][0],
        cum_arrived_[static_cast<std::size_t>(j)][1] + acc[1][0]};
  }

  // Integrator breakpoints.
  const double tau = model.config().transfer.transit_time_s;
  std::array<double, kMaxBreakpoints> b{};
  int n = 0;
  for (int j = 0; j < n_flow_; ++j) {
    b[static_cast<std::size_t>(n++)] = flow_t_[static_cast<std::size_t>(j)];
    if (tau > 0.0) b[static_cast<std::size_t>(n++)] = flow_t_[static_cast<std::size_t>(j)] + tau;
  }
  sort_prefix(b, n);
  n_break_ = 0;
  for (int i = 0; i < n; ++i) {
    if (n_break_ == 0 || b[static_cast<std::size_t>(i)] > breaks_[static_cast<std::size_t>(n_break_ - 1)]) {
      breaks_[static_cast<std::size_t>(n_break_++)] = b[static_cast<std::size_t>(i)];
    }
  }
  return InitResult{};
}

double Profiles::interface_time_s(const int i) const {
  const int first = contact_s_ > 0.0 ? 2 : 1;
  return flow_t_[static_cast<std::size_t>(first + i)];
}

double Profiles::interface_depth_m(const int i) const {
  const int first = contact_s_ > 0.0 ? 2 : 1;
  return flow_depth_[static_cast<std::size_t>(first + i)];
}

DrillState Profiles::drill(const double t_s, const Side side) const {
  DrillState d;
  const double t_end = params_.duration_s;
  if (t_s < 0.0 || (t_s == 0.0 && side == Side::kBefore)) {
    d.z_m = zb0_;
  } else if (t_s >= t_end) {
    d.z_m = 0.0;
  } else {
    d.z_m = z_.value(t_s);
    d.rate_mps = drill_rate_mps(t_s);
    d.accel_mps2 = drill_accel_mps2(t_s);
  }
  return d;
}

void Profiles::stored_fraction(const double t_s, double& alpha, double& alpha_rate_ps) const {
  const double t_end = params_.duration_s;
  const double a0 = params_.alpha_start;
  const double da = params_.alpha_end - a0;
  if (t_s <= 0.0) {
    alpha = a0;
    alpha_rate_ps = 0.0;
  } else if (t_s >= t_end) {
    alpha = params_.alpha_end;
    alpha_rate_ps = 0.0;
  } else {
    const double u = t_s / t_end;
    alpha = a0 + da * u * u * (3.0 - 2.0 * u);
    alpha_rate_ps = da * 6.0 * u * (1.0 - u) / t_end;
  }
}

int Profiles::piece_at(const double t_s, const Side side) const {
  for (int j = 0; j + 1 < n_flow_; ++j) {
    const double a = flow_t_[static_cast<std::size_t>(j)];
    const double b = flow_t_[static_cast<std::size_t>(j + 1)];
    const bool in = side == Side::kAfter ? (t_s >= a && t_s < b) : (t_s > a && t_s <= b);
    if (in) return j;
  }
  return -1;
}

// The same arithmetic as Quintic::rate / Quintic::accel, without rebuilding the derivative
// polynomials on every call.
double Profiles::drill_rate_mps(const double t_s) const {
  return horner(dz_, t_s / z_.duration_s) / z_.duration_s;
}

double Profiles::drill_accel_mps2(const double t_s) const {
  return horner(ddz_, t_s / z_.duration_s) / (z_.duration_s * z_.duration_s);
}

double Profiles::alpha_at(const double t_s) const {
  const double t_end = params_.duration_s;
  const double a0 = params_.alpha_start;
  if (t_s <= 0.0) return a0;
  if (t_s >= t_end) return params_.alpha_end;
  const double u = t_s / t_end;
  return a0 + (params_.alpha_end - a0) * u * u * (3.0 - 2.0 * u);
}

template <bool kMoments>
void Profiles::integrate_piece(const Model& model, const int piece, const double a,
                               const double b, const double t_s, const double tau,
                               std::array<std::array<double, 3>, 2>& acc) const {
  const int seg = flow_seg_[static_cast<std::size_t>(piece)];
  if (!(b > a) || seg < 0) return;
  // Per piece: the line density and the node mapping (GaussLegendre5::node/weight, hoisted).
  const double lambda = model.line_density_kgpm(seg);
  const double mid = 0.5 * (a + b);
  const double half = 0.5 * (b - a);
  for (std::size_t q = 0; q < 5; ++q) {
    const double s = mid + half * GaussLegendre5::kNode[q];
    const double w = half * GaussLegendre5::kWeight[q];
    const double alpha = alpha_at(s);
    const double m = lambda * drill_rate_mps(s);
    const double wm0 = w * (alpha * m);
    const double wm1 = w * ((1.0 - alpha) * m);
    acc[0][0] += wm0;
    acc[1][0] += wm1;
    if constexpr (kMoments) {
      const double u = tau > 0.0 ? (t_s - s) / tau : 0.0;
      acc[0][1] += wm0 * u;
      acc[0][2] += wm0 * u * u;
      acc[1][1] += wm1 * u;
      acc[1][2] += wm1 * u * u;
    }
  }
}

Status Profiles::state(const Model& model, const double t_s, const Side side,
                       ExtractionState& out) const {
  if (!initialised_ || !model.initialised()) return Status::kNotInitialised;
  if (!std::isfinite(t_s)) return Status::kNonFinite;
  const double zlow = model.core_bottom_min_z_m();
  const double t_end = params_.duration_s;
  const double tau = model.config().transfer.transit_time_s;

  // Core kinematics: moving with the drill on an active piece, else at rest.
  const int p = piece_at(t_s, side);
  const bool active = p >= 0 && flow_seg_[static_cast<std::size_t>(p)] >= 0;
  if (active) {
    const DrillState d = drill(t_s, side);
    // The drill is at or above zeta_low here; only rounding of the contact time can put it a
    // few ulps below, and the mouth cannot be passed (z <= 0 was validated at init).
    out.core_bottom_z_m = d.z_m < zlow ? zlow : (d.z_m > 0.0 ? 0.0 : d.z_m);
    out.core_bottom_rate_mps = d.rate_mps;
    out.core_bottom_accel_mps2 = d.accel_mps2;
    out.mouth_segment = flow_seg_[static_cast<std::size_t>(p)];
  } else {
    const bool done = t_s >= t_end;
    out.core_bottom_z_m = done ? 0.0 : zlow;
    out.core_bottom_rate_mps = 0.0;
    out.core_bottom_accel_mps2 = 0.0;
    out.mouth_segment = done ? 0 : model.segment_count() - 1;
  }
  stored_fraction(t_s, out.stored_fraction, out.stored_fraction_rate_ps);

  // Mass that has arrived: everything that left the mouth before t - tau.
  const double ta = t_s - tau;
  std::array<double, 2> arrived{0.0, 0.0};
  if (ta >= t_end) {
    arrived = cum_arrived_[static_cast<std::size_t>(n_flow_ - 1)];
  } else if (ta > 0.0) {
    const int q = piece_at(ta, Side::kAfter);  // always found: 0 < ta < T
    if (q < 0) return Status::kStateOutOfRange;
    std::array<std::array<double, 3>, 2> acc{};
    integrate_piece<false>(model, q, flow_t_[static_cast<std::size_t>(q)], ta, 0.0, 0.0, acc);
    arrived = {cum_arrived_[static_cast<std::size_t>(q)][0] + acc[0][0],
               cum_arrived_[static_cast<std::size_t>(q)][1] + acc[1][0]};
  }
  out.store = PathState{};
  out.discard = PathState{};
  out.store.arrived_kg = arrived[0];
  out.discard.arrived_kg = arrived[1];

  // Flow into the paths at time s (one-sided), and its rate.
  const auto flow = [&](const double s, std::array<double, 2>& m, std::array<double, 2>& md) {
    m = {0.0, 0.0};
    md = {0.0, 0.0};
    const int j = piece_at(s, side);
    if (j < 0 || flow_seg_[static_cast<std::size_t>(j)] < 0) return;
    const double lambda = model.line_density_kgpm(flow_seg_[static_cast<std::size_t>(j)]);
    double alpha = 0.0;
    double alpha_rate = 0.0;
    stored_fraction(s, alpha, alpha_rate);
    const double f = lambda * drill_rate_mps(s);
    const double fd = lambda * drill_accel_mps2(s);
    m = {alpha * f, (1.0 - alpha) * f};
    md = {alpha_rate * f + alpha * fd, -alpha_rate * f + (1.0 - alpha) * fd};
  };
  std::array<double, 2> arr{};
  std::array<double, 2> arr_d{};
  flow(ta, arr, arr_d);
  if (tau > 0.0) {
    std::array<std::array<double, 3>, 2> acc{};
    for (int j = 0; j + 1 < n_flow_; ++j) {
      const double a0 = flow_t_[static_cast<std::size_t>(j)];
      const double b0 = flow_t_[static_cast<std::size_t>(j + 1)];
      const double a = a0 > ta ? a0 : ta;
      const double b = b0 < t_s ? b0 : t_s;
      integrate_piece<true>(model, j, a, b, t_s, tau, acc);
    }
    PathState* const ps[2] = {&out.store, &out.discard};
    for (std::size_t k = 0; k < 2; ++k) {
      ps[k]->transit_kg = acc[k][0];
      ps[k]->transit_u1_kg = acc[k][1];
      ps[k]->transit_u2_kg = acc[k][2];
    }
  }
  out.store.arrival_kgps = arr[0];
  out.store.arrival_rate_kgps2 = arr_d[0];
  out.discard.arrival_kgps = arr[1];
  out.discard.arrival_rate_kgps2 = arr_d[1];
  return Status::kOk;
}

Status Profiles::evaluate(const Model& model, const double t_s, const Side side,
                          MassProperties& out) const {
  ExtractionState s;
  const Status st = state(model, t_s, side, s);
  if (st != Status::kOk) return st;
  return model.evaluate(s, out);
}

}  // namespace spinhold::massprops
