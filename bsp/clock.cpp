#include "bsp/clock.hpp"

#include <cerrno>
#include <ctime>

namespace spinhold::bsp {

std::int64_t monotonic_ns() {
  timespec ts{};
  // CLOCK_MONOTONIC cannot fail with a valid pointer; a zero result would show up at once.
  if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) return 0;
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t MonotonicClock::now_ns() const { return monotonic_ns(); }

bool MonotonicClock::sleep_until_ns(std::int64_t t_ns) {
  if (t_ns < 0) return true;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  // An absolute deadline makes retrying after a signal exact: no drift accumulates.
  for (;;) {
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) return true;
    if (rc != EINTR) return false;
  }
}

}  // namespace spinhold::bsp
