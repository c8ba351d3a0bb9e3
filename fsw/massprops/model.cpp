#include "fsw/massprops/model.hpp"

#include <cmath>
#include <cstring>
#include <type_traits>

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

// Calls f(i, j) for the upper triangle (i <= j) of a 3x3 matrix, row by row (unrolled).
template <class F>
void for_upper(F&& f) {
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) f(i, j);
  }
}

Moments point(const double m, const Vec3& d) {
  Moments p;
  p.m_kg = m;
  p.s_kgm = m * d;
  for_upper([&](const int i, const int j) {  // exactly symmetric (MP-40)
    p.p_kgm2(i, j) = d(j) * (m * d(i));
    p.p_kgm2(j, i) = p.p_kgm2(i, j);
  });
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
  build_lane_tables();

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

inline Model::Cumulative Model::cumulative_at(const double zeta_top_m, const int seg) const {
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

inline Moments Model::core_moments(const Cumulative& c, const double lift_m) const {
  const double s = lift_m;
  Moments m;
  m.m_kg = c.m0;
  m.s_kgm = Vec3(c.x0, c.y0, c.m1 + s * c.m0);
  m.p_kgm2 << c.jxx, c.jxy, c.x1 + s * c.x0,
              c.jxy, c.jyy, c.y1 + s * c.y0,
              c.x1 + s * c.x0, c.y1 + s * c.y0, c.m2 + s * (2.0 * c.m1 + s * c.m0);
  return m;
}

double Model::core_mass_at_kg(const double core_bottom_z_m) const {
  const double zeta_top = zeta_[0] - core_bottom_z_m;
  return cumulative_at(zeta_top, segment_at(zeta_top)).m0;
}

Status Model::evaluate(const ExtractionState& st, MassProperties& out) const {
  if (!initialised_) return Status::kNotInitialised;
  const double zlow = zeta_[0];
  // x * 0 is NaN exactly when x is infinite or NaN: the sum of the products is 0 exactly when
  // every input is finite (one pass, no branch per value).
  double probe = st.core_bottom_z_m * 0.0 + st.core_bottom_rate_mps * 0.0 +
                 st.core_bottom_accel_mps2 * 0.0 + st.stored_fraction * 0.0 +
                 st.stored_fraction_rate_ps * 0.0;
  for (const PathState* p : {&st.store, &st.discard}) {
    probe += p->arrived_kg * 0.0 + p->transit_kg * 0.0 + p->transit_u1_kg * 0.0 +
             p->transit_u2_kg * 0.0 + p->arrival_kgps * 0.0 + p->arrival_rate_kgps2 * 0.0;
  }
  if (probe != 0.0) return Status::kNonFinite;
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

namespace {

// Pair q of an upper triangle (00|01, 02|11, 12|22) into a column-major 3 x 3 matrix (Eigen's
// layout): symmetric, or from its elements (i, j) in `up` and (j, i) in `lo` (on the diagonal
// the two are equal).
template <int Q>
[[gnu::always_inline]] inline void store_two_sided(double* m, const Pair up, const Pair lo) {
  if constexpr (Q == 0) {
    store2(m, lo);  // 00, 10
    m[3] = up[1];   // 01
  } else if constexpr (Q == 1) {
    m[2] = lo[0];  // 20
    m[4] = up[1];  // 11
    m[6] = up[0];  // 02
  } else {
    m[5] = lo[0];       // 21
    store2(m + 7, up);  // 12, 22
  }
}

// Elements i and j of upper pair Q of a 3-vector given as (x, y) and z.
template <int Q>
[[gnu::always_inline]] inline Pair lanes_i(const Pair xy, const double z) {
  if constexpr (Q == 0) return Pair{xy[0], xy[0]};
  else if constexpr (Q == 1) return xy;
  else return Pair{xy[1], z};
}

template <int Q>
[[gnu::always_inline]] inline Pair lanes_j(const Pair xy, const double z) {
  if constexpr (Q == 0) return xy;
  else if constexpr (Q == 1) return Pair{z, xy[1]};
  else return Pair{z, z};
}

template <int Q>
[[gnu::always_inline]] inline void store_symmetric(double* m, const Pair u) {
  store_two_sided<Q>(m, u, u);
}

}  // namespace

void Model::build_lane_tables() {
  static constexpr int kI[6] = {0, 0, 0, 1, 1, 2};
  static constexpr int kJ[6] = {0, 1, 2, 1, 2, 2};
  const Mat3& lander = cfg_.lander.inertia_about_center_kgm2;
  for (std::size_t k = 0; k < 6; ++k) {
    const int i = kI[k];
    const int j = kJ[k];
    lanes_.fixed_p[k] = fixed_.p_kgm2(i, j);
    lanes_.lander_ij[k] = lander(i, j);
    lanes_.lander_ji[k] = lander(j, i);
  }
  const auto path = [&](const Vec3& d, LaneTables::Path& p) {
    for (std::size_t i = 0; i < 3; ++i) p.d[i] = d(static_cast<int>(i));
    p.d[3] = 0.0;
    for (std::size_t k = 0; k < 6; ++k) {
      const double di = d(kI[k]);
      const double dj = d(kJ[k]);
      p.di[k] = di;
      p.dj[k] = dj;
      p.dd[k] = dj * di;
    }
  };
  path(cfg_.transfer.store_m, lanes_.store);
  path(cfg_.transfer.discard_m, lanes_.discard);
}

void Model::compute(const ExtractionState& st, MassProperties& out) const {
  const double zlow = zeta_[0];
  const double tau = cfg_.transfer.transit_time_s;

  // Core: original depths [zeta_low, zeta_top] lifted by s (thesis 1.60; note section 3).
  const double lift = st.core_bottom_z_m - zlow;
  const double zeta_top = -lift;
  const int seg = st.mouth_segment >= 0 ? st.mouth_segment : segment_at(zeta_top);
  const AreaMoments& sec = section_[static_cast<std::size_t>(seg)];
  // cumulative_at and core_moments, term by term (no Cumulative or Moments copied).
  const Cumulative& c0 = cum_[static_cast<std::size_t>(seg)];
  const double za = zeta_[static_cast<std::size_t>(seg)];
  const double dz0 = zeta_top - za;
  const double dz1 = 0.5 * (zeta_top - za) * (zeta_top + za);
  const double dz2 = (zeta_top - za) * (zeta_top * zeta_top + za * zeta_top + za * za) / 3.0;
  const double c_m0 = c0.m0 + sec.a * dz0;
  const double c_m1 = c0.m1 + sec.a * dz1;
  const double c_m2 = c0.m2 + sec.a * dz2;
  const double c_x0 = c0.x0 + sec.x * dz0;
  const double c_x1 = c0.x1 + sec.x * dz1;
  const double c_y0 = c0.y0 + sec.y * dz0;
  const double c_y1 = c0.y1 + sec.y * dz1;
  const double c_jxx = c0.jxx + sec.xx * dz0;
  const double c_jyy = c0.jyy + sec.yy * dz0;
  const double c_jxy = c0.jxy + sec.xy * dz0;
  struct {
    double m_kg;
    Vec3 s_kgm;
  } core{c_m0, Vec3(c_x0, c_y0, c_m1 + lift * c_m0)};
  const double core_p[6] = {c_jxx, c_jxy, c_x1 + lift * c_x0, c_jyy, c_y1 + lift * c_y0,
                            c_m2 + lift * (2.0 * c_m1 + lift * c_m0)};
  const double zd = st.core_bottom_rate_mps;
  const double zdd = st.core_bottom_accel_mps2;
  const double alpha = st.stored_fraction;
  const double alpha_d = st.stored_fraction_rate_ps;

  // Flow at the mouth and into each path (store, discard).
  const double outflow = sec.a * zd;
  const double outflow_d = sec.a * zdd;

  // Core rates (material leaves exactly at z = 0, so boundary terms cancel).
  const double core_m_d = -sec.a * zd;
  const Vec3 core_s_d(-sec.x * zd, -sec.y * zd, core.m_kg * zd);
  const Vec3 core_s_dd(-sec.x * zdd, -sec.y * zdd, core_m_d * zd + core.m_kg * zdd);

  // Paths: end points, material in transit, and the path momentum
  // Pi = sum_k d_k w_k (w_k = m_k / tau, or the inflow for tau = 0), which is both the rate of
  // the paths' static moment and what enters h.
  // Second moments and inertias are symmetric: their upper triangle (i <= j) is formed and
  // mirrored (MP-40). Sums that start from zero keep the explicit 0.0 + x so that signed
  // zeros come out as before.
  // The sums run in locals and each output is stored once (accumulated in `out`, every term
  // would be a load and a store). 3-vectors are a pair (x, y) and a scalar z; upper
  // triangles are three pairs (00|01, 02|11, 12|22) whose lane partners (d_i, d_j, d_j d_i,
  // the fixed part, the lander) rebuild_tables lays out in the same order (lanes_). Each
  // lane's operations and their order are those of the element-wise formulas (MP-41).
  const Pair e[3] = {{1.0, 0.0}, {0.0, 1.0}, {0.0, 1.0}};  // identity, upper triangle
  double sys_m = fixed_.m_kg + core.m_kg;
  Pair sys_s = load2(fixed_.s_kgm.data()) + Pair{core.s_kgm.x(), core.s_kgm.y()};
  double sys_s2 = fixed_.s_kgm.z() + core.s_kgm.z();
  Pair sys_p[3] = {
      load2(&lanes_.fixed_p[0]) + load2(&core_p[0]), load2(&lanes_.fixed_p[2]) + load2(&core_p[2]),
      load2(&lanes_.fixed_p[4]) + load2(&core_p[4])};
  // The core's dP/dt, upper triangle.
  Pair p_d[3] = {Pair{-sec.xx, -sec.xy} * zd, Pair{core.s_kgm.x(), -sec.yy} * zd,
                 Pair{core.s_kgm.y(), 2.0 * core.s_kgm.z()} * zd};
  Pair pi = {0.0, 0.0};
  double pi2 = 0.0;
  Pair pi_d = {0.0, 0.0};
  double pi_d2 = 0.0;
  double transit_m = 0.0;
  // One path (store, then discard): p its state, k its end point's lanes, in_k and in_d_k
  // its inflow and the inflow's rate.
  const auto add_path = [&](const PathState& p, const LaneTables::Path& k, const double in_k,
                            const double in_d_k) {
    const Pair d = load2(&k.d[0]);
    const double d2 = k.d[2];
    const auto di = [&](const int q) { return load2(&k.di[static_cast<std::size_t>(2 * q)]); };
    const auto dj = [&](const int q) { return load2(&k.dj[static_cast<std::size_t>(2 * q)]); };
    const auto dd = [&](const int q) { return load2(&k.dd[static_cast<std::size_t>(2 * q)]); };
    // Arrived mass: a point mass at d.
    const double ma = p.arrived_kg;
    sys_m += ma;
    sys_s += ma * d;
    sys_s2 += ma * d2;
    for (int q = 0; q < 3; ++q) sys_p[q] += dj(q) * (ma * di(q));
    if (tau > 0.0) {
      sys_m += p.transit_kg;
      const double u1 = p.transit_u1_kg;
      const double u2 = p.transit_u2_kg;
      sys_s += u1 * d;
      sys_s2 += u1 * d2;
      transit_m += p.transit_kg;
      const double w = p.transit_kg / tau;
      const double w_d = (in_k - p.arrival_kgps) / tau;
      pi += w * d;
      pi2 += w * d2;
      pi_d += w_d * d;
      pi_d2 += w_d * d2;
      // d/dt of the u^2 moment: -arrival + 2 u1 / tau; arrivals add d d^T.
      const double c = 2.0 * u1 / tau;
      for (int q = 0; q < 3; ++q) {
        sys_p[q] += u2 * dd(q);
        p_d[q] += c * dd(q);
      }
    } else {
      pi += in_k * d;
      pi2 += in_k * d2;
      pi_d += in_d_k * d;
      pi_d2 += in_d_k * d2;
      for (int q = 0; q < 3; ++q) p_d[q] += in_k * dd(q);
    }
  };
  add_path(st.store, lanes_.store, alpha * outflow, alpha_d * outflow + alpha * outflow_d);
  add_path(st.discard, lanes_.discard, (1.0 - alpha) * outflow,
           -alpha_d * outflow + (1.0 - alpha) * outflow_d);
  const Pair s_d = Pair{core_s_d.x(), core_s_d.y()} + pi;
  const double s_d2 = core_s_d.z() + pi2;
  const Pair s_dd = Pair{core_s_dd.x(), core_s_dd.y()} + pi_d;
  const double s_dd2 = core_s_dd.z() + pi_d2;

  const double mass = sys_m;
  const Pair dg = sys_s / mass;
  const double dg2 = sys_s2 / mass;
  const Pair dg_d = s_d / mass;
  const double dg_d2 = s_d2 / mass;
  const Pair dg_dd = s_dd / mass;
  const double dg_dd2 = s_dd2 / mass;
  // I_D = tr(P) 1 - P (+ lander), I_G = I_D - m (|d_G|^2 1 - d_G d_G^T) and their rates; the
  // identity is multiplied in (x * 0.0, not 0.0) so that signed zeros come out as before.
  const double tr_p = sys_p[0][0] + (sys_p[1][1] + sys_p[2][1]);  // trace()'s order
  const double tr_pd = p_d[0][0] + (p_d[1][1] + p_d[2][1]);
  const double dgsq = (dg[0] * dg[0] + dg[1] * dg[1]) + dg2 * dg2;
  const double two_dgdgd = 2.0 * ((dg[0] * dg_d[0] + dg[1] * dg_d[1]) + dg2 * dg_d2);
  // The lander's inertia is symmetric only to 1e-12 (validated): both of its elements.
  Moments& sys = out.about_D;
  const auto element_pair = [&](auto qc) {
    constexpr int q = decltype(qc)::value;
    constexpr auto k = static_cast<std::size_t>(2 * q);
    const Pair id_rock = tr_p * e[q] - sys_p[q];
    const Pair id_ij = id_rock + load2(&lanes_.lander_ij[k]);
    const Pair id_ji = id_rock + load2(&lanes_.lander_ji[k]);
    const Pair id_d = tr_pd * e[q] - p_d[q];
    const Pair gi = lanes_i<q>(dg, dg2);  // d_G(i), d_G(j) and their rates
    const Pair gj = lanes_j<q>(dg, dg2);
    const Pair gdi = lanes_i<q>(dg_d, dg_d2);
    const Pair gdj = lanes_j<q>(dg_d, dg_d2);
    const Pair shift = mass * (dgsq * e[q] - gj * gi);
    const Pair ig_d = id_d - mass * ((two_dgdgd * e[q] - gj * gdi) - gdj * gi);
    store_symmetric<q>(sys.p_kgm2.data(), sys_p[q]);
    store_two_sided<q>(out.inertia_D_kgm2.data(), id_ij, id_ji);
    store_symmetric<q>(out.inertia_D_rate_kgm2ps.data(), id_d);
    store_two_sided<q>(out.inertia_G_kgm2.data(), id_ij - shift, id_ji - shift);
    store_symmetric<q>(out.inertia_G_rate_kgm2ps.data(), ig_d);
  };
  element_pair(std::integral_constant<int, 0>{});
  element_pair(std::integral_constant<int, 1>{});
  element_pair(std::integral_constant<int, 2>{});
  sys.m_kg = mass;
  store2(sys.s_kgm.data(), sys_s);
  sys.s_kgm.z() = sys_s2;
  store2(out.barycenter_m.data(), dg);
  out.barycenter_m.z() = dg2;
  store2(out.barycenter_velocity_mps.data(), dg_d);
  out.barycenter_velocity_mps.z() = dg_d2;
  store2(out.barycenter_acceleration_mps2.data(), dg_dd);
  out.barycenter_acceleration_mps2.z() = dg_dd2;

  // Relative angular momentum about G of the moving mass (note section 3 / 3b).
  const Vec3 ez(0.0, 0.0, 1.0);
  const Vec3 dgv(dg[0], dg[1], dg2);
  const Vec3 dg_dv(dg_d[0], dg_d[1], dg_d2);
  const Vec3 piv(pi[0], pi[1], pi2);
  const Vec3 pi_dv(pi_d[0], pi_d[1], pi_d2);
  const Vec3 arm = core.s_kgm - core.m_kg * dgv;  // integral (rho - d_G) dm over the core
  const Vec3 arm_d = core_s_d - core_m_d * dgv - core.m_kg * dg_dv;
  const Vec3 h_core = arm.cross(zd * ez);
  const Vec3 h_core_d = arm_d.cross(zd * ez) + arm.cross(zdd * ez);
  const Vec3 h_tr = piv.cross(dgv);
  const Vec3 h_tr_d = pi_dv.cross(dgv) + piv.cross(dg_dv);

  out.mass_kg = mass;
  out.core_mass_kg = core.m_kg;
  out.transit_mass_kg = transit_m;
  out.stored_mass_kg = st.store.arrived_kg;
  out.discarded_mass_kg = st.discard.arrived_kg;
  out.bookkeeping_residual_kg =
      core0_.m_kg - (core.m_kg + transit_m + st.store.arrived_kg + st.discard.arrived_kg);
  out.outflow_kgps = outflow;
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
