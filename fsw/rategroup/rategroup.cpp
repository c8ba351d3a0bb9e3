#include "fsw/rategroup/rategroup.hpp"

#include <limits>

namespace spinhold::rategroup {

void DurationStats::add(std::int64_t v_ns) {
  if (count_ == 0 || v_ns < min_) min_ = v_ns;
  if (count_ == 0 || v_ns > max_) max_ = v_ns;
  ++count_;
  sum_ += v_ns;
  std::int64_t bin = 0;
  if (v_ns < 0) {
    ++negative_;
  } else {
    bin = v_ns / bin_ns_;
    if (bin >= kHistogramBins) bin = kHistogramBins - 1;  // overflow bin, documented
  }
  ++hist_[static_cast<std::size_t>(bin)];
}

double DurationStats::mean_ns() const {
  return count_ == 0 ? 0.0 : static_cast<double>(sum_) / static_cast<double>(count_);
}

std::int64_t DurationStats::quantile_upper_ns(double q) const {
  if (count_ == 0) return 0;
  const double need = q * static_cast<double>(count_);
  std::uint64_t acc = 0;
  for (int i = 0; i < kHistogramBins - 1; ++i) {
    acc += hist_[static_cast<std::size_t>(i)];
    if (static_cast<double>(acc) >= need) return (i + 1) * bin_ns_;
  }
  return std::numeric_limits<std::int64_t>::max();
}

RateGroup::RateGroup(const Config& cfg, std::int64_t start_ns)
    : period_(cfg.period_ns > 0 ? cfg.period_ns : 1),
      valid_(cfg.period_ns > 0),
      t0_(start_ns),
      next_release_(start_ns),
      exec_(cfg.exec_bin_ns),
      latency_(cfg.latency_bin_ns) {}

CycleInfo RateGroup::begin_cycle(std::int64_t now_ns) {
  CycleInfo info;
  if (now_ns < next_release_) {
    ++early_wakes_;
  } else if (now_ns - next_release_ >= period_) {
    const std::int64_t missed = (now_ns - next_release_) / period_;
    next_release_ += missed * period_;
    skipped_ += static_cast<std::uint64_t>(missed);
    info.skipped = static_cast<std::uint64_t>(missed);
  }
  info.release_ns = next_release_;
  info.release_index = static_cast<std::uint64_t>((next_release_ - t0_) / period_);
  info.latency_ns = now_ns > next_release_ ? now_ns - next_release_ : 0;
  latency_.add(info.latency_ns);
  cycle_start_ = now_ns;
  in_cycle_ = true;
  ++cycles_;
  next_release_ += period_;
  return info;
}

bool RateGroup::end_cycle(std::int64_t now_ns) {
  if (!in_cycle_) return false;
  in_cycle_ = false;
  exec_.add(now_ns - cycle_start_);
  if (now_ns <= next_release_) return false;
  ++overruns_;
  // Skip every release at or before now: the next cycle starts at the first future one.
  const std::int64_t missed = (now_ns - next_release_) / period_ + 1;
  next_release_ += missed * period_;
  skipped_ += static_cast<std::uint64_t>(missed);
  return true;
}

}  // namespace spinhold::rategroup
