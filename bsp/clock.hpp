#pragma once
// Time for the flight task: CLOCK_MONOTONIC in nanoseconds and absolute sleeps.
#include <cstdint>

namespace spinhold::bsp {

class Clock {
 public:
  virtual ~Clock() = default;
  /// Monotonic time, ns.
  [[nodiscard]] virtual std::int64_t now_ns() const = 0;
  /// Sleeps until the absolute monotonic time t_ns (returns at once if it is past). Returns
  /// false only if the sleep failed for a reason other than a signal (signals are retried).
  virtual bool sleep_until_ns(std::int64_t t_ns) = 0;
};

/// CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME).
class MonotonicClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const override;
  bool sleep_until_ns(std::int64_t t_ns) override;
};

/// CLOCK_MONOTONIC now, ns.
[[nodiscard]] std::int64_t monotonic_ns();

}  // namespace spinhold::bsp
