// HIL: real SocketCAN on vcan0 (docs/sdd/hil.md). Asserts behaviour only (frames intact, in
// order, none lost); the round-trip figures are printed and written to JSON beside this
// binary, never asserted (HIL-07).
#include <gtest/gtest.h>

#include <linux/can.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "test/hil/can_echo_rtt/echo.hpp"

#ifndef SPINHOLD_HIL_OUT_DIR
#error "SPINHOLD_HIL_OUT_DIR (where the figures go) must be defined by the build"
#endif

namespace spinhold::hil {
namespace {

// HIL-04: without CAN the test says SKIPPED and why, unless the run promised CAN.
#define SPINHOLD_REQUIRE_CAN(iface)                                                       \
  do {                                                                                    \
    const std::string why = can_unavailable_reason(iface);                                \
    if (!why.empty()) {                                                                   \
      if (can_required()) FAIL() << "SPINHOLD_HIL_REQUIRE_CAN=1 but " << why;             \
      GTEST_SKIP() << why;                                                                \
    }                                                                                     \
  } while (false)

// HIL-03: vcan0 is up and carries CAN FD (MTU 72).
TEST(CanEchoRtt, InterfaceIsUpWithCanFdMtu) {
  const std::string iface = can_iface();
  SPINHOLD_REQUIRE_CAN(iface);
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(s, 0);
  ifreq req{};
  std::snprintf(req.ifr_name, IFNAMSIZ, "%s", iface.c_str());
  const int got = ioctl(s, SIOCGIFMTU, &req);
  close(s);
  ASSERT_EQ(got, 0) << std::strerror(errno);
  EXPECT_EQ(req.ifr_mtu, static_cast<int>(CANFD_MTU));
}

void check_ping_pong(bool fd, bool child_process, const char* what, const char* json_name) {
  const std::string iface = can_iface();
  EchoOptions options;
  options.frames = 2000;
  options.fd = fd;
  options.echo_in_child_process = child_process;
  const EchoRun run = run_echo(iface, options);
  ASSERT_TRUE(run.error.empty()) << run.error;
  EXPECT_EQ(run.sent, options.frames);
  EXPECT_EQ(run.received, options.frames);
  EXPECT_EQ(run.lost, 0U);
  EXPECT_EQ(run.corrupted, 0U);
  EXPECT_EQ(run.out_of_order, 0U);

  const LatencyStats stats = summarize(run.rtt_us);
  std::printf("%s echo round trip on %s: %zu frames, p50 %.1f us, p99 %.1f us, max %.1f us\n",
              what, iface.c_str(), stats.count, stats.p50_us, stats.p99_us, stats.max_us);
  const std::string path = std::string(SPINHOLD_HIL_OUT_DIR) + "/" + json_name;
  EXPECT_TRUE(write_stats_json(path, what, iface, stats))
      << "cannot write " << path << " (in the VM, share the build directory: --share)";
}

// HIL-05, HIL-07: classic frames (4..8 bytes) come back intact, in order, none lost.
TEST(CanEchoRtt, ClassicFramesComeBackIntactInOrder) {
  SPINHOLD_REQUIRE_CAN(can_iface());
  check_ping_pong(false, false, "classic", "can_echo_rtt_classic.json");
}

// HIL-05, HIL-07: CAN FD frames (12..64 bytes, bit-rate switch) come back intact and in order.
TEST(CanEchoRtt, FdFramesComeBackIntactInOrder) {
  SPINHOLD_REQUIRE_CAN(can_iface());
  check_ping_pong(true, false, "fd", "can_echo_rtt_fd.json");
}

// HIL-05, HIL-07: the same with the echo in a second process, as the simulator and
// spinhold-fsw are: the baseline of the two-process lockstep round trip (HIL-06).
TEST(CanEchoRtt, FdFramesComeBackIntactFromAnotherProcess) {
  SPINHOLD_REQUIRE_CAN(can_iface());
  check_ping_pong(true, true, "fd-process", "can_echo_rtt_fd_process.json");
}

// HIL-05: with 16 frames in flight (far below the socket buffers) nothing is lost or reordered.
TEST(CanEchoRtt, PipelinedStreamLosesNothing) {
  SPINHOLD_REQUIRE_CAN(can_iface());
  EchoOptions options;
  options.frames = 5000;
  options.fd = true;
  options.window = 16;
  const EchoRun run = run_echo(can_iface(), options);
  ASSERT_TRUE(run.error.empty()) << run.error;
  EXPECT_EQ(run.received, options.frames);
  EXPECT_EQ(run.lost, 0U);
  EXPECT_EQ(run.corrupted, 0U);
  EXPECT_EQ(run.out_of_order, 0U);
}

// The percentile rule the figures use (nearest rank), checked on a set with known ranks.
TEST(LatencyStats, NearestRankPercentiles) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(static_cast<double>(i));
  const LatencyStats s = summarize(v);
  EXPECT_EQ(s.count, 100U);
  EXPECT_EQ(s.p50_us, 50.0);
  EXPECT_EQ(s.p99_us, 99.0);
  EXPECT_EQ(s.max_us, 100.0);
  EXPECT_EQ(summarize({7.0}).p99_us, 7.0);
  EXPECT_EQ(summarize({}).count, 0U);
}

}  // namespace
}  // namespace spinhold::hil
