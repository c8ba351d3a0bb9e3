// The C++ tables must say what docs/can/spinhold.dbc says (CAN-01). Ground-side test: it
// parses the DBC with a small reader of the standard BO_/SG_/BA_ lines.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "fsw/can/dictionary.hpp"

namespace {

using namespace spinhold::can;

struct DbcSignal {
  std::string name;
  int start{0}, length{0};
  bool intel{true}, is_signed{false};
  double factor{0}, offset{0}, min{0}, max{0};
  std::string unit, receivers;
};
struct DbcMessage {
  std::uint32_t id{0};
  std::string name, sender;
  int dlc{0};
  std::vector<DbcSignal> signals;
  std::map<std::string, std::string> attrs;
};

std::map<std::uint32_t, DbcMessage> read_dbc(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  const std::regex bo(R"re(^BO_ (\d+) (\w+): (\d+) (\w+)\s*$)re");
  const std::regex sg(
      R"re(^ SG_ (\w+) : (\d+)\|(\d+)@([01])([+-]) \(([^,]+),([^)]+)\) \[([^|]+)\|([^\]]+)\] "([^"]*)" (\S+)\s*$)re");
  const std::regex ba(R"re(^BA_ "(\w+)" BO_ (\d+) (.+);\s*$)re");
  std::map<std::uint32_t, DbcMessage> out;
  DbcMessage* cur = nullptr;
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, bo)) {
      const auto id = static_cast<std::uint32_t>(std::stoul(m[1]));
      cur = &out[id];
      cur->id = id;
      cur->name = m[2];
      cur->dlc = std::stoi(m[3]);
      cur->sender = m[4];
    } else if (std::regex_match(line, m, sg)) {
      EXPECT_NE(cur, nullptr) << "signal outside a message: " << line;
      if (cur == nullptr) continue;
      DbcSignal s;
      s.name = m[1];
      s.start = std::stoi(m[2]);
      s.length = std::stoi(m[3]);
      s.intel = m[4] == "1";
      s.is_signed = m[5] == "-";
      s.factor = std::stod(m[6]);
      s.offset = std::stod(m[7]);
      s.min = std::stod(m[8]);
      s.max = std::stod(m[9]);
      s.unit = m[10];
      s.receivers = m[11];
      cur->signals.push_back(s);
    } else if (std::regex_match(line, m, ba)) {
      std::string v = m[3];
      if (v.size() >= 2 && v.front() == '"') v = v.substr(1, v.size() - 2);
      out[static_cast<std::uint32_t>(std::stoul(m[2]))].attrs[m[1]] = v;
    } else if (line.rfind(" SG_", 0) == 0 || line.rfind("BO_ ", 0) == 0) {
      ADD_FAILURE() << "unparsed DBC line: " << line;
    } else if (line.empty() || line[0] != ' ') {
      cur = line.rfind("BO_", 0) == 0 ? cur : nullptr;
    }
  }
  return out;
}

bool close(double a, double b) { return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(b)); }

TEST(DbcSync, EveryMessageAndSignalMatchesTheCppTable) {  // CAN-01
  const auto dbc = read_dbc(std::string(SPINHOLD_SOURCE_DIR) + "/docs/can/spinhold.dbc");
  ASSERT_EQ(dbc.size(), kMessageCount);
  for (const MessageDef& d : messages()) {
    SCOPED_TRACE(d.name);
    const auto it = dbc.find(d.id);
    ASSERT_NE(it, dbc.end());
    const DbcMessage& m = it->second;
    EXPECT_EQ(m.name, d.name);
    EXPECT_EQ(m.dlc, d.len);
    EXPECT_EQ(m.sender, d.sender);
    EXPECT_EQ(m.attrs.at("VFrameFormat"), d.fd ? "14" : "0");
    EXPECT_EQ(m.attrs.at("GenMsgCycleTime"), std::to_string(d.period_ms));
    EXPECT_EQ(m.attrs.at("E2E_Profile"), "P01");
    EXPECT_EQ(m.attrs.at("E2E_DataID"), std::to_string(d.e2e.data_id));
    EXPECT_EQ(m.attrs.at("E2E_DataLength"), std::to_string(d.e2e.data_length_bits));
    ASSERT_EQ(m.signals.size(), d.signal_count);
    for (std::size_t i = 0; i < d.signal_count; ++i) {
      const SignalDef& c = d.signals[i];
      const DbcSignal& s = m.signals[i];
      SCOPED_TRACE(c.name);
      EXPECT_EQ(s.name, c.name);
      EXPECT_EQ(s.start, c.start_bit);
      EXPECT_EQ(s.length, c.length);
      EXPECT_TRUE(s.intel);
      EXPECT_EQ(s.is_signed, c.is_signed);
      EXPECT_TRUE(close(s.factor, c.factor)) << s.factor << " vs " << c.factor;
      EXPECT_TRUE(close(s.offset, c.offset));
      EXPECT_TRUE(close(s.min, c.min)) << s.min << " vs " << c.min;
      EXPECT_TRUE(close(s.max, c.max)) << s.max << " vs " << c.max;
      EXPECT_EQ(s.unit, c.unit);
      EXPECT_EQ(s.receivers, d.receivers);
    }
  }
}

// Table consistency the DBC cannot express: fields inside the frame and not overlapping,
// raw limits representable in the field, E2E configuration valid and covering the signals.
TEST(DbcSync, TablesAreSelfConsistent) {  // CAN-02
  for (const MessageDef& d : messages()) {
    SCOPED_TRACE(d.name);
    EXPECT_TRUE(is_valid_fd_len(d.len));
    EXPECT_TRUE(e2e_p01_config_valid(d.e2e));
    EXPECT_LE(d.e2e.data_length_bits, d.len * 8);
    std::vector<int> owner(d.len * 8, -1);
    for (std::uint8_t i = 0; i < d.signal_count; ++i) {
      const SignalDef& s = d.signals[i];
      SCOPED_TRACE(s.name);
      ASSERT_LE(s.start_bit + s.length, d.e2e.data_length_bits) << "outside the E2E-protected bytes";
      for (int b = s.start_bit; b < s.start_bit + s.length; ++b) {
        EXPECT_EQ(owner[static_cast<std::size_t>(b)], -1) << "bit " << b << " used twice";
        owner[static_cast<std::size_t>(b)] = i;
      }
      const double lo = s.is_signed ? -std::ldexp(1.0, s.length - 1) : 0.0;
      const double hi = s.is_signed ? std::ldexp(1.0, s.length - 1) - 1 : std::ldexp(1.0, s.length) - 1;
      EXPECT_GE(static_cast<double>(raw_min(s)), lo);
      EXPECT_LE(static_cast<double>(raw_max(s)), hi);
      // Limits are whole steps, so the raw limits are exact.
      EXPECT_NEAR(static_cast<double>(raw_min(s)) * s.factor + s.offset, s.min, s.factor * 1e-6);
      EXPECT_NEAR(static_cast<double>(raw_max(s)) * s.factor + s.offset, s.max, s.factor * 1e-6);
    }
    EXPECT_EQ(d.signals[0].role, SignalRole::kE2eCrc);
    EXPECT_EQ(d.signals[0].start_bit, d.e2e.crc_offset_bits);
    EXPECT_EQ(d.signals[1].role, SignalRole::kE2eCounter);
    EXPECT_EQ(d.signals[1].start_bit, d.e2e.counter_offset_bits);
    EXPECT_EQ(find_message(d.id), &d);
  }
}

}  // namespace
