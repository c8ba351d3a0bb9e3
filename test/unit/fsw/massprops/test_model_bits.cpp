// Model::evaluate's outputs, bit for bit, against a plain scalar transcription of the model's
// element-wise formulas (MP-41): every field, random and edge-case states, tau > 0 and tau = 0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "fsw/massprops/model.hpp"
#include "sim/profiles/reference_case.hpp"

namespace spinhold::massprops {
namespace {

// Every field of MassProperties is a double (no padding): the whole struct is compared at once.
constexpr int kFields = 7 + 3 * 3 + (1 + 3 + 9) + 4 * 9 + 4 * 3;
static_assert(sizeof(MassProperties) == kFields * sizeof(double), "MassProperties has padding");

using V3 = double[3];

void cross(const V3& a, const V3& b, V3& r) {  // Eigen's cross(): its products and order
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

// The model's formulas element by element, from the core's moments and the cross-section
// the model's tables give (core_moments_at, section_moments), in the order the model's
// design evaluates them: sums over store then discard, upper triangles mirrored.
MassProperties scalar_reference(const Model& model, const ExtractionState& st) {
  const Config& cfg = model.config();
  const double tau = cfg.transfer.transit_time_s;
  const double zlow = model.core_bottom_min_z_m();
  const int seg = st.mouth_segment >= 0 ? st.mouth_segment
                                        : model.segment_at(-(st.core_bottom_z_m - zlow));
  const Moments core = model.core_moments_at(st.core_bottom_z_m, seg);
  const AreaMoments& sec = model.section_moments(seg);
  const Moments& fixed = model.fixed_part();
  const Mat3& lander = model.lander_inertia_kgm2();
  const double zd = st.core_bottom_rate_mps;
  const double zdd = st.core_bottom_accel_mps2;
  const double alpha = st.stored_fraction;
  const double alpha_d = st.stored_fraction_rate_ps;
  const double outflow = sec.a * zd;
  const double outflow_d = sec.a * zdd;
  const double core_m_d = -sec.a * zd;
  const V3 core_s = {core.s_kgm(0), core.s_kgm(1), core.s_kgm(2)};
  const V3 core_s_d = {-sec.x * zd, -sec.y * zd, core.m_kg * zd};
  const V3 core_s_dd = {-sec.x * zdd, -sec.y * zdd, core_m_d * zd + core.m_kg * zdd};

  double sys_m = fixed.m_kg + core.m_kg;
  double sys_s[3];
  double sys_p[3][3] = {};
  double p_d[3][3] = {};
  for (int i = 0; i < 3; ++i) sys_s[i] = fixed.s_kgm(i) + core_s[i];
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) sys_p[i][j] = fixed.p_kgm2(i, j) + core.p_kgm2(i, j);
  }
  p_d[0][0] = -sec.xx * zd;
  p_d[0][1] = -sec.xy * zd;
  p_d[0][2] = core_s[0] * zd;
  p_d[1][1] = -sec.yy * zd;
  p_d[1][2] = core_s[1] * zd;
  p_d[2][2] = 2.0 * core_s[2] * zd;
  double s_d[3], s_dd[3];
  for (int i = 0; i < 3; ++i) {
    s_d[i] = core_s_d[i];
    s_dd[i] = core_s_dd[i];
  }
  double pi[3] = {0.0, 0.0, 0.0};
  double pi_d[3] = {0.0, 0.0, 0.0};
  double transit_m = 0.0;
  const auto add_path = [&](const PathState& p, const Vec3& dv, const double in_k,
                            const double in_d_k) {
    const double d[3] = {dv(0), dv(1), dv(2)};
    const double ma = p.arrived_kg;
    sys_m += ma;
    for (int i = 0; i < 3; ++i) sys_s[i] += ma * d[i];
    for (int i = 0; i < 3; ++i) {
      for (int j = i; j < 3; ++j) sys_p[i][j] += d[j] * (ma * d[i]);
    }
    if (tau > 0.0) {
      sys_m += p.transit_kg;
      for (int i = 0; i < 3; ++i) sys_s[i] += p.transit_u1_kg * d[i];
      transit_m += p.transit_kg;
      const double w = p.transit_kg / tau;
      const double w_d = (in_k - p.arrival_kgps) / tau;
      for (int i = 0; i < 3; ++i) {
        pi[i] += w * d[i];
        pi_d[i] += w_d * d[i];
      }
      const double c = 2.0 * p.transit_u1_kg / tau;
      for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
          sys_p[i][j] += p.transit_u2_kg * (d[j] * d[i]);
          p_d[i][j] += c * (d[j] * d[i]);
        }
      }
    } else {
      for (int i = 0; i < 3; ++i) {
        pi[i] += in_k * d[i];
        pi_d[i] += in_d_k * d[i];
      }
      for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) p_d[i][j] += in_k * (d[j] * d[i]);
      }
    }
  };
  add_path(st.store, cfg.transfer.store_m, alpha * outflow, alpha_d * outflow + alpha * outflow_d);
  add_path(st.discard, cfg.transfer.discard_m, (1.0 - alpha) * outflow,
           -alpha_d * outflow + (1.0 - alpha) * outflow_d);
  for (int i = 0; i < 3; ++i) {
    s_d[i] += pi[i];
    s_dd[i] += pi_d[i];
  }

  MassProperties out;
  const double mass = sys_m;
  double dg[3], dg_d[3];
  for (int i = 0; i < 3; ++i) {
    dg[i] = sys_s[i] / mass;
    dg_d[i] = s_d[i] / mass;
    out.barycenter_m(i) = dg[i];
    out.barycenter_velocity_mps(i) = dg_d[i];
    out.barycenter_acceleration_mps2(i) = s_dd[i] / mass;
    out.about_D.s_kgm(i) = sys_s[i];
  }
  out.about_D.m_kg = mass;
  const double tr_p = sys_p[0][0] + (sys_p[1][1] + sys_p[2][2]);
  const double tr_pd = p_d[0][0] + (p_d[1][1] + p_d[2][2]);
  const double dg2 = (dg[0] * dg[0] + dg[1] * dg[1]) + dg[2] * dg[2];
  const double two_dgdgd = 2.0 * ((dg[0] * dg_d[0] + dg[1] * dg_d[1]) + dg[2] * dg_d[2]);
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      const double e = i == j ? 1.0 : 0.0;
      const double id_rock = tr_p * e - sys_p[i][j];
      const double idd = tr_pd * e - p_d[i][j];
      const double shift = mass * (dg2 * e - dg[j] * dg[i]);
      const double igd = idd - mass * ((two_dgdgd * e - dg[j] * dg_d[i]) - dg_d[j] * dg[i]);
      out.about_D.p_kgm2(i, j) = out.about_D.p_kgm2(j, i) = sys_p[i][j];
      out.inertia_D_kgm2(i, j) = id_rock + lander(i, j);
      out.inertia_D_kgm2(j, i) = id_rock + lander(j, i);
      out.inertia_D_rate_kgm2ps(i, j) = out.inertia_D_rate_kgm2ps(j, i) = idd;
      out.inertia_G_kgm2(i, j) = (id_rock + lander(i, j)) - shift;
      out.inertia_G_kgm2(j, i) = (id_rock + lander(j, i)) - shift;
      out.inertia_G_rate_kgm2ps(i, j) = out.inertia_G_rate_kgm2ps(j, i) = igd;
    }
  }
  // h about G: arm = S_core - m_core d_G, h_core = arm x (zd e_z), h_transit = Pi x d_G.
  V3 arm, arm_d;
  for (int i = 0; i < 3; ++i) {
    arm[i] = core_s[i] - core.m_kg * dg[i];
    arm_d[i] = (core_s_d[i] - core_m_d * dg[i]) - core.m_kg * dg_d[i];
  }
  const V3 zd_ez = {zd * 0.0, zd * 0.0, zd * 1.0};
  const V3 zdd_ez = {zdd * 0.0, zdd * 0.0, zdd * 1.0};
  V3 h_core, a1, a2, h_tr, b1, b2;
  cross(arm, zd_ez, h_core);
  cross(arm_d, zd_ez, a1);
  cross(arm, zdd_ez, a2);
  cross(pi, dg, h_tr);
  cross(pi_d, dg, b1);
  cross(pi, dg_d, b2);
  for (int i = 0; i < 3; ++i) {
    out.h_core_Nms(i) = h_core[i];
    out.h_transit_Nms(i) = h_tr[i];
    out.h_rel_Nms(i) = h_core[i] + h_tr[i];
    out.h_rel_rate_Nm(i) = (a1[i] + a2[i]) + (b1[i] + b2[i]);
  }
  out.mass_kg = mass;
  out.core_mass_kg = core.m_kg;
  out.transit_mass_kg = transit_m;
  out.stored_mass_kg = st.store.arrived_kg;
  out.discarded_mass_kg = st.discard.arrived_kg;
  out.bookkeeping_residual_kg = model.initial_core_mass_kg() -
                                (core.m_kg + transit_m + st.store.arrived_kg + st.discard.arrived_kg);
  out.outflow_kgps = outflow;
  return out;
}

// Index of the first double whose bits differ, -1 if none.
int first_difference(const MassProperties& a, const MassProperties& b) {
  if (std::memcmp(&a, &b, sizeof a) == 0) return -1;
  double x[kFields], y[kFields];
  std::memcpy(x, &a, sizeof a);
  std::memcpy(y, &b, sizeof b);
  for (int k = 0; k < kFields; ++k) {
    if (std::memcmp(&x[k], &y[k], sizeof(double)) != 0) return k;
  }
  return kFields;
}

// A value for a state field: mostly random, sometimes 0, -0 or (for masses) a bound.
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

void check_model(const Model& model, const std::uint64_t seed, const int draws) {
  ASSERT_TRUE(model.initialised());
  std::mt19937_64 g(seed);
  const double zlow = model.core_bottom_min_z_m();
  int compared = 0;
  const auto check = [&](const ExtractionState& st) {
    MassProperties got;
    ASSERT_EQ(model.evaluate(st, got), Status::kOk);
    const MassProperties want = scalar_reference(model, st);
    const int k = first_difference(got, want);
    ASSERT_EQ(k, -1) << "double #" << k << " of MassProperties differs; z " << st.core_bottom_z_m
                     << " seg " << st.mouth_segment << " zd " << st.core_bottom_rate_mps
                     << " alpha " << st.stored_fraction;
    ++compared;
  };
  // The initial state as rebuild_tables evaluates it.
  ExtractionState s0{};
  s0.core_bottom_z_m = zlow;
  s0.mouth_segment = model.segment_count() - 1;
  EXPECT_EQ(first_difference(model.initial(), scalar_reference(model, s0)), -1);
  check(s0);
  for (int n = 0; n < draws; ++n) {
    ExtractionState st{};
    // Each segment in turn, the core bottom inside it, on its boundaries, or at the ends.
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
      st.core_bottom_rate_mps = n % 2 ? 0.0 : -0.0;
      st.core_bottom_accel_mps2 = -0.0;
      st.store = PathState{};
      st.discard = PathState{};
      st.discard.arrived_kg = -0.0;
    }
    check(st);
  }
  EXPECT_EQ(compared, draws + 1);
}

Config skewed_config(const double tau_s) {
  Config c = reference_config(1.5, -22.0, tau_s);
  // Off-diagonal lander inertia, asymmetric in its last bit, and negative zeros in the end
  // points: each lane of the model's pairs sees its own element.
  c.lander.inertia_about_center_kgm2(0, 1) = 5.0;
  c.lander.inertia_about_center_kgm2(1, 0) = std::nextafter(5.0, 6.0);
  c.lander.inertia_about_center_kgm2(1, 2) = -0.0;
  c.lander.inertia_about_center_kgm2(0, 2) = -7.0;
  c.lander.inertia_about_center_kgm2(2, 0) = -7.0;
  c.transfer.store_m = Vec3(-2.0, -0.0, 1.0);
  c.transfer.discard_m = Vec3(0.0, 1.5, -0.0);
  return c;
}

// MP-41: every output field of evaluate() equals, bit for bit (signed zeros included), the
// scalar element-wise evaluation of the model's formulas.
TEST(ModelBits, EveryFieldEqualsTheScalarFormulas) {
  for (const double tau : {30.0, 0.0}) {
    for (const double r : {1.5, 0.5}) {
      Model m;
      ASSERT_EQ(m.init(reference_config(r, -22.0, tau)).status, Status::kOk);
      check_model(m, 1000 + static_cast<std::uint64_t>(tau), 600);
    }
    Model m;
    ASSERT_EQ(m.init(skewed_config(tau)).status, Status::kOk);
    check_model(m, 7, 600);
    DensityScale s = unit_density_scale();
    s[0] = 1.25;
    s[1] = 0.8;
    ASSERT_EQ(m.set_density_scale(s), Status::kOk);
    check_model(m, 8, 600);
  }
}

}  // namespace
}  // namespace spinhold::massprops
