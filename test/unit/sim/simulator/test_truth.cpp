// SIM-02: the simulator's truth along the reference scenario: the Hermite middle (the
// simulator's choice) against exact evaluation, and the sample against a fresh evaluation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/scenario/history.hpp"
#include "sim/scenario/scenario.hpp"
#include "sim/simulator/truth.hpp"

namespace sim = spinhold::simulator;
using spinhold::Vec3;
using spinhold::massprops::Side;
using spinhold::plant::Midpoint;

namespace {

spinhold::scenario::Scenario reference_scenario() {
  return spinhold::scenario::load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
}

}  // namespace

// SIM-02: the whole reference run (15 s standby, the extraction, 0.1 s steps) with the ideal
// feed-forward held over each step, in all three variants: the Hermite route follows the exact
// one to <= 1e-12 of |omega0|, and both report the same mass properties (evaluated exactly at
// every step end either way).
TEST(Truth, HermiteMidpointFollowsExactAlongTheReferenceRun) {
  const auto s = reference_scenario();
  for (const sim::PlantVariant v :
       {sim::PlantVariant::kFull, sim::PlantVariant::kQuasiStatic, sim::PlantVariant::kThesis}) {
    const double t0 = -s.sim.params.standby_s;
    sim::Truth exact(s, v, 0.1, t0, Midpoint::kExact);
    sim::Truth hermite(s, v, 0.1, t0, Midpoint::kHermite);
    double worst = 0.0;
    bool same_mass_properties = true;
    for (int k = 1; t0 + 0.1 * k <= s.run.duration_s + 1e-9; ++k) {
      const Vec3 tau = exact.sample().feedforward_ideal_Nm;
      exact.advance_to(t0 + 0.1 * k, tau);
      hermite.advance_to(t0 + 0.1 * k, tau);
      const sim::TruthSample a = exact.sample();
      const sim::TruthSample b = hermite.sample();
      worst = std::fmax(worst, (a.omega_radps - b.omega_radps).norm() / exact.omega0_norm());
      same_mass_properties = same_mass_properties && a.inertia_kgm2 == b.inertia_kgm2 &&
                             a.cg_m == b.cg_m && a.drill.stored_kg == b.drill.stored_kg;
    }
    std::printf("VALIDATION truth_hermite_vs_exact variant=%s worst_rate_rel=%.2e\n",
                spinhold::plant::variant_name(sim::to_plant_variant(v)), worst);
    EXPECT_LT(worst, 1e-12);
    EXPECT_GT(worst, 0.0);  // two routes, not one twice
    EXPECT_TRUE(same_mass_properties);
  }
}

// SIM-02: the sample reuses the plant's latest evaluation; it must be the truth at the
// sample's time (limit from after), across breakpoints too (t = 0, interfaces, T, T + tau).
TEST(Truth, SampleIsTheFreshEvaluationAtItsTime) {
  const auto s = reference_scenario();
  const spinhold::scenario::Timeline line(s);
  sim::Truth truth(s, sim::PlantVariant::kFull, 0.5, -2.0);
  std::vector<double> stops{-1.0, 0.0, 30.0, 1200.0, 1230.0, 1231.25};
  for (int i = 0; i < line.profiles().interface_count(); ++i)
    stops.push_back(line.profiles().interface_time_s(i) + line.profile_start_s());
  std::sort(stops.begin(), stops.end());
  for (const double t : stops) {
    truth.advance_to(t, Vec3(1.0, -2.0, 3.0));
    const sim::TruthSample got = truth.sample();
    spinhold::massprops::ExtractionState st;
    spinhold::massprops::MassProperties mp;
    line.evaluate(t, Side::kAfter, st, mp);
    EXPECT_EQ(got.t_s, t);
    EXPECT_EQ(got.inertia_kgm2, mp.inertia_G_kgm2) << t;
    EXPECT_EQ(got.cg_m, mp.barycenter_m) << t;
    EXPECT_EQ(got.mass_kg, mp.mass_kg) << t;
    EXPECT_EQ(got.drill.bottom_z_m, st.core_bottom_z_m) << t;
    EXPECT_EQ(got.drill.bottom_rate_mps, st.core_bottom_rate_mps) << t;
    EXPECT_EQ(got.drill.stored_kg, mp.stored_mass_kg) << t;
    EXPECT_EQ(got.drill.discarded_kg, mp.discarded_mass_kg) << t;
  }
}

// SIM-02: the simulator's truth evaluates the mass model exactly on a 0.5 s grid (and at
// every breakpoint) and interpolates in between. Along the whole reference run, in all three
// variants, with the ideal feed-forward held over each 0.1 s step, it follows the truth that
// evaluates exactly at every step: the rate to <= 1e-12 of |omega0|, the inertia and centre of
// mass to <= 1e-13 (relative to |I| and to 1 m), the ideal feed-forward (which has the
// interpolant's derivative in it) to <= 1e-8 of its largest value, the drill truth to 1e-12 m
// and 2e-12 m, 1e-7 kg (1e-13 of the 22 m hole and of the 855 t core).
TEST(Truth, ResampledMassPropertiesFollowExactAlongTheReferenceRun) {
  const auto s = reference_scenario();
  for (const sim::PlantVariant v :
       {sim::PlantVariant::kFull, sim::PlantVariant::kQuasiStatic, sim::PlantVariant::kThesis}) {
    const double t0 = -s.sim.params.standby_s;
    sim::Truth exact(s, v, 0.1, t0, Midpoint::kHermite, 0.0);
    sim::Truth resampled(s, v, 0.1, t0, Midpoint::kHermite, 0.5);
    double rate = 0.0, inertia = 0.0, cg = 0.0, ff = 0.0, ff_max = 0.0, drill_z = 0.0;
    double drill_kg = 0.0;
    int interpolated = 0;
    for (int k = 1; t0 + 0.1 * k <= s.run.duration_s + 1e-9; ++k) {
      const Vec3 tau = exact.sample().feedforward_ideal_Nm;
      exact.advance_to(t0 + 0.1 * k, tau);
      resampled.advance_to(t0 + 0.1 * k, tau);
      const sim::TruthSample a = exact.sample();
      const sim::TruthSample b = resampled.sample();
      rate = std::fmax(rate, (a.omega_radps - b.omega_radps).norm() / exact.omega0_norm());
      inertia = std::fmax(inertia, (a.inertia_kgm2 - b.inertia_kgm2).norm() / a.inertia_kgm2.norm());
      cg = std::fmax(cg, (a.cg_m - b.cg_m).norm());
      ff = std::fmax(ff, (a.feedforward_ideal_Nm - b.feedforward_ideal_Nm).norm());
      ff_max = std::fmax(ff_max, a.feedforward_ideal_Nm.norm());
      drill_z = std::fmax(drill_z, std::fabs(a.drill.bottom_z_m - b.drill.bottom_z_m) +
                                       std::fabs(a.drill.bottom_rate_mps - b.drill.bottom_rate_mps));
      drill_kg = std::fmax(drill_kg, std::fabs(a.drill.stored_kg - b.drill.stored_kg) +
                                         std::fabs(a.drill.discarded_kg - b.drill.discarded_kg));
      if (a.inertia_kgm2 != b.inertia_kgm2) ++interpolated;
      ASSERT_EQ(a.drill_state, b.drill_state);
    }
    ff /= ff_max;
    std::printf("VALIDATION truth_resampled_vs_exact variant=%s rate_rel=%.2e inertia_rel=%.2e "
                "cg_m=%.2e ff_rel=%.2e drill_m=%.2e drill_kg=%.2e\n",
                spinhold::plant::variant_name(sim::to_plant_variant(v)), rate, inertia, cg, ff,
                drill_z, drill_kg);
    EXPECT_LT(rate, 1e-12);
    EXPECT_LT(inertia, 1e-13);
    EXPECT_LT(cg, 1e-13);
    EXPECT_LT(ff, 1e-8);
    EXPECT_LT(drill_z, 2e-12);
    EXPECT_LT(drill_kg, 1e-7);
    EXPECT_GT(interpolated, 8000);  // most samples fall between nodes: two routes
  }
}

// SIM-02: at a grid node and at a breakpoint (both one-sided limits) the resampled source
// gives the exact evaluation itself; between nodes the fields it does not interpolate are NaN,
// so that no caller can use them unknowingly.
TEST(ResampledMassProps, NodesAreExactAndTheRestIsMarked) {
  const auto s = reference_scenario();
  const spinhold::scenario::Timeline line(s);
  sim::ResampledMassProps r(line, false, 0.5);
  spinhold::massprops::ExtractionState st, st_exact;
  spinhold::massprops::MassProperties mp, mp_exact;
  const double t_if = line.profiles().interface_time_s(0) + line.profile_start_s();
  // Forward in time, as the plant asks: the start, a node, both limits at t = 0, between
  // nodes, a node, both limits at the first interface, between nodes.
  const double times[] = {-3.0, -2.5, 0.0, 0.0, 100.25, 100.5, t_if, t_if, t_if + 0.1};
  const Side sides[] = {Side::kAfter, Side::kBefore, Side::kBefore, Side::kAfter, Side::kAfter,
                        Side::kBefore, Side::kBefore, Side::kAfter, Side::kAfter};
  for (int i = 0; i < 9; ++i) {
    const double t = times[i];
    r.evaluate(t, sides[i], st, mp);
    line.evaluate(t, sides[i], st_exact, mp_exact);
    const bool node = t == std::round(2.0 * t) / 2.0 || t == t_if;
    if (node) {
      EXPECT_EQ(mp.inertia_G_kgm2, mp_exact.inertia_G_kgm2) << t;
      EXPECT_EQ(mp.h_rel_Nms, mp_exact.h_rel_Nms) << t;
      EXPECT_EQ(mp.about_D.p_kgm2, mp_exact.about_D.p_kgm2) << t;
      EXPECT_EQ(st.core_bottom_rate_mps, st_exact.core_bottom_rate_mps) << t;
    } else {
      EXPECT_LT((mp.inertia_G_kgm2 - mp_exact.inertia_G_kgm2).norm(),
                1e-13 * mp_exact.inertia_G_kgm2.norm()) << t;
      EXPECT_NE(mp.inertia_G_kgm2, mp_exact.inertia_G_kgm2) << t;  // interpolated indeed
      EXPECT_TRUE(std::isnan(mp.about_D.m_kg) && std::isnan(mp.inertia_D_kgm2(0, 0)) &&
                  std::isnan(mp.h_core_Nms.x()) && std::isnan(mp.barycenter_acceleration_mps2.z()))
          << t;
    }
  }
  // The interface's two limits differ (the outflow jumps), and both came out exact above.
  spinhold::massprops::MassProperties before, after;
  line.evaluate(t_if, Side::kBefore, st_exact, before);
  line.evaluate(t_if, Side::kAfter, st_exact, after);
  EXPECT_NE(before.inertia_G_rate_kgm2ps, after.inertia_G_rate_kgm2ps);
  // A first query from before a breakpoint gets that limit, not the one its interval starts
  // with.
  sim::ResampledMassProps fresh(line, false, 0.5);
  fresh.evaluate(t_if, Side::kBefore, st, mp);
  EXPECT_EQ(mp.inertia_G_rate_kgm2ps, before.inertia_G_rate_kgm2ps);
}
