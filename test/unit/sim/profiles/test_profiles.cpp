// Profiles: quintic boundary conditions, overshoot and backwards detection, breakpoints,
// bookkeeping and exact derivatives along the extraction.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "sim/profiles/profiles.hpp"
#include "sim/profiles/reference_case.hpp"

namespace spinhold::massprops {
namespace {

// MP-20: the quintic meets its six boundary conditions.
TEST(Quintic, MeetsBoundaryConditions) {
  const Quintic q = Quintic::to_rest(-22.0, 0.01, 1.5e-4, 120.0);
  EXPECT_NEAR(q.value(0.0), -22.0, 1e-14);
  EXPECT_NEAR(q.rate(0.0), 0.01, 1e-15);
  EXPECT_NEAR(q.accel(0.0), 1.5e-4, 1e-16);
  EXPECT_NEAR(q.value(120.0), 0.0, 1e-12);
  EXPECT_NEAR(q.rate(120.0), 0.0, 1e-13);
  EXPECT_NEAR(q.accel(120.0), 0.0, 1e-14);
}

// MP-21: profiles that overshoot the surface or run backwards are errors.
TEST(ProfilesInit, DetectsOvershootAndBackwards) {
  Model m6;
  ASSERT_TRUE(m6.init(reference_config(1.5, -6.0, 0.0)).ok());
  Profiles p;
  // The thesis's unscaled speeds at 20 min from -6 m overshoot to z = +2.25 m.
  ProfileParams pp = reference_profile(1200.0, true);
  pp.start_rate_mps = 1e-2;
  pp.start_accel_mps2 = 1.5e-4;
  EXPECT_EQ(p.init(m6, pp).status, Status::kProfileOvershoot);
  EXPECT_FALSE(p.initialised());
  pp = reference_profile(1200.0, true);
  pp.start_rate_mps = -1e-3;
  EXPECT_EQ(p.init(m6, pp).status, Status::kProfileBackwards);
  pp = reference_profile(1200.0, false);  // scaled speeds are fine
  EXPECT_TRUE(p.init(m6, pp).ok());
  pp.duration_s = 0.0;
  EXPECT_EQ(p.init(m6, pp).status, Status::kBadDuration);
  pp = reference_profile(1200.0, true);
  pp.alpha_end = 1.1;
  EXPECT_EQ(p.init(m6, pp).status, Status::kBadStoredFraction);
  // Every case of the thesis matrix with scaled speeds is valid.
  for (const double r : {0.5, 1.5}) {
    for (const double zb : {-25.0, -22.0, -18.0, -6.0}) {
      for (const double t : {120.0, 1200.0}) {
        Model m;
        ASSERT_TRUE(m.init(reference_config(r, zb, 0.0)).ok());
        EXPECT_TRUE(p.init(m, reference_profile(t, false)).ok()) << r << " " << zb << " " << t;
      }
    }
  }
}

// MP-22: the interface at zeta = -20 m reaches the mouth at 912 s with the thesis's scaled
// profile (the note's figure), at 914.8 s from rest (the reference scenario).
TEST(ProfilesInit, InterfaceTimeAndBreakpoints) {
  Model m;
  ASSERT_TRUE(m.init(reference_config(1.5, -22.0, 30.0)).ok());
  Profiles p;
  ASSERT_TRUE(p.init(m, reference_profile(1200.0, false)).ok());
  ASSERT_EQ(p.interface_count(), 1);
  EXPECT_NEAR(p.interface_time_s(0), 912.09, 0.01);
  ASSERT_TRUE(p.init(m, reference_profile(1200.0, true)).ok());
  ASSERT_EQ(p.interface_count(), 1);
  EXPECT_DOUBLE_EQ(p.interface_depth_m(0), -20.0);
  EXPECT_NEAR(p.interface_time_s(0), 914.835, 0.001);
  EXPECT_NEAR(p.drill(p.interface_time_s(0)).z_m, -2.0, 1e-12);
  // Breakpoints: 0, 912, 1200 and each + 30 s.
  ASSERT_EQ(p.breakpoint_count(), 6);
  EXPECT_EQ(p.breakpoint_s(0), 0.0);
  EXPECT_EQ(p.breakpoint_s(1), 30.0);
  EXPECT_NEAR(p.breakpoint_s(3), p.interface_time_s(0) + 30.0, 1e-12);
  EXPECT_EQ(p.breakpoint_s(5), 1230.0);
  // -25 m: contact with the body bottom at -24 m is a breakpoint too.
  Model m25;
  ASSERT_TRUE(m25.init(reference_config(1.5, -25.0, 0.0)).ok());
  ASSERT_TRUE(p.init(m25, reference_profile(120.0, false)).ok());
  EXPECT_GT(p.contact_time_s(), 0.0);
  EXPECT_NEAR(p.drill(p.contact_time_s()).z_m, -24.0, 1e-12);
  EXPECT_EQ(p.interface_count(), 1);
  EXPECT_EQ(p.breakpoint_count(), 4);
}

// MP-10: mass bookkeeping closes along every trajectory of the matrix (both transit
// models).
TEST(ProfilesState, BookkeepingCloses) {
  for (const double tau : {0.0, 30.0}) {
    for (const double r : {0.5, 1.5}) {
      for (const double zb : {-25.0, -22.0, -18.0, -6.0}) {
        for (const double t_end : {120.0, 1200.0}) {
          Model m;
          ASSERT_TRUE(m.init(reference_config(r, zb, tau)).ok());
          Profiles p;
          ASSERT_TRUE(p.init(m, reference_profile(t_end, false)).ok());
          const double m0 = m.initial_core_mass_kg();
          double worst = 0.0;
          for (int i = 0; i <= 200; ++i) {
            const double t = (t_end + tau + 10.0) * i / 200.0;
            MassProperties mp;
            ASSERT_EQ(p.evaluate(m, t, Side::kAfter, mp), Status::kOk);
            worst = std::fmax(worst, std::fabs(mp.bookkeeping_residual_kg) / m0);
            EXPECT_NEAR(mp.mass_kg, m.total_mass_kg(), 1e-9 * m.total_mass_kg());
          }
          EXPECT_LT(worst, 1e-12) << r << " " << zb << " " << t_end << " " << tau;
          MassProperties end;
          ASSERT_EQ(p.evaluate(m, t_end + tau + 1.0, Side::kAfter, end), Status::kOk);
          EXPECT_NEAR(end.core_mass_kg, 0.0, 1e-9 * m0);
          EXPECT_NEAR(end.transit_mass_kg, 0.0, 1e-9 * m0);
        }
      }
    }
  }
}

// MP-23: the -25 m case: nothing changes until the drill reaches the body bottom.
TEST(ProfilesState, NothingChangesBeforeContact) {
  Model m;
  ASSERT_TRUE(m.init(reference_config(1.5, -25.0, 0.0)).ok());
  Profiles p;
  ASSERT_TRUE(p.init(m, reference_profile(120.0, false)).ok());
  const double tc = p.contact_time_s();
  for (const double t : {0.0, 0.3 * tc, 0.9 * tc, tc}) {
    MassProperties mp;
    ASSERT_EQ(p.evaluate(m, t, Side::kBefore, mp), Status::kOk);
    EXPECT_EQ(mp.inertia_G_kgm2, m.initial().inertia_G_kgm2) << t;
    EXPECT_EQ(mp.barycenter_m, m.initial().barycenter_m) << t;
    EXPECT_TRUE(mp.h_rel_Nms.isZero(0.0));
    EXPECT_TRUE(mp.inertia_G_rate_kgm2ps.isZero(0.0));
  }
  MassProperties after;
  ASSERT_EQ(p.evaluate(m, tc + 1.0, Side::kAfter, after), Status::kOk);
  EXPECT_GT((after.inertia_G_kgm2 - m.initial().inertia_G_kgm2).norm(), 1.0);
}

}  // namespace
}  // namespace spinhold::massprops

namespace spinhold::massprops {
namespace {

// Fourth-order central difference of f at t with step d.
// (Returns a concrete type: an Eigen expression would refer to dead temporaries.)
template <typename T, typename F>
T fd4(const F& f, const double t, const double d) {
  const T a = f(t - 2 * d), b = f(t - d), c = f(t + d), e = f(t + 2 * d);
  return (a - 8.0 * b + 8.0 * c - e) / (12.0 * d);
}


struct FdWorst {
  // Largest finite-difference error and largest analytic rate over the run, per quantity.
  std::array<double, 5> err{}, scale{};
  double rel(const int i) const { return err[static_cast<std::size_t>(i)] / scale[static_cast<std::size_t>(i)]; }
};

FdWorst fd_check(const double r, const double zb, const double t_end, const double tau,
                 const bool from_rest) {
  Model m;
  EXPECT_TRUE(m.init(reference_config(r, zb, tau)).ok());
  Profiles p;
  EXPECT_TRUE(p.init(m, reference_profile(t_end, from_rest)).ok());
  const double d = 4e-4 * t_end;
  const auto at = [&](const double t) {
    MassProperties mp;
    EXPECT_EQ(p.evaluate(m, t, Side::kAfter, mp), Status::kOk);
    return mp;
  };
  FdWorst w;
  const auto note = [&w](const int i, const double err, const double scale) {
    w.err[static_cast<std::size_t>(i)] = std::fmax(w.err[static_cast<std::size_t>(i)], err);
    w.scale[static_cast<std::size_t>(i)] = std::fmax(w.scale[static_cast<std::size_t>(i)], scale);
  };
  for (int i = 1; i < 40; ++i) {
    const double t = (t_end + tau) * i / 40.0 + 0.123 * d;
    bool near_break = false;
    for (int b = 0; b < p.breakpoint_count(); ++b) {
      near_break = near_break || std::fabs(t - p.breakpoint_s(b)) < 3.0 * d;
    }
    if (near_break) continue;
    const MassProperties mp = at(t);
    const Vec3 dg = fd4<Vec3>([&](double s) { return Vec3(at(s).barycenter_m); }, t, d);
    const Vec3 dgd = fd4<Vec3>([&](double s) { return Vec3(at(s).barycenter_velocity_mps); }, t, d);
    const Mat3 id = fd4<Mat3>([&](double s) { return Mat3(at(s).inertia_D_kgm2); }, t, d);
    const Mat3 ig = fd4<Mat3>([&](double s) { return Mat3(at(s).inertia_G_kgm2); }, t, d);
    const Vec3 h = fd4<Vec3>([&](double s) { return Vec3(at(s).h_rel_Nms); }, t, d);
    note(0, (dg - mp.barycenter_velocity_mps).norm(), mp.barycenter_velocity_mps.norm());
    note(1, (dgd - mp.barycenter_acceleration_mps2).norm(), mp.barycenter_acceleration_mps2.norm());
    note(2, (id - mp.inertia_D_rate_kgm2ps).norm(), mp.inertia_D_rate_kgm2ps.norm());
    note(3, (ig - mp.inertia_G_rate_kgm2ps).norm(), mp.inertia_G_rate_kgm2ps.norm());
    note(4, (h - mp.h_rel_rate_Nm).norm(), mp.h_rel_rate_Nm.norm());
  }
  return w;
}

// MP-11: analytic rates agree with finite differences of the closed form (<= 1e-6 relative
// to the rate's scale over the run) on every case of the matrix, teleport and 30 s transit.
TEST(ProfilesState, RatesMatchFiniteDifferences) {
  std::array<double, 5> worst{};
  for (const double tau : {0.0, 30.0}) {
    for (const double r : {0.5, 1.5}) {
      for (const double zb : {-25.0, -22.0, -18.0, -6.0}) {
        for (const double t_end : {120.0, 1200.0}) {
          const FdWorst w = fd_check(r, zb, t_end, tau, false);
          const char* names[] = {"dG rate", "dG accel", "I_D rate", "I_G rate", "h rate"};
          for (int q = 0; q < 5; ++q) {
            EXPECT_LT(w.rel(q), 1e-6) << names[q] << " r=" << r << " zb=" << zb << " T=" << t_end
                                      << " tau=" << tau;
            worst[static_cast<std::size_t>(q)] = std::fmax(worst[static_cast<std::size_t>(q)], w.rel(q));
          }
        }
      }
    }
  }
  std::printf("VALIDATION fd_rates worst_rel dG_rate=%.2e dG_accel=%.2e I_D_rate=%.2e I_G_rate=%.2e h_rate=%.2e\n",
              worst[0], worst[1], worst[2], worst[3], worst[4]);
}

// MP-40: second moments and inertias are exactly symmetric (formed on the upper triangle and
// mirrored), and I_D, I_G re-derived from the reported moments about D in long double agree
// to 2e-15 of |I_D| (an independent evaluation of the inertia stage; I_G is a difference of
// terms of the size of I_D).
TEST(ProfilesState, InertiasExactlySymmetricAndConsistentWithMoments) {
  for (const double tau : {0.0, 30.0}) {
    Model m;
    ASSERT_TRUE(m.init(reference_config(1.5, -22.0, tau)).ok());
    Profiles p;
    ASSERT_TRUE(p.init(m, reference_profile(1200.0, false)).ok());
    double worst = 0.0;
    for (int i = 0; i <= 240; ++i) {
      const double t = (1200.0 + tau + 10.0) * i / 240.0;
      MassProperties mp;
      ASSERT_EQ(p.evaluate(m, t, Side::kAfter, mp), Status::kOk);
      const std::array<const Mat3*, 5> sym{&mp.about_D.p_kgm2, &mp.inertia_D_rate_kgm2ps,
                                           &mp.inertia_G_kgm2, &mp.inertia_G_rate_kgm2ps,
                                           &mp.inertia_D_kgm2};
      for (const Mat3* x : sym) EXPECT_EQ(*x, x->transpose()) << "t " << t;
      using Mat3L = Eigen::Matrix<long double, 3, 3>;
      using Vec3L = Eigen::Matrix<long double, 3, 1>;
      const Mat3L pl = mp.about_D.p_kgm2.cast<long double>();
      const Mat3L id = pl.trace() * Mat3L::Identity() - pl + m.lander_inertia_kgm2().cast<long double>();
      const auto mass = static_cast<long double>(mp.about_D.m_kg);
      const Vec3L dg = mp.about_D.s_kgm.cast<long double>() / mass;
      const Mat3L ig = id - mass * (dg.squaredNorm() * Mat3L::Identity() - dg * dg.transpose());
      const long double scale = id.cwiseAbs().maxCoeff();  // I_G = I_D - (...) cancels
      worst = std::fmax(worst, static_cast<double>((mp.inertia_D_kgm2.cast<long double>() - id)
                                                       .cwiseAbs().maxCoeff() / scale));
      worst = std::fmax(worst, static_cast<double>((mp.inertia_G_kgm2.cast<long double>() - ig)
                                                       .cwiseAbs().maxCoeff() / scale));
    }
    EXPECT_LT(worst, 2e-15) << "tau " << tau;
    std::printf("tau %g: inertia stage vs long double %.2e of |I_D|\n", tau, worst);
  }
}

}  // namespace
}  // namespace spinhold::massprops
