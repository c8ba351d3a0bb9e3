// The C++ tables must say what docs/can/spinhold.dbc says (CAN-01). Ground-side test: it
// parses the DBC with a small reader of the standard BO_/SG_/BA_ lines (canmatrix is the
// second, independent reader: check_dbc_canmatrix.py).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <cstdio>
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

// One SG_ line; false if malformed.
bool parse_signal(const std::string& line, DbcSignal& s) {
  // " SG_ NAME : START|LEN@ORDSIGN (FACTOR,OFFSET) [MIN|MAX] "UNIT" RECEIVERS"
  char name[64] = {}, ord = 0, sign = 0;
  int start = 0, length = 0, used = 0;
  double factor = 0, offset = 0, mn = 0, mx = 0;
  if (std::sscanf(line.c_str(), " SG_ %63s : %d|%d@%c%c (%lf,%lf) [%lf|%lf] %n", name, &start,
                  &length, &ord, &sign, &factor, &offset, &mn, &mx, &used) != 9) {
    return false;
  }
  const std::string rest = line.substr(static_cast<std::size_t>(used));
  const std::size_t q1 = rest.find('"');
  const std::size_t q2 = rest.find('"', q1 + 1);
  if (q1 != 0 || q2 == std::string::npos) return false;
  s.name = name;
  s.start = start;
  s.length = length;
  s.intel = ord == '1';
  s.is_signed = sign == '-';
  s.factor = factor;
  s.offset = offset;
  s.min = mn;
  s.max = mx;
  s.unit = rest.substr(1, q2 - 1);
  std::istringstream rx(rest.substr(q2 + 1));
  rx >> s.receivers;
  return !s.receivers.empty();
}

std::map<std::uint32_t, DbcMessage> read_dbc(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::map<std::uint32_t, DbcMessage> out;
  DbcMessage* cur = nullptr;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("BO_ ", 0) == 0) {
      unsigned id = 0;
      int dlc = 0;
      char name[64] = {}, sender[64] = {};
      if (std::sscanf(line.c_str(), "BO_ %u %63[^:]: %d %63s", &id, name, &dlc, sender) != 4) {
        ADD_FAILURE() << "unparsed DBC line: " << line;
        continue;
      }
      cur = &out[id];
      cur->id = id;
      cur->name = name;
      cur->dlc = dlc;
      cur->sender = sender;
    } else if (line.rfind(" SG_ ", 0) == 0) {
      DbcSignal s;
      if (!parse_signal(line, s) || cur == nullptr) {
        ADD_FAILURE() << "unparsed DBC line or signal outside a message: " << line;
        continue;
      }
      cur->signals.push_back(s);
    } else if (line.rfind("BA_ \"", 0) == 0 && line.find("\" BO_ ") != std::string::npos) {
      char attr[64] = {};
      unsigned id = 0;
      int used = 0;
      if (std::sscanf(line.c_str(), "BA_ \"%63[^\"]\" BO_ %u %n", attr, &id, &used) != 2) {
        ADD_FAILURE() << "unparsed DBC line: " << line;
        continue;
      }
      std::string v = line.substr(static_cast<std::size_t>(used));
      v = v.substr(0, v.find(';'));
      if (v.size() >= 2 && v.front() == '"') v = v.substr(1, v.size() - 2);
      out[id].attrs[attr] = v;
    } else if (line.empty()) {
      cur = nullptr;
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
