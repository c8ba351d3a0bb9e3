// Model::evaluate against an independent long-double transcription of docs/model.md §1–§3
// (MP-41): every output field, random and edge-case states, tau > 0 and tau = 0, an
// asymmetric lander inertia and a density correction. The core's moments are integrated
// here segment by segment from the cross-sections (not from the model's cumulative tables).
// Each value carries the magnitude its rounding scales with (the sum of the absolute values
// of the terms that formed it), so the tolerance is a small multiple of the unit roundoff of
// that magnitude, also where a result cancels to near zero.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "fsw/massprops/model.hpp"
#include "sim/profiles/reference_case.hpp"

namespace spinhold::massprops {
namespace {

// A long double value and the magnitude of the terms behind it.
struct R {
  long double v{0.0L};
  long double a{0.0L};
};
R in(const double d) {
  const auto v = static_cast<long double>(d);
  return {v, std::fabs(v)};
}
R operator+(const R x, const R y) { return {x.v + y.v, x.a + y.a}; }
R operator-(const R x, const R y) { return {x.v - y.v, x.a + y.a}; }
R operator-(const R x) { return {-x.v, x.a}; }
R operator*(const R x, const R y) { return {x.v * y.v, x.a * y.a}; }
R operator/(const R x, const R y) { return {x.v / y.v, x.a / std::fabs(y.v)}; }

using V = std::array<R, 3>;
using M = std::array<V, 3>;

V vec_in(const Vec3& d) { return {in(d(0)), in(d(1)), in(d(2))}; }
M mat_in(const Mat3& d) {
  M m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = in(d(i, j));
  return m;
}
V operator+(const V& x, const V& y) { return {x[0] + y[0], x[1] + y[1], x[2] + y[2]}; }
V operator-(const V& x, const V& y) { return {x[0] - y[0], x[1] - y[1], x[2] - y[2]}; }
V operator*(const R k, const V& x) { return {k * x[0], k * x[1], k * x[2]}; }
R dot(const V& x, const V& y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }
V cross(const V& x, const V& y) {
  return {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
}
M outer(const V& x, const V& y) {
  M m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = x[i] * y[j];
  return m;
}
M operator+(const M& x, const M& y) {
  M m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = x[i][j] + y[i][j];
  return m;
}
M operator*(const R k, const M& x) {
  M m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = k * x[i][j];
  return m;
}
M scalar_minus(const R s, const M& x) {  // s 1 - x
  M m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = i == j ? s - x[i][j] : -x[i][j];
  return m;
}
M operator-(const M& x, const M& y) { return x + R{-1.0L, 1.0L} * y; }
R trace(const M& x) { return x[0][0] + x[1][1] + x[2][2]; }

struct Want {  // MassProperties in long double
  R mass, core_mass, transit_mass, stored, discarded, residual, outflow;
  V dg, dg_d, dg_dd, s;
  M p, id, id_d, ig, ig_d;
  V h, h_d, h_core, h_tr;
};

Want transcribe(const Model& model, const ExtractionState& st) {
  const Config& cfg = model.config();
  const double tau = cfg.transfer.transit_time_s;
  const R lift = in(st.core_bottom_z_m) - in(model.core_bottom_min_z_m());
  const R zeta_top = -lift;
  const int seg = st.mouth_segment >= 0 ? st.mouth_segment
                                        : model.segment_at(static_cast<double>(zeta_top.v));
  // §2, depth tables: the integrals of lambda zeta^k, mu zeta^k and j from zeta_low to zeta_top.
  R m0, m1, m2, x0, x1, y0, y1, jxx, jyy, jxy;
  for (int k = 0; k <= seg; ++k) {
    const AreaMoments& s = model.section_moments(k);
    const R lo = in(model.zeta_boundary_m(k));
    const R hi = k == seg ? zeta_top : in(model.zeta_boundary_m(k + 1));
    const R d0 = hi - lo;
    const R d1 = R{0.5L, 0.5L} * (hi * hi - lo * lo);
    const R d2 = (hi * hi * hi - lo * lo * lo) / R{3.0L, 3.0L};
    m0 = m0 + in(s.a) * d0;
    m1 = m1 + in(s.a) * d1;
    m2 = m2 + in(s.a) * d2;
    x0 = x0 + in(s.x) * d0;
    x1 = x1 + in(s.x) * d1;
    y0 = y0 + in(s.y) * d0;
    y1 = y1 + in(s.y) * d1;
    jxx = jxx + in(s.xx) * d0;
    jyy = jyy + in(s.yy) * d0;
    jxy = jxy + in(s.xy) * d0;
  }
  const R two{2.0L, 2.0L};
  const R one{1.0L, 1.0L};
  // The lifted core: M_c = m0, S_c = (X0, Y0, m1 + s m0), P_c.
  const R core_m = m0;
  const V core_s = {x0, y0, m1 + lift * m0};
  const M core_p = {V{jxx, jxy, x1 + lift * x0}, V{jxy, jyy, y1 + lift * y0},
                    V{x1 + lift * x0, y1 + lift * y0, m2 + two * lift * m1 + lift * lift * m0}};
  // §2, rates (lambda, mu, j at the mouth).
  const AreaMoments& sec = model.section_moments(seg);
  const R zd = in(st.core_bottom_rate_mps), zdd = in(st.core_bottom_accel_mps2);
  const R lam = in(sec.a), mux = in(sec.x), muy = in(sec.y);
  const R core_m_d = -lam * zd;
  const V core_s_d = {-mux * zd, -muy * zd, core_m * zd};
  const V core_s_dd = {-mux * zdd, -muy * zdd, core_m_d * zd + core_m * zdd};
  const M core_p_d = zd * M{V{-in(sec.xx), -in(sec.xy), core_s[0]},
                            V{-in(sec.xy), -in(sec.yy), core_s[1]},
                            V{core_s[0], core_s[1], two * core_s[2]}};
  // Mouth flow and its split.
  const R alpha = in(st.stored_fraction), alpha_d = in(st.stored_fraction_rate_ps);
  const R outflow = lam * zd, outflow_d = lam * zdd;
  const std::array<R, 2> flow{alpha * outflow, (one - alpha) * outflow};
  const std::array<R, 2> flow_d{alpha_d * outflow + alpha * outflow_d,
                                -alpha_d * outflow + (one - alpha) * outflow_d};
  // §1: the system's moments about D, §3: the paths.
  const Moments& fixed = model.fixed_part();
  R mass = in(fixed.m_kg) + core_m;
  V s = vec_in(fixed.s_kgm) + core_s;
  M p = mat_in(fixed.p_kgm2) + core_p;
  M p_d = core_p_d;
  V pi{}, pi_d{};
  R transit{};
  const std::array<const PathState*, 2> paths{&st.store, &st.discard};
  const std::array<Vec3, 2> ends{cfg.transfer.store_m, cfg.transfer.discard_m};
  for (std::size_t k = 0; k < 2; ++k) {
    const PathState& ps = *paths[k];
    const V d = vec_in(ends[k]);
    const M dd = outer(d, d);
    const R ma = in(ps.arrived_kg);
    mass = mass + ma;
    s = s + ma * d;
    p = p + ma * dd;
    if (tau > 0.0) {
      const R t = in(tau);
      mass = mass + in(ps.transit_kg);
      s = s + in(ps.transit_u1_kg) * d;
      p = p + in(ps.transit_u2_kg) * dd;
      transit = transit + in(ps.transit_kg);
      pi = pi + (in(ps.transit_kg) / t) * d;
      pi_d = pi_d + ((flow[k] - in(ps.arrival_kgps)) / t) * d;
      p_d = p_d + (two * in(ps.transit_u1_kg) / t) * dd;
    } else {
      pi = pi + flow[k] * d;
      pi_d = pi_d + flow_d[k] * d;
      p_d = p_d + flow[k] * dd;
    }
  }
  Want w;
  w.mass = mass;
  w.core_mass = core_m;
  w.transit_mass = transit;
  w.stored = in(st.store.arrived_kg);
  w.discarded = in(st.discard.arrived_kg);
  w.residual = in(model.initial_core_mass_kg()) - (core_m + transit + w.stored + w.discarded);
  w.outflow = outflow;
  w.s = s;
  w.p = p;
  const R inv_m = one / mass;
  w.dg = inv_m * s;
  w.dg_d = inv_m * (core_s_d + pi);
  w.dg_dd = inv_m * (core_s_dd + pi_d);
  w.id = scalar_minus(trace(p), p) + mat_in(model.lander_inertia_kgm2());
  w.id_d = scalar_minus(trace(p_d), p_d);
  w.ig = w.id - mass * scalar_minus(dot(w.dg, w.dg), outer(w.dg, w.dg));
  w.ig_d = w.id_d - mass * scalar_minus(two * dot(w.dg, w.dg_d),
                                        outer(w.dg_d, w.dg) + outer(w.dg, w.dg_d));
  // §3: h = (S_c - M_c d_G) x z' e_z + Pi x d_G and its rate.
  const V ez{R{}, R{}, one};
  const V arm = core_s - core_m * w.dg;
  const V arm_d = core_s_d - core_m_d * w.dg - core_m * w.dg_d;
  w.h_core = cross(arm, zd * ez);
  w.h_tr = cross(pi, w.dg);
  w.h = w.h_core + w.h_tr;
  w.h_d = cross(arm_d, zd * ez) + cross(arm, zdd * ez) + cross(pi_d, w.dg) + cross(pi, w.dg_d);
  return w;
}

// Largest |got - want| over the magnitude its rounding scales with, in units of the double
// unit roundoff; +inf where a value that must be exactly zero is not.
struct Worst {
  double ratio{0.0};
  const char* field{""};
  void note(const double got, const R& want, const char* name) {
    const long double err = std::fabs(static_cast<long double>(got) - want.v);
    const long double unit = want.a * 0x1.0p-53L;
    const double r = err == 0.0L ? 0.0 : unit > 0.0L ? static_cast<double>(err / unit) : HUGE_VAL;
    if (r > ratio) {
      ratio = r;
      field = name;
    }
  }
  void note(const Vec3& got, const V& want, const char* name) {
    for (std::size_t i = 0; i < 3; ++i) note(got(static_cast<Eigen::Index>(i)), want[i], name);
  }
  void note(const Mat3& got, const M& want, const char* name) {
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j) note(got(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)), want[i][j], name);
  }
};

void compare(const MassProperties& got, const Want& w, Worst& worst) {
  worst.note(got.mass_kg, w.mass, "mass");
  worst.note(got.core_mass_kg, w.core_mass, "core mass");
  worst.note(got.transit_mass_kg, w.transit_mass, "transit mass");
  worst.note(got.stored_mass_kg, w.stored, "stored mass");
  worst.note(got.discarded_mass_kg, w.discarded, "discarded mass");
  worst.note(got.bookkeeping_residual_kg, w.residual, "bookkeeping residual");
  worst.note(got.outflow_kgps, w.outflow, "outflow");
  worst.note(got.barycenter_m, w.dg, "d_G");
  worst.note(got.barycenter_velocity_mps, w.dg_d, "d_G rate");
  worst.note(got.barycenter_acceleration_mps2, w.dg_dd, "d_G acceleration");
  worst.note(got.about_D.m_kg, w.mass, "m about D");
  worst.note(got.about_D.s_kgm, w.s, "S about D");
  worst.note(got.about_D.p_kgm2, w.p, "P about D");
  worst.note(got.inertia_D_kgm2, w.id, "I_D");
  worst.note(got.inertia_D_rate_kgm2ps, w.id_d, "I_D rate");
  worst.note(got.inertia_G_kgm2, w.ig, "I_G");
  worst.note(got.inertia_G_rate_kgm2ps, w.ig_d, "I_G rate");
  worst.note(got.h_rel_Nms, w.h, "h");
  worst.note(got.h_rel_rate_Nm, w.h_d, "h rate");
  worst.note(got.h_core_Nms, w.h_core, "h core");
  worst.note(got.h_transit_Nms, w.h_tr, "h transit");
}

// A value for a state field: mostly random, sometimes 0 or -0.
double draw(std::mt19937_64& g, const double lo, const double hi) {
  const auto pick = std::uniform_int_distribution<int>(0, 9)(g);
  if (pick == 0) return 0.0;
  if (pick == 1) return -0.0;
  return std::uniform_real_distribution<double>(lo, hi)(g);
}

PathState draw_path(std::mt19937_64& g) {
  PathState p;
  p.arrived_kg = draw(g, 0.0, 5e5);
  p.transit_kg = draw(g, 0.0, 2e4);
  p.transit_u1_kg = draw(g, 0.0, 1e4);
  p.transit_u2_kg = draw(g, 0.0, 7e3);
  p.arrival_kgps = draw(g, 0.0, 800.0);
  p.arrival_rate_kgps2 = draw(g, -5.0, 5.0);
  return p;
}

// Random and edge-case states: each segment in turn, the core bottom inside it, on its
// boundaries or at the ends, the mouth segment given or found, zero rates, empty paths.
double check_model(const Model& model, const std::uint64_t seed, const int draws,
                   const bool symmetric_lander) {
  std::mt19937_64 g(seed);
  const double zlow = model.core_bottom_min_z_m();
  Worst worst;
  const auto check = [&](const ExtractionState& st) {
    MassProperties got;
    EXPECT_EQ(model.evaluate(st, got), Status::kOk);
    compare(got, transcribe(model, st), worst);
    // MP-40: exactly symmetric (I_D and I_G when the lander's own inertia is).
    EXPECT_EQ(got.about_D.p_kgm2, got.about_D.p_kgm2.transpose());
    EXPECT_EQ(got.inertia_D_rate_kgm2ps, got.inertia_D_rate_kgm2ps.transpose());
    EXPECT_EQ(got.inertia_G_rate_kgm2ps, got.inertia_G_rate_kgm2ps.transpose());
    if (symmetric_lander) {
      EXPECT_EQ(got.inertia_D_kgm2, got.inertia_D_kgm2.transpose());
      EXPECT_EQ(got.inertia_G_kgm2, got.inertia_G_kgm2.transpose());
    }
  };
  ExtractionState s0{};  // the initial state, as Model::initial() is formed
  s0.core_bottom_z_m = zlow;
  s0.mouth_segment = model.segment_count() - 1;
  compare(model.initial(), transcribe(model, s0), worst);
  check(s0);
  for (int n = 0; n < draws; ++n) {
    ExtractionState st{};
    const int seg = n % model.segment_count();
    const double za = zlow - model.zeta_boundary_m(seg + 1);  // core bottom for zeta_top = b
    const double zb = zlow - model.zeta_boundary_m(seg);
    switch (std::uniform_int_distribution<int>(0, 5)(g)) {
      case 0: st.core_bottom_z_m = za; break;
      case 1: st.core_bottom_z_m = zb; break;
      case 2: st.core_bottom_z_m = n % 2 ? zlow : -0.0; break;
      default: st.core_bottom_z_m = std::uniform_real_distribution<double>(za, zb)(g); break;
    }
    if (st.core_bottom_z_m > 0.0) st.core_bottom_z_m = 0.0;
    st.mouth_segment = (n / 3) % 2 ? seg : -1;
    st.core_bottom_rate_mps = draw(g, 0.0, 0.05);
    st.core_bottom_accel_mps2 = draw(g, -1e-3, 1e-3);
    st.stored_fraction = n % 7 == 0 ? 1.0 : draw(g, 0.0, 1.0);
    st.stored_fraction_rate_ps = draw(g, -0.01, 0.01);
    st.store = draw_path(g);
    st.discard = draw_path(g);
    if (n % 11 == 0) {  // at rest: zero rates, empty paths
      st.core_bottom_rate_mps = 0.0;
      st.core_bottom_accel_mps2 = -0.0;
      st.store = PathState{};
      st.discard = PathState{};
    }
    check(st);
  }
  EXPECT_LE(worst.ratio, 16.0) << "worst field: " << worst.field;
  return worst.ratio;
}

Config skewed_config(const double tau_s) {
  Config c = reference_config(1.5, -22.0, tau_s);
  // Off-diagonal lander inertia, asymmetric in its last bit, and zeros in the end points.
  c.lander.inertia_about_center_kgm2(0, 1) = 5.0;
  c.lander.inertia_about_center_kgm2(1, 0) = std::nextafter(5.0, 6.0);
  c.lander.inertia_about_center_kgm2(0, 2) = -7.0;
  c.lander.inertia_about_center_kgm2(2, 0) = -7.0;
  c.transfer.store_m = Vec3(-2.0, -0.0, 1.0);
  c.transfer.discard_m = Vec3(0.0, 1.5, -0.0);
  return c;
}

// MP-41: every output field within 16 unit roundoffs of the magnitude of its terms.
TEST(ModelLongDouble, EveryFieldMatchesTheTranscribedEquations) {
  double worst = 0.0;
  for (const double tau : {30.0, 0.0}) {
    for (const double r : {1.5, 0.5}) {
      Model m;
      ASSERT_EQ(m.init(reference_config(r, -22.0, tau)).status, Status::kOk);
      worst = std::fmax(worst, check_model(m, 1000 + static_cast<std::uint64_t>(tau), 600, true));
    }
    Model m;
    ASSERT_EQ(m.init(skewed_config(tau)).status, Status::kOk);
    worst = std::fmax(worst, check_model(m, 7, 600, false));
    DensityScale s = unit_density_scale();
    s[0] = 1.25;
    s[1] = 0.8;
    ASSERT_EQ(m.set_density_scale(s), Status::kOk);
    worst = std::fmax(worst, check_model(m, 8, 600, false));
  }
  std::printf("VALIDATION model_vs_long_double worst %.1f unit roundoffs of the terms' magnitude\n",
              worst);
}

}  // namespace
}  // namespace spinhold::massprops
