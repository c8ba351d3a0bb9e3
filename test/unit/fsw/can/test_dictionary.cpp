// Message encode/decode with E2E, at the limits, and the errors. Requirements: docs/sdd/can.md.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

#include "fsw/can/dictionary.hpp"

namespace {

using namespace spinhold;
using namespace spinhold::can;

const double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class M>
M round_trip(const M& in) {
  CanFrame f;
  const CodecResult e = encode(in, f);
  EXPECT_TRUE(e.ok()) << to_string(e.error) << " signal " << int(e.signal);
  EXPECT_EQ(f.id, MessageTraits<M>::id);
  EXPECT_EQ(f.len, def_of<M>().len);
  EXPECT_TRUE(f.is_fd());
  M out{};
  const CodecResult d = decode(f, out);
  EXPECT_TRUE(d.ok()) << to_string(d.error) << " signal " << int(d.signal);
  return out;
}

using AllMessages = std::tuple<LockstepTick, RateTelemetry, DrillTelemetry, TorqueCommand,
                               FswStatus, MassPropsA, MassPropsB, GroundCommand>;
template <class F>
void for_each_message_type(F&& f) {
  std::apply([&](auto... m) { (f(m), ...); }, AllMessages{});
}

// Independent CRC route: MSB-first long division by 0x1D, bit by bit, from a zero register
// (P01: data ID low, high, then the protected bytes after the CRC byte; docs/sdd/e2e.md).
std::uint8_t p01_crc_bitwise(std::uint16_t data_id, const std::vector<std::uint8_t>& bytes) {
  std::vector<std::uint8_t> in = {static_cast<std::uint8_t>(data_id & 0xFF),
                                  static_cast<std::uint8_t>(data_id >> 8)};
  in.insert(in.end(), bytes.begin() + 1, bytes.end());
  unsigned reg = 0;
  for (std::uint8_t b : in) {
    for (int i = 7; i >= 0; --i) {
      const unsigned top = ((reg >> 7) ^ (b >> i)) & 1u;
      reg = (reg << 1) & 0xFFu;
      if (top != 0) reg ^= 0x1Du;
    }
  }
  return static_cast<std::uint8_t>(reg);
}

std::vector<std::uint8_t> payload(const CanFrame& f) { return {f.data.begin(), f.data.begin() + f.len}; }

// Frames written out by hand from docs/icd.md's layout (CRC byte 0, counter low nibble of
// byte 1, little-endian fields), the CRC by long division.
TEST(Dictionary, FramesMatchHandComputedBytes) {  // CAN-12
  TorqueCommand t;
  t.cycle = 0x01020304;
  t.mode = FswMode::kActive;
  t.torque_Nm = Vec3(1.5, -0.002, 0.0);
  t.saturated_axes = 5;
  std::vector<std::uint8_t> want = {
      0x00, 0x10,              // CRC, TRQ_Mode 1 in the high nibble, counter 0
      0x04, 0x03, 0x02, 0x01,  // TRQ_Cycle, bit 16
      0xDC, 0x05, 0x00, 0x00,  // TRQ_X, bit 48: 1500 mN.m
      0xFE, 0xFF, 0xFF, 0xFF,  // TRQ_Y, bit 80: -2
      0x00, 0x00, 0x00, 0x00,  // TRQ_Z, bit 112
      0x05, 0x00};             // TRQ_Saturated, bit 144; padding
  ASSERT_EQ(want.size(), 20u);
  E2eP01ProtectState tx;
  CanFrame f;
  ASSERT_TRUE(encode_protected(t, tx, f).ok());
  want[0] = p01_crc_bitwise(kIdTorqueCommand, want);
  EXPECT_EQ(payload(f), want);
  EXPECT_EQ(f.id, 0x130u);
  EXPECT_EQ(f.flags, kFlagFd);
  ASSERT_TRUE(encode_protected(t, tx, f).ok());  // the next frame: counter 1
  want[1] = 0x11;
  want[0] = p01_crc_bitwise(kIdTorqueCommand, want);
  EXPECT_EQ(payload(f), want);
  // And back from the hand-written bytes.
  TorqueCommand back;
  ASSERT_TRUE(decode(f, back).ok());
  EXPECT_EQ(back.cycle, t.cycle);
  EXPECT_EQ(back.mode, FswMode::kActive);
  EXPECT_EQ(back.saturated_axes, 5);
  EXPECT_NEAR(back.torque_Nm.x(), 1.5, 1e-15);
  EXPECT_NEAR(back.torque_Nm.y(), -0.002, 1e-18);
  EXPECT_EQ(back.torque_Nm.z(), 0.0);

  // Ground command: GCMD_Command a whole byte at bit 16, GCMD_Sequence at bit 32.
  std::vector<std::uint8_t> g = {0x00, 0x00, 0x01, 0x00, 0xD4, 0xC3, 0xB2, 0xA1};
  g[0] = p01_crc_bitwise(kIdGroundCommand, g);
  E2eP01ProtectState gtx;
  ASSERT_TRUE(encode_protected(GroundCommand{GroundCommandCode::kArm, 0xA1B2C3D4u}, gtx, f).ok());
  EXPECT_EQ(payload(f), g);

  // Rate telemetry: RATE_SensorOk bit 12, RATE_X at bit 48 in nrad/s (signed).
  RateTelemetry r;
  r.sample = 0x0A0B0C0D;
  r.sensor_ok = true;
  r.rate_radps = Vec3(-1e-9, 2.0, -2.0);
  std::vector<std::uint8_t> w = {
      0x00, 0x10,              // CRC, RATE_SensorOk (bit 12), counter 0
      0x0D, 0x0C, 0x0B, 0x0A,  // RATE_Sample
      0xFF, 0xFF, 0xFF, 0xFF,  // RATE_X -1 nrad/s
      0x00, 0x94, 0x35, 0x77,  // RATE_Y 2e9 nrad/s
      0x00, 0x6C, 0xCA, 0x88,  // RATE_Z -2e9 nrad/s
      0x00, 0x00};
  w[0] = p01_crc_bitwise(kIdRateTelemetry, w);
  E2eP01ProtectState rtx;
  ASSERT_TRUE(encode_protected(r, rtx, f).ok());
  EXPECT_EQ(payload(f), w);
}

// The data signals of d (E2E signals left out), in table order.
std::vector<const SignalDef*> data_signals(const MessageDef& d) {
  std::vector<const SignalDef*> out;
  for (std::uint8_t i = 0; i < d.signal_count; ++i) {
    if (d.signals[i].role == SignalRole::kData) out.push_back(&d.signals[i]);
  }
  return out;
}

TEST(Dictionary, EveryStructFieldIsOneDataSignalInTableOrder) {  // CAN-11
  for_each_message_type([](auto m) {
    using M = decltype(m);
    const MessageDef& d = def_of<M>();
    std::size_t fields = 0;
    MessageTraits<M>::fields(m, [&](auto&, auto&...) { ++fields; });
    EXPECT_EQ(fields, data_signals(d).size()) << d.name;
    EXPECT_LE(fields, kMaxDataSignals) << d.name;
  });
}

// Each signal at its limits (and one step inside) survives the struct's field types: the
// frame decoded into the struct encodes to the same bytes.
TEST(Dictionary, LimitsSurviveTheStructFields) {  // CAN-11
  for_each_message_type([](auto m) {
    using M = decltype(m);
    const MessageDef& d = def_of<M>();
    for (int which = 0; which < 4; ++which) {
      SignalValues v{};
      std::size_t k = 0;
      for (const SignalDef* s : data_signals(d)) {
        const double steps[] = {s->min, s->max, s->min + s->factor, s->max - s->factor};
        v[k++] = steps[which];
      }
      CanFrame f, g;
      ASSERT_TRUE(encode_values(d, v, f).ok()) << d.name;
      ASSERT_TRUE(decode(f, m).ok()) << d.name;
      ASSERT_TRUE(encode(m, g).ok()) << d.name;
      EXPECT_EQ(payload(g), payload(f)) << d.name << " " << which;
    }
  });
}

// Random in-range values: decode(encode(m)) is m within half a step per signal (integers
// exactly), and encoding what was decoded gives the same frame.
TEST(Dictionary, RandomValuesRoundTripWithinHalfAStep) {  // CAN-04
  std::mt19937_64 rng(7);
  for_each_message_type([&](auto m) {
    using M = decltype(m);
    const MessageDef& d = def_of<M>();
    for (int n = 0; n < 2000; ++n) {
      const std::vector<const SignalDef*> sig = data_signals(d);
      SignalValues v{};
      for (std::size_t k = 0; k < sig.size(); ++k) {
        const SignalDef& s = *sig[k];
        v[k] = s.factor == 1.0
                   ? static_cast<double>(std::uniform_int_distribution<std::int64_t>(s.raw_lo, s.raw_hi)(rng))
                   : std::uniform_real_distribution<double>(s.min, s.max)(rng);
      }
      CanFrame f, g;
      ASSERT_TRUE(encode_values(d, v, f).ok());
      ASSERT_TRUE(decode(f, m).ok());
      SignalValues back{};
      std::size_t j = 0;
      MessageTraits<M>::fields(m, [&](const auto& field, const auto&...) {
        back[j++] = detail::to_phys(field);
      });
      for (std::size_t k = 0; k < sig.size(); ++k) {
        EXPECT_LE(std::fabs(back[k] - v[k]), 0.5 * sig[k]->factor * (1 + 1e-9)) << sig[k]->name;
      }
      ASSERT_TRUE(encode(m, g).ok());
      ASSERT_EQ(payload(g), payload(f)) << d.name;
    }
  });
}

TEST(Dictionary, RateTelemetryAtLimitsAndResolution) {  // CAN-04
  RateTelemetry m;
  m.sample = 0xFFFFFFFFu;
  m.sensor_ok = false;
  m.rate_radps = Vec3(-2.0, 2.0, 1e-9);
  const RateTelemetry r = round_trip(m);
  EXPECT_EQ(r.sample, m.sample);
  EXPECT_EQ(r.sensor_ok, false);
  EXPECT_NEAR(r.rate_radps.x(), -2.0, 1e-15);
  EXPECT_NEAR(r.rate_radps.y(), 2.0, 1e-15);
  EXPECT_NEAR(r.rate_radps.z(), 1e-9, 1e-18);
  // Typical asteroid rate: quantisation error at most half a step.
  m.rate_radps = Vec3(8.63e-4 + 3.3e-10, -1.234567891e-4, 0.0);
  const RateTelemetry q = round_trip(m);
  EXPECT_LE((q.rate_radps - m.rate_radps).cwiseAbs().maxCoeff(), 0.5e-9 + 1e-18);
}

TEST(Dictionary, DrillTelemetryAtLimits) {  // CAN-04
  DrillTelemetry m;
  m.sample = 7;
  m.state = DrillState::kFault;
  m.core_bottom_pos_m = -20000.0;
  m.core_bottom_rate_mps = 20.0;
  m.stored_mass_kg = 4e7;
  m.discarded_mass_kg = 0.01;
  const DrillTelemetry r = round_trip(m);
  EXPECT_EQ(r.state, DrillState::kFault);
  EXPECT_EQ(r.sample, 7u);
  EXPECT_NEAR(r.core_bottom_pos_m, -20000.0, 1e-9);
  EXPECT_NEAR(r.core_bottom_rate_mps, 20.0, 1e-12);
  EXPECT_NEAR(r.stored_mass_kg, 4e7, 1e-6);
  EXPECT_NEAR(r.discarded_mass_kg, 0.01, 1e-12);
  m.core_bottom_pos_m = -23.45678;  // 0.1 mm resolution required, 10 um provided
  EXPECT_NEAR(round_trip(m).core_bottom_pos_m, -23.45678, 0.5e-5 + 1e-12);
}

TEST(Dictionary, TorqueCommandAtLimits) {  // CAN-04
  TorqueCommand m;
  m.cycle = 12000;
  m.mode = FswMode::kSafe;
  m.torque_Nm = Vec3(-2e6, 2e6, -0.001);
  m.saturated_axes = 7;
  const TorqueCommand r = round_trip(m);
  EXPECT_EQ(r.cycle, 12000u);
  EXPECT_EQ(r.mode, FswMode::kSafe);
  EXPECT_EQ(r.saturated_axes, 7);
  EXPECT_NEAR(r.torque_Nm.x(), -2e6, 1e-9);
  EXPECT_NEAR(r.torque_Nm.y(), 2e6, 1e-9);
  EXPECT_NEAR(r.torque_Nm.z(), -0.001, 1e-12);
}

TEST(Dictionary, StatusTickCommandAtLimits) {  // CAN-04
  FswStatus s{0xFFFFFFFFu, FswMode::kActive, 0xFFFFFFFFu, 0x80000001u};
  const FswStatus rs = round_trip(s);
  EXPECT_EQ(rs.cycle, s.cycle);
  EXPECT_EQ(rs.mode, FswMode::kActive);
  EXPECT_EQ(rs.overruns, s.overruns);
  EXPECT_EQ(rs.faults, s.faults);
  FswStatus fdi{1, FswMode::kSafe, 0, 0, 7, 2};  // the actuator FDI's field at its limits
  const FswStatus rf = round_trip(fdi);
  EXPECT_EQ(rf.actuator_axes, 7u);
  EXPECT_EQ(rf.actuator_action, 2u);
  // The calibration field (bits 124..127) and the CALIBRATE mode at their limits.
  FswStatus c{};
  c.cycle = 1u;
  c.mode = FswMode::kCalibrate;
  c.calibration = 15u;
  const FswStatus rc = round_trip(c);
  EXPECT_EQ(rc.mode, FswMode::kCalibrate);
  EXPECT_EQ(rc.calibration, 15u);
  EXPECT_EQ(rc.faults, 0u);
  EXPECT_EQ(round_trip(LockstepTick{0xFFFFFFFFu}).step, 0xFFFFFFFFu);
  EXPECT_EQ(round_trip(LockstepTick{0}).step, 0u);
  const GroundCommand g = round_trip(GroundCommand{GroundCommandCode::kResetFaults, 42});
  EXPECT_EQ(g.command, GroundCommandCode::kResetFaults);
  EXPECT_EQ(g.sequence, 42u);
}

TEST(Dictionary, MassPropsSplitAndFuse) {  // CAN-08
  MassPropsEstimate e;
  e.cycle = 99;
  e.mass_kg = 1.176e7 + 5000.0;
  e.cg_m = Vec3(-3.41, -0.95, -10.98);
  e.density_scale = 0.7;
  e.inertia_kgm2 << 1.82e8, -1.5e6, 2.0e5, -1.5e6, 2.08e9, 3.0e4, 2.0e5, 3.0e4, 2.14e9;
  MassPropsA a;
  MassPropsB b;
  split(e, a, b);
  const MassPropsA ra = round_trip(a);
  const MassPropsB rb = round_trip(b);
  MassPropsEstimate f;
  ASSERT_TRUE(fuse(ra, rb, f));
  EXPECT_EQ(f.cycle, 99u);
  EXPECT_NEAR(f.mass_kg, e.mass_kg, 0.05);
  EXPECT_LE((f.cg_m - e.cg_m).cwiseAbs().maxCoeff(), 0.5e-6);
  EXPECT_NEAR(f.density_scale, 0.7, 0.5e-4);
  EXPECT_LE((f.inertia_kgm2 - e.inertia_kgm2).cwiseAbs().maxCoeff(), 5.0);
  EXPECT_EQ(f.inertia_kgm2, f.inertia_kgm2.transpose());
  MassPropsB late = rb;
  late.cycle = 100;
  MassPropsEstimate g;
  EXPECT_FALSE(fuse(ra, late, g));  // parts of different cycles never fused
}

TEST(Dictionary, EncodeReportsTheOffendingSignal) {  // CAN-05
  CanFrame f;
  RateTelemetry r;
  r.rate_radps = Vec3(0.0, 2.0 + 1e-9, 0.0);
  CodecResult e = encode(r, f);
  EXPECT_EQ(e.error, CodecError::kOutOfRange);
  EXPECT_STREQ(def_of<RateTelemetry>().signals[e.signal].name, "RATE_Y");
  r.rate_radps = Vec3(0.0, 0.0, kNaN);
  e = encode(r, f);
  EXPECT_EQ(e.error, CodecError::kNotFinite);
  EXPECT_STREQ(def_of<RateTelemetry>().signals[e.signal].name, "RATE_Z");
  TorqueCommand t;
  t.torque_Nm = Vec3(-2.1e6, 0, 0);
  e = encode(t, f);
  EXPECT_EQ(e.error, CodecError::kOutOfRange);
  EXPECT_STREQ(def_of<TorqueCommand>().signals[e.signal].name, "TRQ_X");
  t = TorqueCommand{};
  t.saturated_axes = 8;
  EXPECT_EQ(encode(t, f).error, CodecError::kOutOfRange);
  t = TorqueCommand{};
  t.mode = static_cast<FswMode>(4);
  EXPECT_EQ(encode(t, f).error, CodecError::kOutOfRange);
  DrillTelemetry d;
  d.stored_mass_kg = -0.01;
  EXPECT_EQ(encode(d, f).error, CodecError::kOutOfRange);
}

TEST(Dictionary, DecodeReportsFrameAndSignalErrors) {  // CAN-06
  CanFrame f;
  ASSERT_TRUE(encode(TorqueCommand{}, f).ok());
  RateTelemetry r;
  EXPECT_EQ(decode(f, r).error, CodecError::kWrongId);
  TorqueCommand t;
  CanFrame g = f;
  g.len = 24;
  EXPECT_EQ(decode(g, t).error, CodecError::kWrongLength);
  g = f;
  g.flags = 0;
  EXPECT_EQ(decode(g, t).error, CodecError::kWrongFormat);
  g = f;
  g.flags |= kFlagExtended;
  EXPECT_EQ(decode(g, t).error, CodecError::kWrongId);
  g = f;
  g.data[1] = 0x40;  // mode 4: not a defined mode
  CodecResult e = decode(g, t);
  EXPECT_EQ(e.error, CodecError::kOutOfRange);
  EXPECT_STREQ(def_of<TorqueCommand>().signals[e.signal].name, "TRQ_Mode");
  g = f;
  PayloadWords w = to_words(g.data);
  put_raw(w, 80, 32, 0x7FFFFFFFu);  // TRQ_Y raw 2^31-1 > 2e9
  to_bytes(w, g.len, g.data);
  t.cycle = 555;
  e = decode(g, t);
  EXPECT_EQ(e.error, CodecError::kOutOfRange);
  EXPECT_STREQ(def_of<TorqueCommand>().signals[e.signal].name, "TRQ_Y");
  EXPECT_EQ(t.cycle, 555u) << "struct must be untouched on error";
}

TEST(Dictionary, ProtectedFramesPassTheReceiverCheck) {  // CAN-09
  E2eP01ProtectState tx;
  E2eP01CheckState rx;
  RateTelemetry in;
  RateTelemetry out;
  for (std::uint32_t k = 0; k < 20; ++k) {
    in.sample = k;
    in.rate_radps = Vec3(1e-4 * k, -2e-4, 3e-4);
    CanFrame f;
    ASSERT_TRUE(encode_protected(in, tx, f).ok());
    const RxResult r = receive(&f, rx, out);
    EXPECT_EQ(r.e2e, k == 0 ? E2eStatus::kInitial : E2eStatus::kOk);
    EXPECT_TRUE(r.codec.ok());
    EXPECT_EQ(r.usable(), k != 0);
    EXPECT_EQ(out.sample, k);
  }
  // No frame this cycle; then a corrupted one; then a frame of another message.
  EXPECT_EQ(receive<RateTelemetry>(nullptr, rx, out).e2e, E2eStatus::kNoNewData);
  CanFrame f;
  ASSERT_TRUE(encode_protected(in, tx, f).ok());
  f.data[7] ^= 0x01;
  const RxResult bad = receive(&f, rx, out);
  EXPECT_EQ(bad.e2e, E2eStatus::kWrongCrc);
  EXPECT_FALSE(bad.usable());
  E2eP01ProtectState tx2;
  CanFrame other;
  ASSERT_TRUE(encode_protected(DrillTelemetry{}, tx2, other).ok());
  // A frame that cannot be this message is reported and leaves the check's state alone, as
  // a wrong CRC does (TSK-26).
  const E2eP01CheckState before = rx;
  const RxResult wrong = receive(&other, rx, out);
  EXPECT_EQ(wrong.codec.error, CodecError::kWrongId);
  EXPECT_EQ(wrong.e2e, E2eStatus::kBadArgument);
  CanFrame shorter = f;
  shorter.len = 12;
  EXPECT_EQ(receive(&shorter, rx, out).codec.error, CodecError::kWrongLength);
  EXPECT_EQ(rx.status, before.status);
  EXPECT_EQ(rx.last_valid_counter, before.last_valid_counter);
  EXPECT_EQ(rx.no_new_or_repeated_data_counter, before.no_new_or_repeated_data_counter);
}

TEST(Dictionary, E2eDataIdsAreUniqueAndEachFrameIsBoundToItsId) {  // CAN-09
  for (const MessageDef& a : messages()) {
    for (const MessageDef& b : messages()) {
      if (&a != &b) {
        EXPECT_NE(a.e2e.data_id, b.e2e.data_id);
      }
    }
  }
  // A rate frame relabelled as a drill frame (same length would be needed): fails the CRC
  // because the data ID differs. Build a 24-byte rate-like payload under the drill ID.
  E2eP01ProtectState tx;
  CanFrame f;
  ASSERT_TRUE(encode_protected(DrillTelemetry{}, tx, f).ok());
  f.id = kIdMassPropsA;  // same length (24), different data ID
  E2eP01CheckState rx;
  EXPECT_EQ(check(def_of<MassPropsA>(), rx, &f), E2eStatus::kWrongCrc);
}

TEST(Dictionary, MassPropsBPaddingOutsideProtection) {  // CAN-08
  const MessageDef& d = def_of<MassPropsB>();
  EXPECT_EQ(d.len, 32);
  EXPECT_EQ(d.e2e.data_length_bits, 240);
  E2eP01ProtectState tx;
  CanFrame f;
  ASSERT_TRUE(encode_protected(MassPropsB{}, tx, f).ok());
  EXPECT_EQ(f.data[30], 0);
  EXPECT_EQ(f.data[31], 0);
}

TEST(Dictionary, FilterIdsListEveryMessage) {  // CAN-10
  const auto ids = message_ids();
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    EXPECT_EQ(ids[i], messages()[i].id);
    EXPECT_NE(find_message(ids[i]), nullptr);
    if (i > 0) {
      EXPECT_LT(ids[i - 1], ids[i]);
    }
  }
  EXPECT_EQ(find_message(0x7FF), nullptr);
}

}  // namespace
