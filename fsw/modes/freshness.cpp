#include "fsw/modes/freshness.hpp"

#include <algorithm>
#include <cmath>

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

double clock_update(SampleClock& c, const std::uint32_t sample, const double seen_s,
                    const double cycle_s) {
  const std::uint32_t step = ahead(c.last, sample);
  if (c.count == 0 || !in_step(step)) {
    c = SampleClock{sample, seen_s, 0.0, 0.0, 1};
    return 0.0;
  }
  const double d = static_cast<double>(step);
  if (c.count == 1) {  // the line through two points
    c.period_s = (seen_s - c.time_s) / d;
    c.time_s = seen_s;
  } else {
    // Alpha-beta gains of the least-squares line over k points (k = count + 1), floored at
    // the kClockMemorySamples-point ones: a growing window that becomes a fading one.
    const double k = static_cast<double>(std::min(c.count + 1, kClockMemorySamples));
    const double alpha = 2.0 * (2.0 * k - 1.0) / (k * (k + 1.0));
    const double beta = 6.0 / (k * (k + 1.0));
    const double predicted_s = c.time_s + d * c.period_s;
    const double residual_s = seen_s - predicted_s;
    c.time_s = predicted_s + alpha * residual_s;
    c.period_s += beta * residual_s / d;
  }
  c.last = sample;
  c.count = std::min(c.count + 1, kClockMemorySamples);
  if (c.count < kClockLockSamples || !(c.period_s > 0.0)) {
    c.age_s = 0.0;
  } else {
    const double age = seen_s - c.time_s + 0.5 * cycle_s;
    c.age_s = std::isfinite(age) ? std::clamp(age, 0.0, c.period_s + 3.0 * cycle_s) : 0.0;
  }
  return c.age_s;
}

int expected_gap_cycles(const SampleClock& c, const double cycle_s) {
  if (c.count < kClockLockSamples || !(c.period_s > 0.0) || !(cycle_s > 0.0)) return 0;
  // Cycles without a new sample between two samples; the tenth of a cycle absorbs the
  // estimate's noise about a period of a whole number of cycles.
  const double gap = std::ceil(c.period_s / cycle_s - 0.1) - 1.0;
  return static_cast<int>(std::clamp(gap, 0.0, 1000.0));
}

}  // namespace spinhold::modes
