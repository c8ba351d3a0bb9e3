// HIL: bsp::SocketCanPort on a real CAN interface (vcan0), run through test/hil/vm/run-in-vm.sh
// where the host kernel has no CAN. Without CAN outside the harness every test reports
// SKIPPED with the reason; inside it (SPINHOLD_HIL_REQUIRE_CAN=1) missing CAN fails.
// Requirements: docs/sdd/bsp.md (BSP-2x). No timing is asserted.
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "bsp/clock.hpp"
#include "bsp/socketcan.hpp"
#include "fsw/can/dictionary.hpp"
#include "test/hil/can_echo_rtt/echo.hpp"

namespace {

using namespace spinhold;
using namespace spinhold::bsp;
using can::CanFrame;

#define REQUIRE_CAN()                                                                       \
  do {                                                                                      \
    const std::string why = hil::can_unavailable_reason(hil::can_iface());                  \
    if (!why.empty()) {                                                                     \
      if (hil::can_required()) FAIL() << "SPINHOLD_HIL_REQUIRE_CAN=1 but " << why;          \
      GTEST_SKIP() << why;                                                                  \
    }                                                                                       \
  } while (false)

// Test-only identifiers, clear of the dictionary and of the echo test's 0x7A0/0x7A1.
constexpr std::uint32_t kA = 0x6A0, kB = 0x6A1, kC = 0x6A2;

CanFrame frame(std::uint32_t id, std::uint8_t len, bool fd, std::uint8_t seed = 0) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.flags = fd ? static_cast<std::uint8_t>(can::kFlagFd | can::kFlagBrs) : std::uint8_t{0};
  for (std::size_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(seed + i * 13);
  return f;
}

struct Ports : ::testing::Test {
  SocketCanPort tx, rx;
  std::string iface = hil::can_iface();
  void open_pair(std::initializer_list<std::uint32_t> ids, int rcvbuf = 0, bool arrival = false) {
    SocketCanConfig t;
    t.iface = iface.c_str();
    const OpenResult a = tx.open(t);
    ASSERT_TRUE(a.ok()) << a.message;
    const std::vector<std::uint32_t> v(ids);
    SocketCanConfig r;
    r.iface = iface.c_str();
    r.ids = v.data();
    r.id_count = v.size();
    r.rcvbuf_bytes = rcvbuf;
    r.arrival_time = arrival;
    const OpenResult b = rx.open(r);
    ASSERT_TRUE(b.ok()) << b.message;
  }
  // Drains rx until nothing arrives for 200 ms (generous under TCG; not a timing assertion).
  std::vector<CanFrame> drain() {
    std::vector<CanFrame> got;
    for (;;) {
      CanFrame f;
      const RxStatus s = rx.receive(f);
      if (s == RxStatus::kFrame) {
        got.push_back(f);
        continue;
      }
      EXPECT_EQ(s, RxStatus::kEmpty);
      if (rx.wait_readable(200'000'000) != WaitStatus::kReadable) return got;
    }
  }
};

TEST_F(Ports, FilterPassesOnlyTheConfiguredStandardIds) {  // BSP-21
  REQUIRE_CAN();
  open_pair({kA, kC});
  ASSERT_EQ(tx.send(frame(kA, 8, false)), TxStatus::kOk);
  ASSERT_EQ(tx.send(frame(kB, 8, false)), TxStatus::kOk);
  CanFrame ext = frame(kA, 8, false);
  ext.flags |= can::kFlagExtended;  // 29-bit 0x6A0 is another identifier
  ASSERT_EQ(tx.send(ext), TxStatus::kOk);
  ASSERT_EQ(tx.send(frame(kC, 16, true)), TxStatus::kOk);
  const auto got = drain();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].id, kA);
  EXPECT_EQ(got[1].id, kC);
  // The sender receives nothing: no filter ids and no own messages (CAN_RAW default).
  CanFrame f;
  EXPECT_EQ(tx.receive(f), RxStatus::kEmpty);
  EXPECT_EQ(tx.counters().tx_frames, 4u);
}

TEST_F(Ports, ClassicAndFdFramesArriveIntactWithMonotonicReceiveTime) {  // BSP-22, BSP-25
  REQUIRE_CAN();
  open_pair({kA});
  const std::uint8_t lens[] = {0, 1, 8, 12, 16, 20, 24, 32, 48, 64};
  std::vector<CanFrame> sent;
  const std::int64_t t0 = monotonic_ns();
  for (std::uint8_t k = 0; k < 3; ++k) {
    sent.push_back(frame(kA, static_cast<std::uint8_t>(k * 3), false, k));
  }
  for (std::uint8_t len : lens) sent.push_back(frame(kA, len, true, len));
  for (const CanFrame& f : sent) ASSERT_EQ(tx.send(f), TxStatus::kOk);
  const auto got = drain();
  const std::int64_t t1 = monotonic_ns();
  ASSERT_EQ(got.size(), sent.size());
  std::int64_t last = t0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_TRUE(can::same_content(got[i], sent[i])) << i;
    EXPECT_GE(got[i].time_ns, last);
    EXPECT_LE(got[i].time_ns, t1);
    last = got[i].time_ns;
  }
  EXPECT_EQ(rx.counters().rx_frames, sent.size());
}

// With arrival_time, time_ns is when the frame reached the socket: two frames sent 20 ms
// apart and read together are stamped at least 20 ms apart (their dequeue times would be
// microseconds apart), in order, inside the send-to-drain window. A lower bound from a sleep
// the test itself makes, not a timing figure.
TEST_F(Ports, ArrivalTimeIsWhenTheFrameReachedTheSocket) {  // BSP-27
  REQUIRE_CAN();
  open_pair({kA}, 0, true);
  MonotonicClock clock;
  const std::int64_t t0 = monotonic_ns();
  ASSERT_EQ(tx.send(frame(kA, 8, false, 1)), TxStatus::kOk);
  const std::int64_t gap_ns = 20'000'000;
  ASSERT_TRUE(clock.sleep_until_ns(monotonic_ns() + gap_ns));
  ASSERT_EQ(tx.send(frame(kA, 8, false, 2)), TxStatus::kOk);
  const auto got = drain();
  const std::int64_t t1 = monotonic_ns();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_GE(got[0].time_ns, t0);
  EXPECT_GE(got[1].time_ns - got[0].time_ns, gap_ns);
  EXPECT_LE(got[1].time_ns, t1);
}

TEST_F(Ports, DictionaryFramesPassEndToEnd) {  // BSP-22
  REQUIRE_CAN();
  SocketCanConfig t;
  t.iface = iface.c_str();
  ASSERT_TRUE(tx.open(t).ok());
  const auto ids = can::message_ids();
  SocketCanConfig r;
  r.iface = iface.c_str();
  r.ids = ids.data();
  r.id_count = ids.size();
  ASSERT_TRUE(rx.open(r).ok());
  can::E2eP01ProtectState ps;
  can::E2eP01CheckState cs;
  for (std::uint32_t k = 0; k < 5; ++k) {
    can::RateTelemetry m;
    m.sample = k;
    m.rate_radps = Vec3(8.6e-4, -1e-5 * k, 2e-9);
    CanFrame f;
    ASSERT_TRUE(can::encode_protected(m, ps, f).ok());
    ASSERT_EQ(tx.send(f), TxStatus::kOk);
    ASSERT_EQ(rx.wait_readable(2'000'000'000), WaitStatus::kReadable);
    CanFrame g;
    ASSERT_EQ(rx.receive(g), RxStatus::kFrame);
    can::RateTelemetry out;
    const can::RxResult res = can::receive(&g, cs, out);
    EXPECT_TRUE(res.codec.ok());
    EXPECT_EQ(res.e2e, k == 0 ? can::E2eStatus::kInitial : can::E2eStatus::kOk);
    EXPECT_EQ(out.sample, k);
  }
}

TEST_F(Ports, ReadsNeverBlock) {  // BSP-23
  REQUIRE_CAN();
  open_pair({kA});
  CanFrame f;
  const std::int64_t t0 = monotonic_ns();
  for (int i = 0; i < 100; ++i) ASSERT_EQ(rx.receive(f), RxStatus::kEmpty);
  EXPECT_EQ(rx.wait_readable(0), WaitStatus::kTimeout);
  EXPECT_EQ(rx.wait_readable(1'000'000), WaitStatus::kTimeout);
  // 100 empty reads and two waits return: a blocking read would hang here until the ctest
  // timeout, so reaching this line is the assertion (no bound on how fast).
  EXPECT_GE(monotonic_ns(), t0);
  ASSERT_EQ(tx.send(frame(kA, 8, false)), TxStatus::kOk);
  EXPECT_EQ(rx.wait_readable(2'000'000'000), WaitStatus::kReadable);
  EXPECT_EQ(rx.receive(f), RxStatus::kFrame);
}

TEST_F(Ports, ReceiveQueueOverflowIsCountedExactly) {  // BSP-24
  REQUIRE_CAN();
  open_pair({kA}, /*rcvbuf=*/1);  // the kernel raises it to its minimum
  // Fewer frames than the kernel's input backlog, so every loss is a socket-queue loss.
  constexpr std::uint32_t kBurst = 600;
  std::uint32_t sent = 0;
  for (std::uint32_t k = 0; k < kBurst; ++k) {
    const TxStatus s = tx.send(frame(kA, 64, true, static_cast<std::uint8_t>(k)));
    if (s == TxStatus::kOk) ++sent;
    // Full transmit queue is counted, never fatal.
    ASSERT_TRUE(s == TxStatus::kOk || s == TxStatus::kWouldBlock || s == TxStatus::kNoBuffer);
  }
  auto got = drain();
  // The kernel stamps each queued frame with the socket's drop count so far: losses after
  // the last queued frame become known with the next frame, so send one more.
  ASSERT_EQ(tx.send(frame(kA, 8, false)), TxStatus::kOk);
  ++sent;
  const auto marker = drain();
  ASSERT_EQ(marker.size(), 1u);
  got.push_back(marker[0]);
  const PortCounters& c = rx.counters();
  std::printf("sent %u, received %zu, dropped %llu, tx would-block %llu, no-buffer %llu\n", sent,
              got.size(), static_cast<unsigned long long>(c.rx_dropped),
              static_cast<unsigned long long>(tx.counters().tx_would_block),
              static_cast<unsigned long long>(tx.counters().tx_no_buffer));
  EXPECT_GT(c.rx_dropped, 0u) << "a minimal receive buffer must overflow with " << kBurst << " FD frames";
  EXPECT_EQ(got.size() + c.rx_dropped, sent);
  EXPECT_EQ(tx.counters().tx_frames + tx.counters().tx_would_block + tx.counters().tx_no_buffer, kBurst + 1);
}

// vcan has no controller, but an error frame written by another CAN_RAW socket reaches every
// socket whose error mask matches, as a controller's would.
class ErrorFrames : public Ports {
 protected:
  int raw_ = -1;
  void TearDown() override {
    if (raw_ >= 0) close(raw_);
  }
  // Returns an empty string, or why the kernel refused to carry the error frame.
  std::string inject(canid_t err_class, std::uint8_t d1 = 0) {
    if (raw_ < 0) {
      raw_ = socket(PF_CAN, SOCK_RAW, CAN_RAW);
      sockaddr_can a{};
      a.can_family = AF_CAN;
      a.can_ifindex = static_cast<int>(if_nametoindex(iface.c_str()));
      if (raw_ < 0 || bind(raw_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        return std::string("raw socket: ") + std::strerror(errno);
      }
    }
    can_frame e{};
    e.can_id = CAN_ERR_FLAG | err_class;
    e.len = CAN_ERR_DLC;
    e.data[1] = d1;
    if (write(raw_, &e, sizeof e) != static_cast<ssize_t>(sizeof e)) {
      return std::string("writing an error frame: ") + std::strerror(errno);
    }
    return {};
  }
};

TEST_F(ErrorFrames, BusOffControllerStateAndRestart) {  // BSP-26
  REQUIRE_CAN();
  open_pair({kA});
  const std::string why = inject(CAN_ERR_BUSOFF);
  if (!why.empty()) GTEST_SKIP() << "this kernel's vcan does not carry error frames: " << why;
  ASSERT_EQ(tx.send(frame(kA, 8, false)), TxStatus::kOk);  // a data frame after the error
  auto got = drain();
  ASSERT_EQ(got.size(), 1u) << "the error frame must be consumed, never returned as data";
  EXPECT_EQ(got[0].id, kA);
  EXPECT_TRUE(rx.bus_state().bus_off);
  EXPECT_EQ(rx.counters().error_frames, 1u);
  EXPECT_EQ(rx.counters().bus_off_events, 1u);
  ASSERT_EQ(inject(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE), "");
  (void)drain();
  EXPECT_TRUE(rx.bus_state().error_passive);
  ASSERT_EQ(inject(CAN_ERR_RESTARTED), "");
  (void)drain();
  EXPECT_FALSE(rx.bus_state().bus_off);
  EXPECT_FALSE(rx.bus_state().error_passive);
  EXPECT_EQ(rx.counters().error_frames, 3u);
}

TEST(SocketCanOpen, FdOnTheInterfaceAndMissingInterfaceReported) {  // BSP-20
  REQUIRE_CAN();
  SocketCanPort p;
  SocketCanConfig c;
  c.iface = "spinholdnone0";
  const OpenResult r = p.open(c);
  EXPECT_EQ(r.status, OpenStatus::kNoInterface);
  EXPECT_NE(std::string(r.message).find("spinholdnone0"), std::string::npos);
  const std::string iface = hil::can_iface();
  c.iface = iface.c_str();
  ASSERT_TRUE(p.open(c).ok());  // vcan0 has MTU 72: CAN FD accepted
  EXPECT_TRUE(p.is_open());
}

}  // namespace
