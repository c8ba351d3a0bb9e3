// Monotonic clock, absolute sleeps, real-time setup on the host. Requirements: docs/sdd/bsp.md.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include "bsp/clock.hpp"
#include "bsp/realtime.hpp"

namespace {

using namespace spinhold::bsp;

TEST(Clock, MonotonicNeverGoesBack) {  // BSP-01
  MonotonicClock c;
  std::int64_t last = c.now_ns();
  EXPECT_GT(last, 0);
  for (int i = 0; i < 10000; ++i) {
    const std::int64_t t = c.now_ns();
    ASSERT_GE(t, last);
    last = t;
  }
}

TEST(Clock, AbsoluteSleepNeverReturnsEarly) {  // BSP-02
  MonotonicClock c;
  const std::int64_t t0 = c.now_ns();
  for (int k = 1; k <= 5; ++k) {
    const std::int64_t target = t0 + k * 2'000'000;
    ASSERT_TRUE(c.sleep_until_ns(target));
    EXPECT_GE(c.now_ns(), target);  // no upper bound: that would depend on machine load
  }
  const std::int64_t before = c.now_ns();
  ASSERT_TRUE(c.sleep_until_ns(before - 1'000'000'000));  // past: returns at once
  ASSERT_TRUE(c.sleep_until_ns(-1));
}

TEST(Realtime, NothingRequestedIsOk) {  // BSP-03
  const RtResult r = setup_realtime(RtConfig{});
  EXPECT_EQ(r.status, RtStatus::kOk);
}

TEST(Realtime, InvalidPriorityFails) {  // BSP-03
  RtConfig c;
  c.priority = 100;
  const RtResult r = setup_realtime(c);
  EXPECT_EQ(r.status, RtStatus::kFailed);
  EXPECT_NE(std::string(r.message).find("out of the SCHED_FIFO range"), std::string::npos);
}

// SCHED_FIFO in a forked child, so the test runner's own scheduling is never changed. The
// outcome depends on the host's permission; both outcomes are checked for what they promise.
TEST(Realtime, RequiredFailsHardOrSucceedsOptionalDegradesWithOneWarning) {  // BSP-04
  for (bool required : {true, false}) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      RtConfig c;
      c.priority = 10;
      c.lock_memory = false;
      c.required = required;
      const RtResult r = setup_realtime(c);
      int code = 1;
      if (r.status == RtStatus::kOk) code = 0;
      if (r.status == RtStatus::kFailed && required && r.err != 0 && r.message[0] != '\0') code = 10;
      if (r.status == RtStatus::kDegraded && !required && r.message[0] != '\0') code = 20;
      _exit(code);
    }
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    const int code = WEXITSTATUS(status);
    EXPECT_TRUE(code == 0 || code == (required ? 10 : 20)) << "required=" << required << " code " << code;
  }
}

}  // namespace
