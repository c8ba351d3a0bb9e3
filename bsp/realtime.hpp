#pragma once
// Real-time process setup: lock memory (mlockall) and run under SCHED_FIFO.
#include <cstddef>
#include <cstdint>

namespace spinhold::bsp {

struct RtConfig {
  int priority{0};        ///< SCHED_FIFO priority 1..99; 0 = leave the scheduler alone
  bool lock_memory{true}; ///< mlockall(MCL_CURRENT | MCL_FUTURE) when priority > 0
  bool required{false};   ///< target: any failure is fatal (the caller must exit)
};

enum class RtStatus : std::uint8_t {
  kOk = 0,        ///< everything requested is in place (or nothing was requested)
  kDegraded,      ///< not permitted on this host: one warning printed, running without
  kFailed,        ///< required and not achieved, or an invalid priority: message filled
};

struct RtResult {
  RtStatus status{RtStatus::kOk};
  int err{0};               ///< errno of the first failure
  char message[160]{};      ///< what failed and why
};

/// Applies cfg to the calling process/thread. With required == false, a permission
/// failure prints exactly one warning (stderr) and returns kDegraded; with required == true
/// it returns kFailed and prints nothing (the caller reports and exits).
RtResult setup_realtime(const RtConfig& cfg);

}  // namespace spinhold::bsp
