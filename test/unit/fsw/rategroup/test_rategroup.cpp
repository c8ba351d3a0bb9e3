// Rate group with a fake clock: absolute releases, overrun skipping, statistics.
// Requirements: docs/sdd/rategroup.md.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "fsw/rategroup/rategroup.hpp"

namespace {

using namespace spinhold::rategroup;

constexpr std::int64_t kP = 100'000'000;  // 10 Hz
constexpr std::int64_t kT0 = 5'000'000'000;

// The task loop of the flight binary with a fake clock: sleep to the release (plus a wake-up
// delay), run for exec_ns, record when each cycle started.
struct FakeLoop {
  RateGroup rg;
  std::int64_t now;
  std::vector<std::int64_t> starts;
  std::vector<std::uint64_t> indices;
  explicit FakeLoop(const Config& c) : rg(c, kT0), now(kT0 - 123) {}
  void cycle(std::int64_t wake_delay_ns, std::int64_t exec_ns) {
    if (now < rg.next_release_ns()) now = rg.next_release_ns();  // absolute sleep
    now += wake_delay_ns;
    const CycleInfo info = rg.begin_cycle(now);
    starts.push_back(now);
    indices.push_back(info.release_index);
    now += exec_ns;
    rg.end_cycle(now);
  }
};

TEST(RateGroup, ReleasesAreAbsoluteAndDoNotDrift) {  // RG-01
  Config c;
  c.period_ns = kP;
  FakeLoop l(c);
  for (int k = 0; k < 1000; ++k) l.cycle(/*wake*/ 37'000 + (k % 7) * 1000, /*exec*/ 2'000'000);
  for (int k = 0; k < 1000; ++k) {
    EXPECT_EQ(l.indices[static_cast<std::size_t>(k)], static_cast<std::uint64_t>(k));
    // Start = release + this cycle's wake delay only: delays never accumulate.
    EXPECT_EQ(l.starts[static_cast<std::size_t>(k)], kT0 + k * kP + 37'000 + (k % 7) * 1000);
  }
  EXPECT_EQ(l.rg.overruns(), 0u);
  EXPECT_EQ(l.rg.skipped(), 0u);
  EXPECT_EQ(l.rg.next_release_ns(), kT0 + 1000 * kP);
}

TEST(RateGroup, OverrunSkipsMissedReleasesNeverBursts) {  // RG-02
  Config c;
  c.period_ns = kP;
  FakeLoop l(c);
  l.cycle(0, 1'000'000);           // cycle 0, fine
  l.cycle(0, 3 * kP + 10'000'000); // cycle 1 runs 3.1 periods: releases 2, 3, 4 pass
  EXPECT_EQ(l.rg.overruns(), 1u);
  EXPECT_EQ(l.rg.skipped(), 3u);
  l.cycle(0, 1'000'000);           // next cycle is release 5, on time
  l.cycle(0, 1'000'000);
  EXPECT_EQ(l.indices[2], 5u);
  EXPECT_EQ(l.indices[3], 6u);
  EXPECT_EQ(l.starts[2], kT0 + 5 * kP);
  // Never two cycles closer than a period: no catch-up burst.
  for (std::size_t i = 1; i < l.starts.size(); ++i) EXPECT_GE(l.starts[i] - l.starts[i - 1], kP);
}

TEST(RateGroup, OverrunByLessThanAPeriodSkipsOneRelease) {  // RG-02
  Config c;
  c.period_ns = kP;
  FakeLoop l(c);
  l.cycle(0, kP + 1);  // ends 1 ns after release 1
  EXPECT_EQ(l.rg.overruns(), 1u);
  EXPECT_EQ(l.rg.skipped(), 1u);
  EXPECT_EQ(l.rg.next_release_ns(), kT0 + 2 * kP);
  // Ending exactly at the release is on time.
  RateGroup g(c, 0);
  g.begin_cycle(0);
  EXPECT_FALSE(g.end_cycle(kP));
  EXPECT_EQ(g.next_release_ns(), kP);
}

TEST(RateGroup, LateWakeUpSkipsAndCounts) {  // RG-03
  Config c;
  c.period_ns = kP;
  RateGroup g(c, 0);
  CycleInfo i0 = g.begin_cycle(0);
  g.end_cycle(1000);
  EXPECT_EQ(i0.release_index, 0u);
  // The process was descheduled: wakes 2.5 periods after release 1.
  const CycleInfo i = g.begin_cycle(kP + 2 * kP + kP / 2);
  EXPECT_EQ(i.skipped, 2u);
  EXPECT_EQ(i.release_index, 3u);
  EXPECT_EQ(i.latency_ns, kP / 2);
  EXPECT_EQ(g.skipped(), 2u);
  EXPECT_EQ(g.overruns(), 0u);  // late wake-up is not an overrun of a cycle
  EXPECT_EQ(g.next_release_ns(), 4 * kP);
}

TEST(RateGroup, EarlyWakeIsCountedAndServed) {  // RG-03
  Config c;
  c.period_ns = kP;
  RateGroup g(c, 1000);
  const CycleInfo i = g.begin_cycle(900);
  EXPECT_EQ(i.release_index, 0u);
  EXPECT_EQ(i.latency_ns, 0);
  EXPECT_EQ(g.early_wakes(), 1u);
}

TEST(RateGroup, StatisticsMinMaxMeanHistogram) {  // RG-04
  Config c;
  c.period_ns = kP;
  c.exec_bin_ns = 1'000'000;
  c.latency_bin_ns = 10'000;
  FakeLoop l(c);
  const std::int64_t exec[] = {1'500'000, 2'500'000, 2'700'000, 40'000'000, 500'000};
  const std::int64_t wake[] = {5'000, 15'000, 25'000, 1'000'000, 0};
  for (int k = 0; k < 5; ++k) l.cycle(wake[k], exec[k]);
  const DurationStats& e = l.rg.exec_stats();
  EXPECT_EQ(e.count(), 5u);
  EXPECT_EQ(e.min_ns(), 500'000);
  EXPECT_EQ(e.max_ns(), 40'000'000);
  EXPECT_DOUBLE_EQ(e.mean_ns(), (1.5e6 + 2.5e6 + 2.7e6 + 40e6 + 0.5e6) / 5.0);
  EXPECT_EQ(e.histogram()[0], 1u);
  EXPECT_EQ(e.histogram()[1], 1u);
  EXPECT_EQ(e.histogram()[2], 2u);
  EXPECT_EQ(e.histogram()[kHistogramBins - 1], 1u);  // 40 ms is past 32 bins of 1 ms
  EXPECT_EQ(e.quantile_upper_ns(0.6), 3'000'000);
  const DurationStats& j = l.rg.latency_stats();
  EXPECT_EQ(j.min_ns(), 0);
  EXPECT_EQ(j.max_ns(), 1'000'000);
  EXPECT_EQ(j.histogram()[0], 2u);  // 0 and 5 us
  EXPECT_EQ(j.histogram()[1], 1u);
  EXPECT_EQ(j.histogram()[2], 1u);
  EXPECT_EQ(j.histogram()[kHistogramBins - 1], 1u);
  EXPECT_EQ(l.rg.cycles(), 5u);
}

TEST(RateGroup, DurationStatsEdgeCases) {  // RG-04
  DurationStats s(100);
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.mean_ns(), 0.0);
  EXPECT_EQ(s.quantile_upper_ns(0.5), 0);
  s.add(-5);
  EXPECT_EQ(s.negative(), 1u);
  EXPECT_EQ(s.histogram()[0], 1u);
  EXPECT_EQ(s.min_ns(), -5);
  DurationStats z(0);  // a zero bin width is replaced by 1 ns, not a division by zero
  z.add(3);
  EXPECT_EQ(z.histogram()[3], 1u);
}

TEST(RateGroup, InvalidPeriodIsFlagged) {  // RG-05
  Config c;
  c.period_ns = 0;
  RateGroup g(c, 0);
  EXPECT_FALSE(g.valid());
  EXPECT_EQ(g.period_ns(), 1);
  c.period_ns = kP;
  EXPECT_TRUE(RateGroup(c, 0).valid());
}

TEST(RateGroup, EndWithoutBeginIsIgnored) {  // RG-05
  Config c;
  RateGroup g(c, 0);
  EXPECT_FALSE(g.end_cycle(10 * c.period_ns));
  EXPECT_EQ(g.overruns(), 0u);
  EXPECT_EQ(g.exec_stats().count(), 0u);
}

}  // namespace
