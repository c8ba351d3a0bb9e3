#include "bsp/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace spinhold::bsp {

RtResult setup_realtime(const RtConfig& cfg) {
  RtResult r;
  if (cfg.priority == 0) return r;
  const int lo = sched_get_priority_min(SCHED_FIFO);
  const int hi = sched_get_priority_max(SCHED_FIFO);
  if (cfg.priority < lo || cfg.priority > hi) {
    r.status = RtStatus::kFailed;
    r.err = EINVAL;
    std::snprintf(r.message, sizeof r.message,
                  "real-time priority %d out of the SCHED_FIFO range %d..%d", cfg.priority, lo, hi);
    return r;
  }
  const char* what = nullptr;
  if (cfg.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    r.err = errno;
    what = "mlockall(MCL_CURRENT|MCL_FUTURE)";
  }
  sched_param sp{};
  sp.sched_priority = cfg.priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0 && what == nullptr) {
    r.err = errno;
    what = "sched_setscheduler(SCHED_FIFO)";
  }
  if (what == nullptr) return r;
  std::snprintf(r.message, sizeof r.message, "%s at priority %d failed: %s", what, cfg.priority,
                std::strerror(r.err));
  if (cfg.required) {
    r.status = RtStatus::kFailed;
  } else {
    r.status = RtStatus::kDegraded;
    std::fprintf(stderr, "spinhold: warning: %s; running without real-time guarantees\n",
                 r.message);
  }
  return r;
}

}  // namespace spinhold::bsp
