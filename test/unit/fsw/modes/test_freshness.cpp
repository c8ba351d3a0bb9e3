// Sample freshness from the sensors' own sample numbers (MOD-2x, docs/sdd/modes.md).
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace spinhold::modes
