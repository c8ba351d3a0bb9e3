// Bit-field packing and signal scaling. Requirements: docs/sdd/can.md.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "fsw/can/dictionary.hpp"
#include "fsw/can/signal.hpp"

namespace {

using namespace spinhold::can;

TEST(Signal, PutGetRawRoundTripAtEveryOffsetAndLength) {  // CAN-03
  for (int start = 0; start < 64; ++start) {
    for (int len = 1; len <= 64 && start + len <= 128; ++len) {
      std::array<std::uint8_t, kMaxFdLen> d{};
      d.fill(0xA5);
      const std::uint64_t mask = len == 64 ? ~0ull : ((1ull << len) - 1);
      const std::uint64_t v = 0x9E3779B97F4A7C15ull & mask;
      const auto before = d;
      PayloadWords w = to_words(d);
      put_raw(w, static_cast<std::uint16_t>(start), static_cast<std::uint8_t>(len), v);
      ASSERT_EQ(get_raw(w, static_cast<std::uint16_t>(start), static_cast<std::uint8_t>(len)), v)
          << start << "/" << len;
      to_bytes(w, kMaxFdLen, d);
      // Bits outside the field are untouched.
      for (int b = 0; b < 8 * kMaxFdLen; ++b) {
        if (b >= start && b < start + len) continue;
        ASSERT_EQ((d[b / 8] >> (b % 8)) & 1, (before[b / 8] >> (b % 8)) & 1) << b;
      }
    }
  }
}

// Independent route: the Intel layout's definition, one bit at a time.
void ref_put_raw(std::uint8_t* data, unsigned start_bit, unsigned length, std::uint64_t raw) {
  for (unsigned k = 0; k < length; ++k) {
    const unsigned b = start_bit + k;
    const auto bit = static_cast<std::uint8_t>(1u << (b % 8));
    data[b / 8] = ((raw >> k) & 1u) != 0 ? static_cast<std::uint8_t>(data[b / 8] | bit)
                                         : static_cast<std::uint8_t>(data[b / 8] & ~bit);
  }
}

TEST(Signal, BitFieldsMatchBitByBitReferenceAnywhereInAnFdFrame) {  // CAN-03
  std::mt19937_64 rng(3);
  for (std::uint8_t len = 1; len <= 64; ++len) {
    for (std::uint16_t start = 0; start + len <= 8 * kMaxFdLen; ++start) {
      std::array<std::uint8_t, kMaxFdLen> a{}, b{};
      for (std::size_t i = 0; i < a.size(); ++i) a[i] = b[i] = static_cast<std::uint8_t>(rng());
      const std::uint64_t raw = rng() >> (64 - len);
      PayloadWords w = to_words(a);
      put_raw(w, start, len, raw);
      to_bytes(w, kMaxFdLen, a);
      ref_put_raw(b.data(), start, len, raw);
      ASSERT_EQ(a, b) << start << "/" << int(len);
      ASSERT_EQ(get_raw(to_words(b), start, len), raw) << start << "/" << int(len);
    }
  }
}

// The encoder's rounding is std::llround's (half away from zero), at the hard cases: ties,
// the double just below one half, above 2^52, and random magnitudes up to 2^63.
TEST(Signal, RoundingIsLlround) {  // CAN-04
  std::vector<double> v = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994,
                           -0.49999999999999994, 5e-324, -5e-324, 4503599627370495.5,
                           -4503599627370495.5, 4503599627370497.0, 9007199254740993.0,
                           4611686018427387904.0, -9223372036854774784.0,
                           9223372036854774784.0};
  for (double k : {0.0, 1.0, 2.0, 3.0, 1e6, 2147483647.0, 4294967295.0, 4503599627370494.0}) {
    for (double x : {k + 0.5, -k - 0.5, k, -k}) {
      double up = x, down = x;
      for (int u = 0; u < 3; ++u) {
        up = std::nextafter(up, 1e300);
        down = std::nextafter(down, -1e300);
        v.push_back(up);
        v.push_back(down);
      }
      v.push_back(x);
    }
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(1.0, 2.0), wide(-1e6, 1e6);
  for (int i = 0; i < 100000; ++i) {
    const double m = std::ldexp(unit(rng), static_cast<int>(rng() % 1136) - 1074);
    v.push_back(rng() % 2 == 0 ? m : -m);
    v.push_back(std::round(wide(rng)) + (rng() % 2 == 0 ? 0.5 : -0.5));
  }
  for (double x : v) {
    ASSERT_LT(std::fabs(x), 9223372036854775808.0);
    ASSERT_EQ(round_to_int64(x), std::llround(x)) << std::hexfloat << x;
  }
}

TEST(Signal, IntelLayoutIsLittleEndian) {  // CAN-03
  std::array<std::uint8_t, kMaxFdLen> d{};
  PayloadWords w{};
  put_raw(w, 16, 32, 0x11223344u);
  put_raw(w, 12, 4, 0xB);
  put_raw(w, 60, 8, 0xC3);  // straddles words 0 and 1: bytes 7 and 8
  to_bytes(w, 16, d);
  EXPECT_EQ(d[2], 0x44);
  EXPECT_EQ(d[3], 0x33);
  EXPECT_EQ(d[4], 0x22);
  EXPECT_EQ(d[5], 0x11);
  EXPECT_EQ(d[1], 0xB0);
  EXPECT_EQ(d[7], 0x30);
  EXPECT_EQ(d[8], 0x0C);
  // Whole words, and nothing past the length asked for.
  EXPECT_EQ(w[0], 0x30001122'3344B000ull);
  d.fill(0xEE);
  to_bytes(w, 5, d);
  EXPECT_EQ(d[7], 0x30);
  EXPECT_EQ(d[8], 0xEE);
  EXPECT_EQ(to_words(d, 5)[1], 0u);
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
        PayloadWords d{};
        ASSERT_EQ(encode_signal(s, v, d), CodecError::kNone) << v;
        double back = 0;
        ASSERT_EQ(decode_signal(s, d, back), CodecError::kNone) << v;
        EXPECT_NEAR(back, v, s.factor * 1e-6) << v;
      }
      PayloadWords d{};
      EXPECT_EQ(encode_signal(s, s.max + 0.4 * s.factor, d), CodecError::kNone);
      EXPECT_EQ(encode_signal(s, s.max + 0.6 * s.factor, d), CodecError::kOutOfRange) << s.max;
      EXPECT_EQ(encode_signal(s, s.min - 0.6 * s.factor, d), CodecError::kOutOfRange);
      EXPECT_EQ(encode_signal(s, std::numeric_limits<double>::quiet_NaN(), d), CodecError::kNotFinite);
      EXPECT_EQ(encode_signal(s, std::numeric_limits<double>::infinity(), d), CodecError::kNotFinite);
      // A step of one resolution is seen: v and v + factor decode differently.
      PayloadWords a{}, b{};
      ASSERT_EQ(encode_signal(s, s.min, a), CodecError::kNone);
      ASSERT_EQ(encode_signal(s, s.min + s.factor, b), CodecError::kNone);
      double va = 0, vb = 0;
      ASSERT_EQ(decode_signal(s, a, va), CodecError::kNone);
      ASSERT_EQ(decode_signal(s, b, vb), CodecError::kNone);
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
      PayloadWords d{};
      put_raw(d, s.start_bit, s.length, static_cast<std::uint64_t>(raw_max(s) + 1));
      double v = 12345.0;
      EXPECT_EQ(decode_signal(s, d, v), CodecError::kOutOfRange);
      EXPECT_EQ(v, 12345.0);
      if (s.is_signed) {
        put_raw(d, s.start_bit, s.length, static_cast<std::uint64_t>(raw_min(s) - 1));
        EXPECT_EQ(decode_signal(s, d, v), CodecError::kOutOfRange);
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
