#pragma once
// Sample freshness: whether a sensor frame carries new data, judged by the sensor's own sample
// number (docs/icd.md: RATE_Sample, DRILL_Sample). A sensor slower than the cycle repeats its
// last sample in a new frame; a frozen sensor stops counting; a replayed or stale frame carries
// an older number. Only a number ahead of the last one used is new data. The sample clock
// dates each new sample on the FSW's time axis from its number (the ICD carries no sample
// times). Requirements MOD-2x in docs/sdd/modes.md.
#include <cstdint>

namespace spinhold::modes {

/// Largest step of the sample number accepted as new data (a 50 s gap at 20 Hz); beyond it,
/// or backwards, the sample is out of sequence.
inline constexpr std::uint32_t kMaxSampleStep = 1000;
/// In-sequence samples needed after an out-of-sequence one before its numbering is adopted
/// (a sensor that restarted its count): a single replayed frame is never adopted.
inline constexpr std::uint8_t kResyncSamples = 3;

enum class Freshness : std::uint8_t {
  kNew = 0,            ///< ahead of the last sample used by 1..kMaxSampleStep
  kRepeat = 1,         ///< the same sample again (a slower sensor): usable, not new data
  kOutOfSequence = 2,  ///< behind, or too far ahead: not usable
};

struct SampleTrack {
  std::uint32_t last{0};       ///< newest sample number accepted
  bool seen{false};            ///< a sample has been accepted since start
  std::uint32_t candidate{0};  ///< newest out-of-sequence number, a possible new numbering
  std::uint8_t candidate_run{0};  ///< in-sequence samples seen after the candidate
};

/// Classifies `sample` against the track and advances it (kNew, and a completed re-sync, make
/// it the last sample used).
Freshness classify(SampleTrack& track, std::uint32_t sample);

/// New samples over which the sample clock averages once settled (its memory).
inline constexpr int kClockMemorySamples = 256;
/// New samples the clock needs before it dates a sample (before, ages are zero).
inline constexpr int kClockLockSamples = 4;

/// A sensor's sample clock: its sample instants t(n) = t0 + n T fitted to the FSW times at
/// which each new sample was first seen, by an alpha-beta tracker whose gains are those of the
/// least-squares line over the samples so far (exact for noise-free data), floored at a
/// kClockMemorySamples-long memory. The fit passes through the mean delay from sample to
/// reception; the cycle quantises that delay uniformly over one period, so the sample's age is
/// its residual plus half a cycle. A delay common to all samples is not observable.
struct SampleClock {
  std::uint32_t last{0};  ///< number of the newest sample dated
  double time_s{0.0};     ///< its fitted instant on the FSW time axis
  double period_s{0.0};   ///< estimated sample period T (valid once count >= 2)
  double age_s{0.0};      ///< estimated age of the newest sample when it was first seen
  int count{0};           ///< samples in the fit (saturates at kClockMemorySamples)
};

/// Dates a new sample (classify() gave kNew) first seen at FSW time seen_s (non-decreasing),
/// the FSW cycle being cycle_s long. A number that does not follow the last one by 1 to
/// kMaxSampleStep (a re-synchronised numbering) restarts the fit. Returns the sample's age at
/// seen_s, in [0, period + 3 cycles]; 0 until the clock has kClockLockSamples samples.
double clock_update(SampleClock& clock, std::uint32_t sample, double seen_s, double cycle_s);

/// Longest run of cycles the sensor is expected to go without a new sample, from its period
/// (at least 0: a sensor at or above the cycle rate; 0 while the period is unknown).
int expected_gap_cycles(const SampleClock& clock, double cycle_s);

}  // namespace spinhold::modes
