// candump log lines. Requirements: docs/sdd/can.md (CAN-2x).
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "sim/can/candump.hpp"
#include "fsw/can/dictionary.hpp"

namespace {

using namespace spinhold::can;

std::string fmt(const CanFrame& f, std::int64_t t, const char* iface = "vcan0") {
  char buf[kMaxCandumpLine + 1];
  const std::size_t n = format_candump_line(f, t, iface, buf, sizeof buf);
  return n == 0 ? std::string("<error>") : std::string(buf, n);
}

CandumpParse parse(const std::string& s, CandumpRecord& r) { return parse_candump_line(s.data(), s.size(), r); }

TEST(Candump, FormatsClassicFdAndExtendedLikeCanUtils) {  // CAN-20
  CanFrame c;
  c.id = 0x123;
  c.len = 3;
  c.data[0] = 0xDE;
  c.data[1] = 0xAD;
  c.data[2] = 0x0F;
  EXPECT_EQ(fmt(c, 1'700'000'000'123'456'789), "(1700000000.123456) vcan0 123#DEAD0F");
  c.flags = kFlagFd | kFlagBrs;
  c.len = 12;
  EXPECT_EQ(fmt(c, 5'000), "(0000000000.000005) vcan0 123##5DEAD0F000000000000000000");
  CanFrame e;
  e.id = 0x1ABCDEF0;
  e.flags = kFlagExtended;
  e.len = 0;
  EXPECT_EQ(fmt(e, 0, "can1"), "(0000000000.000000) can1 1ABCDEF0#");
}

TEST(Candump, RejectsMalformedFramesOnFormat) {  // CAN-20
  CanFrame f;
  f.id = 0x800;  // beyond 11 bits
  EXPECT_EQ(fmt(f, 0), "<error>");
  f.id = 0x100;
  f.len = 9;  // classic
  EXPECT_EQ(fmt(f, 0), "<error>");
  f.flags = kFlagFd;
  f.len = 13;  // not an FD length
  EXPECT_EQ(fmt(f, 0), "<error>");
  f.len = 8;
  EXPECT_EQ(fmt(f, -1), "<error>");
  EXPECT_EQ(fmt(f, 0, ""), "<error>");
  EXPECT_EQ(fmt(f, 0, "a_very_long_ifname"), "<error>");
  char small[10];
  EXPECT_EQ(format_candump_line(f, 0, "vcan0", small, sizeof small), 0u);
}

TEST(Candump, EveryDictionaryFrameRoundTrips) {  // CAN-21
  E2eP01ProtectState tx;
  TorqueCommand t;
  t.cycle = 77;
  t.torque_Nm = spinhold::Vec3(-123.456, 0.001, 999.999);
  CanFrame f;
  ASSERT_TRUE(encode_protected(t, tx, f).ok());
  const std::string line = fmt(f, 1234'567890'000) + "\n";
  CandumpRecord r;
  ASSERT_TRUE(parse(line, r).ok()) << line;
  EXPECT_TRUE(same_content(r.frame, f));
  EXPECT_EQ(r.frame.time_ns, 1234'567890'000);
  EXPECT_STREQ(r.iface, "vcan0");
  for (const MessageDef& d : messages()) {
    CanFrame g;
    g.id = d.id;
    g.len = d.len;
    g.flags = kFlagFd;
    for (std::size_t i = 0; i < d.len; ++i) g.data[i] = static_cast<std::uint8_t>(i * 37 + d.id);
    CandumpRecord q;
    ASSERT_TRUE(parse(fmt(g, 42'000'000'000), q).ok()) << d.name;
    EXPECT_TRUE(same_content(q.frame, g)) << d.name;
  }
}

TEST(Candump, ParsesLowerCaseAndCrLf) {  // CAN-21
  CandumpRecord r;
  ASSERT_TRUE(parse("(1.000001) vcan0 7ff#0a0B\r\n", r).ok());
  EXPECT_EQ(r.frame.id, 0x7FFu);
  EXPECT_EQ(r.frame.len, 2);
  EXPECT_EQ(r.frame.data[0], 0x0A);
  EXPECT_EQ(r.frame.data[1], 0x0B);
  EXPECT_EQ(r.frame.time_ns, 1'000'001'000);
  EXPECT_FALSE(r.frame.is_fd());
  ASSERT_TRUE(parse("(1.000001) vcan0 110##3", r).ok());
  EXPECT_TRUE(r.frame.is_fd());
  EXPECT_EQ(r.frame.flags & (kFlagBrs | kFlagEsi), kFlagBrs | kFlagEsi);
  EXPECT_EQ(r.frame.len, 0);
}

// candump -x writes " R" (received) or " T" (sent by the logging host) after the data, in
// log format too (can-utils candump.c, extra_info).
TEST(Candump, AcceptsCandumpDirectionToken) {  // CAN-25
  CandumpRecord r;
  ASSERT_TRUE(parse("(1700000000.000001) vcan0 130##1DEAD R\n", r).ok());
  EXPECT_EQ(r.direction, CandumpDirection::kReceived);
  EXPECT_EQ(r.frame.len, 2);
  EXPECT_EQ(r.frame.data[1], 0xAD);
  ASSERT_TRUE(parse("(1.000001) can0 12345678#00 T", r).ok());
  EXPECT_EQ(r.direction, CandumpDirection::kTransmitted);
  EXPECT_TRUE(r.frame.is_extended());
  ASSERT_TRUE(parse("(1.000001) can0 123#00", r).ok());
  EXPECT_EQ(r.direction, CandumpDirection::kUnknown);
}

TEST(Candump, ReportsWhatAndWhere) {  // CAN-22
  struct Case {
    const char* line;
    CandumpError err;
    std::size_t col;
  };
  const Case cases[] = {
      {"1.000001) vcan0 123#00", CandumpError::kTimestamp, 0},
      {"(1.0001) vcan0 123#00", CandumpError::kTimestamp, 7},
      {"(12345678901.000001) vcan0 123#00", CandumpError::kTimestamp, 11},  // > 10 digits
      {"(9999999999.000001) vcan0 123#00", CandumpError::kTimestamp, 11},   // beyond int64 ns
      {"(1.000001)vcan0 123#00", CandumpError::kInterface, 10},
      {"(1.000001) vcan0", CandumpError::kInterface, 16},
      {"(1.000001) vcan0 12#00", CandumpError::kIdentifier, 17},
      {"(1.000001) vcan0 1234#00", CandumpError::kIdentifier, 17},
      {"(1.000001) vcan0 123:00", CandumpError::kSeparator, 20},
      {"(1.000001) vcan0 123##X00", CandumpError::kSeparator, 22},
      {"(1.000001) vcan0 123#0", CandumpError::kData, 21},
      {"(1.000001) vcan0 123#0G", CandumpError::kData, 21},
      {"(1.000001) vcan0 123#000000000000000000", CandumpError::kLength, 39},
      {"(1.000001) vcan0 123##0000000000000000000", CandumpError::kLength, 41},  // 9 bytes
      {"(1.000001) vcan0 123#R", CandumpError::kUnsupported, 21},
      {"(1.000001) vcan0 20000004#0000000000000000", CandumpError::kUnsupported, 25},
      {"(1.000001) vcan0 123#00 X", CandumpError::kTrailing, 23},
      {"(1.000001) vcan0 123#00 RT", CandumpError::kTrailing, 23},
      {"(1.000001) vcan0 123#00  R", CandumpError::kTrailing, 23},
      {"(1.000001) vcan0 123#00 r", CandumpError::kTrailing, 23},
      {"(1.000001) vcan0 123#00 R 1", CandumpError::kTrailing, 23},
  };
  for (const Case& c : cases) {
    CandumpRecord r;
    const CandumpParse p = parse(c.line, r);
    EXPECT_EQ(p.error, c.err) << c.line << ": " << to_string(p.error);
    EXPECT_EQ(p.column, c.col) << c.line;
    EXPECT_STRNE(to_string(p.error), "?");
  }
}

}  // namespace
