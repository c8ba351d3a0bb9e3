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
