// SIM-12: candump log lines as can-utils writes and canplayer reads them.
#include <gtest/gtest.h>

#include <stdexcept>

#include "sim/simulator/candump.hpp"

namespace sim = spinhold::simulator;

TEST(Candump, FormatsClassicFrameAsCandumpDoes) {
  sim::LogFrame f;
  f.time_us = 1436509052249713;
  f.id = 0x44;
  f.len = 5;
  const unsigned char d[] = {0x2A, 0x36, 0x6C, 0x2B, 0xBA};
  for (int i = 0; i < 5; ++i) f.data[i] = d[i];
  // The example line of can-utils' log format (candump -l).
  EXPECT_EQ(sim::format_candump(f), "(1436509052.249713) vcan0 044#2A366C2BBA");
}

TEST(Candump, SmallTimestampsKeepSixMicrosecondDigits) {
  sim::LogFrame f;
  f.time_us = 12300005;
  f.id = 0x123;
  EXPECT_EQ(sim::format_candump(f), "(0000000012.300005) vcan0 123#");
}

TEST(Candump, FdAndExtendedRoundTrip) {
  sim::LogFrame f;
  f.time_us = 7;
  f.id = 0x1ABCDEF0;
  f.extended = true;
  f.fd = true;
  f.fd_flags = 1;
  f.len = 12;
  for (int i = 0; i < 12; ++i) f.data[i] = static_cast<std::uint8_t>(i * 17);
  const std::string line = sim::format_candump(f);
  EXPECT_EQ(line, "(0000000000.000007) vcan0 1ABCDEF0##100112233445566778899AABB");
  const sim::LogFrame g = sim::parse_candump(line);
  EXPECT_EQ(g.time_us, 7);
  EXPECT_EQ(g.id, f.id);
  EXPECT_TRUE(g.extended);
  EXPECT_TRUE(g.fd);
  EXPECT_EQ(g.fd_flags, 1);
  EXPECT_EQ(g.len, 12);
  EXPECT_EQ(g.data, f.data);
}

TEST(Candump, ParsesDotSeparatedData) {
  const auto f = sim::parse_candump("(1.000000) can1 123#11.22.33");
  EXPECT_EQ(f.iface, "can1");
  EXPECT_EQ(f.len, 3);
  EXPECT_EQ(f.data[2], 0x33);
}

TEST(Candump, RejectsMalformedLinesSayingWhy) {
  for (const char* bad : {"1.000000 vcan0 123#00", "(1.5) vcan0 123#00", "(1.000000) vcan0 12#00",
                          "(1.000000) vcan0 800#00", "(1.000000) vcan0 123#0",
                          "(1.000000) vcan0 123#001122334455667788", "(1.000000) vcan0 123#R",
                          "(1.000000) vcan0 123##1" "00112233445566778899", "(1.000000) vcan0 12G#00"}) {
    EXPECT_THROW(sim::parse_candump(bad), std::invalid_argument) << bad;
  }
}
