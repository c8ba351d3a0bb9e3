// SIM-10 (CSV) and SIM-11 (summary).
#include <gtest/gtest.h>

#include <sstream>

#include "sim/simulator/record.hpp"

namespace sim = spinhold::simulator;
using spinhold::Vec3;

TEST(Csv, RowHasOneFieldPerHeaderColumnAndExactNumbers) {
  std::ostringstream h, r;
  sim::write_csv_header(h);
  sim::CycleRecord rec;
  rec.t_s = 0.1;
  rec.omega_radps = Vec3(1.0 / 3.0, 0, 0);
  sim::write_csv_row(r, rec);
  auto count = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EXPECT_EQ(count(h.str()), count(r.str()));
  // cycle, t_s, omega_radps_x, ...; 17 significant digits read back exactly.
  EXPECT_EQ(h.str().rfind("cycle,t_s,omega_radps_x,", 0), 0u) << h.str();
  std::istringstream row(r.str());
  std::string cycle, t, wx;
  std::getline(row, cycle, ',');
  std::getline(row, t, ',');
  std::getline(row, wx, ',');
  EXPECT_EQ(cycle, "0");
  EXPECT_EQ(std::stod(t), 0.1);
  EXPECT_EQ(std::stod(wx), 1.0 / 3.0);
}

TEST(Summary, PeakRmsImpulseSaturationAndTransitions) {
  sim::SummaryBuilder s(0.5, 2.0);
  const double errs[] = {0.0, 0.3, 0.4, 0.0};
  const int modes[] = {0, 1, 1, 2};
  for (int k = 0; k < 4; ++k) {
    sim::CycleRecord r;
    r.t_s = 0.5 * k;
    r.omega_ref_radps = Vec3(1, 0, 0);
    r.omega_radps = Vec3(1, errs[k], 0);
    r.applied_Nm = Vec3(3, 4, 0);          // |.| = 5
    r.feedforward_ideal_Nm = Vec3(0, 0, 2);
    r.saturated = k == 2;
    r.mode = modes[k];
    s.add(r);
  }
  const auto j = s.to_json({{"overruns", 3}});
  EXPECT_DOUBLE_EQ(j["rate_error"]["peak_radps"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(j["rate_error"]["peak_rel"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["rate_error"]["peak_t_s"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["rate_error"]["rms_radps"].get<double>(), std::sqrt(0.25 / 4));
  EXPECT_DOUBLE_EQ(j["angular_impulse_Nms"]["applied"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["angular_impulse_Nms"]["ideal_feedforward"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["time_saturated_s"].get<double>(), 0.5);
  ASSERT_EQ(j["mode_transitions"].size(), 2u);
  EXPECT_EQ(j["mode_transitions"][1]["to"].get<int>(), 2);
  EXPECT_EQ(j["overruns"].get<int>(), 3);
  EXPECT_NE(sim::format_summary_table(j).find("overruns"), std::string::npos);
}

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/simulator/stats.hpp"

TEST(Percentiles, NearestRank) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);  // 1..100, unsorted
  const auto p = sim::percentiles(v);
  EXPECT_EQ(p.count, 100u);
  EXPECT_EQ(p.p50, 50.0);
  EXPECT_EQ(p.p99, 99.0);
  EXPECT_EQ(p.max, 100.0);
  EXPECT_DOUBLE_EQ(p.mean, 50.5);
  EXPECT_EQ(sim::percentiles({7.0}).p99, 7.0);
  EXPECT_EQ(sim::percentiles({}).count, 0u);
}

// The selections give the ranks a full sort gives, for any size and with repeated values.
TEST(Percentiles, SameRanksAsSorting) {
  std::mt19937 gen(7);
  for (std::size_t n : {1u, 2u, 3u, 99u, 100u, 101u, 1000u, 12151u}) {
    std::vector<double> v(n);
    for (double& x : v) x = static_cast<double>(gen() % 50);  // many ties
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const auto at = [&](double q) {
      const auto k = static_cast<std::size_t>(std::ceil(q / 100.0 * static_cast<double>(n)));
      return sorted[std::min(n - 1, k == 0 ? 0 : k - 1)];
    };
    const auto p = sim::percentiles(v);
    EXPECT_EQ(p.p50, at(50.0)) << n;
    EXPECT_EQ(p.p99, at(99.0)) << n;
    EXPECT_EQ(p.max, sorted.back()) << n;
  }
}
