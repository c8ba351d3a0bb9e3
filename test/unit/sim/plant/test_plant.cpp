// Truth plant: conservation, energy identity, convergence, breakpoints, feed-forward tracking.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sim/profiles/reference_case.hpp"
#include "sim/plant/plant.hpp"

namespace spinhold::plant {
namespace {

using massprops::MassProperties;
using massprops::Model;
using massprops::Profiles;
using massprops::Side;

struct Case {
  Model model;
  Profiles profiles;
  Case(const double radius, const double bottom, const double tau, const double t_end,
       const bool from_rest) {
    EXPECT_TRUE(model.init(massprops::reference_config(radius, bottom, tau)).ok());
    EXPECT_TRUE(profiles.init(model, massprops::reference_profile(t_end, from_rest)).ok());
  }
  Plant plant(const Variant v, const Vec3& w0, const double max_step = 1.0,
              const Midpoint midpoint = Midpoint::kExact, const double t0 = 0.0) const {
    PlantOptions o;
    o.variant = v;
    o.max_step_s = max_step;
    o.midpoint = midpoint;
    o.breakpoints = profile_breakpoints(profiles);
    return Plant(o, profile_source(model, profiles), t0, w0);
  }
};

Vec3 principal_spin(const Model& m) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(m.initial().inertia_G_kgm2);
  Vec3 e = es.eigenvectors().col(2);
  if (e.dot(massprops::thesis_spin_radps()) < 0.0) e = -e;
  return massprops::thesis_spin_radps().norm() * e;
}

// PL-01: torque-free, the inertial angular momentum R(q) H is conserved to <= 1e-12 relative
// over 24 h in all three variants (extraction included, nutating thesis spin, both transit
// models).
TEST(Plant, TorqueFreeConservesInertialMomentumOver24h) {
  for (const double tau : {30.0, 0.0}) {
    const Case c(1.5, -22.0, tau, 1200.0, tau > 0.0);
    for (const Variant v : {Variant::kFull, Variant::kQuasiStatic, Variant::kThesis}) {
      Plant p = c.plant(v, massprops::thesis_spin_radps());
      const Vec3 h0 = p.h_inertial_Nms();
      double worst = 0.0;
      for (int k = 0; k < 24 * 60; ++k) {
        p.step(60.0, Vec3::Zero());
        worst = std::fmax(worst, (p.h_inertial_Nms() - h0).norm() / h0.norm());
      }
      EXPECT_NEAR(p.t_s(), 86400.0, 1e-9);
      EXPECT_LT(worst, 1e-12) << variant_name(v) << " tau=" << tau;
      std::printf("VALIDATION plant_conservation variant=%s tau=%g worst_rel=%.2e\n",
                  variant_name(v), tau, worst);
    }
  }
}

// PL-02: quasi-static energy identity dT/dt = -1/2 w^T dI/dt w: the change of kinetic energy
// over the extraction equals the integral of the right-hand side (composite Simpson on each
// smooth piece between breakpoints).
TEST(Plant, QuasiStaticEnergyIdentity) {
  for (const double tau : {30.0, 0.0}) {
    const Case c(1.5, -22.0, tau, 1200.0, true);
    Plant p = c.plant(Variant::kQuasiStatic, massprops::thesis_spin_radps());
    const auto src = profile_source(c.model, c.profiles);
    const auto integrand = [&](const double t, const Side side, const Vec3& h) {
      const MassProperties mp = src(t, side);
      const Vec3 w = mp.inertia_G_kgm2.ldlt().solve(h);
      return -0.5 * w.dot(mp.inertia_G_rate_kgm2ps * w);
    };
    const double e0 = p.kinetic_energy_J();
    double integral = 0.0;
    std::vector<double> cuts = profile_breakpoints(c.profiles);
    cuts.push_back(1500.0);
    double t0 = 0.0;
    for (const double b : cuts) {
      if (!(b > t0)) continue;
      const int n = 2 * static_cast<int>(std::ceil((b - t0) / 0.5 / 2.0));  // even
      const double h = (b - t0) / n;
      double sum = integrand(t0, Side::kAfter, p.h_body_Nms());
      for (int i = 1; i <= n; ++i) {
        p.step(h, Vec3::Zero());
        const double f = integrand(p.t_s(), i == n ? Side::kBefore : Side::kAfter, p.h_body_Nms());
        sum += (i == n ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0)) * f;
      }
      integral += sum * h / 3.0;
      t0 = b;
    }
    const double de = p.kinetic_energy_J() - e0;
    EXPECT_LT(std::fabs(de - integral), 1e-9 * e0) << "tau=" << tau;
    EXPECT_GT(std::fabs(de), 0.05 * e0);  // the identity is not trivially 0 = 0
    std::printf("VALIDATION qs_energy tau=%g dT=%.6e J integral=%.6e J rel_to_T0=%.2e\n", tau,
                de, integral, std::fabs(de - integral) / e0);
  }
}

// PL-03: RK4 step halving over the extraction: fourth-order convergence and >= 6 digits of
// agreement between 4 s, 2 s and 1 s sub-steps (FULL, 2-minute extraction, thesis spin).
TEST(Plant, Rk4StepHalvingConverges) {
  const Case c(1.5, -22.0, 30.0, 120.0, false);
  Vec3 w[3];
  const double steps[3] = {0.4, 0.2, 0.1};
  for (int i = 0; i < 3; ++i) {
    Plant p = c.plant(Variant::kFull, massprops::thesis_spin_radps(), steps[i]);
    p.step(600.0, Vec3::Zero());
    w[i] = p.omega_radps();
  }
  const double e1 = (w[0] - w[1]).norm();
  const double e2 = (w[1] - w[2]).norm();
  const double order = std::log2(e1 / e2);
  std::printf("VALIDATION rk4_halving diff(0.4,0.2)=%.2e diff(0.2,0.1)=%.2e order=%.2f\n",
              e1 / w[2].norm(), e2 / w[2].norm(), order);
  EXPECT_GT(order, 3.5);
  EXPECT_LT(order, 4.5);
  EXPECT_LT(e1 / w[2].norm(), 1e-6);
}

// PL-11: the Hermite middle keeps RK4 fourth order (the step halving of PL-03).
TEST(Plant, HermiteMidpointKeepsFourthOrder) {
  const Case c(1.5, -22.0, 30.0, 120.0, false);
  Vec3 w[3];
  const double steps[3] = {0.4, 0.2, 0.1};
  for (int i = 0; i < 3; ++i) {
    Plant p = c.plant(Variant::kFull, massprops::thesis_spin_radps(), steps[i], Midpoint::kHermite);
    p.step(600.0, Vec3::Zero());
    w[i] = p.omega_radps();
  }
  const double e1 = (w[0] - w[1]).norm();
  const double e2 = (w[1] - w[2]).norm();
  const double order = std::log2(e1 / e2);
  std::printf("VALIDATION rk4_halving_hermite diff(0.4,0.2)=%.2e diff(0.2,0.1)=%.2e order=%.2f\n",
              e1 / w[2].norm(), e2 / w[2].norm(), order);
  EXPECT_GT(order, 3.5);
  EXPECT_LT(order, 4.5);
  EXPECT_LT(e1 / w[2].norm(), 1e-6);
}

// PL-11: along the reference extraction (0.1 s sub-steps, the simulator's, from 15 s before
// the start to 300 s after the end, through every breakpoint) the Hermite middle and the
// exact one give the same rate to <= 1e-12 of |omega0| and the same attitude to <= 1e-12 rad,
// in all three variants and with instantaneous transfer (jumps of h at the interfaces). A
// linear middle (without the rate terms) is off by 3e-10 here, and second order.
TEST(Plant, HermiteMidpointAgreesWithExactAlongTheReferenceExtraction) {
  struct Run {
    double tau;
    Variant v;
  };
  for (const Run r : {Run{30.0, Variant::kFull}, Run{30.0, Variant::kQuasiStatic},
                      Run{30.0, Variant::kThesis}, Run{0.0, Variant::kFull}}) {
    const Case c(1.5, -22.0, r.tau, 1200.0, true);
    const Vec3 w0 = principal_spin(c.model);
    Plant exact = c.plant(r.v, w0, 0.1, Midpoint::kExact, -15.0);
    Plant hermite = c.plant(r.v, w0, 0.1, Midpoint::kHermite, -15.0);
    double worst_rate = 0.0;
    double worst_angle = 0.0;
    while (exact.t_s() < 1500.0 - 1e-6) {
      exact.step(1.0, Vec3::Zero());
      hermite.step(1.0, Vec3::Zero());
      ASSERT_EQ(exact.t_s(), hermite.t_s());
      worst_rate = std::fmax(worst_rate, (hermite.omega_radps() - exact.omega_radps()).norm() /
                                             w0.norm());
      worst_angle =
          std::fmax(worst_angle, exact.attitude().angularDistance(hermite.attitude()));
    }
    std::printf("VALIDATION hermite_vs_exact variant=%s tau=%g worst_rate_rel=%.2e "
                "worst_attitude_rad=%.2e\n",
                variant_name(r.v), r.tau, worst_rate, worst_angle);
    EXPECT_LT(worst_rate, 1e-12) << variant_name(r.v) << " tau=" << r.tau;
    EXPECT_LT(worst_angle, 1e-12) << variant_name(r.v) << " tau=" << r.tau;
    EXPECT_GT(worst_rate, 0.0);  // two different routes, not the same one twice
  }
}

// PL-12: the cofactor inverse that the plant's solves use agrees with Eigen's pivoted LDLT
// (an independent route): to <= 2e-15 relative on the reference run's I_G and I_D, and to
// <= 1e-15 * condition number on random SPD matrices of condition number up to 1e4 (both
// routes round: this bounds their sum). Matrices that are not positive definite are refused.
TEST(Plant, SymmetricInverseAgreesWithLdlt) {
  const Case c(1.5, -22.0, 30.0, 1200.0, true);
  const auto src = profile_source(c.model, c.profiles);
  const Vec3 b(0.3, -1.1, 0.7);
  auto rel_error = [&b](const Mat3& a) {
    Mat3 inv;
    EXPECT_TRUE(symmetric_inverse(a, inv));
    const Vec3 want = a.ldlt().solve(b);
    return (inv * b - want).norm() / want.norm();
  };
  double worst_ref = 0.0;
  for (int k = 0; k <= 123; ++k) {
    const MassProperties mp = src(10.0 * k, Side::kAfter);
    worst_ref = std::fmax(worst_ref, rel_error(mp.inertia_G_kgm2));
    worst_ref = std::fmax(worst_ref, rel_error(mp.inertia_D_kgm2));
  }
  double worst_scaled = 0.0;
  std::srand(7);
  auto uniform = [] { return static_cast<double>(std::rand()) / RAND_MAX; };
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::Vector4d(
        uniform() - 0.5, uniform() - 0.5, uniform() - 0.5, uniform() - 0.5)).normalized();
    const double cond = std::pow(10.0, 4.0 * uniform());
    const Vec3 eig(1.0, 1.0 + (cond - 1.0) * uniform(), cond);
    const Mat3 r = q.toRotationMatrix();
    Mat3 a = 3e8 * r * eig.asDiagonal() * r.transpose();
    a = 0.5 * (a + a.transpose()).eval();
    worst_scaled = std::fmax(worst_scaled, rel_error(a) / cond);
  }
  std::printf("VALIDATION symmetric_inverse reference_worst_rel=%.2e random_worst_rel/cond=%.2e\n",
              worst_ref, worst_scaled);
  EXPECT_LT(worst_ref, 2e-15);
  EXPECT_LT(worst_scaled, 1e-15);
  Mat3 inv = Mat3::Identity();
  EXPECT_FALSE(symmetric_inverse(Vec3(1.0, -1.0, -1.0).asDiagonal(), inv));  // det > 0
  EXPECT_FALSE(symmetric_inverse(Vec3(1.0, 1.0, 0.0).asDiagonal(), inv));
  EXPECT_FALSE(symmetric_inverse(Vec3(1.0, std::nan(""), 1.0).asDiagonal(), inv));
  EXPECT_EQ(inv, Mat3::Identity());
  MassProperties bad = c.model.initial();
  bad.inertia_G_kgm2(2, 2) = -1.0;
  EXPECT_THROW(Plant(PlantOptions{}, constant_source(bad), 0.0, Vec3::Zero()), std::runtime_error);
}

// PL-04: a step across a breakpoint lands on it: one long step equals two steps split there.
TEST(Plant, StepsExactlyOntoBreakpoints) {
  const Case c(1.5, -22.0, 0.0, 1200.0, true);
  const double tb = c.profiles.interface_time_s(0);
  Plant a = c.plant(Variant::kFull, massprops::thesis_spin_radps(), 1000.0);
  Plant b = c.plant(Variant::kFull, massprops::thesis_spin_radps(), 1000.0);
  a.step(1000.0, Vec3::Zero());
  b.step(tb, Vec3::Zero());
  b.step(1000.0 - tb, Vec3::Zero());
  EXPECT_NEAR((a.h_body_Nms() - b.h_body_Nms()).norm(), 0.0, 1e-12 * a.h_body_Nms().norm());
}

// PL-04: step ends within 1e-9 relative of a breakpoint snap onto it, whatever the order of
// the list and with duplicates; breakpoints inside a step cut it (then RK4 is exact for a
// constant-rate spin about a principal axis, so only the times are checked).
TEST(Plant, StepEndsSnapOntoNearbyBreakpoints) {
  const Case c(1.5, -22.0, 30.0, 1200.0, true);
  PlantOptions o;
  o.breakpoints = {5.0, 3.0 + 2e-9, 5.0, 7.0 + 4e-9, 0.5};
  o.max_step_s = 10.0;
  int source_calls = 0;
  const MassProperties mp0 = c.model.initial();
  Plant p(o,
          [&](double, Side) {
            ++source_calls;
            return mp0;
          },
          0.0, Vec3::Zero());
  const double want[] = {1.0, 2.0, 3.0 + 2e-9, 4.0 + 2e-9, 5.0, 6.0, 7.0 + 4e-9};
  for (const double t : want) {
    p.step(1.0, Vec3::Zero());
    EXPECT_EQ(p.t_s(), t);
  }
  // Calls: 1 at the start; per sub-step the middle and the end, and the limit from after at
  // each breakpoint landed on (0.5 cuts the first step in two; 3, 5, 7 are step ends).
  EXPECT_EQ(source_calls, 1 + 2 * 8 + 4);
}

// PL-05: bad arguments are rejected.
TEST(Plant, RejectsBadArguments) {
  const Case c(1.5, -22.0, 30.0, 1200.0, true);
  EXPECT_THROW(c.plant(Variant::kFull, massprops::thesis_spin_radps(), 0.0), std::invalid_argument);
  Plant p = c.plant(Variant::kFull, massprops::thesis_spin_radps());
  EXPECT_THROW(p.step(0.0, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(p.step(-1.0, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(p.step(1.0, Vec3(std::nan(""), 0, 0)), std::invalid_argument);
}

// PL-06: with the exact feed-forward of the note (section 6), FULL follows the reference
// principal-axis spin (omega_r constant) to ~1e-8 relative through the whole extraction
// (30 s transit: h continuous, no impulse needed).
TEST(Plant, ExactFeedForwardTracksReference) {
  const Case c(1.5, -22.0, 30.0, 1200.0, true);
  const Vec3 wr = principal_spin(c.model);
  Plant p = c.plant(Variant::kFull, wr);
  // The torque is evaluated at each RK stage from the model at that stage (one-sided at the
  // breakpoints, where dI/dt and dh/dt jump).
  const TorqueFn ff = [&](const Stage& s) {
    const MassProperties& mp = s.mass_properties;
    return Vec3(mp.inertia_G_rate_kgm2ps * wr + mp.h_rel_rate_Nm +
                wr.cross(mp.inertia_G_kgm2 * wr + mp.h_rel_Nms));
  };
  double worst = 0.0;
  for (int k = 0; k < 1500; ++k) {
    p.step_with(1.0, ff);
    worst = std::fmax(worst, (p.omega_radps() - wr).norm() / wr.norm());
  }
  std::printf("VALIDATION feedforward_tracking worst_rel=%.2e\n", worst);
  EXPECT_LT(worst, 1e-8);
}


// PL-10: with instantaneous transfer (tau = 0) h jumps at the density interface; the exact
// feed-forward then needs the impulse dh there. With it FULL still holds the principal spin to
// ~1e-8; without it the spin is off by about |dh| / |H| for the rest of the run.
TEST(Plant, TeleportNeedsTheInterfaceImpulse) {
  const Case c(1.5, -22.0, 0.0, 1200.0, true);
  const Vec3 wr = principal_spin(c.model);
  const auto src = profile_source(c.model, c.profiles);
  const TorqueFn ff = [&](const Stage& s) {
    const MassProperties& mp = s.mass_properties;
    return Vec3(mp.inertia_G_rate_kgm2ps * wr + mp.h_rel_rate_Nm +
                wr.cross(mp.inertia_G_kgm2 * wr + mp.h_rel_Nms));
  };
  const double ti = c.profiles.interface_time_s(0);
  double worst[2] = {0.0, 0.0};
  for (int with_impulse = 0; with_impulse < 2; ++with_impulse) {
    Plant p = c.plant(Variant::kFull, wr);
    p.step_with(ti, ff);  // lands exactly on the interface
    if (with_impulse == 1) {
      p.apply_impulse(src(ti, Side::kAfter).h_rel_Nms - src(ti, Side::kBefore).h_rel_Nms);
    }
    while (p.t_s() < 1500.0) {
      p.step_with(1.0, ff);
      worst[with_impulse] = std::fmax(worst[with_impulse], (p.omega_radps() - wr).norm() / wr.norm());
    }
  }
  std::printf("VALIDATION teleport_feedforward worst_rel without_impulse=%.2e with_impulse=%.2e\n",
              worst[0], worst[1]);
  EXPECT_LT(worst[1], 1e-8);
  EXPECT_GT(worst[0], 1e-3);
  EXPECT_THROW(Plant(c.plant(Variant::kFull, wr)).apply_impulse(Vec3(0, std::nan(""), 0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace spinhold::plant
