// Every scenario shipped under sim/scenarios/ loads (SC-15), and the thesis validation matrix
// is complete with the thesis's profile scaling, zero transit and spin (SC-16).
#include <filesystem>
#include <set>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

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
  EXPECT_EQ(count, 17);  // reference + 16 thesis cases
}

TEST(ShippedScenarios, ThesisMatrixComplete) {
  std::set<std::tuple<double, double, double>> cases;
  for (const auto& e : fs::directory_iterator(SPINHOLD_SOURCE_DIR "/sim/scenarios/thesis")) {
    if (e.path().extension() != ".toml") continue;
    const Scenario s = load_scenario(e.path().string());
    const double T = s.profile.duration_s;
    cases.emplace(s.config.drill.radius_m, s.config.drill.bottom_z_m, T);
    EXPECT_DOUBLE_EQ(s.profile.start_rate_mps, 1e-2 * (120.0 / T)) << s.file;
    EXPECT_DOUBLE_EQ(s.profile.start_accel_mps2, 1.5e-4 * (120.0 / T) * (120.0 / T)) << s.file;
    EXPECT_EQ(s.profile_start_s, 0.0) << s.file;
    EXPECT_EQ(s.profile.alpha_start, 0.1) << s.file;
    EXPECT_EQ(s.profile.alpha_end, 1.0) << s.file;
    EXPECT_EQ(s.config.transfer.transit_time_s, 0.0) << s.file;
    EXPECT_EQ(s.spin.omega0_radps, Vec3(6.114e-4, 4.442e-4, 4.363e-4)) << s.file;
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
