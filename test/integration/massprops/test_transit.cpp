// MP-14: material in transit and the relative angular momentum of the transport.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/profiles/reference_case.hpp"

namespace spinhold::massprops {
namespace {

struct Scenario {
  Model model;
  Profiles prof;
  Scenario(const double tau, const double t_end, const bool from_rest, const double r = 1.5) {
    EXPECT_TRUE(model.init(reference_config(r, -22.0, tau)).ok());
    EXPECT_TRUE(prof.init(model, reference_profile(t_end, from_rest)).ok());
  }
  MassProperties at(const double t, const Side side = Side::kAfter) const {
    MassProperties mp;
    EXPECT_EQ(prof.evaluate(model, t, side, mp), Status::kOk);
    return mp;
  }
};

// MP-14: the window moments (Gauss-Legendre on polynomial pieces) equal a brute-force sum
// over the window built from differences of the core mass (no flow formula involved).
TEST(Transit, WindowMomentsMatchBruteForce) {
  const double tau = 30.0;
  const Scenario s(tau, 1200.0, true);
  double worst = 0.0;
  for (const double t : {10.0, 25.0, 300.0, 700.0, 915.0, 930.0, 1199.0, 1215.0}) {
    ExtractionState st;
    ASSERT_EQ(s.prof.state(s.model, t, Side::kAfter, st), Status::kOk);
    const int n = 200000;
    std::array<std::array<double, 3>, 2> acc{};
    const auto core_mass = [&](const double x) {
      ExtractionState e;
      s.model.core_from_drill(s.prof.drill(x).z_m, 0, 0, e);
      return s.model.core_mass_at_kg(e.core_bottom_z_m);
    };
    for (int i = 0; i < n; ++i) {
      const double a = t - tau + tau * i / n, b = t - tau + tau * (i + 1) / n;
      if (b <= 0.0) continue;
      const double lo = std::fmax(a, 0.0), mid = 0.5 * (lo + b);
      const double dm = core_mass(lo) - core_mass(b);  // mass that left the mouth in [lo, b]
      double alpha = 0, alpha_rate = 0;
      s.prof.stored_fraction(mid, alpha, alpha_rate);
      const double u = (t - mid) / tau;
      const double mk[2] = {alpha * dm, (1 - alpha) * dm};
      for (int k = 0; k < 2; ++k) {
        acc[static_cast<std::size_t>(k)][0] += mk[k];
        acc[static_cast<std::size_t>(k)][1] += mk[k] * u;
        acc[static_cast<std::size_t>(k)][2] += mk[k] * u * u;
      }
    }
    const PathState* ps[2] = {&st.store, &st.discard};
    for (int k = 0; k < 2; ++k) {
      const double scale = std::fmax(ps[k]->transit_kg, 1.0);
      const double e = std::fmax(std::fabs(ps[k]->transit_kg - acc[static_cast<std::size_t>(k)][0]),
                                 std::fmax(std::fabs(ps[k]->transit_u1_kg - acc[static_cast<std::size_t>(k)][1]),
                                           std::fabs(ps[k]->transit_u2_kg - acc[static_cast<std::size_t>(k)][2]))) /
                       scale;
      worst = std::fmax(worst, e);
      EXPECT_LT(e, 1e-6) << "t=" << t << " path " << k;
    }
  }
  std::printf("VALIDATION transit_window_vs_bruteforce worst_rel=%.2e\n", worst);
}

// MP-14: as tau -> 0 the outputs tend to the teleport outputs (away from breakpoints), the
// difference shrinking linearly with tau.
TEST(Transit, SmallTransitTendsToTeleport) {
  const Scenario s0(0.0, 1200.0, true);
  double prev = 1e300;
  for (const double tau : {1.0, 0.1, 0.01}) {
    const Scenario s(tau, 1200.0, true);
    double worst = 0.0;
    for (const double t : {100.0, 400.0, 800.0, 1000.0}) {
      const MassProperties a = s.at(t), b = s0.at(t);
      worst = std::fmax(worst, (a.h_rel_Nms - b.h_rel_Nms).norm() / b.h_rel_Nms.norm());
      worst = std::fmax(worst, (a.inertia_G_kgm2 - b.inertia_G_kgm2).norm() / b.inertia_G_kgm2.norm());
      worst = std::fmax(worst, (a.h_rel_rate_Nm - b.h_rel_rate_Nm).norm() / b.h_rel_rate_Nm.norm());
    }
    std::printf("VALIDATION transit_limit tau=%g worst_rel_vs_teleport=%.2e\n", tau, worst);
    EXPECT_LT(worst, 5e-3 * tau);
    EXPECT_LT(worst, prev);
    prev = worst;
  }
}

// MP-14: with tau > 0 the transport part of h is continuous at every breakpoint (and all of h
// except at t = 0, where the thesis's profile starts the core at v0 != 0); with tau = 0 h jumps
// by the amounts the note gives (thesis's scaled profile, r = 1.5 m): interface 9.3e3 N m s
// (20 min) / 9.3e4 (2 min), start-up kick 2.8e3 / 2.8e4 N m s.
TEST(Transit, JumpsOfTheTeleportAndContinuityWithTransit) {
  for (const double t_end : {1200.0, 120.0}) {
    const Scenario s0(0.0, t_end, false);
    const double ti = s0.prof.interface_time_s(0);
    const double jump = (s0.at(ti, Side::kAfter).h_rel_Nms - s0.at(ti, Side::kBefore).h_rel_Nms).norm();
    const double kick = s0.at(0.0, Side::kAfter).h_rel_Nms.norm();
    const double k = 1200.0 / t_end;
    std::printf("VALIDATION teleport_jumps T=%g interface_dh=%.3e start_kick=%.3e N m s\n", t_end, jump, kick);
    EXPECT_NEAR(jump, 9.3e3 * k, 0.05e3 * k);
    EXPECT_NEAR(kick, 2.8e3 * k, 0.05e3 * k);
    const Scenario s(30.0 * t_end / 1200.0, t_end, false);
    for (int b = 0; b < s.prof.breakpoint_count(); ++b) {
      const double tb = s.prof.breakpoint_s(b);
      const MassProperties before = s.at(tb, Side::kBefore), after = s.at(tb, Side::kAfter);
      EXPECT_LT((after.h_transit_Nms - before.h_transit_Nms).norm(), 1e-9 * 1e5) << "t=" << tb;
      if (tb > 0.0) {
        EXPECT_LT((after.h_rel_Nms - before.h_rel_Nms).norm(), 1e-9 * 1e5) << "t=" << tb;
      }
      EXPECT_LT((after.inertia_G_kgm2 - before.inertia_G_kgm2).norm(), 1e-9 * after.inertia_G_kgm2.norm());
    }
  }
}

// MP-15: the note's figures over the 20-min, r = 1.5 m extraction (thesis's scaled profile):
// I_G,xx and I_G,yy rise by 16.7 % and 15.8 %, I_D,xx and I_D,yy fall by 6.2 % and 5.8 %,
// G moves 0.88 m. (|h| peaks at 7.1e4 N m s here, where the note says 6.5e4: reported in
// docs/model.md, not asserted.)
TEST(Transit, ReferenceExtractionFigures) {
  const Scenario s(0.0, 1200.0, false);
  const MassProperties a = s.at(0.0, Side::kBefore), b = s.at(1300.0);
  const auto change = [](const double x0, const double x1) { return x1 / x0 - 1.0; };
  EXPECT_NEAR(change(a.inertia_G_kgm2(0, 0), b.inertia_G_kgm2(0, 0)), 0.167, 0.001);
  EXPECT_NEAR(change(a.inertia_G_kgm2(1, 1), b.inertia_G_kgm2(1, 1)), 0.158, 0.001);
  EXPECT_NEAR(change(a.inertia_D_kgm2(0, 0), b.inertia_D_kgm2(0, 0)), -0.062, 0.001);
  EXPECT_NEAR(change(a.inertia_D_kgm2(1, 1), b.inertia_D_kgm2(1, 1)), -0.058, 0.001);
  EXPECT_NEAR((b.barycenter_m - a.barycenter_m).norm(), 0.88, 0.005);
  double peak = 0.0;
  for (int i = 0; i <= 12000; ++i) peak = std::fmax(peak, s.at(0.1 * i).h_rel_Nms.norm());
  std::printf("VALIDATION reference_extraction IGxx=%+.2f%% IGyy=%+.2f%% IDxx=%+.2f%% IDyy=%+.2f%% dG_shift=%.3f m h_peak=%.3e N m s\n",
              100 * change(a.inertia_G_kgm2(0, 0), b.inertia_G_kgm2(0, 0)),
              100 * change(a.inertia_G_kgm2(1, 1), b.inertia_G_kgm2(1, 1)),
              100 * change(a.inertia_D_kgm2(0, 0), b.inertia_D_kgm2(0, 0)),
              100 * change(a.inertia_D_kgm2(1, 1), b.inertia_D_kgm2(1, 1)),
              (b.barycenter_m - a.barycenter_m).norm(), peak);
}

}  // namespace
}  // namespace spinhold::massprops
