#include "fsw/modes/freshness.hpp"

namespace spinhold::modes {
namespace {

// Forward distance from `from` to `to` modulo 2^32: the counters wrap.
std::uint32_t ahead(std::uint32_t from, std::uint32_t to) { return to - from; }

bool in_step(std::uint32_t d) { return d >= 1u && d <= kMaxSampleStep; }

}  // namespace

Freshness classify(SampleTrack& t, const std::uint32_t sample) {
  if (!t.seen || in_step(ahead(t.last, sample))) {
    t.seen = true;
    t.last = sample;
    t.candidate_run = 0;
    return Freshness::kNew;
  }
  if (sample == t.last) return Freshness::kRepeat;
  // Out of sequence. Count it towards a new numbering only if it continues the previous
  // out-of-sequence sample (a repeat of it keeps the count: a slow sensor); adopt the
  // numbering after kResyncSamples such samples in a row.
  if (t.candidate_run > 0 && sample == t.candidate) return Freshness::kOutOfSequence;
  if (t.candidate_run > 0 && in_step(ahead(t.candidate, sample))) {
    ++t.candidate_run;
  } else {
    t.candidate_run = 1;
  }
  t.candidate = sample;
  if (t.candidate_run > kResyncSamples) {
    t.last = sample;
    t.candidate_run = 0;
    return Freshness::kNew;
  }
  return Freshness::kOutOfSequence;
}

}  // namespace spinhold::modes
