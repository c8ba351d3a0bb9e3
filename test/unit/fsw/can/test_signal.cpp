// Bit-field packing and signal scaling. Requirements: docs/sdd/can.md.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "fsw/can/dictionary.hpp"
#include "fsw/can/signal.hpp"

namespace {

using namespace spinhold::can;

TEST(Signal, PutGetRawRoundTripAtEveryOffsetAndLength) {  // CAN-03
  for (int start = 0; start < 64; ++start) {
    for (int len = 1; len <= 64 && start + len <= 128; ++len) {
      std::array<std::uint8_t, 16> d{};
      d.fill(0xA5);
      const std::uint64_t mask = len == 64 ? ~0ull : ((1ull << len) - 1);
      const std::uint64_t v = 0x9E3779B97F4A7C15ull & mask;
      const auto before = d;
      put_raw(d.data(), static_cast<std::uint16_t>(start), static_cast<std::uint8_t>(len), v);
      ASSERT_EQ(get_raw(d.data(), static_cast<std::uint16_t>(start), static_cast<std::uint8_t>(len)), v)
          << start << "/" << len;
      // Bits outside the field are untouched.
      for (int b = 0; b < 128; ++b) {
        if (b >= start && b < start + len) continue;
        ASSERT_EQ((d[b / 8] >> (b % 8)) & 1, (before[b / 8] >> (b % 8)) & 1) << b;
      }
    }
  }
}

TEST(Signal, IntelLayoutIsLittleEndian) {  // CAN-03
  std::array<std::uint8_t, 8> d{};
  put_raw(d.data(), 16, 32, 0x11223344u);
  EXPECT_EQ(d[2], 0x44);
  EXPECT_EQ(d[3], 0x33);
  EXPECT_EQ(d[4], 0x22);
  EXPECT_EQ(d[5], 0x11);
  put_raw(d.data(), 12, 4, 0xB);
  EXPECT_EQ(d[1], 0xB0);
}

// Every data signal of the dictionary at its limits, one step inside and at a mid value
// encodes and decodes exactly; half a step beyond a limit rounds, more is an error.
TEST(Signal, EverySignalRoundTripsAtLimitsAndResolution) {  // CAN-04, CAN-05
  for (const MessageDef& m : messages()) {
    for (std::uint8_t i = 0; i < m.signal_count; ++i) {
      const SignalDef& s = m.signals[i];
      SCOPED_TRACE(s.name);
      const double values[] = {s.min, s.max, s.min + s.factor, s.max - s.factor,
                               std::floor((s.min + s.max) / 2 / s.factor) * s.factor};
      for (double v : values) {
        std::array<std::uint8_t, 64> d{};
        ASSERT_EQ(encode_signal(s, v, d.data()), CodecError::kNone) << v;
        double back = 0;
        ASSERT_EQ(decode_signal(s, d.data(), back), CodecError::kNone) << v;
        EXPECT_NEAR(back, v, s.factor * 1e-6) << v;
      }
      std::array<std::uint8_t, 64> d{};
      EXPECT_EQ(encode_signal(s, s.max + 0.4 * s.factor, d.data()), CodecError::kNone);
      EXPECT_EQ(encode_signal(s, s.max + 0.6 * s.factor, d.data()), CodecError::kOutOfRange) << s.max;
      EXPECT_EQ(encode_signal(s, s.min - 0.6 * s.factor, d.data()), CodecError::kOutOfRange);
      EXPECT_EQ(encode_signal(s, std::numeric_limits<double>::quiet_NaN(), d.data()), CodecError::kNotFinite);
      EXPECT_EQ(encode_signal(s, std::numeric_limits<double>::infinity(), d.data()), CodecError::kNotFinite);
      // A step of one resolution is seen: v and v + factor decode differently.
      std::array<std::uint8_t, 64> a{}, b{};
      ASSERT_EQ(encode_signal(s, s.min, a.data()), CodecError::kNone);
      ASSERT_EQ(encode_signal(s, s.min + s.factor, b.data()), CodecError::kNone);
      double va = 0, vb = 0;
      ASSERT_EQ(decode_signal(s, a.data(), va), CodecError::kNone);
      ASSERT_EQ(decode_signal(s, b.data(), vb), CodecError::kNone);
      EXPECT_NEAR(vb - va, s.factor, s.factor * 1e-6);
    }
  }
}

TEST(Signal, RawBeyondLimitsIsReportedOnDecode) {  // CAN-06
  for (const MessageDef& m : messages()) {
    for (std::uint8_t i = 0; i < m.signal_count; ++i) {
      const SignalDef& s = m.signals[i];
      const std::int64_t field_max = s.is_signed ? (std::int64_t{1} << (s.length - 1)) - 1
                                                 : (std::int64_t{1} << s.length) - 1;
      if (raw_max(s) >= field_max) continue;  // the field cannot hold more than the limit
      SCOPED_TRACE(s.name);
      std::array<std::uint8_t, 64> d{};
      put_raw(d.data(), s.start_bit, s.length, static_cast<std::uint64_t>(raw_max(s) + 1));
      double v = 12345.0;
      EXPECT_EQ(decode_signal(s, d.data(), v), CodecError::kOutOfRange);
      EXPECT_EQ(v, 12345.0);
      if (s.is_signed) {
        put_raw(d.data(), s.start_bit, s.length, static_cast<std::uint64_t>(raw_min(s) - 1));
        EXPECT_EQ(decode_signal(s, d.data(), v), CodecError::kOutOfRange);
      }
    }
  }
}

// The resolution and range requirements, checked on the table (CAN-07).
TEST(Signal, ResolutionAndRangeRequirements) {
  auto sig = [](std::uint32_t id, const char* name) -> const SignalDef& {
    const MessageDef* m = find_message(id);
    for (std::uint8_t i = 0; i < m->signal_count; ++i) {
      if (std::string(m->signals[i].name) == name) return m->signals[i];
    }
    ADD_FAILURE() << name;
    return m->signals[0];
  };
  for (const char* n : {"RATE_X", "RATE_Y", "RATE_Z"}) {
    const SignalDef& s = sig(kIdRateTelemetry, n);
    EXPECT_LE(s.factor, 1e-9);
    EXPECT_LE(s.min, -0.01);
    EXPECT_GE(s.max, 0.01);
  }
  for (const char* n : {"TRQ_X", "TRQ_Y", "TRQ_Z"}) {
    const SignalDef& s = sig(kIdTorqueCommand, n);
    EXPECT_LE(s.factor, 1e-3);
    EXPECT_LE(s.min, -1e4);
    EXPECT_GE(s.max, 1e4);
  }
  EXPECT_LE(sig(kIdDrillTelemetry, "DRILL_CoreBottomPos").factor, 1e-4);
  EXPECT_LE(sig(kIdDrillTelemetry, "DRILL_StoredMass").factor, 1.0);
  EXPECT_LE(sig(kIdDrillTelemetry, "DRILL_DiscardedMass").factor, 1.0);
}

}  // namespace
