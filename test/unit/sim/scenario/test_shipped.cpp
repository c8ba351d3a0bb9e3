// Every scenario shipped under sim/scenarios/ loads (SC-15), and the thesis validation matrix
// is complete with the thesis's profile scaling, zero transit and spin (SC-16).
#include <filesystem>
#include <set>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "sim/profiles/reference_case.hpp"
#include "sim/scenario/error.hpp"
#include "sim/scenario/scenario.hpp"

namespace spinhold::scenario {
namespace {

namespace fs = std::filesystem;

TEST(ShippedScenarios, AllLoad) {
  int count = 0;
  for (const auto& e : fs::recursive_directory_iterator(SPINHOLD_SOURCE_DIR "/sim/scenarios")) {
    if (e.path().extension() != ".toml") continue;
    ++count;
    try {
      (void)load_scenario(e.path().string());
    } catch (const ScenarioError& err) {
      ADD_FAILURE() << err.what();
    }
  }
  EXPECT_EQ(count, 18);  // reference, zero-transit + 16 thesis cases
}

void expect_same_config(const massprops::Config& a, const massprops::Config& b, const std::string& f) {
  ASSERT_EQ(a.body.box_count, b.body.box_count) << f;
  for (int i = 0; i < a.body.box_count; ++i) {
    const auto& x = a.body.boxes[static_cast<std::size_t>(i)];
    const auto& y = b.body.boxes[static_cast<std::size_t>(i)];
    EXPECT_EQ(x.min_m, y.min_m) << f << " box " << i;
    EXPECT_EQ(x.max_m, y.max_m) << f << " box " << i;
    EXPECT_EQ(x.density_kgpm3, y.density_kgpm3) << f << " box " << i;
  }
  EXPECT_EQ(a.lander.mass_kg, b.lander.mass_kg) << f;
  EXPECT_EQ(a.lander.center_m, b.lander.center_m) << f;
  EXPECT_EQ(a.lander.inertia_about_center_kgm2, b.lander.inertia_about_center_kgm2) << f;
  EXPECT_EQ(a.drill.radius_m, b.drill.radius_m) << f;
  EXPECT_EQ(a.drill.bottom_z_m, b.drill.bottom_z_m) << f;
  EXPECT_EQ(a.transfer.store_m, b.transfer.store_m) << f;
  EXPECT_EQ(a.transfer.discard_m, b.transfer.discard_m) << f;
  EXPECT_EQ(a.transfer.transit_time_s, b.transfer.transit_time_s) << f;
}

// SC-16: the reference file is the massprops engineer's reference case (written independently
// in sim/profiles/reference_case.hpp), from rest over 20 min.
TEST(ShippedScenarios, ReferenceIsTheReferenceCase) {
  const Scenario s = load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
  expect_same_config(s.config, massprops::reference_config(1.5, -22.0, 30.0), s.file);
  const auto p = massprops::reference_profile(1200.0, true);
  EXPECT_EQ(s.profile.duration_s, p.duration_s);
  EXPECT_EQ(s.profile.start_rate_mps, p.start_rate_mps);
  EXPECT_EQ(s.profile.start_accel_mps2, p.start_accel_mps2);
  EXPECT_EQ(s.profile.alpha_start, p.alpha_start);
  EXPECT_EQ(s.profile.alpha_end, p.alpha_end);
  EXPECT_EQ(s.run.duration_s, 1200.0);
  EXPECT_NEAR(s.spin.omega0_radps.norm(), massprops::thesis_spin_radps().norm(), 1e-18);
}

// FF-15: the zero-transit file is the reference case with the thesis's instantaneous transfer.
TEST(ShippedScenarios, ZeroTransitIsTheReferenceCaseWithoutTransit) {
  const Scenario s = load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios/zero-transit.toml");
  const Scenario r = load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
  expect_same_config(s.config, massprops::reference_config(1.5, -22.0, 0.0), s.file);
  EXPECT_EQ(s.profile.duration_s, r.profile.duration_s);
  EXPECT_EQ(s.profile.start_rate_mps, r.profile.start_rate_mps);
  EXPECT_EQ(s.profile.start_accel_mps2, r.profile.start_accel_mps2);
  EXPECT_EQ(s.run.duration_s, r.run.duration_s);
  EXPECT_EQ(s.spin.omega0_radps, r.spin.omega0_radps);
}

TEST(ShippedScenarios, ThesisMatrixComplete) {
  std::set<std::tuple<double, double, double>> cases;
  for (const auto& e : fs::directory_iterator(SPINHOLD_SOURCE_DIR "/sim/scenarios/thesis")) {
    if (e.path().extension() != ".toml") continue;
    const Scenario s = load_scenario(e.path().string());
    const double T = s.profile.duration_s;
    cases.emplace(s.config.drill.radius_m, s.config.drill.bottom_z_m, T);
    expect_same_config(s.config,
                       massprops::reference_config(s.config.drill.radius_m,
                                                   s.config.drill.bottom_z_m, 0.0),
                       s.file);
    EXPECT_DOUBLE_EQ(s.profile.start_rate_mps, 1e-2 * (120.0 / T)) << s.file;
    EXPECT_DOUBLE_EQ(s.profile.start_accel_mps2, 1.5e-4 * (120.0 / T) * (120.0 / T)) << s.file;
    EXPECT_EQ(s.profile_start_s, 0.0) << s.file;
    EXPECT_EQ(s.profile.alpha_start, 0.1) << s.file;
    EXPECT_EQ(s.profile.alpha_end, 1.0) << s.file;
    EXPECT_EQ(s.config.transfer.transit_time_s, 0.0) << s.file;
    EXPECT_EQ(s.spin.omega0_radps, massprops::thesis_spin_radps()) << s.file;
    EXPECT_GE(s.run.duration_s, T) << s.file;
  }
  std::set<std::tuple<double, double, double>> want;
  for (double r : {0.5, 1.5}) {
    for (double zb : {-25.0, -22.0, -18.0, -6.0}) {
      for (double T : {120.0, 1200.0}) want.emplace(r, zb, T);
    }
  }
  EXPECT_EQ(cases, want);
}

}  // namespace
}  // namespace spinhold::scenario
