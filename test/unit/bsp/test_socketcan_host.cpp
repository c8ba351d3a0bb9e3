// SocketCanPort checks that hold on any host, with or without CAN in its kernel.
// The behaviour on a real interface is tested under label hil (test/hil/bsp).
#include <gtest/gtest.h>

#include <string>

#include "bsp/socketcan.hpp"

namespace {

using namespace spinhold::bsp;

TEST(SocketCanHost, BadConfigurationIsRefusedBeforeTouchingTheOs) {  // BSP-20
  SocketCanPort p;
  SocketCanConfig c;
  c.iface = "";
  EXPECT_EQ(p.open(c).status, OpenStatus::kBadConfig);
  c.iface = "an_interface_name_too_long";
  EXPECT_EQ(p.open(c).status, OpenStatus::kBadConfig);
  c.iface = "vcan0";
  c.id_count = kMaxFilterIds + 1;
  std::uint32_t ids[kMaxFilterIds + 1] = {};
  c.ids = ids;
  EXPECT_EQ(p.open(c).status, OpenStatus::kBadConfig);
  c.ids = nullptr;
  c.id_count = 2;
  EXPECT_EQ(p.open(c).status, OpenStatus::kBadConfig);
  EXPECT_FALSE(p.is_open());
}

TEST(SocketCanHost, MissingCanOrInterfaceIsAClearError) {  // BSP-20
  SocketCanPort p;
  SocketCanConfig c;
  c.iface = "spinholdnone0";
  const OpenResult r = p.open(c);
  // Without CAN in the kernel: no CAN support; with it: no such interface. Never OK.
  EXPECT_TRUE(r.status == OpenStatus::kNoCanSupport || r.status == OpenStatus::kNoInterface)
      << static_cast<int>(r.status);
  EXPECT_NE(r.err, 0);
  EXPECT_NE(std::string(r.message).find("spinholdnone0"), std::string::npos) << r.message;
  EXPECT_FALSE(p.is_open());
}

TEST(SocketCanHost, ClosedPortCountsErrors) {  // BSP-20
  SocketCanPort p;
  spinhold::can::CanFrame f;
  EXPECT_EQ(p.send(f), TxStatus::kError);
  EXPECT_EQ(p.receive(f), RxStatus::kError);
  EXPECT_EQ(p.wait_readable(0), WaitStatus::kError);
  EXPECT_EQ(p.counters().tx_errors, 1u);
  EXPECT_EQ(p.counters().rx_errors, 1u);
}

}  // namespace
