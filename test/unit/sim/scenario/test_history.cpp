// The scenario timeline and history (SC-20, SC-21): the output grid, the profile start
// offset, and agreement with the flight model evaluated directly.
#include <string>

#include <gtest/gtest.h>

#include "fsw/massprops/model.hpp"
#include "sim/profiles/profiles.hpp"
#include "sim/scenario/history.hpp"
#include "sim/scenario/scenario.hpp"

namespace spinhold::scenario {
namespace {

Scenario reference() { return load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml"); }

// SC-20: 0, dt, 2 dt, ... below the duration, then the duration itself.
TEST(History, OutputGrid) {
  EXPECT_EQ(output_count(1200.0, 1.0), 1201U);
  EXPECT_EQ(output_count(1200.0, 60.0), 21U);
  EXPECT_EQ(output_count(1200.0, 7.0), 173U);    // 0..1197 (172 values), then 1200
  EXPECT_EQ(output_count(1200.0, 0.1), 12001U);  // 12000 * 0.1 reaches the end, no extra record
  EXPECT_EQ(output_count(1200.0, 5000.0), 2U);   // start and end
  Scenario s = reference();
  s.run.duration_s = 10.0;
  const auto h = massprops_history(s, 3.0);
  ASSERT_EQ(h.size(), 5U);
  EXPECT_EQ(h[0].t_s, 0.0);
  EXPECT_EQ(h[3].t_s, 9.0);
  EXPECT_EQ(h[4].t_s, 10.0);
}

// SC-21: the history is the flight model and profiles evaluated at each time, bit for bit.
TEST(History, IsTheFlightModel) {
  const Scenario s = reference();
  massprops::Model model;
  ASSERT_TRUE(model.init(s.config).ok());
  massprops::Profiles profiles;
  ASSERT_TRUE(profiles.init(model, s.profile).ok());
  const auto h = massprops_history(s, 100.0);
  for (const auto& r : h) {
    massprops::MassProperties direct;
    ASSERT_EQ(profiles.evaluate(model, r.t_s, massprops::Side::kAfter, direct),
              massprops::Status::kOk);
    EXPECT_EQ(r.mp.inertia_G_kgm2, direct.inertia_G_kgm2) << r.t_s;
    EXPECT_EQ(r.mp.h_rel_Nms, direct.h_rel_Nms) << r.t_s;
    EXPECT_EQ(r.mp.core_mass_kg, direct.core_mass_kg) << r.t_s;
  }
}

// SC-21: with [profile.core] t_start_s = t0, nothing moves before t0 and the state at t0 + u
// is the unshifted state at u.
TEST(History, ProfileStartOffset) {
  const Scenario s0 = reference();
  Scenario s = s0;
  s.profile_start_s = 250.0;
  const Timeline shifted(s);
  const Timeline plain(s0);
  const auto before = shifted.at(100.0);
  const auto start = plain.at(0.0);
  EXPECT_EQ(before.core_mass_kg, start.core_mass_kg);
  EXPECT_EQ(before.inertia_G_kgm2, start.inertia_G_kgm2);
  EXPECT_EQ(before.h_rel_Nms, Vec3::Zero());
  for (double u : {0.0, 10.0, 333.0, 1199.0}) {
    EXPECT_EQ(shifted.at(250.0 + u).inertia_G_kgm2, plain.at(u).inertia_G_kgm2) << u;
  }
}

}  // namespace
}  // namespace spinhold::scenario
