#pragma once
// Fixed-rate cycle scheduling, pure: the caller supplies the times (monotonic ns) and sleeps
// until next_release_ns() itself (bsp::Clock::sleep_until_ns). Releases are absolute,
// t0 + k * period, so they never drift. A cycle that ends after the next release (an
// overrun), or a wake-up later than one period, skips every release already past and counts
// it: the task never runs missed cycles back to back. Requirements: docs/sdd/rategroup.md.
#include <array>
#include <cstdint>

namespace spinhold::rategroup {

inline constexpr int kHistogramBins = 32;

/// min / max / mean / histogram of a duration series (ns). Bin i counts values in
/// [i * bin_ns, (i + 1) * bin_ns); the last bin also takes everything above; negative
/// values go to bin 0 and are counted in `negative`.
class DurationStats {
 public:
  explicit DurationStats(std::int64_t bin_ns = 1000) : bin_ns_(bin_ns > 0 ? bin_ns : 1) {}
  void add(std::int64_t v_ns);
  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] std::int64_t min_ns() const { return count_ ? min_ : 0; }
  [[nodiscard]] std::int64_t max_ns() const { return count_ ? max_ : 0; }
  [[nodiscard]] double mean_ns() const;
  [[nodiscard]] std::int64_t bin_ns() const { return bin_ns_; }
  [[nodiscard]] const std::array<std::uint64_t, kHistogramBins>& histogram() const { return hist_; }
  [[nodiscard]] std::uint64_t negative() const { return negative_; }
  /// Smallest bin upper edge below which at least fraction q (0..1] of the values lie
  /// (a histogram quantile; resolution one bin; INT64_MAX if it falls in the overflow bin).
  [[nodiscard]] std::int64_t quantile_upper_ns(double q) const;

 private:
  std::int64_t bin_ns_;
  std::uint64_t count_{0};
  std::int64_t min_{0};
  std::int64_t max_{0};
  // Sum in long double would be platform-dependent; int64 ns overflows after ~292 years.
  std::int64_t sum_{0};
  std::uint64_t negative_{0};
  std::array<std::uint64_t, kHistogramBins> hist_{};
};

struct Config {
  std::int64_t period_ns{100'000'000};  ///< 10 Hz
  std::int64_t exec_bin_ns{10'000};     ///< execution-time histogram bin width
  std::int64_t latency_bin_ns{10'000};  ///< start-latency (jitter) histogram bin width
};

/// What begin_cycle() tells the task about the cycle it is starting.
struct CycleInfo {
  std::uint64_t release_index{0};  ///< k of the release t0 + k * period being served
  std::int64_t release_ns{0};
  std::int64_t latency_ns{0};      ///< start time - release time (>= 0)
  std::uint64_t skipped{0};        ///< releases skipped just before this one (late wake-up)
};

class RateGroup {
 public:
  /// First release at start_ns. period_ns must be > 0 (else valid() is false and the
  /// group behaves as if the period were 1 ns).
  RateGroup(const Config& cfg, std::int64_t start_ns);

  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] std::int64_t period_ns() const { return period_; }
  /// Absolute time to sleep until before calling begin_cycle().
  [[nodiscard]] std::int64_t next_release_ns() const { return next_release_; }

  /// Starts a cycle at now_ns. If now_ns is one period or more past the next release, the
  /// releases already fully past are skipped (counted) and the latest one is served. A call
  /// before the release (early wake-up) serves it, with latency 0, and counts an early wake.
  CycleInfo begin_cycle(std::int64_t now_ns);

  /// Ends the cycle begun last at now_ns. Returns true if it overran (ended after the next
  /// release); then every release up to now_ns is skipped and counted.
  bool end_cycle(std::int64_t now_ns);

  [[nodiscard]] std::uint64_t cycles() const { return cycles_; }         ///< cycles begun
  [[nodiscard]] std::uint64_t overruns() const { return overruns_; }     ///< cycles that overran
  [[nodiscard]] std::uint64_t skipped() const { return skipped_; }       ///< releases skipped
  [[nodiscard]] std::uint64_t early_wakes() const { return early_wakes_; }
  [[nodiscard]] const DurationStats& exec_stats() const { return exec_; }
  [[nodiscard]] const DurationStats& latency_stats() const { return latency_; }

 private:
  std::int64_t period_;
  bool valid_;
  std::int64_t t0_;
  std::int64_t next_release_;
  std::int64_t cycle_start_{0};
  bool in_cycle_{false};
  std::uint64_t cycles_{0};
  std::uint64_t overruns_{0};
  std::uint64_t skipped_{0};
  std::uint64_t early_wakes_{0};
  DurationStats exec_;
  DurationStats latency_;
};

}  // namespace spinhold::rategroup
