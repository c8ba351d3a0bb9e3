#include "fsw/massprops/model.hpp"

#include <cmath>

#include "fsw/common/quadrature.hpp"
#include "fsw/common/small_sort.hpp"

namespace spinhold::massprops {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Relative tolerance for geometric coverage checks (areas are exact to ~1e-14).
constexpr double kCoverTol = 1e-9;
// Tolerance on state variables that only rounding should push out of their domain.
constexpr double kStateTol = 1e-9;

bool finite(const double v) { return std::isfinite(v); }
bool finite(const Vec3& v) { return v.allFinite(); }
bool finite(const Mat3& m) { return m.allFinite(); }

double clamp1(const double v) { return v > 1.0 ? 1.0 : (v < -1.0 ? -1.0 : v); }

Moments box_moments_unit_density(const Box& b) {
  const Vec3 lo = b.min_m;
  const Vec3 hi = b.max_m;
  const Vec3 len = hi - lo;
  const double vol = len.prod();
  Vec3 i1;  // integral of x_i over [lo_i, hi_i]
  Vec3 i2;  // integral of x_i^2
  for (int k = 0; k < 3; ++k) {
    i1(k) = 0.5 * (hi(k) * hi(k) - lo(k) * lo(k));
    i2(k) = (hi(k) * hi(k) * hi(k) - lo(k) * lo(k) * lo(k)) / 3.0;
  }
  Moments m;
  m.m_kg = vol;
  for (int k = 0; k < 3; ++k) {
    m.s_kgm(k) = vol / len(k) * i1(k);
    m.p_kgm2(k, k) = vol / len(k) * i2(k);
  }
  for (int a = 0; a < 3; ++a) {
    for (int c = a + 1; c < 3; ++c) {
      const int other = 3 - a - c;
      m.p_kgm2(a, c) = i1(a) * i1(c) * len(other);
      m.p_kgm2(c, a) = m.p_kgm2(a, c);
    }
  }
  return m;
}

void add_scaled(AreaMoments& acc, const AreaMoments& m, const double k) {
  acc.a += k * m.a;
  acc.x += k * m.x;
  acc.y += k * m.y;
  acc.xx += k * m.xx;
  acc.yy += k * m.yy;
  acc.xy += k * m.xy;
}

void add_scaled(Moments& acc, const Moments& m, const double k) {
  acc.m_kg += k * m.m_kg;
  acc.s_kgm += k * m.s_kgm;
  acc.p_kgm2 += k * m.p_kgm2;
}

// A point mass m at d: (m, m d, m d d^T), P exactly symmetric (MP-40).
Moments point(const double m, const Vec3& d) {
  Moments p;
  p.m_kg = m;
  p.s_kgm = m * d;
  p.p_kgm2 = m * (d * d.transpose());
  return p;
}

double overlap_volume(const Box& a, const Box& b) {
  double v = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = a.min_m(k) > b.min_m(k) ? a.min_m(k) : b.min_m(k);
    const double hi = a.max_m(k) < b.max_m(k) ? a.max_m(k) : b.max_m(k);
    if (!(hi > lo)) return 0.0;
    v *= hi - lo;
  }
  return v;
}

InitResult fail(const Status s, const int box = -1, const int other = -1, const double z = 0.0) {
  InitResult r;
  r.status = s;
  r.box = box;
  r.other_box = other;
  r.depth_m = z;
  return r;
}

}  // namespace

DensityScale unit_density_scale() {
  DensityScale s{};
  s.fill(1.0);
  return s;
}

AreaMoments disc_rect_moments(const double radius_m, const double x0, const double x1,
                              const double y0, const double y1) {
  AreaMoments m;
  const double r = radius_m;
  const double xa = x0 > -r ? x0 : -r;
  const double xb = x1 < r ? x1 : r;
  if (!(xb > xa) || !(y1 > y0) || y0 >= r || y1 <= -r) return m;
  // Break the x range where the circle meets y = y0 or y = y1: between breaks the y limits
  // have one closed form each and the integrand is smooth in the angle theta (x = r sin theta).
  std::array<double, 6> bp{};
  int n = 0;
  bp[static_cast<std::size_t>(n++)] = xa;
  const std::array<double, 2> ys{y0, y1};
  for (const double y : ys) {
    if (std::fabs(y) < r) {
      const double c = std::sqrt(r * r - y * y);
      if (-c > xa && -c < xb) bp[static_cast<std::size_t>(n++)] = -c;
      if (c > xa && c < xb) bp[static_cast<std::size_t>(n++)] = c;
    }
  }
  bp[static_cast<std::size_t>(n++)] = xb;
  sort_prefix(bp, n);
  constexpr int kPieces = 16;  // per interval; 5-point rule each: ~1e-15 for these trig polynomials
  for (int i = 0; i + 1 < n; ++i) {
    const double ta = std::asin(clamp1(bp[static_cast<std::size_t>(i)] / r));
    const double tb = std::asin(clamp1(bp[static_cast<std::size_t>(i + 1)] / r));
    if (!(tb > ta)) continue;
    const double h = (tb - ta) / kPieces;
    for (int p = 0; p < kPieces; ++p) {
      const double a = ta + h * p;
      const double b = a + h;
      for (int q = 0; q < 5; ++q) {
        const double th = GaussLegendre5::node(a, b, q);
        const double x = r * std::sin(th);
        const double c = r * std::cos(th);
        const double w = GaussLegendre5::weight(a, b, q) * c;  // dx = r cos(theta) dtheta
        const double hi = y1 < c ? y1 : c;
        const double lo = y0 > -c ? y0 : -c;
        if (!(hi > lo)) continue;
        const double d1 = hi - lo;
        const double d2 = 0.5 * (hi * hi - lo * lo);
        const double d3 = (hi * hi * hi - lo * lo * lo) / 3.0;
        m.a += w * d1;
        m.x += w * x * d1;
        m.y += w * d2;
        m.xx += w * x * x * d1;
        m.yy += w * d3;
        m.xy += w * x * d2;
      }
    }
  }
  return m;
}

InitResult Model::init(const Config& cfg) {
  initialised_ = false;
  const Body& body = cfg.body;
  if (body.box_count < 1 || body.box_count > kMaxBoxes) return fail(Status::kBadBoxCount);
  const int nb = body.box_count;
  const double r = cfg.drill.radius_m;
  const double zb0 = cfg.drill.bottom_z_m;
  // Scalar and box checks.
  for (int i = 0; i < nb; ++i) {
    const Box& b = body.boxes[static_cast<std::size_t>(i)];
    if (!finite(b.min_m) || !finite(b.max_m) || !finite(b.density_kgpm3)) {
      return fail(Status::kNonFinite, i);
    }
    if (!((b.max_m - b.min_m).minCoeff() > 0.0)) return fail(Status::kEmptyBox, i);
    if (!(b.density_kgpm3 > 0.0)) return fail(Status::kBadDensity, i);
  }
  for (int i = 0; i < nb; ++i) {
    for (int j = i + 1; j < nb; ++j) {
      const Box& a = body.boxes[static_cast<std::size_t>(i)];
      const Box& b = body.boxes[static_cast<std::size_t>(j)];
      const double va = (a.max_m - a.min_m).prod();
      const double vb = (b.max_m - b.min_m).prod();
      if (overlap_volume(a, b) > 1e-12 * (va < vb ? va : vb)) {
        return fail(Status::kBoxesOverlap, i, j);
      }
    }
  }
  if (!finite(r) || !finite(zb0)) return fail(Status::kNonFinite);
  if (!(r > 0.0)) return fail(Status::kBadRadius);
  if (!(zb0 < 0.0)) return fail(Status::kBottomNotBelowSurface);
  const Lander& l = cfg.lander;
  if (!finite(l.mass_kg) || !finite(l.center_m) || !finite(l.inertia_about_center_kgm2)) {
    return fail(Status::kNonFinite);
  }
  if (!(l.mass_kg >= 0.0)) return fail(Status::kBadLanderMass);
  {
    const Mat3& li = l.inertia_about_center_kgm2;
    const double scale = li.cwiseAbs().maxCoeff();
    if ((li - li.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
      return fail(Status::kBadLanderInertia);
    }
    if (scale > 0.0) {
      const Eigen::SelfAdjointEigenSolver<Mat3> es(li, Eigen::EigenvaluesOnly);
      const Vec3 ev = es.eigenvalues();  // ascending
      if (ev(0) < -1e-12 * scale || ev(0) + ev(1) < ev(2) * (1.0 - 1e-12)) {
        return fail(Status::kBadLanderInertia);
      }
    }
  }
  const Transfer& tr = cfg.transfer;
  if (!finite(tr.store_m) || !finite(tr.discard_m) || !finite(tr.transit_time_s)) {
    return fail(Status::kNonFinite);
  }
  if (!(tr.transit_time_s >= 0.0)) return fail(Status::kBadTransitTime);

  // Per-box cross-sections with the drill disc and full-box moments (unit density).
  for (int i = 0; i < nb; ++i) {
    const Box& b = body.boxes[static_cast<std::size_t>(i)];
    box_disc_[static_cast<std::size_t>(i)] =
        disc_rect_moments(r, b.min_m.x(), b.max_m.x(), b.min_m.y(), b.max_m.y());
    box_full_[static_cast<std::size_t>(i)] = box_moments_unit_density(b);
    if (b.max_m.z() > 0.0 && box_disc_[static_cast<std::size_t>(i)].a > 0.0) {
      return fail(Status::kBoxAboveMouth, i);
    }
  }

  // Depth breaks: z_b0, every box z face strictly inside (z_b0, 0), and 0.
  std::array<double, 2 * kMaxBoxes + 2> br{};
  int n = 0;
  br[static_cast<std::size_t>(n++)] = zb0;
  br[static_cast<std::size_t>(n++)] = 0.0;
  for (int i = 0; i < nb; ++i) {
    const Box& b = body.boxes[static_cast<std::size_t>(i)];
    const std::array<double, 2> zs{b.min_m.z(), b.max_m.z()};
    for (const double z : zs) {
      if (z > zb0 && z < 0.0) br[static_cast<std::size_t>(n++)] = z;
    }
  }
  sort_prefix(br, n);
  // Drop duplicates.
  int m = 1;
  for (int i = 1; i < n; ++i) {
    if (br[static_cast<std::size_t>(i)] > br[static_cast<std::size_t>(m - 1)]) {
      br[static_cast<std::size_t>(m++)] = br[static_cast<std::size_t>(i)];
    }
  }
  // Coverage of each slab, from the mouth downwards: full, then possibly empty to the bottom.
  const double disc_area = kPi * r * r;
  int lowest = m - 1;  // index of the lowest break that bounds material
  bool empty_below = false;
  double empty_z = 0.0;  // middle of the highest empty slab
  std::array<std::uint32_t, 2 * kMaxBoxes + 1> cover{};
  for (int k = m - 2; k >= 0; --k) {
    const double zmid = 0.5 * (br[static_cast<std::size_t>(k)] + br[static_cast<std::size_t>(k + 1)]);
    double area = 0.0;
    std::uint32_t bits = 0;
    for (int i = 0; i < nb; ++i) {
      const Box& b = body.boxes[static_cast<std::size_t>(i)];
      if (b.min_m.z() < zmid && zmid < b.max_m.z() && box_disc_[static_cast<std::size_t>(i)].a > 0.0) {
        area += box_disc_[static_cast<std::size_t>(i)].a;
        bits |= (1u << static_cast<unsigned>(i));
      }
    }
    cover[static_cast<std::size_t>(k)] = bits;
    const bool full = std::fabs(area - disc_area) <= kCoverTol * disc_area;
    const bool none = area <= kCoverTol * disc_area;
    if (!full && !none) return fail(Status::kDrillLeavesBody, -1, -1, zmid);
    if (none) {
      if (k == m - 2) return fail(Status::kNoMaterialAtMouth, -1, -1, zmid);
      if (!empty_below) empty_z = zmid;
      empty_below = true;
    } else {
      if (empty_below) return fail(Status::kVoidInCore, -1, -1, empty_z);
      lowest = k;
    }
  }
  n_seg_ = m - 1 - lowest;
  for (int k = 0; k <= n_seg_; ++k) {
    zeta_[static_cast<std::size_t>(k)] = br[static_cast<std::size_t>(k + lowest)];
  }
  for (int k = 0; k < n_seg_; ++k) {
    seg_boxes_[static_cast<std::size_t>(k)] = cover[static_cast<std::size_t>(k + lowest)];
  }
  cfg_ = cfg;
  scale_ = unit_density_scale();
  rebuild_tables();
  initialised_ = true;
  return InitResult{};
}

Status Model::set_density_scale(const DensityScale& scale) {
  if (!initialised_) return Status::kNotInitialised;
  for (int i = 0; i < cfg_.body.box_count; ++i) {
    const double s = scale[static_cast<std::size_t>(i)];
    if (!finite(s)) return Status::kNonFinite;
    if (!(s > 0.0)) return Status::kBadDensityScale;
  }
  scale_ = scale;
  rebuild_tables();
  return Status::kOk;
}

void Model::rebuild_tables() {
  const int nb = cfg_.body.box_count;
  // Cross-sections and cumulative integrals along the original depth zeta.
  Cumulative c{};
  for (int k = 0; k < n_seg_; ++k) {
    AreaMoments s{};
    for (int i = 0; i < nb; ++i) {
      if ((seg_boxes_[static_cast<std::size_t>(k)] >> static_cast<unsigned>(i)) & 1u) {
        const double rho = cfg_.body.boxes[static_cast<std::size_t>(i)].density_kgpm3 *
                           scale_[static_cast<std::size_t>(i)];
        add_scaled(s, box_disc_[static_cast<std::size_t>(i)], rho);
      }
    }
    section_[static_cast<std::size_t>(k)] = s;
    cum_[static_cast<std::size_t>(k)] = c;
    const double a = zeta_[static_cast<std::size_t>(k)];
    const double b = zeta_[static_cast<std::size_t>(k + 1)];
    const double d0 = b - a;
    const double d1 = 0.5 * (b * b - a * a);
    const double d2 = (b * b * b - a * a * a) / 3.0;
    accumulate(c, s, d0, d1, d2);
  }
  cum_[static_cast<std::size_t>(n_seg_)] = c;
  core0_ = core_moments(c, 0.0);

  Moments rock{};
  for (int i = 0; i < nb; ++i) {
    const double rho = cfg_.body.boxes[static_cast<std::size_t>(i)].density_kgpm3 *
                       scale_[static_cast<std::size_t>(i)];
    add_scaled(rock, box_full_[static_cast<std::size_t>(i)], rho);
  }
  fixed_ = rock;
  add_scaled(fixed_, core0_, -1.0);
  add_scaled(fixed_, point(cfg_.lander.mass_kg, cfg_.lander.center_m), 1.0);
  total_mass_kg_ = fixed_.m_kg + core0_.m_kg;

  ExtractionState s0{};
  s0.core_bottom_z_m = zeta_[0];
  s0.mouth_segment = n_seg_ - 1;
  compute(s0, initial_);
}

int Model::segment_at(const double zeta_m) const {
  // Ties to the lower segment: the segment whose material is at the mouth just after the
  // interface has passed it.
  int k = 0;
  for (int j = 1; j < n_seg_; ++j) {
    if (zeta_m > zeta_[static_cast<std::size_t>(j)]) k = j;
  }
  return k;
}

void Model::accumulate(Cumulative& c, const AreaMoments& s, const double d0, const double d1,
                       const double d2) {
  // d0, d1, d2: integrals of 1, zeta and zeta^2 over the depth interval.
  c.m0 += s.a * d0;
  c.m1 += s.a * d1;
  c.m2 += s.a * d2;
  c.x0 += s.x * d0;
  c.x1 += s.x * d1;
  c.y0 += s.y * d0;
  c.y1 += s.y * d1;
  c.jxx += s.xx * d0;
  c.jyy += s.yy * d0;
  c.jxy += s.xy * d0;
}

Model::Cumulative Model::cumulative_at(const double zeta_top_m, const int seg) const {
  Cumulative c = cum_[static_cast<std::size_t>(seg)];
  const AreaMoments& s = section_[static_cast<std::size_t>(seg)];
  const double a = zeta_[static_cast<std::size_t>(seg)];
  const double b = zeta_top_m;
  const double d0 = b - a;
  const double d1 = 0.5 * (b - a) * (b + a);
  const double d2 = (b - a) * (b * b + a * b + a * a) / 3.0;
  accumulate(c, s, d0, d1, d2);
  return c;
}

Moments Model::core_moments(const Cumulative& c, const double lift_m) const {
  const double s = lift_m;
  Moments m;
  m.m_kg = c.m0;
  m.s_kgm = Vec3(c.x0, c.y0, c.m1 + s * c.m0);
  m.p_kgm2 << c.jxx, c.jxy, c.x1 + s * c.x0,
              c.jxy, c.jyy, c.y1 + s * c.y0,
              c.x1 + s * c.x0, c.y1 + s * c.y0, c.m2 + s * (2.0 * c.m1 + s * c.m0);
  return m;
}

void Model::core_from_drill(const double drill_z_m, const double drill_rate_mps,
                            const double drill_accel_mps2, ExtractionState& out) const {
  const bool lifting = drill_z_m >= zeta_[0];
  out.core_bottom_z_m = lifting ? drill_z_m : zeta_[0];
  out.core_bottom_rate_mps = lifting ? drill_rate_mps : 0.0;
  out.core_bottom_accel_mps2 = lifting ? drill_accel_mps2 : 0.0;
}

double Model::core_mass_at_kg(const double core_bottom_z_m) const {
  const double zeta_top = zeta_[0] - core_bottom_z_m;
  return cumulative_at(zeta_top, segment_at(zeta_top)).m0;
}

Status Model::evaluate(const ExtractionState& st, MassProperties& out) const {
  if (!initialised_) return Status::kNotInitialised;
  const double zlow = zeta_[0];
  if (!finite(st.core_bottom_z_m) || !finite(st.core_bottom_rate_mps) ||
      !finite(st.core_bottom_accel_mps2) || !finite(st.stored_fraction) ||
      !finite(st.stored_fraction_rate_ps)) {
    return Status::kNonFinite;
  }
  for (const PathState* p : {&st.store, &st.discard}) {
    if (!finite(p->arrived_kg) || !finite(p->transit_kg) || !finite(p->transit_u1_kg) ||
        !finite(p->transit_u2_kg) || !finite(p->arrival_kgps) || !finite(p->arrival_rate_kgps2)) {
      return Status::kNonFinite;
    }
  }
  const double ztol = kStateTol * (1.0 - zlow);
  if (st.core_bottom_z_m < zlow - ztol || st.core_bottom_z_m > ztol) return Status::kStateOutOfRange;
  if (st.stored_fraction < -kStateTol || st.stored_fraction > 1.0 + kStateTol) {
    return Status::kStateOutOfRange;
  }
  if (st.mouth_segment >= n_seg_ || st.mouth_segment < -1) return Status::kStateOutOfRange;
  compute(st, out);
  return Status::kOk;
}

Moments Model::core_moments_at(const double core_bottom_z_m, const int seg) const {
  const double lift = core_bottom_z_m - zeta_[0];
  return core_moments(cumulative_at(-lift, seg), lift);
}

void Model::compute(const ExtractionState& st, MassProperties& out) const {
  const double tau = cfg_.transfer.transit_time_s;

  // Lifted core (docs/model.md §2, "Depth tables"): original depths [zeta_low, zeta_top]
  // raised by the lift s.
  const double lift = st.core_bottom_z_m - zeta_[0];
  const double zeta_top = -lift;
  const int seg = st.mouth_segment >= 0 ? st.mouth_segment : segment_at(zeta_top);
  const Moments core = core_moments(cumulative_at(zeta_top, seg), lift);
  const AreaMoments& sec = section_[static_cast<std::size_t>(seg)];  // lambda, mu, j at the mouth
  const double zd = st.core_bottom_rate_mps;
  const double zdd = st.core_bottom_accel_mps2;
  const double alpha = st.stored_fraction;
  const double alpha_d = st.stored_fraction_rate_ps;

  // Core rates (§2, "Rates"): M_c' = -lambda z', S_c' = (-mu_x z', -mu_y z', M_c z'),
  // P_c' = [[-j_xx, -j_xy, X0], [-j_xy, -j_yy, Y0], [X0, Y0, 2 S_c,z]] z'; S_c'' adds the
  // z'' terms.
  const double core_m_d = -sec.a * zd;
  const Vec3 core_s_d(-sec.x * zd, -sec.y * zd, core.m_kg * zd);
  const Vec3 core_s_dd(-sec.x * zdd, -sec.y * zdd, core_m_d * zd + core.m_kg * zdd);
  Mat3 core_p_d;
  core_p_d << -sec.xx, -sec.xy, core.s_kgm.x(),
              -sec.xy, -sec.yy, core.s_kgm.y(),
              core.s_kgm.x(), core.s_kgm.y(), 2.0 * core.s_kgm.z();
  core_p_d *= zd;

  // Mouth flow m' = lambda z' and its rate, split alpha : 1 - alpha into store and discard.
  const double outflow = sec.a * zd;
  const double outflow_d = sec.a * zdd;
  const std::array<double, 2> in{alpha * outflow, (1.0 - alpha) * outflow};
  const std::array<double, 2> in_d{alpha_d * outflow + alpha * outflow_d,
                                   -alpha_d * outflow + (1.0 - alpha) * outflow_d};
  const std::array<const PathState*, 2> paths{&st.store, &st.discard};
  const std::array<const Vec3*, 2> ends{&cfg_.transfer.store_m, &cfg_.transfer.discard_m};

  // The system's moments about D (§1, §2): fixed part + lifted core + per path (§3) the
  // arrived point mass (m_a, m_a d, m_a d d^T) and the material in transit
  // (m_k, U1_k d, U2_k d d^T); Pi is the paths' momentum, Sum (m_k / tau) d_k, or
  // Sum m_k' d_k for tau = 0, and the rate of their static moment.
  Moments sys = fixed_;
  add_scaled(sys, core, 1.0);
  Vec3 s_d = core_s_d;
  Vec3 s_dd = core_s_dd;
  Mat3 p_d = core_p_d;
  Vec3 pi = Vec3::Zero();
  Vec3 pi_d = Vec3::Zero();
  double transit_m = 0.0;
  for (std::size_t k = 0; k < 2; ++k) {
    const PathState& p = *paths[k];
    const Vec3& d = *ends[k];
    const Mat3 dd = d * d.transpose();  // exactly symmetric: d_i d_j = d_j d_i
    sys.m_kg += p.arrived_kg;
    sys.s_kgm += p.arrived_kg * d;
    sys.p_kgm2 += p.arrived_kg * dd;
    if (tau > 0.0) {
      sys.m_kg += p.transit_kg;
      sys.s_kgm += p.transit_u1_kg * d;
      sys.p_kgm2 += p.transit_u2_kg * dd;
      transit_m += p.transit_kg;
      // Pi' = Sum (m_k'(t) - m_k'(t - tau)) d_k / tau; d/dt U2_k = 2 U1_k / tau - arrivals,
      // and the arrivals add the same d d^T to the arrived point mass.
      pi += (p.transit_kg / tau) * d;
      pi_d += ((in[k] - p.arrival_kgps) / tau) * d;
      p_d += (2.0 * p.transit_u1_kg / tau) * dd;
    } else {
      pi += in[k] * d;
      pi_d += in_d[k] * d;
      p_d += in[k] * dd;
    }
  }
  s_d += pi;
  s_dd += pi_d;

  // Barycentre and inertias (§1): d_G = S / M, I_D = tr(P) 1 - P + lander,
  // I_G = I_D - M (|d_G|^2 1 - d_G d_G^T), and their time derivatives (§2, "Rates").
  const Mat3 one = Mat3::Identity();
  const double mass = sys.m_kg;
  const Vec3 dg = sys.s_kgm / mass;
  const Vec3 dg_d = s_d / mass;
  const Vec3 dg_dd = s_dd / mass;
  const Mat3 id = (sys.p_kgm2.trace() * one - sys.p_kgm2) + cfg_.lander.inertia_about_center_kgm2;
  const Mat3 id_d = p_d.trace() * one - p_d;
  const Mat3 ig = id - mass * (dg.squaredNorm() * one - dg * dg.transpose());
  // The bracket's two outer products are summed first, so that the result stays exactly
  // symmetric (MP-40).
  const Mat3 ig_d = id_d - mass * (2.0 * dg.dot(dg_d) * one -
                                   (dg_d * dg.transpose() + dg * dg_d.transpose()));

  // Relative angular momentum of the moving mass about G (§3):
  // h = (S_c - M_c d_G) x z' e_z + Pi x d_G, and h' by the product rule.
  const Vec3 ez = Vec3::UnitZ();
  const Vec3 arm = core.s_kgm - core.m_kg * dg;
  const Vec3 arm_d = core_s_d - core_m_d * dg - core.m_kg * dg_d;
  const Vec3 h_core = arm.cross(zd * ez);
  const Vec3 h_core_d = arm_d.cross(zd * ez) + arm.cross(zdd * ez);
  const Vec3 h_tr = pi.cross(dg);
  const Vec3 h_tr_d = pi_d.cross(dg) + pi.cross(dg_d);

  out.mass_kg = mass;
  out.core_mass_kg = core.m_kg;
  out.transit_mass_kg = transit_m;
  out.stored_mass_kg = st.store.arrived_kg;
  out.discarded_mass_kg = st.discard.arrived_kg;
  out.bookkeeping_residual_kg =
      core0_.m_kg - (core.m_kg + transit_m + st.store.arrived_kg + st.discard.arrived_kg);
  out.outflow_kgps = outflow;
  out.barycenter_m = dg;
  out.barycenter_velocity_mps = dg_d;
  out.barycenter_acceleration_mps2 = dg_dd;
  out.about_D = sys;
  out.inertia_D_kgm2 = id;
  out.inertia_D_rate_kgm2ps = id_d;
  out.inertia_G_kgm2 = ig;
  out.inertia_G_rate_kgm2ps = ig_d;
  out.h_core_Nms = h_core;
  out.h_transit_Nms = h_tr;
  out.h_rel_Nms = h_core + h_tr;
  out.h_rel_rate_Nm = h_core_d + h_tr_d;
}

const char* status_text(const Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kNotInitialised: return "model not initialised";
    case Status::kBadBoxCount: return "box count outside [1, 16]";
    case Status::kNonFinite: return "value is not a finite number";
    case Status::kEmptyBox: return "box has min >= max on some axis";
    case Status::kBadDensity: return "density must be > 0";
    case Status::kBoxesOverlap: return "boxes overlap";
    case Status::kBadRadius: return "drill radius must be > 0";
    case Status::kBottomNotBelowSurface: return "drill bottom must be below the surface (z_b0 < 0)";
    case Status::kBoxAboveMouth: return "material above z = 0 over the drill disc (the mouth must be on the top face)";
    case Status::kNoMaterialAtMouth: return "no material under the drill mouth";
    case Status::kDrillLeavesBody: return "drill cylinder leaves the body laterally";
    case Status::kVoidInCore: return "drill cylinder crosses a void inside the body";
    case Status::kBadLanderMass: return "lander mass must be >= 0";
    case Status::kBadLanderInertia: return "lander inertia must be symmetric, positive semi-definite and satisfy the triangle inequality";
    case Status::kBadTransitTime: return "transit time must be >= 0";
    case Status::kBadDensityScale: return "density scale factor must be > 0";
    case Status::kStateOutOfRange: return "extraction state outside its domain";
    case Status::kBadDuration: return "profile duration must be > 0";
    case Status::kBadStoredFraction: return "stored fraction must be in [0, 1]";
    case Status::kProfileOvershoot: return "drill-bottom profile rises above the surface";
    case Status::kProfileBackwards: return "drill-bottom profile runs backwards (negative rate)";
  }
  return "unknown status";
}

}  // namespace spinhold::massprops
