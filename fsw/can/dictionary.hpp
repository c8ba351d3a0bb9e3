#pragma once
// The spinhold frame dictionary: message and signal tables (kept identical to
// docs/can/spinhold.dbc by test/unit/fsw/can/test_dbc_sync.cpp), the decoded message types,
// and their encode/decode functions with E2E Profile 1 protection. All frames are CAN FD,
// 11-bit identifiers, E2E variant 1A (CRC byte 0, counter in the low nibble of byte 1, both
// data ID bytes). Interface control document: docs/icd.md. Requirements: docs/sdd/can.md.
#include <array>
#include <cstdint>

#include "fsw/can/e2e_p01.hpp"
#include "fsw/can/frame.hpp"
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

template <class M> struct MessageTraits;
template <> struct MessageTraits<LockstepTick> {
  static constexpr std::uint32_t id = kIdLockstepTick;
  static constexpr std::size_t index = 0;
};
template <> struct MessageTraits<RateTelemetry> {
  static constexpr std::uint32_t id = kIdRateTelemetry;
  static constexpr std::size_t index = 1;
};
template <> struct MessageTraits<DrillTelemetry> {
  static constexpr std::uint32_t id = kIdDrillTelemetry;
  static constexpr std::size_t index = 2;
};
template <> struct MessageTraits<TorqueCommand> {
  static constexpr std::uint32_t id = kIdTorqueCommand;
  static constexpr std::size_t index = 3;
};
template <> struct MessageTraits<FswStatus> {
  static constexpr std::uint32_t id = kIdFswStatus;
  static constexpr std::size_t index = 4;
};
template <> struct MessageTraits<MassPropsA> {
  static constexpr std::uint32_t id = kIdMassPropsA;
  static constexpr std::size_t index = 5;
};
template <> struct MessageTraits<MassPropsB> {
  static constexpr std::uint32_t id = kIdMassPropsB;
  static constexpr std::size_t index = 6;
};
template <> struct MessageTraits<GroundCommand> {
  static constexpr std::uint32_t id = kIdGroundCommand;
  static constexpr std::size_t index = 7;
};

/// The table entry of a message type (a compile-time constant; defined in
/// dictionary_codec.hpp).
template <class M>
[[nodiscard]] constexpr const MessageDef& def_of();

// ---- Codec (no E2E): frame fields id/len/flags set, E2E bytes zero --------------------------
// encode: every signal is range-checked; on error the frame content is unspecified and the
// result names the failing signal. decode: identifier, length and format checked, then every
// signal's raw value against its limits (enumerations: against their defined values).
[[nodiscard]] CodecResult encode(const LockstepTick& m, CanFrame& out);
[[nodiscard]] CodecResult encode(const RateTelemetry& m, CanFrame& out);
[[nodiscard]] CodecResult encode(const DrillTelemetry& m, CanFrame& out);
[[nodiscard]] CodecResult encode(const TorqueCommand& m, CanFrame& out);
[[nodiscard]] CodecResult encode(const FswStatus& m, CanFrame& out);
[[nodiscard]] CodecResult encode(const MassPropsA& m, CanFrame& out);
[[nodiscard]] CodecResult encode(const MassPropsB& m, CanFrame& out);
[[nodiscard]] CodecResult encode(const GroundCommand& m, CanFrame& out);

// (decode is defined inline, in dictionary_codec.hpp.)
[[nodiscard]] inline CodecResult decode(const CanFrame& f, LockstepTick& m);
[[nodiscard]] inline CodecResult decode(const CanFrame& f, RateTelemetry& m);
[[nodiscard]] inline CodecResult decode(const CanFrame& f, DrillTelemetry& m);
[[nodiscard]] inline CodecResult decode(const CanFrame& f, TorqueCommand& m);
[[nodiscard]] inline CodecResult decode(const CanFrame& f, FswStatus& m);
[[nodiscard]] inline CodecResult decode(const CanFrame& f, MassPropsA& m);
[[nodiscard]] inline CodecResult decode(const CanFrame& f, MassPropsB& m);
[[nodiscard]] inline CodecResult decode(const CanFrame& f, GroundCommand& m);

/// Splits an estimate into its two frames' contents. Inline: where the estimate has just been
/// assembled field by field, the compiler then forwards the fields instead of reading the
/// struct back as packets (a store-forwarding stall per packet).
inline void split(const MassPropsEstimate& e, MassPropsA& a, MassPropsB& b) {
  a.cycle = e.cycle;
  a.mass_kg = e.mass_kg;
  a.cg_m = e.cg_m;
  a.density_scale = e.density_scale;
  b.cycle = e.cycle;
  b.inertia_kgm2 = e.inertia_kgm2;
}
/// Fuses the two parts; false (out untouched) if their cycle numbers differ.
[[nodiscard]] bool fuse(const MassPropsA& a, const MassPropsB& b, MassPropsEstimate& out);

// ---- E2E around the codec -----------------------------------------------------------------
/// Applies the message's P01 protection to an encoded frame (counter, CRC) and advances the
/// sender's counter. False if the frame is not one of the dictionary's.
[[nodiscard]] bool protect(E2eP01ProtectState& state, CanFrame& frame);

/// One receive cycle of the message's P01 check. frame == nullptr: nothing new this cycle.
E2eStatus check(const MessageDef& def, E2eP01CheckState& state, const CanFrame* frame);

/// Outcome of receiving one message in one cycle.
struct RxResult {
  E2eStatus e2e{E2eStatus::kNoNewData};
  CodecResult codec{};
  std::uint8_t unused{0};  ///< padding to 4 bytes, always 0
  /// True if out holds fresh, E2E-valid (OK or OK-SOME-LOST) and in-range data.
  [[nodiscard]] bool usable() const { return e2e_data_usable(e2e) && codec.ok(); }
};

// The two below exist for the eight message types of the dictionary (defined inline, with the
// message's table entry as a compile-time constant, in dictionary_codec.hpp).

/// encode + protect. A failing protect (state out of range) is reported as kWrongId.
template <class M>
[[nodiscard]] CodecResult encode_protected(const M& m, E2eP01ProtectState& state, CanFrame& out);

/// check + decode: frame == nullptr means no new frame this cycle. A frame of another
/// identifier or length is reported (codec error) and counts as no new data. The frame is decoded
/// whenever its CRC is right (any status but WRONGCRC / NONEWDATA), so that out-of-range
/// content is reported even while the counter is re-synchronising: out is then overwritten
/// even if the data is not usable. Use it only when usable().
template <class M>
RxResult receive(const CanFrame* frame, E2eP01CheckState& state, M& out);

}  // namespace spinhold::can

// The definitions of receive and encode_protected, inline (with the tables they need).
#include "fsw/can/dictionary_codec.hpp"
