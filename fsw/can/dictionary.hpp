#pragma once
// The spinhold frame dictionary: message and signal tables (kept identical to
// docs/can/spinhold.dbc by test/unit/fsw/can/test_dbc_sync.cpp and check_dbc_canmatrix.py),
// the decoded message types, and one table-driven encode/decode with E2E Profile 1
// protection. All frames are CAN FD,
// 11-bit identifiers, E2E variant 1A (CRC byte 0, counter in the low nibble of byte 1, both
// data ID bytes). Interface control document: docs/icd.md. Requirements: docs/sdd/can.md.
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "fsw/can/e2e_p01.hpp"
#include "bsp/can_frame.hpp"
#include "fsw/can/signal.hpp"
#include "fsw/common/linalg.hpp"

namespace spinhold::can {

// ---- Identifiers --------------------------------------------------------------------------
inline constexpr std::uint32_t kIdLockstepTick = 0x100;
inline constexpr std::uint32_t kIdRateTelemetry = 0x110;
inline constexpr std::uint32_t kIdDrillTelemetry = 0x120;
inline constexpr std::uint32_t kIdTorqueCommand = 0x130;
inline constexpr std::uint32_t kIdFswStatus = 0x140;
inline constexpr std::uint32_t kIdMassPropsA = 0x150;
inline constexpr std::uint32_t kIdMassPropsB = 0x151;
inline constexpr std::uint32_t kIdGroundCommand = 0x160;

// ---- Enumerations carried in frames ---------------------------------------------------------
enum class FswMode : std::uint8_t { kStandby = 0, kActive = 1, kSafe = 2 };
enum class DrillState : std::uint8_t {
  kIdle = 0, kExtracting = 1, kPaused = 2, kDone = 3, kFault = 4
};
enum class GroundCommandCode : std::uint8_t {
  kNone = 0,         ///< heartbeat: keeps the receiver's E2E check synchronised
  kArm = 1,
  kDisarm = 2,
  kResetFaults = 3,
};

// ---- Decoded messages ---------------------------------------------------------------------
/// Simulator -> FSW in lockstep: run exactly one cycle for this step.
struct LockstepTick {
  std::uint32_t step{0};
};

/// Simulator (gyro) -> FSW: body rates in the body frame.
struct RateTelemetry {
  std::uint32_t sample{0};  ///< gyro sample number
  bool sensor_ok{true};     ///< gyro's own health flag
  Vec3 rate_radps{Vec3::Zero()};
};

/// Simulator (drill encoder, load cells) -> FSW.
struct DrillTelemetry {
  std::uint32_t sample{0};
  DrillState state{DrillState::kIdle};
  double core_bottom_pos_m{0.0};     ///< z of the core's bottom face, body frame
  double core_bottom_rate_mps{0.0};  ///< its time derivative
  double stored_mass_kg{0.0};        ///< cumulative mass delivered to storage
  double discarded_mass_kg{0.0};     ///< cumulative mass discarded
};

/// FSW -> simulator (thrusters) and ground.
struct TorqueCommand {
  std::uint32_t cycle{0};  ///< FSW cycle (in lockstep: the tick's step) that produced it
  FswMode mode{FswMode::kStandby};
  Vec3 torque_Nm{Vec3::Zero()};  ///< about the barycentre, body frame
  std::uint8_t saturated_axes{0};  ///< bit 0 x, bit 1 y, bit 2 z: limited this cycle
};

/// FSW -> ground.
struct FswStatus {
  std::uint32_t cycle{0};
  FswMode mode{FswMode::kStandby};
  std::uint32_t overruns{0};  ///< deadline overruns since start
  std::uint32_t faults{0};    ///< fault bits (meaning defined by the flight task, docs/icd.md)
};

/// FSW -> ground: the estimate, sent as two frames (MassPropsA, MassPropsB) carrying the
/// same cycle number; the ground fuses them only when the cycles match.
struct MassPropsEstimate {
  std::uint32_t cycle{0};
  double mass_kg{0.0};          ///< estimated total mass
  Vec3 cg_m{Vec3::Zero()};      ///< estimated barycentre, body frame
  double density_scale{1.0};    ///< estimated / prior density of the zones crossed
  Mat3 inertia_kgm2{Mat3::Zero()};  ///< about the barycentre, body frame (tensor elements)
};
struct MassPropsA {
  std::uint32_t cycle{0};
  double mass_kg{0.0};
  Vec3 cg_m{Vec3::Zero()};
  double density_scale{1.0};
};
struct MassPropsB {
  std::uint32_t cycle{0};
  Mat3 inertia_kgm2{Mat3::Zero()};  ///< symmetric: decoded from the upper triangle
};

/// Ground -> FSW.
struct GroundCommand {
  GroundCommandCode command{GroundCommandCode::kNone};
  std::uint32_t sequence{0};  ///< sender's command number
};

// ---- Tables -------------------------------------------------------------------------------
struct MessageDef {
  const char* name;        ///< DBC message name
  std::uint32_t id;
  std::uint8_t len;        ///< payload bytes (DBC DLC field)
  bool fd;                 ///< CAN FD frame (DBC VFrameFormat StandardCAN_FD)
  const char* sender;      ///< DBC node
  const char* receivers;   ///< DBC nodes, comma separated
  std::uint16_t period_ms; ///< nominal period, 0 = on event (DBC GenMsgCycleTime)
  E2eP01Config e2e;        ///< data ID = DBC E2E_DataID, length = DBC E2E_DataLength
  const SignalDef* signals;
  std::uint8_t signal_count;
};

inline constexpr std::size_t kMessageCount = 8;
/// All messages, in identifier order.
[[nodiscard]] const std::array<MessageDef, kMessageCount>& messages();
/// The message with this identifier, or nullptr.
[[nodiscard]] const MessageDef* find_message(std::uint32_t id);
/// Identifiers of all messages (for receive filters).
[[nodiscard]] std::array<std::uint32_t, kMessageCount> message_ids();

// ---- Message struct <-> signals ------------------------------------------------------------
// MessageTraits<M>::fields(m, f) calls f once per data signal of M's table, in table order,
// with the struct field that signal carries: the one place that ties a struct to its table.
// A field given with a mirror, f(field, mirror), is decoded into both (the symmetric inertia).
template <class M> struct MessageTraits;
template <> struct MessageTraits<LockstepTick> {
  static constexpr std::uint32_t id = kIdLockstepTick;
  static constexpr std::size_t index = 0;
  template <class S, class F> static void fields(S& m, F&& f) { f(m.step); }
};
template <> struct MessageTraits<RateTelemetry> {
  static constexpr std::uint32_t id = kIdRateTelemetry;
  static constexpr std::size_t index = 1;
  template <class S, class F> static void fields(S& m, F&& f) {
    f(m.sensor_ok);
    f(m.sample);
    f(m.rate_radps.x());
    f(m.rate_radps.y());
    f(m.rate_radps.z());
  }
};
template <> struct MessageTraits<DrillTelemetry> {
  static constexpr std::uint32_t id = kIdDrillTelemetry;
  static constexpr std::size_t index = 2;
  template <class S, class F> static void fields(S& m, F&& f) {
    f(m.state);
    f(m.sample);
    f(m.core_bottom_pos_m);
    f(m.core_bottom_rate_mps);
    f(m.stored_mass_kg);
    f(m.discarded_mass_kg);
  }
};
template <> struct MessageTraits<TorqueCommand> {
  static constexpr std::uint32_t id = kIdTorqueCommand;
  static constexpr std::size_t index = 3;
  template <class S, class F> static void fields(S& m, F&& f) {
    f(m.mode);
    f(m.cycle);
    f(m.torque_Nm.x());
    f(m.torque_Nm.y());
    f(m.torque_Nm.z());
    f(m.saturated_axes);
  }
};
template <> struct MessageTraits<FswStatus> {
  static constexpr std::uint32_t id = kIdFswStatus;
  static constexpr std::size_t index = 4;
  template <class S, class F> static void fields(S& m, F&& f) {
    f(m.mode);
    f(m.cycle);
    f(m.overruns);
    f(m.faults);
  }
};
template <> struct MessageTraits<MassPropsA> {
  static constexpr std::uint32_t id = kIdMassPropsA;
  static constexpr std::size_t index = 5;
  template <class S, class F> static void fields(S& m, F&& f) {
    f(m.cycle);
    f(m.mass_kg);
    f(m.cg_m.x());
    f(m.cg_m.y());
    f(m.cg_m.z());
    f(m.density_scale);
  }
};
template <> struct MessageTraits<MassPropsB> {
  static constexpr std::uint32_t id = kIdMassPropsB;
  static constexpr std::size_t index = 6;
  template <class S, class F> static void fields(S& m, F&& f) {
    auto& i = m.inertia_kgm2;
    f(m.cycle);
    f(i(0, 0));
    f(i(1, 1));
    f(i(2, 2));
    f(i(0, 1), i(1, 0));
    f(i(0, 2), i(2, 0));
    f(i(1, 2), i(2, 1));
  }
};
template <> struct MessageTraits<GroundCommand> {
  static constexpr std::uint32_t id = kIdGroundCommand;
  static constexpr std::size_t index = 7;
  template <class S, class F> static void fields(S& m, F&& f) {
    f(m.command);
    f(m.sequence);
  }
};

/// The eight message types of the dictionary.
template <class M>
concept Message = requires { MessageTraits<M>::index; };

/// The table entry of a message type.
template <Message M>
[[nodiscard]] const MessageDef& def_of() { return messages()[MessageTraits<M>::index]; }

// ---- Codec over the table (no E2E): frame fields id/len/flags set, E2E bytes zero -----------
/// Most data signals in one message.
inline constexpr std::size_t kMaxDataSignals = 8;
/// A message's data signals as physical values, in table order (E2E signals left out).
using SignalValues = std::array<double, kMaxDataSignals>;

/// Encodes the data signals of table entry d from values. Every signal is range-checked;
/// on error the frame content is unspecified and the result names the failing signal.
[[nodiscard]] CodecResult encode_values(const MessageDef& d, const SignalValues& values,
                                        CanFrame& out);
/// Checks identifier, length and format, then decodes every data signal (raw value against
/// its limits: enumerations against their defined values) into values. On error values is
/// unspecified.
[[nodiscard]] CodecResult decode_values(const MessageDef& d, const CanFrame& f,
                                        SignalValues& values);

namespace detail {
template <class T>
double to_phys(const T& v) {
  if constexpr (std::is_enum_v<T>) {
    return static_cast<double>(static_cast<std::underlying_type_t<T>>(v));
  } else {
    return static_cast<double>(v);
  }
}
// v is a decoded value within the signal's limits, which the field's type holds
// (test_dictionary checks every limit round-trips through its field).
template <class T>
T from_phys(double v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v != 0.0;
  } else if constexpr (std::is_enum_v<T>) {
    return static_cast<T>(static_cast<std::underlying_type_t<T>>(v));
  } else {
    return static_cast<T>(v);
  }
}
}  // namespace detail

/// m's signals into a frame (see encode_values).
template <Message M>
[[nodiscard]] CodecResult encode(const M& m, CanFrame& out) {
  SignalValues v{};
  std::size_t k = 0;
  MessageTraits<M>::fields(m, [&](const auto& field, const auto&...) {
    if (k < v.size()) v[k] = detail::to_phys(field);
    ++k;
  });
  return encode_values(def_of<M>(), v, out);
}

/// A frame into m (see decode_values). m is written only when every signal is valid, so a
/// bad frame never leaves half-updated data behind.
template <Message M>
[[nodiscard]] CodecResult decode(const CanFrame& f, M& m) {
  SignalValues v{};
  const CodecResult r = decode_values(def_of<M>(), f, v);
  if (!r.ok()) return r;
  std::size_t k = 0;
  MessageTraits<M>::fields(m, [&](auto& field, auto&... mirrors) {
    using T = std::remove_reference_t<decltype(field)>;
    field = detail::from_phys<T>(k < v.size() ? v[k] : 0.0);
    ((mirrors = field), ...);
    ++k;
  });
  return r;
}

/// Splits an estimate into its two frames' contents.
void split(const MassPropsEstimate& e, MassPropsA& a, MassPropsB& b);
/// Fuses the two parts; false (out untouched) if their cycle numbers differ.
[[nodiscard]] bool fuse(const MassPropsA& a, const MassPropsB& b, MassPropsEstimate& out);

// ---- E2E around the codec -----------------------------------------------------------------
/// Applies the message's P01 protection to an encoded frame (counter, CRC) and advances the
/// sender's counter. False if the frame is not one of the dictionary's.
[[nodiscard]] bool protect(E2eP01ProtectState& state, CanFrame& frame);

/// One receive cycle of the message's P01 check. frame == nullptr: nothing new this cycle.
/// A frame shorter than the protected length is kBadArgument.
E2eStatus check(const MessageDef& def, E2eP01CheckState& state, const CanFrame* frame);

/// Outcome of receiving one message in one cycle.
struct RxResult {
  E2eStatus e2e{E2eStatus::kNoNewData};
  CodecResult codec{};
  /// True if out holds fresh, E2E-valid (OK or OK-SOME-LOST) and in-range data.
  [[nodiscard]] bool usable() const { return e2e_data_usable(e2e) && codec.ok(); }
};

/// encode + P01 protection with the message's configuration. A failing protection (state
/// out of range) is reported as kWrongId.
template <Message M>
[[nodiscard]] CodecResult encode_protected(const M& m, E2eP01ProtectState& state, CanFrame& out) {
  CodecResult r = encode(m, out);
  if (r.ok() && !e2e_p01_protect(def_of<M>().e2e, state, out.data.data())) {
    r.error = CodecError::kWrongId;
  }
  return r;
}

/// check + decode: frame == nullptr means no new frame this cycle. A frame of another
/// identifier or length is reported (codec error, kBadArgument) and leaves the E2E state
/// alone, as a frame with a wrong CRC does: it is not a cycle's reception. The frame is
/// decoded whenever its CRC is right (any status but WRONGCRC / NONEWDATA), so that
/// out-of-range content is reported even while the counter is re-synchronising: out is then
/// overwritten even if the data is not usable. Use it only when usable().
template <Message M>
RxResult receive(const CanFrame* frame, E2eP01CheckState& state, M& out) {
  const MessageDef& d = def_of<M>();
  RxResult r;
  if (frame != nullptr && (frame->id != d.id || frame->len != d.len)) {
    r.codec.error = frame->id != d.id ? CodecError::kWrongId : CodecError::kWrongLength;
    r.e2e = E2eStatus::kBadArgument;
    return r;
  }
  r.e2e = check(d, state, frame);
  if (frame != nullptr && r.e2e != E2eStatus::kWrongCrc && r.e2e != E2eStatus::kBadArgument) {
    r.codec = decode(*frame, out);
  }
  return r;
}

}  // namespace spinhold::can
