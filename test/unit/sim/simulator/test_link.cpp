// SIM-04 (link to the FSW): a port link that may wait delivers the next data frame within
// the time it was given, past wake-ups that brought only error frames.
#include <gtest/gtest.h>

#include <deque>

#include "sim/simulator/link.hpp"

namespace sim = spinhold::simulator;
namespace bsp = spinhold::bsp;
namespace can = spinhold::can;

namespace {

// A port whose receive queue is a script: kEmpty stands for an error frame the port consumed.
class ScriptedPort final : public bsp::CanPort {
 public:
  std::deque<bsp::RxStatus> script;
  int waits{0};
  bsp::TxStatus send(const can::CanFrame&) override { return bsp::TxStatus::kOk; }
  bsp::RxStatus receive(can::CanFrame& out) override {
    if (script.empty()) return bsp::RxStatus::kEmpty;
    const bsp::RxStatus s = script.front();
    script.pop_front();
    if (s == bsp::RxStatus::kFrame) out.id = 0x130;
    return s;
  }
  bsp::WaitStatus wait_readable(std::int64_t) override {
    ++waits;
    return script.empty() ? bsp::WaitStatus::kTimeout : bsp::WaitStatus::kReadable;
  }
  const bsp::PortCounters& counters() const override { return counters_; }
  bsp::BusState bus_state() const override { return {}; }

 private:
  bsp::PortCounters counters_{};
};

TEST(PortLink, WaitsAgainAfterAWakeUpWithOnlyAnErrorFrame) {
  ScriptedPort port;
  port.script = {bsp::RxStatus::kEmpty, bsp::RxStatus::kEmpty, bsp::RxStatus::kFrame};
  sim::PortLink link(port);
  can::CanFrame f;
  ASSERT_TRUE(link.receive(f, 1'000'000'000));
  EXPECT_EQ(f.id, 0x130u);
  EXPECT_EQ(port.waits, 3);
}

TEST(PortLink, GivesUpOnATimeoutOrAReadError) {
  ScriptedPort port;
  sim::PortLink link(port);
  can::CanFrame f;
  EXPECT_FALSE(link.receive(f, 1'000'000));  // nothing comes
  port.script = {bsp::RxStatus::kError};
  EXPECT_FALSE(link.receive(f, 1'000'000'000));
  port.script = {bsp::RxStatus::kFrame};
  EXPECT_TRUE(link.receive(f, 0));  // a poll reads without waiting
}

}  // namespace
