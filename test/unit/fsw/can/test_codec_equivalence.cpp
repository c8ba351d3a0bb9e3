// The fast codec against a reference codec, over many random and edge-case inputs: frames
// byte for byte, decoded values bit for bit, errors (code and signal) identical.
// The reference is the codec as it was before it was made fast (generic loop over the table,
// std::llround, isfinite first, struct <-> value array), restated here with bit-by-bit field
// access and a bit-by-bit CRC, so that it shares no code with the library beyond the tables.
// Requirements: docs/sdd/can.md (CAN-11), docs/sdd/e2e.md (E2E-01, E2E-03).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "fsw/can/crc8.hpp"
#include "fsw/can/dictionary.hpp"
#include "fsw/can/e2e_p01.hpp"
#include "fsw/can/signal.hpp"

namespace {

using namespace spinhold;
using namespace spinhold::can;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t bits_of(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// ---- Reference: bit fields, one bit at a time ---------------------------------------------
void ref_put_raw(std::uint8_t* data, unsigned start_bit, unsigned length, std::uint64_t raw) {
  for (unsigned k = 0; k < length; ++k) {
    const unsigned b = start_bit + k;
    const auto bit = static_cast<std::uint8_t>(1u << (b % 8));
    if (((raw >> k) & 1u) != 0) {
      data[b / 8] = static_cast<std::uint8_t>(data[b / 8] | bit);
    } else {
      data[b / 8] = static_cast<std::uint8_t>(data[b / 8] & ~bit);
    }
  }
}

std::uint64_t ref_get_raw(const std::uint8_t* data, unsigned start_bit, unsigned length) {
  std::uint64_t raw = 0;
  for (unsigned k = 0; k < length; ++k) {
    const unsigned b = start_bit + k;
    raw |= static_cast<std::uint64_t>((data[b / 8] >> (b % 8)) & 1u) << k;
  }
  return raw;
}

// ---- Reference: signals ---------------------------------------------------------------------
CodecError ref_encode_signal(const SignalDef& s, double phys, std::uint8_t* data) {
  if (!std::isfinite(phys)) return CodecError::kNotFinite;
  const double raw_d = (phys - s.offset) / s.factor;
  if (!(raw_d > static_cast<double>(s.raw_lo) - 0.5) ||
      !(raw_d < static_cast<double>(s.raw_hi) + 0.5)) {
    return CodecError::kOutOfRange;
  }
  ref_put_raw(data, s.start_bit, s.length, static_cast<std::uint64_t>(std::llround(raw_d)));
  return CodecError::kNone;
}

CodecError ref_decode_signal(const SignalDef& s, const std::uint8_t* data, double& phys) {
  const std::uint64_t u = ref_get_raw(data, s.start_bit, s.length);
  std::int64_t raw = 0;
  if (s.is_signed && s.length < 64 && ((u >> (s.length - 1)) & 1u) != 0) {
    raw = static_cast<std::int64_t>(u | (~std::uint64_t{0} << s.length));
  } else {
    raw = static_cast<std::int64_t>(u);
  }
  if (raw < s.raw_lo || raw > s.raw_hi) return CodecError::kOutOfRange;
  phys = static_cast<double>(raw) * s.factor + s.offset;
  return CodecError::kNone;
}

// ---- Reference: messages as arrays of physical values in table order ------------------------
constexpr std::size_t kMaxSignals = 12;
using Values = std::array<double, kMaxSignals>;

enum class Kind { kE2e, kReal, kBool, kU8, kU32 };  // what the struct field of a signal is

template <class M> struct Ref;
template <> struct Ref<LockstepTick> {
  static constexpr Kind kinds[] = {Kind::kE2e, Kind::kE2e, Kind::kU32};
  static void to(const LockstepTick& m, Values& v) { v = {0, 0, double(m.step)}; }
  static void from(const Values& v, LockstepTick& m) { m.step = std::uint32_t(v[2]); }
};
template <> struct Ref<RateTelemetry> {
  static constexpr Kind kinds[] = {Kind::kE2e, Kind::kE2e, Kind::kBool, Kind::kU32,
                                   Kind::kReal, Kind::kReal, Kind::kReal};
  static void to(const RateTelemetry& m, Values& v) {
    v = {0, 0, m.sensor_ok ? 1.0 : 0.0, double(m.sample), m.rate_radps.x(), m.rate_radps.y(),
         m.rate_radps.z()};
  }
  static void from(const Values& v, RateTelemetry& m) {
    m.sensor_ok = v[2] != 0.0;
    m.sample = std::uint32_t(v[3]);
    m.rate_radps = Vec3(v[4], v[5], v[6]);
  }
};
template <> struct Ref<DrillTelemetry> {
  static constexpr Kind kinds[] = {Kind::kE2e, Kind::kE2e, Kind::kU8, Kind::kU32,
                                   Kind::kReal, Kind::kReal, Kind::kReal, Kind::kReal};
  static void to(const DrillTelemetry& m, Values& v) {
    v = {0, 0, double(m.state), double(m.sample), m.core_bottom_pos_m, m.core_bottom_rate_mps,
         m.stored_mass_kg, m.discarded_mass_kg};
  }
  static void from(const Values& v, DrillTelemetry& m) {
    m.state = static_cast<DrillState>(std::uint8_t(v[2]));
    m.sample = std::uint32_t(v[3]);
    m.core_bottom_pos_m = v[4];
    m.core_bottom_rate_mps = v[5];
    m.stored_mass_kg = v[6];
    m.discarded_mass_kg = v[7];
  }
};
template <> struct Ref<TorqueCommand> {
  static constexpr Kind kinds[] = {Kind::kE2e, Kind::kE2e, Kind::kU8, Kind::kU32,
                                   Kind::kReal, Kind::kReal, Kind::kReal, Kind::kU8};
  static void to(const TorqueCommand& m, Values& v) {
    v = {0, 0, double(m.mode), double(m.cycle), m.torque_Nm.x(), m.torque_Nm.y(),
         m.torque_Nm.z(), double(m.saturated_axes)};
  }
  static void from(const Values& v, TorqueCommand& m) {
    m.mode = static_cast<FswMode>(std::uint8_t(v[2]));
    m.cycle = std::uint32_t(v[3]);
    m.torque_Nm = Vec3(v[4], v[5], v[6]);
    m.saturated_axes = std::uint8_t(v[7]);
  }
};
template <> struct Ref<FswStatus> {
  static constexpr Kind kinds[] = {Kind::kE2e, Kind::kE2e, Kind::kU8, Kind::kU32, Kind::kU32,
                                   Kind::kU32};
  static void to(const FswStatus& m, Values& v) {
    v = {0, 0, double(m.mode), double(m.cycle), double(m.overruns), double(m.faults)};
  }
  static void from(const Values& v, FswStatus& m) {
    m.mode = static_cast<FswMode>(std::uint8_t(v[2]));
    m.cycle = std::uint32_t(v[3]);
    m.overruns = std::uint32_t(v[4]);
    m.faults = std::uint32_t(v[5]);
  }
};
template <> struct Ref<MassPropsA> {
  static constexpr Kind kinds[] = {Kind::kE2e, Kind::kE2e, Kind::kU32, Kind::kReal,
                                   Kind::kReal, Kind::kReal, Kind::kReal, Kind::kReal};
  static void to(const MassPropsA& m, Values& v) {
    v = {0, 0, double(m.cycle), m.mass_kg, m.cg_m.x(), m.cg_m.y(), m.cg_m.z(), m.density_scale};
  }
  static void from(const Values& v, MassPropsA& m) {
    m.cycle = std::uint32_t(v[2]);
    m.mass_kg = v[3];
    m.cg_m = Vec3(v[4], v[5], v[6]);
    m.density_scale = v[7];
  }
};
template <> struct Ref<MassPropsB> {
  static constexpr Kind kinds[] = {Kind::kE2e, Kind::kE2e, Kind::kU32, Kind::kReal, Kind::kReal,
                                   Kind::kReal, Kind::kReal, Kind::kReal, Kind::kReal};
  static void to(const MassPropsB& m, Values& v) {
    const Mat3& i = m.inertia_kgm2;
    v = {0, 0, double(m.cycle), i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)};
  }
  static void from(const Values& v, MassPropsB& m) {
    m.cycle = std::uint32_t(v[2]);
    Mat3& i = m.inertia_kgm2;
    i(0, 0) = v[3];
    i(1, 1) = v[4];
    i(2, 2) = v[5];
    i(0, 1) = i(1, 0) = v[6];
    i(0, 2) = i(2, 0) = v[7];
    i(1, 2) = i(2, 1) = v[8];
  }
};
template <> struct Ref<GroundCommand> {
  static constexpr Kind kinds[] = {Kind::kE2e, Kind::kE2e, Kind::kU8, Kind::kU32};
  static void to(const GroundCommand& m, Values& v) {
    v = {0, 0, double(m.command), double(m.sequence)};
  }
  static void from(const Values& v, GroundCommand& m) {
    m.command = static_cast<GroundCommandCode>(std::uint8_t(v[2]));
    m.sequence = std::uint32_t(v[3]);
  }
};

// Every field of a decoded struct as bit patterns (MassPropsB: the whole matrix).
template <class M>
std::vector<std::uint64_t> field_bits(const M& m) {
  Values v{};
  Ref<M>::to(m, v);
  std::vector<std::uint64_t> b;
  for (double x : v) b.push_back(bits_of(x));
  if constexpr (std::is_same_v<M, MassPropsB>) {
    for (int k = 0; k < 9; ++k) b.push_back(bits_of(m.inertia_kgm2(k / 3, k % 3)));
  }
  return b;
}

template <class M>
CodecResult ref_encode(const M& m, CanFrame& out) {
  const MessageDef& d = def_of<M>();
  out = CanFrame{};
  out.id = d.id;
  out.len = d.len;
  out.flags = d.fd ? static_cast<std::uint8_t>(kFlagFd) : std::uint8_t{0};
  Values v{};
  Ref<M>::to(m, v);
  for (std::uint8_t i = 0; i < d.signal_count; ++i) {
    if (d.signals[i].role != SignalRole::kData) continue;
    const CodecError e = ref_encode_signal(d.signals[i], v[i], out.data.data());
    if (e != CodecError::kNone) return {e, static_cast<std::int8_t>(i)};
  }
  return {};
}

template <class M>
CodecResult ref_decode(const CanFrame& f, M& m) {
  const MessageDef& d = def_of<M>();
  if (f.id != d.id || f.is_extended()) return {CodecError::kWrongId, -1};
  if (f.len != d.len) return {CodecError::kWrongLength, -1};
  if (f.is_fd() != d.fd) return {CodecError::kWrongFormat, -1};
  Values v{};
  for (std::uint8_t i = 0; i < d.signal_count; ++i) {
    if (d.signals[i].role != SignalRole::kData) continue;
    const CodecError e = ref_decode_signal(d.signals[i], f.data.data(), v[i]);
    if (e != CodecError::kNone) return {e, static_cast<std::int8_t>(i)};
  }
  Ref<M>::from(v, m);
  return {};
}

// ---- Reference: CRC and E2E protection (variant 1A: CRC byte 0, counter low nibble of 1) ----
std::uint8_t crc_bitwise(const std::uint8_t* bytes, std::size_t n, std::uint8_t reg) {
  for (std::size_t j = 0; j < n; ++j) {
    for (int i = 7; i >= 0; --i) {
      const unsigned in = (bytes[j] >> i) & 1u;
      const unsigned top = (reg >> 7) & 1u;
      reg = static_cast<std::uint8_t>(reg << 1);
      if ((top ^ in) != 0) reg = static_cast<std::uint8_t>(reg ^ 0x1Du);
    }
  }
  return reg;
}

std::uint8_t ref_p01_crc(const E2eP01Config& c, const std::uint8_t* data) {
  std::vector<std::uint8_t> in = {static_cast<std::uint8_t>(c.data_id & 0xFF),
                                  static_cast<std::uint8_t>(c.data_id >> 8)};
  in.insert(in.end(), data + 1, data + c.data_length_bits / 8);
  return crc_bitwise(in.data(), in.size(), 0x00);
}

template <class M>
CodecResult ref_encode_protected(const M& m, std::uint8_t& counter, CanFrame& out) {
  const CodecResult r = ref_encode(m, out);
  if (!r.ok()) return r;
  out.data[1] = static_cast<std::uint8_t>((out.data[1] & 0xF0) | counter);
  out.data[0] = ref_p01_crc(def_of<M>().e2e, out.data.data());
  counter = static_cast<std::uint8_t>((counter + 1) % 15);
  return r;
}

// The receive of before: the generic check() (configuration read at run time) + ref_decode.
template <class M>
RxResult ref_receive(const CanFrame* frame, E2eP01CheckState& state, M& out) {
  RxResult r;
  if (frame != nullptr && (frame->id != MessageTraits<M>::id || frame->len != def_of<M>().len)) {
    r.codec.error = frame->id != MessageTraits<M>::id ? CodecError::kWrongId
                                                      : CodecError::kWrongLength;
    r.e2e = check(def_of<M>(), state, nullptr);
    return r;
  }
  r.e2e = check(def_of<M>(), state, frame);
  if (frame != nullptr && r.e2e != E2eStatus::kWrongCrc && r.e2e != E2eStatus::kBadArgument) {
    r.codec = ref_decode(*frame, out);
  }
  return r;
}

// ---- Random inputs ------------------------------------------------------------------------
using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

double nudge(double v, int ulps) {  // ulps steps towards +inf (>0) or -inf (<0)
  for (int k = 0; k < ulps; ++k) v = std::nextafter(v, kInf);
  for (int k = 0; k < -ulps; ++k) v = std::nextafter(v, -kInf);
  return v;
}

// A physical value for signal s: inside, at and beyond the limits, on and between grid
// points, exact half steps, and the values no frame can carry.
double random_phys(const SignalDef& s, Rng& rng) {
  static constexpr double specials[] = {kNaN, -kNaN, kInf, -kInf, 0.0, -0.0, 1e300, -1e300,
                                        5e-324, -5e-324, std::numeric_limits<double>::max(),
                                        -std::numeric_limits<double>::max(), 9.3e18, -9.3e18};
  const double span = s.max - s.min;
  const auto k = std::uniform_int_distribution<std::int64_t>(s.raw_lo - 3, s.raw_hi + 3)(rng);
  const int ulps = static_cast<int>(rng() % 9) - 4;
  switch (rng() % 8) {
    case 0: return uniform(rng, s.min - 0.25 * span, s.max + 0.25 * span);
    case 1: return static_cast<double>(k) * s.factor + s.offset;
    case 2: return nudge((static_cast<double>(k) + 0.5) * s.factor + s.offset, ulps);
    case 3: return nudge((rng() % 2 == 0 ? s.min - 0.5 * s.factor : s.max + 0.5 * s.factor), ulps);
    case 4: return specials[rng() % std::size(specials)];
    case 5: return nudge(rng() % 2 == 0 ? s.min : s.max, ulps);
    case 6: {  // any bit pattern
      double v = 0;
      const std::uint64_t b = rng();
      std::memcpy(&v, &b, sizeof v);
      return v;
    }
    default: return uniform(rng, -3.0, 3.0) * s.factor;
  }
}

double random_field(Kind kind, const SignalDef& s, Rng& rng) {
  switch (kind) {
    case Kind::kE2e: return 0.0;
    case Kind::kReal: return random_phys(s, rng);
    case Kind::kBool: return static_cast<double>(rng() % 2);
    case Kind::kU8:  // mostly near the defined values, sometimes any byte
      return static_cast<double>(rng() % 4 == 0 ? rng() % 256
                                                : rng() % static_cast<std::uint64_t>(s.raw_hi + 3));
    case Kind::kU32:
      switch (rng() % 3) {
        case 0: return static_cast<double>(rng() % 16);
        case 1: return static_cast<double>(0xFFFFFFFFu - rng() % 16);
        default: return static_cast<double>(static_cast<std::uint32_t>(rng()));
      }
  }
  return 0.0;
}

template <class M>
M random_message(Rng& rng, double p_valid) {
  const MessageDef& d = def_of<M>();
  Values v{};
  for (std::uint8_t i = 0; i < d.signal_count; ++i) {
    const SignalDef& s = d.signals[i];
    const Kind kind = Ref<M>::kinds[i];
    if (kind == Kind::kReal && uniform(rng, 0, 1) < p_valid) {
      v[i] = uniform(rng, s.min, s.max);  // an ordinary value, so that most frames are valid
    } else if (kind != Kind::kE2e && uniform(rng, 0, 1) < p_valid) {
      v[i] = static_cast<double>(
          std::uniform_int_distribution<std::int64_t>(s.raw_lo, s.raw_hi)(rng));
    } else {
      v[i] = random_field(kind, s, rng);
    }
  }
  M m{};
  Ref<M>::from(v, m);
  return m;
}

void flip_bit(CanFrame& f, Rng& rng) {
  f.data[static_cast<std::size_t>(rng() % f.len)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
}

CanFrame random_background(Rng& rng) {
  CanFrame f;
  for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
  return f;
}

// ---- Tests --------------------------------------------------------------------------------
// The field kinds above agree with the table (E2E entries, integer fields plain integers).
template <class M>
void expect_kinds_match() {
  const MessageDef& d = def_of<M>();
  ASSERT_EQ(std::size(Ref<M>::kinds), d.signal_count) << d.name;
  for (std::size_t i = 0; i < d.signal_count; ++i) {
    const SignalDef& s = d.signals[i];
    const Kind k = Ref<M>::kinds[i];
    EXPECT_EQ(k == Kind::kE2e, s.role != SignalRole::kData) << s.name;
    if (k != Kind::kReal && k != Kind::kE2e) {
      EXPECT_TRUE(s.factor == 1.0 && s.offset == 0.0 && !s.is_signed) << s.name;
    }
  }
}

TEST(CodecEquivalence, TablesAreWhatTheReferenceAssumes) {  // CAN-11
  for (const MessageDef& d : messages()) {
    EXPECT_EQ(d.e2e.data_id_mode, E2eDataIdMode::kBoth) << d.name;
    EXPECT_EQ(d.e2e.crc_offset_bits, 0) << d.name;
    EXPECT_EQ(d.e2e.counter_offset_bits, 8) << d.name;
    EXPECT_LE(d.signal_count, kMaxSignals);
    for (std::uint8_t i = 0; i < d.signal_count; ++i) {  // limits precomputed at compile time
      const SignalDef& s = d.signals[i];
      EXPECT_EQ(s.raw_lo, std::llround((s.min - s.offset) / s.factor)) << s.name;
      EXPECT_EQ(s.raw_hi, std::llround((s.max - s.offset) / s.factor)) << s.name;
    }
  }
  expect_kinds_match<LockstepTick>();
  expect_kinds_match<RateTelemetry>();
  expect_kinds_match<DrillTelemetry>();
  expect_kinds_match<TorqueCommand>();
  expect_kinds_match<FswStatus>();
  expect_kinds_match<MassPropsA>();
  expect_kinds_match<MassPropsB>();
  expect_kinds_match<GroundCommand>();
}

TEST(CodecEquivalence, RoundingIsLlroundExactly) {  // CAN-11
  std::vector<double> v = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994,
                           -0.49999999999999994, 5e-324, -5e-324, 4503599627370495.5,
                           -4503599627370495.5, 4503599627370497.0, 9007199254740993.0,
                           4611686018427387904.0, -9223372036854774784.0,
                           9223372036854774784.0};
  for (double k : {0.0, 1.0, 2.0, 3.0, 1e6, 2147483647.0, 4294967295.0, 4503599627370494.0}) {
    for (int u = -3; u <= 3; ++u) {
      v.push_back(nudge(k + 0.5, u));
      v.push_back(nudge(-k - 0.5, u));
      v.push_back(nudge(k, u));
      v.push_back(nudge(-k, u));
    }
  }
  Rng rng(11);
  for (int i = 0; i < 200000; ++i) {
    const int e = static_cast<int>(rng() % 1136) - 1074;  // any magnitude below 2^63
    const double m = std::ldexp(uniform(rng, 1.0, 2.0), e);
    v.push_back(rng() % 2 == 0 ? m : -m);
    v.push_back(std::round(uniform(rng, -1e6, 1e6)) + (rng() % 2 == 0 ? 0.5 : -0.5));
  }
  for (double x : v) {
    ASSERT_LT(std::fabs(x), 9223372036854775808.0);
    ASSERT_EQ(round_to_int64(x), std::llround(x)) << std::hexfloat << x;
    ASSERT_EQ(round_half_away(x), std::llround(x)) << std::hexfloat << x;  // the encoder's
  }
}

TEST(CodecEquivalence, BitFieldsMatchBitByBitReference) {  // CAN-03, CAN-11
  Rng rng(3);
  for (std::uint8_t len = 1; len <= 64; ++len) {
    for (std::uint16_t start = 0; start + len <= 8 * kMaxFdLen; ++start) {
      for (int rep = 0; rep < 2; ++rep) {  // every field, anywhere in an FD frame
        std::array<std::uint8_t, kMaxFdLen> a{}, b{};
        for (std::size_t i = 0; i < a.size(); ++i) a[i] = b[i] = static_cast<std::uint8_t>(rng());
        const std::uint64_t raw = rng() >> (64 - len);
        put_raw(a.data(), start, len, raw);
        ref_put_raw(b.data(), start, len, raw);
        ASSERT_EQ(a, b) << start << "/" << int(len);
        ASSERT_EQ(get_raw(a.data(), start, len), ref_get_raw(a.data(), start, len))
            << start << "/" << int(len);
      }
    }
  }
}

TEST(CodecEquivalence, EverySignalEncodesAndDecodesAsTheReference) {  // CAN-04..06, CAN-11
  Rng rng(5);
  for (const MessageDef& m : messages()) {
    for (std::uint8_t i = 0; i < m.signal_count; ++i) {
      const SignalDef& s = m.signals[i];
      SCOPED_TRACE(s.name);
      for (int n = 0; n < 4000; ++n) {
        const double phys = random_phys(s, rng);
        CanFrame a = random_background(rng);
        CanFrame b = a;
        ASSERT_EQ(encode_signal(s, phys, a.data.data()), ref_encode_signal(s, phys, b.data.data()))
            << std::hexfloat << phys;
        ASSERT_EQ(a.data, b.data) << std::hexfloat << phys;
        // Decode: whatever the field holds (random bits give raw values beyond the limits),
        // and the raw values at and next to the limits.
        if (n % 4 == 1) {
          const std::int64_t edge[] = {s.raw_lo - 1, s.raw_lo, s.raw_hi, s.raw_hi + 1};
          ref_put_raw(a.data.data(), s.start_bit, s.length,
                      static_cast<std::uint64_t>(edge[rng() % 4]));
        }
        double pa = -7.25, pb = -7.25;
        ASSERT_EQ(decode_signal(s, a.data.data(), pa), ref_decode_signal(s, a.data.data(), pb));
        ASSERT_EQ(bits_of(pa), bits_of(pb));
      }
    }
  }
}

template <class M>
void expect_messages_match(Rng& rng, int count) {
  SCOPED_TRACE(def_of<M>().name);
  int ok = 0, decode_errors = 0;
  for (int n = 0; n < count; ++n) {
    const M m = random_message<M>(rng, n % 2 == 0 ? 0.95 : 0.0);
    CanFrame a = random_background(rng);
    CanFrame b = random_background(rng);
    const CodecResult ra = encode(m, a);
    const CodecResult rb = ref_encode(m, b);
    ASSERT_EQ(ra.error, rb.error) << n;
    ASSERT_EQ(ra.signal, rb.signal) << n;
    ASSERT_TRUE(same_content(a, b)) << n;  // also on error: the same partial content
    ASSERT_EQ(a.data, b.data) << n;
    ok += ra.ok() ? 1 : 0;

    // Decode the frame, or a damaged copy: random bytes, wrong id, length, format.
    CanFrame f = a;
    switch (rng() % 6) {
      case 0: flip_bit(f, rng); break;
      case 1:
        for (std::size_t k = 0; k < f.len; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
        break;
      case 2: f.id = messages()[rng() % kMessageCount].id; break;
      case 3: f.len = static_cast<std::uint8_t>(rng() % 65); break;
      case 4: f.flags = static_cast<std::uint8_t>(rng() % 16); break;
      default: break;
    }
    M da = random_message<M>(rng, 1.0);
    M db = da;
    const CodecResult qa = decode(f, da);
    const CodecResult qb = ref_decode(f, db);
    ASSERT_EQ(qa.error, qb.error) << n;
    ASSERT_EQ(qa.signal, qb.signal) << n;
    ASSERT_EQ(field_bits(da), field_bits(db)) << n;  // untouched alike on error
    decode_errors += qa.ok() ? 0 : 1;
  }
  // Both the valid paths and the errors are exercised.
  EXPECT_GT(ok, count / 4);
  EXPECT_GT(decode_errors, count / 4);
  EXPECT_LT(decode_errors, count);
}

TEST(CodecEquivalence, EveryMessageEncodesAndDecodesAsTheReference) {  // CAN-04..06, CAN-11
  Rng rng(7);
  expect_messages_match<LockstepTick>(rng, 3000);
  expect_messages_match<RateTelemetry>(rng, 3000);
  expect_messages_match<DrillTelemetry>(rng, 3000);
  expect_messages_match<TorqueCommand>(rng, 3000);
  expect_messages_match<FswStatus>(rng, 3000);
  expect_messages_match<MassPropsA>(rng, 3000);
  expect_messages_match<MassPropsB>(rng, 3000);
  expect_messages_match<GroundCommand>(rng, 3000);
}

void expect_same_state(const E2eP01CheckState& a, const E2eP01CheckState& b, int n) {
  ASSERT_EQ(a.last_valid_counter, b.last_valid_counter) << n;
  ASSERT_EQ(a.max_delta_counter, b.max_delta_counter) << n;
  ASSERT_EQ(a.wait_for_first_data, b.wait_for_first_data) << n;
  ASSERT_EQ(a.lost_data, b.lost_data) << n;
  ASSERT_EQ(a.status, b.status) << n;
  ASSERT_EQ(a.sync_counter, b.sync_counter) << n;
  ASSERT_EQ(a.no_new_or_repeated_data_counter, b.no_new_or_repeated_data_counter) << n;
}

// A sender and a receiver over a bad link: the protected frames are those of the
// reference, and the receiver's statuses, states and data are those of the reference.
template <class M>
void expect_link_matches(Rng& rng, int count) {
  SCOPED_TRACE(def_of<M>().name);
  E2eP01ProtectState tx;
  std::uint8_t ref_counter = 0;
  E2eP01CheckState rx_a, rx_b;
  M out_a{}, out_b{};
  CanFrame last{};
  bool have_last = false;
  std::array<int, 256> seen{};
  for (int n = 0; n < count; ++n) {
    const M m = random_message<M>(rng, 0.97);
    CanFrame a = random_background(rng);
    CanFrame b = random_background(rng);
    const CodecResult ra = encode_protected(m, tx, a);
    const CodecResult rb = ref_encode_protected(m, ref_counter, b);
    ASSERT_EQ(ra.error, rb.error) << n;
    ASSERT_EQ(ra.signal, rb.signal) << n;
    ASSERT_EQ(tx.counter, ref_counter) << n;
    if (ra.ok()) {
      ASSERT_TRUE(same_content(a, b)) << n;
      ASSERT_EQ(a.data, b.data) << n;
    }
    // What the receiver gets this cycle.
    CanFrame f = a;
    const CanFrame* p = ra.ok() ? &f : nullptr;
    switch (rng() % 12) {
      case 0: p = nullptr; break;                       // lost
      case 1: if (have_last) f = last; break;            // repeated
      case 2: flip_bit(f, rng); break;
      case 3: f.id = messages()[rng() % kMessageCount].id; break;
      case 4: f.len = static_cast<std::uint8_t>(rng() % 65); break;
      case 5: f.flags = static_cast<std::uint8_t>(rng() % 16); break;
      case 6: {  // garbage content under a valid CRC and counter
        for (std::size_t k = 2; k < f.len; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
        std::uint8_t c = static_cast<std::uint8_t>(rng() % 16);  // 15: the invalid counter
        f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0xF0) | c);
        f.data[0] = ref_p01_crc(def_of<M>().e2e, f.data.data());
        p = &f;
        break;
      }
      case 7: tx.counter = ref_counter = static_cast<std::uint8_t>(rng() % 15); break;  // gap
      default: break;
    }
    if (ra.ok()) {
      last = a;
      have_last = true;
    }
    const RxResult xa = receive(p, rx_a, out_a);
    const RxResult xb = ref_receive(p, rx_b, out_b);
    ASSERT_EQ(xa.e2e, xb.e2e) << n;
    ASSERT_EQ(xa.codec.error, xb.codec.error) << n;
    ASSERT_EQ(xa.codec.signal, xb.codec.signal) << n;
    expect_same_state(rx_a, rx_b, n);
    ASSERT_EQ(field_bits(out_a), field_bits(out_b)) << n;
    ++seen[static_cast<std::uint8_t>(xa.e2e)];
  }
  // The link exercised the status machine, not only the good path.
  for (E2eStatus s : {E2eStatus::kOk, E2eStatus::kNoNewData, E2eStatus::kWrongCrc,
                      E2eStatus::kRepeated, E2eStatus::kWrongSequence}) {
    EXPECT_GT(seen[static_cast<std::uint8_t>(s)], 0) << to_string(s);
  }
}

TEST(CodecEquivalence, ProtectAndReceiveMatchTheReference) {  // CAN-09, CAN-11, E2E-03
  Rng rng(13);
  expect_link_matches<LockstepTick>(rng, 4000);
  expect_link_matches<RateTelemetry>(rng, 4000);
  expect_link_matches<DrillTelemetry>(rng, 4000);
  expect_link_matches<TorqueCommand>(rng, 4000);
  expect_link_matches<FswStatus>(rng, 4000);
  expect_link_matches<MassPropsA>(rng, 4000);
  expect_link_matches<MassPropsB>(rng, 4000);
  expect_link_matches<GroundCommand>(rng, 4000);
}

TEST(CodecEquivalence, CrcMatchesBitwiseOnRandomBuffers) {  // E2E-01, E2E-03
  Rng rng(17);
  for (int n = 0; n < 20000; ++n) {
    std::array<std::uint8_t, 72> d{};
    for (auto& x : d) x = static_cast<std::uint8_t>(rng());
    const auto len = static_cast<std::size_t>(rng() % 70);
    const auto start = static_cast<std::uint8_t>(rng());
    ASSERT_EQ(crc8_update(start, d.data(), len), crc_bitwise(d.data(), len, start));
    const bool first = n % 2 == 0;
    const auto reg0 = static_cast<std::uint8_t>(first ? 0xFF : start ^ 0xFF);
    ASSERT_EQ(crc8_sae_j1850(d.data(), len, start, first),
              static_cast<std::uint8_t>(crc_bitwise(d.data(), len, reg0) ^ 0xFF));
    // P01 over a random layout, every mode (data ID bytes as E2E-03 spells them out).
    E2eP01Config c;
    c.data_id = static_cast<std::uint16_t>(rng());
    c.data_id_mode = static_cast<E2eDataIdMode>(rng() % 4);
    c.data_length_bits = static_cast<std::uint16_t>(8 * (2 + rng() % 29));
    c.crc_offset_bits = static_cast<std::uint16_t>(8 * (rng() % (c.data_length_bits / 8)));
    const auto counter = static_cast<std::uint8_t>(rng() % 15);
    std::vector<std::uint8_t> in;
    const auto lo = static_cast<std::uint8_t>(c.data_id & 0xFF);
    const auto hi = static_cast<std::uint8_t>(c.data_id >> 8);
    switch (c.data_id_mode) {
      case E2eDataIdMode::kBoth: in = {lo, hi}; break;
      case E2eDataIdMode::kAlt: in = {counter % 2 == 0 ? lo : hi}; break;
      case E2eDataIdMode::kLow: in = {lo}; break;
      case E2eDataIdMode::kNibble: in = {lo, 0}; break;
    }
    for (std::size_t i = 0; i < c.data_length_bits / 8u; ++i) {
      if (i != c.crc_offset_bits / 8u) in.push_back(d[i]);
    }
    ASSERT_EQ(e2e_p01_crc(c, counter, d.data()), crc_bitwise(in.data(), in.size(), 0x00));
  }
}

// The sliced CRC works in blocks of 8 plus one block of 0..7: every length 0..64 at every
// start offset 0..7 (each block/rest split, unaligned starts), every start register 0..255
// against both the bitwise division and the byte-by-byte table form.
TEST(CodecEquivalence, SlicedCrcMatchesBitwiseForEveryLengthOffsetAndStart) {  // E2E-01
  Rng rng(19);
  std::array<std::uint8_t, 80> d{};
  for (auto& x : d) x = static_cast<std::uint8_t>(rng());
  for (std::size_t off = 0; off < 8; ++off) {
    for (std::size_t len = 0; len <= 64; ++len) {
      for (unsigned start = 0; start < 256; ++start) {
        const auto reg = static_cast<std::uint8_t>(start);
        const std::uint8_t want = crc_bitwise(d.data() + off, len, reg);
        ASSERT_EQ(crc8_update(reg, d.data() + off, len), want) << off << " " << len << " " << start;
        ASSERT_EQ(crc8_update_bytewise(reg, d.data() + off, len), want) << off << " " << len;
      }
    }
  }
  // Every byte value in every position of a block reaches its own slice table.
  for (std::size_t pos = 0; pos < 16; ++pos) {
    for (unsigned v = 0; v < 256; ++v) {
      std::array<std::uint8_t, 16> z{};
      z[pos] = static_cast<std::uint8_t>(v);
      ASSERT_EQ(crc8_update(0, z.data(), z.size()), crc_bitwise(z.data(), z.size(), 0)) << pos;
    }
  }
}

}  // namespace
