// In-memory bus: SocketCAN-like frame semantics for host tests. Requirements: docs/sdd/bsp.md.
#include <gtest/gtest.h>

#include <memory>
#include <thread>

#include "bsp/memory_bus.hpp"
#include "fsw/can/dictionary.hpp"

namespace {

using namespace spinhold;
using namespace spinhold::bsp;
using can::CanFrame;

class FakeClock final : public Clock {
 public:
  std::int64_t t{1000};
  std::int64_t now_ns() const override { return t; }
  bool sleep_until_ns(std::int64_t x) override {
    if (x > t) t = x;
    return true;
  }
};

CanFrame frame(std::uint32_t id, std::uint8_t len = 8, bool fd = true) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.flags = fd ? can::kFlagFd : 0;
  for (std::size_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(id + i);
  return f;
}

struct Bus : ::testing::Test {
  FakeClock clock;
  std::unique_ptr<MemoryBus> bus = std::make_unique<MemoryBus>(&clock);
  MemoryPort* open(std::initializer_list<std::uint32_t> ids, std::size_t depth = 64, bool fd = true) {
    const std::vector<std::uint32_t> v(ids);
    MemoryPortConfig c;
    c.ids = v.data();
    c.id_count = v.size();
    c.depth = depth;
    c.fd = fd;
    return bus->open_port(c);
  }
};

TEST_F(Bus, DeliversToOtherPortsNotToTheSender) {  // BSP-10
  MemoryPort* a = open({0x110});
  MemoryPort* b = open({0x110});
  MemoryPort* c = open({0x110});
  ASSERT_TRUE(a && b && c);
  clock.t = 777;
  ASSERT_EQ(a->send(frame(0x110)), TxStatus::kOk);
  CanFrame f;
  EXPECT_EQ(a->receive(f), RxStatus::kEmpty);  // loopback to self off, like CAN_RAW
  ASSERT_EQ(b->receive(f), RxStatus::kFrame);
  EXPECT_TRUE(can::same_content(f, frame(0x110)));
  EXPECT_EQ(f.time_ns, 777);
  ASSERT_EQ(c->receive(f), RxStatus::kFrame);
  EXPECT_EQ(b->receive(f), RxStatus::kEmpty);
  EXPECT_EQ(a->counters().tx_frames, 1u);
  EXPECT_EQ(b->counters().rx_frames, 1u);
}

TEST_F(Bus, ReceiveOwnWhenAsked) {  // BSP-10
  MemoryPortConfig cfg;
  cfg.accept_all = true;
  cfg.receive_own = true;
  MemoryPort* a = bus->open_port(cfg);
  ASSERT_NE(a, nullptr);
  ASSERT_EQ(a->send(frame(0x123)), TxStatus::kOk);
  CanFrame f;
  EXPECT_EQ(a->receive(f), RxStatus::kFrame);
}

TEST_F(Bus, FiltersOnIdentifiers) {  // BSP-11
  MemoryPort* tx = open({});
  MemoryPort* rx = open({0x110, 0x120});
  ASSERT_EQ(tx->send(frame(0x110)), TxStatus::kOk);
  ASSERT_EQ(tx->send(frame(0x130)), TxStatus::kOk);
  ASSERT_EQ(tx->send(frame(0x120)), TxStatus::kOk);
  CanFrame ext = frame(0x110);
  ext.flags |= can::kFlagExtended;  // 29-bit 0x110 is another identifier
  ASSERT_EQ(tx->send(ext), TxStatus::kOk);
  CanFrame f;
  ASSERT_EQ(rx->receive(f), RxStatus::kFrame);
  EXPECT_EQ(f.id, 0x110u);
  ASSERT_EQ(rx->receive(f), RxStatus::kFrame);
  EXPECT_EQ(f.id, 0x120u);
  EXPECT_EQ(rx->receive(f), RxStatus::kEmpty);
  EXPECT_EQ(rx->counters().rx_filtered, 2u);
}

TEST_F(Bus, BoundedQueueCountsOverflowAndKeepsOrder) {  // BSP-12
  MemoryPort* tx = open({});
  MemoryPort* rx = open({0x110}, 4);
  for (std::uint8_t k = 0; k < 7; ++k) {
    CanFrame f = frame(0x110);
    f.data[0] = k;
    ASSERT_EQ(tx->send(f), TxStatus::kOk);  // the sender never sees the receiver's overflow
  }
  EXPECT_EQ(rx->pending(), 4u);
  EXPECT_EQ(rx->counters().rx_dropped, 3u);
  CanFrame f;
  for (std::uint8_t k = 0; k < 4; ++k) {
    ASSERT_EQ(rx->receive(f), RxStatus::kFrame);
    EXPECT_EQ(f.data[0], k);  // oldest first; the newest were lost
  }
  // The ring wraps correctly after draining.
  for (std::uint8_t k = 10; k < 16; ++k) {
    CanFrame g = frame(0x110);
    g.data[0] = k;
    ASSERT_EQ(tx->send(g), TxStatus::kOk);
    ASSERT_EQ(rx->receive(f), RxStatus::kFrame);
    EXPECT_EQ(f.data[0], k);
  }
}

TEST_F(Bus, FdFramesOnlyReachFdPorts) {  // BSP-13
  MemoryPort* tx = open({});
  MemoryPort* classic = open({0x110}, 8, /*fd=*/false);
  MemoryPort* fd = open({0x110});
  ASSERT_EQ(tx->send(frame(0x110, 20)), TxStatus::kOk);
  ASSERT_EQ(tx->send(frame(0x110, 8, false)), TxStatus::kOk);
  CanFrame f;
  ASSERT_EQ(classic->receive(f), RxStatus::kFrame);
  EXPECT_FALSE(f.is_fd());
  EXPECT_EQ(classic->receive(f), RxStatus::kEmpty);
  EXPECT_EQ(fd->pending(), 2u);
  EXPECT_EQ(classic->send(frame(0x110, 20)), TxStatus::kInvalid);  // like a port without FD
}

TEST_F(Bus, InvalidFramesAreRefused) {  // BSP-13
  MemoryPort* tx = open({});
  EXPECT_EQ(tx->send(frame(0x800)), TxStatus::kInvalid);
  EXPECT_EQ(tx->send(frame(0x110, 9, false)), TxStatus::kInvalid);
  EXPECT_EQ(tx->send(frame(0x110, 13, true)), TxStatus::kInvalid);
  EXPECT_EQ(tx->counters().tx_frames, 0u);
}

TEST_F(Bus, InjectedTxFailuresAreCountedNotFatal) {  // BSP-14
  MemoryPort* tx = open({});
  MemoryPort* rx = open({0x110});
  tx->inject_tx_failure(TxStatus::kNoBuffer, 2);
  EXPECT_EQ(tx->send(frame(0x110)), TxStatus::kNoBuffer);
  EXPECT_EQ(tx->send(frame(0x110)), TxStatus::kNoBuffer);
  EXPECT_EQ(tx->send(frame(0x110)), TxStatus::kOk);
  tx->inject_tx_failure(TxStatus::kWouldBlock, 1);
  EXPECT_EQ(tx->send(frame(0x110)), TxStatus::kWouldBlock);
  EXPECT_EQ(tx->counters().tx_no_buffer, 2u);
  EXPECT_EQ(tx->counters().tx_would_block, 1u);
  EXPECT_EQ(tx->counters().tx_frames, 1u);
  EXPECT_EQ(rx->pending(), 1u);
}

TEST_F(Bus, BusOffAndRestart) {  // BSP-15
  MemoryPort* a = open({});
  MemoryPort* b = open({});
  EXPECT_FALSE(a->bus_state().bus_off);
  bus->inject_bus_off();
  bus->inject_bus_off();
  EXPECT_TRUE(a->bus_state().bus_off);
  EXPECT_TRUE(b->bus_state().bus_off);
  EXPECT_EQ(a->counters().bus_off_events, 1u);  // one event until restarted
  EXPECT_EQ(a->counters().error_frames, 2u);
  bus->inject_restart();
  EXPECT_FALSE(a->bus_state().bus_off);
}

TEST_F(Bus, PortLimitAndBadConfig) {  // BSP-16
  MemoryPortConfig bad;
  bad.depth = 0;
  EXPECT_EQ(bus->open_port(bad), nullptr);
  bad.depth = kMemoryPortMaxDepth + 1;
  EXPECT_EQ(bus->open_port(bad), nullptr);
  bad.depth = 4;
  bad.id_count = 2;  // ids missing
  EXPECT_EQ(bus->open_port(bad), nullptr);
  for (std::size_t i = 0; i < kMemoryBusMaxPorts; ++i) EXPECT_NE(open({}), nullptr);
  EXPECT_EQ(open({}), nullptr);
  MemoryPort closed;
  CanFrame f;
  EXPECT_EQ(closed.send(frame(0x110)), TxStatus::kError);
  EXPECT_EQ(closed.receive(f), RxStatus::kError);
}

TEST_F(Bus, WaitReadableWakesOnAFrameFromAnotherThread) {  // BSP-17
  MemoryPort* tx = open({});
  MemoryPort* rx = open({0x100});
  EXPECT_EQ(rx->wait_readable(0), WaitStatus::kTimeout);
  EXPECT_EQ(rx->wait_readable(1'000'000), WaitStatus::kTimeout);
  std::thread t([&] { EXPECT_EQ(tx->send(frame(0x100)), TxStatus::kOk); });
  // Generous bound: the test asserts the wake-up, not its latency.
  EXPECT_EQ(rx->wait_readable(10'000'000'000), WaitStatus::kReadable);
  t.join();
  CanFrame f;
  EXPECT_EQ(rx->receive(f), RxStatus::kFrame);
}

// The flight task's view: a protected dictionary frame through the bus, E2E checked.
TEST_F(Bus, DictionaryFramesEndToEnd) {  // BSP-10
  const auto ids = can::message_ids();
  MemoryPortConfig c;
  c.ids = ids.data();
  c.id_count = ids.size();
  MemoryPort* fsw = bus->open_port(c);
  MemoryPort* sim = open({});
  can::E2eP01ProtectState tx;
  can::E2eP01CheckState rx;
  for (std::uint32_t k = 0; k < 5; ++k) {
    can::CanFrame f;
    ASSERT_TRUE(can::encode_protected(can::LockstepTick{k}, tx, f).ok());
    ASSERT_EQ(sim->send(f), TxStatus::kOk);
    can::CanFrame g;
    ASSERT_EQ(fsw->receive(g), RxStatus::kFrame);
    can::LockstepTick t;
    const can::RxResult r = can::receive(&g, rx, t);
    EXPECT_EQ(t.step, k);
    EXPECT_EQ(r.e2e, k == 0 ? can::E2eStatus::kInitial : can::E2eStatus::kOk);
  }
}

}  // namespace
