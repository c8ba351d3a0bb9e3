#pragma once
// The dictionary's tables and per-message codec as compile-time constants, inline, so that
// receive() and encode_protected() fold into their callers (no call, no result packed into a
// register and unpacked again, the caller's tests on the result merged with the codec's own).
// Included by dictionary.hpp; not an interface of its own: use the functions declared there.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fsw/can/dictionary.hpp"

namespace spinhold::can {
namespace dict {

inline constexpr double kU32Max = 4294967295.0;

constexpr SignalDef crc(const char* name) {
  return make_signal(name, 0, 8, false, 1.0, 0.0, 0.0, 255.0, "", SignalRole::kE2eCrc);
}
constexpr SignalDef counter(const char* name) {
  return make_signal(name, 8, 4, false, 1.0, 0.0, 0.0, 14.0, "", SignalRole::kE2eCounter);
}
constexpr SignalDef u32(const char* name, std::uint16_t start) {
  return make_signal(name, start, 32, false, 1.0, 0.0, 0.0, kU32Max, "", SignalRole::kData);
}
constexpr SignalDef data(const char* name, std::uint16_t start, std::uint8_t len, bool sgn,
                         double factor, double min, double max, const char* unit) {
  return make_signal(name, start, len, sgn, factor, 0.0, min, max, unit, SignalRole::kData);
}

// Receiver tolerance for periodic frames: one lost frame is OK-SOME-LOST (the tolerance
// grows by one per cycle without data), more is WRONG-SEQUENCE followed by two SYNC frames.
constexpr E2eP01Config p01(std::uint16_t data_id, std::uint16_t len_bytes, std::uint8_t sync_init,
                           std::uint8_t max_no_new) {
  E2eP01Config c{};
  c.data_id = data_id;
  c.data_id_mode = E2eDataIdMode::kBoth;
  c.data_length_bits = static_cast<std::uint16_t>(len_bytes * 8);
  c.crc_offset_bits = 0;
  c.counter_offset_bits = 8;
  c.data_id_nibble_offset_bits = 0;
  c.max_delta_counter_init = 1;
  c.max_no_new_or_repeated_data = max_no_new;
  c.sync_counter_init = sync_init;
  return c;
}

// Signal order: E2E fields first, then the decoded struct's fields in declaration order.
inline constexpr SignalDef kTick[] = {
    crc("TICK_CRC"), counter("TICK_Counter"), u32("TICK_Step", 16)};

inline constexpr SignalDef kRate[] = {
    crc("RATE_CRC"), counter("RATE_Counter"),
    data("RATE_SensorOk", 12, 1, false, 1.0, 0.0, 1.0, ""),
    u32("RATE_Sample", 16),
    data("RATE_X", 48, 32, true, 1e-9, -2.0, 2.0, "rad/s"),
    data("RATE_Y", 80, 32, true, 1e-9, -2.0, 2.0, "rad/s"),
    data("RATE_Z", 112, 32, true, 1e-9, -2.0, 2.0, "rad/s")};

inline constexpr SignalDef kDrill[] = {
    crc("DRILL_CRC"), counter("DRILL_Counter"),
    data("DRILL_State", 12, 4, false, 1.0, 0.0, 4.0, ""),
    u32("DRILL_Sample", 16),
    data("DRILL_CoreBottomPos", 48, 32, true, 1e-5, -20000.0, 20000.0, "m"),
    data("DRILL_CoreBottomRate", 80, 32, true, 1e-8, -20.0, 20.0, "m/s"),
    data("DRILL_StoredMass", 112, 32, false, 0.01, 0.0, 4e7, "kg"),
    data("DRILL_DiscardedMass", 144, 32, false, 0.01, 0.0, 4e7, "kg")};

inline constexpr SignalDef kTorque[] = {
    crc("TRQ_CRC"), counter("TRQ_Counter"),
    data("TRQ_Mode", 12, 4, false, 1.0, 0.0, 2.0, ""),
    u32("TRQ_Cycle", 16),
    data("TRQ_X", 48, 32, true, 1e-3, -2e6, 2e6, "N.m"),
    data("TRQ_Y", 80, 32, true, 1e-3, -2e6, 2e6, "N.m"),
    data("TRQ_Z", 112, 32, true, 1e-3, -2e6, 2e6, "N.m"),
    data("TRQ_Saturated", 144, 3, false, 1.0, 0.0, 7.0, "")};

inline constexpr SignalDef kStatus[] = {
    crc("STAT_CRC"), counter("STAT_Counter"),
    data("STAT_Mode", 12, 4, false, 1.0, 0.0, 2.0, ""),
    u32("STAT_Cycle", 16), u32("STAT_Overruns", 48), u32("STAT_Faults", 80)};

inline constexpr SignalDef kMassA[] = {
    crc("MPA_CRC"), counter("MPA_Counter"),
    u32("MPA_Cycle", 16),
    data("MPA_Mass", 48, 32, false, 0.1, 0.0, 4e8, "kg"),
    data("MPA_CgX", 80, 32, true, 1e-6, -2000.0, 2000.0, "m"),
    data("MPA_CgY", 112, 32, true, 1e-6, -2000.0, 2000.0, "m"),
    data("MPA_CgZ", 144, 32, true, 1e-6, -2000.0, 2000.0, "m"),
    data("MPA_DensityScale", 176, 16, false, 1e-4, 0.0, 6.5535, "")};

inline constexpr SignalDef kMassB[] = {
    crc("MPB_CRC"), counter("MPB_Counter"),
    u32("MPB_Cycle", 16),
    data("MPB_Ixx", 48, 32, true, 10.0, -2e10, 2e10, "kg.m2"),
    data("MPB_Iyy", 80, 32, true, 10.0, -2e10, 2e10, "kg.m2"),
    data("MPB_Izz", 112, 32, true, 10.0, -2e10, 2e10, "kg.m2"),
    data("MPB_Ixy", 144, 32, true, 10.0, -2e10, 2e10, "kg.m2"),
    data("MPB_Ixz", 176, 32, true, 10.0, -2e10, 2e10, "kg.m2"),
    data("MPB_Iyz", 208, 32, true, 10.0, -2e10, 2e10, "kg.m2")};

inline constexpr SignalDef kGcmd[] = {
    crc("GCMD_CRC"), counter("GCMD_Counter"),
    data("GCMD_Command", 16, 8, false, 1.0, 0.0, 3.0, ""),
    u32("GCMD_Sequence", 32)};

template <std::size_t N>
constexpr std::uint8_t count(const SignalDef (&)[N]) { return static_cast<std::uint8_t>(N); }

// Ground command: sporadic, with a 1 Hz heartbeat, so up to 14 cycles without new data are
// normal and no re-synchronisation phase (a command must act on its first valid frame).
inline constexpr std::array<MessageDef, kMessageCount> kMessages = {{
    {"LockstepTick", kIdLockstepTick, 8, true, "SIM", "FSW", 100,
     p01(kIdLockstepTick, 8, 2, 2), kTick, count(kTick)},
    {"RateTelemetry", kIdRateTelemetry, 20, true, "SIM", "FSW", 100,
     p01(kIdRateTelemetry, 20, 2, 2), kRate, count(kRate)},
    {"DrillTelemetry", kIdDrillTelemetry, 24, true, "SIM", "FSW", 100,
     p01(kIdDrillTelemetry, 24, 2, 2), kDrill, count(kDrill)},
    {"TorqueCommand", kIdTorqueCommand, 20, true, "FSW", "SIM,GROUND", 100,
     p01(kIdTorqueCommand, 20, 2, 2), kTorque, count(kTorque)},
    {"FswStatus", kIdFswStatus, 16, true, "FSW", "SIM,GROUND", 100,
     p01(kIdFswStatus, 16, 2, 2), kStatus, count(kStatus)},
    {"MassPropsA", kIdMassPropsA, 24, true, "FSW", "GROUND", 100,
     p01(kIdMassPropsA, 24, 2, 2), kMassA, count(kMassA)},
    // 32-byte FD frame; P01 protects at most 240 bits, i.e. bytes 0..29 (30, 31 are padding).
    {"MassPropsB", kIdMassPropsB, 32, true, "FSW", "GROUND", 100,
     p01(kIdMassPropsB, 30, 2, 2), kMassB, count(kMassB)},
    {"GroundCommand", kIdGroundCommand, 8, true, "GROUND", "FSW", 0,
     p01(kIdGroundCommand, 8, 0, 14), kGcmd, count(kGcmd)},
}};

static_assert([] {
  for (const MessageDef& d : kMessages) {
    if (!e2e_p01_config_valid(d.e2e) || d.e2e.data_length_bits / 8u > d.len) return false;
  }
  return true;
}(), "every E2E configuration is valid and inside its frame");

template <class M>
constexpr const MessageDef& def() { return kMessages[MessageTraits<M>::index]; }

// ---- Per-message codec -----------------------------------------------------------------
// Each message's encode/decode names its signals by table index, so every SignalDef is a
// compile-time constant and encode_signal/decode_signal fold to a few instructions per
// signal. Signals are handled in table order and the first error stops the message, which
// keeps the reported signal and the frame content those of the generic loop over the table
// (test_codec_equivalence.cpp checks that against the reference codec).

// Integer-valued fields (counters, enumerations, flags) skip the conversion to double: for
// factor 1, offset 0 and limits well inside 2^52, the double route gives exactly the integer
// range check and the integer itself.
constexpr bool plain_integer(const SignalDef& s) {
  return s.factor == 1.0 && s.offset == 0.0 && !s.is_signed && s.raw_lo >= 0 &&
         s.raw_hi < (std::int64_t{1} << 52);
}

// What Packer and Unpacker share: the first error and the signal it came from.
template <const auto& Table>
class SignalOutcome {
 public:
  [[nodiscard]] CodecResult result() const { return result_; }

 protected:
  template <std::size_t I>
  bool done(CodecError e) {
    static_assert(Table[I].role == SignalRole::kData);
    if (e == CodecError::kNone) return true;
    result_ = {e, static_cast<std::int8_t>(I)};
    return false;
  }
  // The range check of a plain integer field, on its raw value.
  template <std::size_t I>
  static bool raw_in_range(std::uint64_t raw) {
    static_assert(plain_integer(Table[I]));
    return raw >= static_cast<std::uint64_t>(Table[I].raw_lo) &&
           raw <= static_cast<std::uint64_t>(Table[I].raw_hi);
  }

 private:
  CodecResult result_{};
};

template <const auto& Table>
class Packer : public SignalOutcome<Table> {
 public:
  explicit Packer(std::uint8_t* data) : data_(data) {}
  template <std::size_t I>
  bool real(double phys) {
    return this->template done<I>(encode_signal(Table[I], phys, data_));
  }
  template <std::size_t I>
  bool integer(std::uint64_t v) {
    if (!this->template raw_in_range<I>(v)) return this->template done<I>(CodecError::kOutOfRange);
    put_raw(data_, Table[I].start_bit, Table[I].length, v);
    return true;
  }

 private:
  std::uint8_t* data_;
};

template <const auto& Table>
class Unpacker : public SignalOutcome<Table> {
 public:
  explicit Unpacker(const std::uint8_t* data) : data_(data) {}
  template <std::size_t I>
  bool real(double& phys) {
    return this->template done<I>(decode_signal(Table[I], data_, phys));
  }
  template <std::size_t I, class U>
  bool integer(U& v) {
    static_assert(Table[I].raw_hi <= static_cast<std::int64_t>(static_cast<U>(~U{0})));
    const std::uint64_t raw = get_raw(data_, Table[I].start_bit, Table[I].length);
    if (!this->template raw_in_range<I>(raw)) return this->template done<I>(CodecError::kOutOfRange);
    v = static_cast<U>(raw);
    return true;
  }

 private:
  const std::uint8_t* data_;
};

template <class M>
void start_frame(CanFrame& out) {
  constexpr const MessageDef& d = def<M>();
  out = CanFrame{};
  out.id = d.id;
  out.len = d.len;
  out.flags = d.fd ? static_cast<std::uint8_t>(kFlagFd) : std::uint8_t{0};
}

template <class M>
CodecResult check_frame(const CanFrame& f) {
  constexpr const MessageDef& d = def<M>();
  if (f.id != d.id || f.is_extended()) return {CodecError::kWrongId, -1};
  if (f.len != d.len) return {CodecError::kWrongLength, -1};
  if (f.is_fd() != d.fd) return {CodecError::kWrongFormat, -1};
  return {};
}

// check() of the header, inline for the per-message receive below.
// Forced: GCC's heuristics may keep it out of line, and then the table entry is no longer a
// compile-time constant (generic CRC loop, run-time configuration checks).
[[gnu::always_inline]] inline E2eStatus check_inline(const MessageDef& def,
                                                     E2eP01CheckState& state,
                                                     const CanFrame* frame) {
  if (frame == nullptr) return e2e_p01_check(def.e2e, state, nullptr, false);
  if (frame->len < def.e2e.data_length_bits / 8) return E2eStatus::kBadArgument;
  return e2e_p01_check(def.e2e, state, frame->data.data(), true);
}


// ---- decode: into locals, committed to the struct only when all is well ----
// decode_fields: the signals of a frame whose identifier, length and format are checked.
[[gnu::always_inline]] inline CodecResult decode_fields(const CanFrame& f, LockstepTick& m) {
  Unpacker<kTick> u(f.data.data());
  std::uint32_t step = 0;
  if (u.integer<2>(step)) m.step = step;
  return u.result();
}
[[gnu::always_inline]] inline CodecResult decode_fields(const CanFrame& f, RateTelemetry& m) {
  Unpacker<kRate> u(f.data.data());
  std::uint8_t ok = 0;
  std::uint32_t sample = 0;
  double x = 0.0, y = 0.0, z = 0.0;
  if (u.integer<2>(ok) && u.integer<3>(sample) && u.real<4>(x) && u.real<5>(y) && u.real<6>(z)) {
    m.sensor_ok = ok != 0;
    m.sample = sample;
    m.rate_radps = Vec3(x, y, z);
  }
  return u.result();
}
[[gnu::always_inline]] inline CodecResult decode_fields(const CanFrame& f, DrillTelemetry& m) {
  Unpacker<kDrill> u(f.data.data());
  std::uint8_t state = 0;
  std::uint32_t sample = 0;
  double pos = 0.0, rate = 0.0, stored = 0.0, discarded = 0.0;
  if (u.integer<2>(state) && u.integer<3>(sample) && u.real<4>(pos) && u.real<5>(rate) &&
      u.real<6>(stored) && u.real<7>(discarded)) {
    m.state = static_cast<DrillState>(state);
    m.sample = sample;
    m.core_bottom_pos_m = pos;
    m.core_bottom_rate_mps = rate;
    m.stored_mass_kg = stored;
    m.discarded_mass_kg = discarded;
  }
  return u.result();
}
[[gnu::always_inline]] inline CodecResult decode_fields(const CanFrame& f, TorqueCommand& m) {
  Unpacker<kTorque> u(f.data.data());
  std::uint8_t mode = 0, saturated = 0;
  std::uint32_t cycle = 0;
  double x = 0.0, y = 0.0, z = 0.0;
  if (u.integer<2>(mode) && u.integer<3>(cycle) && u.real<4>(x) && u.real<5>(y) &&
      u.real<6>(z) && u.integer<7>(saturated)) {
    m.mode = static_cast<FswMode>(mode);
    m.cycle = cycle;
    m.torque_Nm = Vec3(x, y, z);
    m.saturated_axes = saturated;
  }
  return u.result();
}
[[gnu::always_inline]] inline CodecResult decode_fields(const CanFrame& f, FswStatus& m) {
  Unpacker<kStatus> u(f.data.data());
  std::uint8_t mode = 0;
  std::uint32_t cycle = 0, overruns = 0, faults = 0;
  if (u.integer<2>(mode) && u.integer<3>(cycle) && u.integer<4>(overruns) &&
      u.integer<5>(faults)) {
    m.mode = static_cast<FswMode>(mode);
    m.cycle = cycle;
    m.overruns = overruns;
    m.faults = faults;
  }
  return u.result();
}
[[gnu::always_inline]] inline CodecResult decode_fields(const CanFrame& f, MassPropsA& m) {
  Unpacker<kMassA> u(f.data.data());
  std::uint32_t cycle = 0;
  double mass = 0.0, x = 0.0, y = 0.0, z = 0.0, scale = 0.0;
  if (u.integer<2>(cycle) && u.real<3>(mass) && u.real<4>(x) && u.real<5>(y) && u.real<6>(z) &&
      u.real<7>(scale)) {
    m.cycle = cycle;
    m.mass_kg = mass;
    m.cg_m = Vec3(x, y, z);
    m.density_scale = scale;
  }
  return u.result();
}
[[gnu::always_inline]] inline CodecResult decode_fields(const CanFrame& f, MassPropsB& m) {
  Unpacker<kMassB> u(f.data.data());
  std::uint32_t cycle = 0;
  double xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, xz = 0.0, yz = 0.0;
  if (u.integer<2>(cycle) && u.real<3>(xx) && u.real<4>(yy) && u.real<5>(zz) && u.real<6>(xy) &&
      u.real<7>(xz) && u.real<8>(yz)) {
    m.cycle = cycle;
    Mat3& i = m.inertia_kgm2;
    i(0, 0) = xx;
    i(1, 1) = yy;
    i(2, 2) = zz;
    i(0, 1) = i(1, 0) = xy;
    i(0, 2) = i(2, 0) = xz;
    i(1, 2) = i(2, 1) = yz;
  }
  return u.result();
}
[[gnu::always_inline]] inline CodecResult decode_fields(const CanFrame& f, GroundCommand& m) {
  Unpacker<kGcmd> u(f.data.data());
  std::uint8_t command = 0;
  std::uint32_t sequence = 0;
  if (u.integer<2>(command) && u.integer<3>(sequence)) {
    m.command = static_cast<GroundCommandCode>(command);
    m.sequence = sequence;
  }
  return u.result();
}


/// Frame check, then the signals (inlined into receive() as well as into the public decode).
template <class M>
[[gnu::always_inline]] inline CodecResult decode_message(const CanFrame& f, M& m) {
  if (const CodecResult r = check_frame<M>(f); !r.ok()) return r;
  return decode_fields(f, m);
}

/// True if the frame has the message's identifier and length, is FD as the message is and has
/// a standard identifier: all that check_frame and the E2E length check ask, in one compare
/// of the frame's first 8 bytes (id, len, flags, and two data bytes masked off) where the
/// host is little-endian.
template <class M>
[[gnu::always_inline]] inline bool header_is(const CanFrame& f) {
  constexpr const MessageDef& d = def<M>();
  constexpr std::uint8_t kFlags = d.fd ? std::uint8_t{kFlagFd} : std::uint8_t{0};
  if constexpr (std::endian::native == std::endian::little && offsetof(CanFrame, len) == 4 &&
                offsetof(CanFrame, flags) == 5) {
    constexpr std::uint64_t kMask = 0xFFFFFFFFull | (0xFFull << 32) |
                                    (std::uint64_t{kFlagFd | kFlagExtended} << 40);
    constexpr std::uint64_t kWant = std::uint64_t{d.id} | (std::uint64_t{d.len} << 32) |
                                    (std::uint64_t{kFlags} << 40);
    std::uint64_t head = 0;
    std::memcpy(&head, &f, sizeof head);
    return (head & kMask) == kWant;
  } else {
    return f.id == d.id && f.len == d.len && (f.flags & (kFlagFd | kFlagExtended)) == kFlags;
  }
}

}  // namespace dict

template <class M>
constexpr const MessageDef& def_of() { return dict::def<M>(); }

inline CodecResult decode(const CanFrame& f, LockstepTick& m) {
  return dict::decode_message(f, m);
}
inline CodecResult decode(const CanFrame& f, RateTelemetry& m) {
  return dict::decode_message(f, m);
}
inline CodecResult decode(const CanFrame& f, DrillTelemetry& m) {
  return dict::decode_message(f, m);
}
inline CodecResult decode(const CanFrame& f, TorqueCommand& m) {
  return dict::decode_message(f, m);
}
inline CodecResult decode(const CanFrame& f, FswStatus& m) {
  return dict::decode_message(f, m);
}
inline CodecResult decode(const CanFrame& f, MassPropsA& m) {
  return dict::decode_message(f, m);
}
inline CodecResult decode(const CanFrame& f, MassPropsB& m) {
  return dict::decode_message(f, m);
}
inline CodecResult decode(const CanFrame& f, GroundCommand& m) {
  return dict::decode_message(f, m);
}

// What protect() and check() do, with the message's table entry known at compile time.
template <class M>
[[gnu::always_inline]] inline CodecResult encode_protected(const M& m, E2eP01ProtectState& state,
                                                           CanFrame& out) {
  CodecResult r = encode(m, out);
  if (r.ok() && !e2e_p01_protect(dict::def<M>().e2e, state, out.data.data())) {
    r.error = CodecError::kWrongId;
  }
  return r;
}

template <class M>
[[gnu::always_inline]] inline RxResult receive(const CanFrame* frame, E2eP01CheckState& state,
                                               M& out) {
  constexpr const MessageDef& d = dict::def<M>();
  static_assert(d.e2e.data_length_bits / 8u <= d.len);
  if (frame != nullptr && dict::header_is<M>(*frame)) {  // the usual case, checked once
    const E2eStatus e2e = e2e_p01_check(d.e2e, state, frame->data.data(), true);
    CodecResult codec{};
    if (e2e != E2eStatus::kWrongCrc && e2e != E2eStatus::kBadArgument) {
      codec = dict::decode_fields(*frame, out);
    }
    return {e2e, codec, 0};
  }
  if (frame != nullptr && (frame->id != d.id || frame->len != d.len)) {
    // Not this message's frame: the cycle counts as one without new data.
    const CodecError err = frame->id != d.id ? CodecError::kWrongId : CodecError::kWrongLength;
    return {dict::check_inline(d, state, nullptr), CodecResult{err, -1}, 0};
  }
  const E2eStatus e2e = dict::check_inline(d, state, frame);
  CodecResult codec{};
  if (frame != nullptr && e2e != E2eStatus::kWrongCrc && e2e != E2eStatus::kBadArgument) {
    codec = dict::decode_message(*frame, out);
  }
  return {e2e, codec, 0};
}

}  // namespace spinhold::can
