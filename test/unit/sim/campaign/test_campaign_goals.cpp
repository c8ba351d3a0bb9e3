// Monte Carlo goals: the [goals] table, the population checks, and the runs that miss a goal
// with their causes (CMP-25, CMP-26; docs/campaign.md "Goals").
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim/campaign/goals.hpp"
#include "sim/campaign/report.hpp"
#include "sim/campaign/spec.hpp"
#include "sim/scenario/error.hpp"

namespace cp = spinhold::campaign;

namespace {

const std::string kName = std::string(SPINHOLD_SOURCE_DIR) + "/sim/campaigns/test.toml";
const std::string kHead =
    "[campaign]\nname = \"t\"\nseed = 7\nruns = 10\nscenario = \"../scenarios/reference.toml\"\n";

std::string error_of(const std::string& text) {
  try {
    (void)cp::parse_campaign(text, kName);
  } catch (const spinhold::scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

// n stable runs with peak error (i + 1) * 1e-4, impulse ratio 1 + i * 1e-3 and one drawn
// column "p" equal to the peak error's rank (so that it is perfectly correlated with it).
std::vector<cp::RunResult> ramp(int n) {
  std::vector<cp::RunResult> v;
  for (int i = 0; i < n; ++i) {
    cp::RunResult r;
    r.index = i;
    r.ok = true;
    r.stable = true;
    r.drawn = {static_cast<double>(i), 0.5};
    r.metrics[cp::kPeakErrorRel] = (i + 1) * 1e-4;
    r.metrics[cp::kImpulseRatio] = 1.0 + i * 1e-3;
    v.push_back(r);
  }
  return v;
}
const std::vector<std::string> kDrawn = {"p", "flat"};

}  // namespace

// CMP-25: the keys are read with their values; bad ones name the key.
TEST(CampaignGoals, ParsedFromTheGoalsTable) {
  const cp::Campaign c = cp::parse_campaign(
      kHead + "[goals]\npeak_error_rel_p99 = 2e-3\nimpulse_ratio_p99 = 1.1\nstable_fraction = 1\n",
      kName);
  ASSERT_TRUE(c.goals.peak_error_rel_p99 && c.goals.impulse_ratio_p99 && c.goals.stable_fraction);
  EXPECT_EQ(*c.goals.peak_error_rel_p99, 2e-3);
  EXPECT_EQ(*c.goals.impulse_ratio_p99, 1.1);
  EXPECT_FALSE(c.goals.peak_error_rel_max);
  EXPECT_FALSE(c.goals.safe_s_max);
  EXPECT_FALSE(cp::parse_campaign(kHead, kName).goals.any());
}

TEST(CampaignGoals, BadGoalsAreRefusedWithTheirKey) {
  EXPECT_NE(error_of(kHead + "[goals]\npeak_error_rel_max = -1\n").find("goals.peak_error_rel_max"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + "[goals]\nstable_fraction = 1.5\n").find("goals.stable_fraction"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + "[goals]\npeak_p99 = 1e-3\n").find("peak_p99"), std::string::npos);
  EXPECT_NE(error_of(kHead + "[goals]\nsafe_s_max = \"none\"\n").find("goals.safe_s_max"),
            std::string::npos);
  const std::string matrix = "[campaign]\nkind = \"fault-matrix\"\nscenario = "
                             "\"../scenarios/reference.toml\"\n[[case]]\nname = \"none\"\n";
  EXPECT_NE(error_of(matrix + "[goals]\nsafe_s_max = 0\n").find("no [goals]"), std::string::npos);
}

// CMP-26: the population checks use the nearest-rank percentile of the finite values.
TEST(CampaignGoals, PopulationGoalsAgainstANearestRankPercentile) {
  cp::Goals g;
  g.peak_error_rel_p99 = 9.9e-3;   // the p99 of 100 runs is the 99th value, 9.9e-3
  g.peak_error_rel_max = 9.95e-3;  // the 100th is 1e-2: missed
  g.impulse_ratio_p99 = 1.1;
  g.stable_fraction = 1.0;
  const auto checks = cp::check_goals(g, ramp(100));
  ASSERT_EQ(checks.size(), 4u);
  EXPECT_EQ(checks[0].goal, "peak_error_rel_p99");
  EXPECT_NEAR(checks[0].value, 9.9e-3, 1e-15);
  EXPECT_TRUE(checks[0].met);
  EXPECT_EQ(checks[1].goal, "peak_error_rel_max");
  EXPECT_FALSE(checks[1].met);
  EXPECT_NEAR(checks[2].value, 1.098, 1e-12);
  EXPECT_TRUE(checks[2].met);
  EXPECT_EQ(checks[3].value, 1.0);
  EXPECT_TRUE(checks[3].met);
}

// CMP-26: each run above a limit is listed with the goals it misses; a clean run's cause
// points at the drawn value in the harmful tail, not at a flat one.
TEST(CampaignGoals, RunsMissingAGoalAreListedWithACause) {
  cp::Goals g;
  g.peak_error_rel_p99 = 9.75e-3;  // runs 97, 98, 99 are above
  g.peak_error_rel_max = 9.95e-3;  // run 99 also misses this
  const auto misses = cp::goal_misses(g, kDrawn, ramp(100));
  ASSERT_EQ(misses.size(), 3u);
  EXPECT_EQ(misses[0].run, 97);
  EXPECT_EQ(misses[0].missed, std::vector<std::string>{"peak_error_rel_p99"});
  EXPECT_EQ(misses[2].missed,
            (std::vector<std::string>{"peak_error_rel_p99", "peak_error_rel_max"}));
  EXPECT_NE(misses[2].cause.find("likely: p = 99 (99.5 % of runs below; Spearman with peak "
                                 "error +1.00)"),
            std::string::npos)
      << misses[2].cause;
  EXPECT_EQ(misses[2].cause.find("flat"), std::string::npos) << misses[2].cause;
}

// CMP-26: the run's own figures come first: not run, SAFE with its fault bits.
TEST(CampaignGoals, OwnFiguresComeFirstInTheCause) {
  auto runs = ramp(10);
  runs[3].ok = false;
  runs[3].stable = false;
  runs[3].error = "the FSW refused its configuration";
  runs[5].stable = false;
  runs[5].metrics[cp::kSafeS] = 4.2;
  runs[5].metrics[cp::kFaultBits] = static_cast<double>((1u << 15) | (1u << 31));
  cp::Goals g;
  g.safe_s_max = 0.0;
  g.stable_fraction = 1.0;
  const auto misses = cp::goal_misses(g, kDrawn, runs);
  ASSERT_EQ(misses.size(), 2u);
  EXPECT_EQ(misses[0].run, 3);
  EXPECT_EQ(misses[0].cause, "did not run: the FSW refused its configuration");
  EXPECT_EQ(misses[1].run, 5);
  EXPECT_EQ(misses[1].cause, "4.2 s in SAFE; fault bits raised: sensor data old (15)");
  const auto checks = cp::check_goals(g, runs);
  EXPECT_FALSE(checks[0].met);  // safe_s_max: a run that did not complete counts as infinite
  EXPECT_NEAR(checks[1].value, 0.8, 1e-15);
  EXPECT_FALSE(checks[1].met);
}

TEST(CampaignGoals, FaultBitNamesFoldTheLatchedCopies) {
  EXPECT_EQ(cp::fault_bit_names(0), "none");
  EXPECT_EQ(cp::fault_bit_names((1u << 14) | (1u << 16)), "actuator (14), rate stale (0)");
}

// The goals travel in campaign.json, so that a merge of shards judges them too.
TEST(CampaignGoals, GoalsRoundTripThroughCampaignJson) {
  cp::CampaignInfo i;
  i.goals.peak_error_rel_max = 5e-3;
  i.goals.stable_fraction = 1.0;
  const cp::CampaignInfo back = cp::info_from_json(cp::to_json(i));
  ASSERT_TRUE(back.goals.peak_error_rel_max && back.goals.stable_fraction);
  EXPECT_EQ(*back.goals.peak_error_rel_max, 5e-3);
  EXPECT_FALSE(back.goals.peak_error_rel_p99);
}
