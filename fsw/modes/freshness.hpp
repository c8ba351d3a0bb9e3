#pragma once
// Sample freshness: whether a sensor frame carries new data, judged by the sensor's own sample
// number (docs/icd.md: RATE_Sample, DRILL_Sample). A sensor slower than the cycle repeats its
// last sample in a new frame; a frozen sensor stops counting; a replayed or stale frame carries
// an older number. Only a number ahead of the last one used is new data. Requirements MOD-2x in
// docs/sdd/modes.md.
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

}  // namespace spinhold::modes
