// Sample freshness from the sensors' own sample numbers (MOD-2x, docs/sdd/modes.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "fsw/modes/freshness.hpp"

namespace spinhold::modes {
namespace {

// MOD-20: the first sample is new; a step of 1..kMaxSampleStep is new; the same number again
// is a repeat (usable, not new data), and so on through the wrap of the 32-bit counter.
TEST(Freshness, NewRepeatAndWrap) {
  SampleTrack t;
  EXPECT_EQ(classify(t, 0xFFFFFFFEu), Freshness::kNew);
  EXPECT_EQ(classify(t, 0xFFFFFFFEu), Freshness::kRepeat);
  EXPECT_EQ(classify(t, 0xFFFFFFFFu), Freshness::kNew);
  EXPECT_EQ(classify(t, 1u), Freshness::kNew);  // across the wrap, a step of 2 (a loss)
  EXPECT_EQ(classify(t, 1u + kMaxSampleStep), Freshness::kNew);
  EXPECT_EQ(t.last, 1u + kMaxSampleStep);
}

// MOD-21: an older sample (a replayed or delayed frame) or a jump beyond kMaxSampleStep is out
// of sequence and leaves the track where it was: a single replayed frame is never adopted.
TEST(Freshness, ReplayAndJumpAreOutOfSequence) {
  SampleTrack t;
  for (std::uint32_t s = 100; s <= 110; ++s) ASSERT_EQ(classify(t, s), Freshness::kNew);
  EXPECT_EQ(classify(t, 60u), Freshness::kOutOfSequence);   // replay of an old frame
  EXPECT_EQ(classify(t, 111u), Freshness::kNew);
  EXPECT_EQ(classify(t, 111u + kMaxSampleStep + 1u), Freshness::kOutOfSequence);
  EXPECT_EQ(classify(t, 112u), Freshness::kNew);
  EXPECT_EQ(t.last, 112u);
}

// MOD-22: a sensor that restarted its numbering is adopted after kResyncSamples further
// in-sequence samples (repeats of a slow sensor do not break the count); until then its
// samples are out of sequence.
TEST(Freshness, RestartedNumberingIsAdopted) {
  SampleTrack t;
  for (std::uint32_t s = 5000; s <= 5010; ++s) ASSERT_EQ(classify(t, s), Freshness::kNew);
  EXPECT_EQ(classify(t, 0u), Freshness::kOutOfSequence);
  EXPECT_EQ(classify(t, 0u), Freshness::kOutOfSequence);  // repeat of the candidate
  for (std::uint32_t s = 1; s < kResyncSamples; ++s)
    EXPECT_EQ(classify(t, s), Freshness::kOutOfSequence);
  EXPECT_EQ(classify(t, kResyncSamples), Freshness::kNew);
  EXPECT_EQ(t.last, kResyncSamples);
  EXPECT_EQ(classify(t, kResyncSamples), Freshness::kRepeat);
  EXPECT_EQ(classify(t, kResyncSamples + 1u), Freshness::kNew);
}

// MOD-22: out-of-sequence samples that do not continue one another never resynchronise.
TEST(Freshness, ScatteredOldSamplesNeverAdopted) {
  SampleTrack t;
  ASSERT_EQ(classify(t, 9000u), Freshness::kNew);
  for (std::uint32_t i = 0; i < 50; ++i)
    EXPECT_EQ(classify(t, 10u * (50u - i)), Freshness::kOutOfSequence);  // decreasing
  EXPECT_EQ(t.last, 9000u);
}

// MOD-23: the sample clock is exact on noise-free data: samples seen a constant time after
// they are taken, numbers skipping (lost samples), give the period to rounding and the
// constant half-cycle age; a numbering that jumps restarts the fit.
TEST(SampleClock, ExactOnNoiseFreeData) {
  constexpr double kCycle = 0.1, kPeriod = 1.0 / 7.3;
  SampleClock c;
  constexpr std::uint32_t kStart = 0xFFFFFF00u;  // the numbering wraps on the way
  std::uint32_t n = kStart;
  for (int i = 0; i < 400; ++i) {
    n += (i % 5 == 3) ? 3u : 1u;
    const double seen = 12.0 + kPeriod * static_cast<double>(n - kStart);
    const double age = clock_update(c, n, seen, kCycle);
    if (i + 1 >= kClockLockSamples) EXPECT_NEAR(age, 0.5 * kCycle, 1e-9) << i;
    else EXPECT_EQ(age, 0.0) << i;
  }
  EXPECT_NEAR(c.period_s, kPeriod, 1e-12);
  EXPECT_EQ(expected_gap_cycles(c, kCycle), 1);
  clock_update(c, n + 5000u, 100.0, kCycle);  // beyond kMaxSampleStep: a new numbering
  EXPECT_EQ(c.count, 1);
  EXPECT_EQ(clock_update(c, n + 5001u, 100.1, kCycle), 0.0);
  EXPECT_EQ(expected_gap_cycles(c, kCycle), 0);  // not locked yet
}

// MOD-23: a sensor at any rate the ICD allows (1-20 Hz), seen through the FSW's cycle (the
// newest sample of each cycle) with 10 % of its frames lost: the period comes out within
// 0.5 %, and the ages it gives follow the true ages (time since the sample was taken) up to
// a constant under half a cycle (the mean delay beyond half a cycle, not observable: at 1 Hz
// in step with the cycle the samples come at no delay) with a jitter under 10 % of a cycle
// (samples seen a cycle late after a lost frame move the fit by alpha of it); so the sample
// instants they place on the FSW's time axis are where they were taken. Independent route:
// the sensor's true sample instants.
TEST(SampleClock, DatesSamplesAtAnyIcdRateUnderLoss) {
  constexpr double kCycle = 0.1;
  for (const double rate_hz : {1.0, 5.0, 7.0, 10.0, 13.0, 14.5245, 20.0}) {
    const double period = 1.0 / rate_hz, phase = 0.3 * period;
    SampleClock c;
    std::uint64_t rng = 12345;
    long last = -1;
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int k = 1; k <= 12000; ++k) {
      const double now = k * kCycle;
      const long newest = static_cast<long>(std::floor((now - phase) / period + 1e-9));
      rng = rng * 6364136223846793005ull + 1442695040888963407ull;
      const bool lost = (rng >> 33) % 10 == 0;
      if (lost || newest < 0 || newest <= last) continue;
      last = newest;
      const double age = clock_update(c, static_cast<std::uint32_t>(newest), now, kCycle);
      const double true_age = now - (phase + static_cast<double>(newest) * period);
      if (c.count < kClockMemorySamples) continue;  // settled
      const double e = age - true_age;
      sum += e;
      sum2 += e * e;
      ++n;
    }
    ASSERT_GT(n, 100) << rate_hz;
    const double mean = sum / n, jitter = std::sqrt(std::max(sum2 / n - mean * mean, 0.0));
    std::printf("%7.4f Hz: period error %.2e, age offset %.4f s, jitter %.5f s\n", rate_hz,
                c.period_s / period - 1.0, mean, jitter);
    EXPECT_NEAR(c.period_s, period, 5e-3 * period) << rate_hz;
    EXPECT_LE(std::abs(mean), 0.5 * kCycle) << rate_hz;
    EXPECT_LE(jitter, 0.1 * kCycle) << rate_hz;
  }
}

// MOD-24: the cycles a sensor goes without a new sample between two, from its period.
TEST(SampleClock, ExpectedGap) {
  constexpr double kCycle = 0.1;
  for (const auto& [rate_hz, gap] : {std::pair{1.0, 9}, {5.0, 1}, {7.0, 1}, {10.0, 0}, {20.0, 0}}) {
    SampleClock c;
    for (std::uint32_t n = 0; n < 10; ++n) clock_update(c, n, n / rate_hz, kCycle);
    EXPECT_EQ(expected_gap_cycles(c, kCycle), gap) << rate_hz;
  }
  EXPECT_EQ(expected_gap_cycles(SampleClock{}, kCycle), 0);
}

}  // namespace
}  // namespace spinhold::modes
