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
#include <utility>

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
enum class FswMode : std::uint8_t { kStandby = 0, kActive = 1, kSafe = 2, kCalibrate = 3 };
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
  std::uint8_t actuator_axes{0};    ///< bit 0 x, bit 1 y, bit 2 z: isolated by the actuator FDI
  std::uint8_t actuator_action{0};  ///< 0 none, 1 reconfigured, 2 safe (modes::ActuatorAction)
  std::uint8_t checkpoint{0};  ///< start-up checkpoint: task's checkpoint::Status (docs/icd.md)
  std::uint8_t calibration{0};  ///< calibration phase and outcome (calibration::Outcome)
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

// ---- Tables: docs/can/spinhold.dbc restated (test_dbc_sync, check_dbc_canmatrix.py) -------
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

namespace table {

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
    data("TRQ_Mode", 12, 4, false, 1.0, 0.0, 3.0, ""),
    u32("TRQ_Cycle", 16),
    data("TRQ_X", 48, 32, true, 1e-3, -2e6, 2e6, "N.m"),
    data("TRQ_Y", 80, 32, true, 1e-3, -2e6, 2e6, "N.m"),
    data("TRQ_Z", 112, 32, true, 1e-3, -2e6, 2e6, "N.m"),
    data("TRQ_Saturated", 144, 3, false, 1.0, 0.0, 7.0, "")};

inline constexpr SignalDef kStatus[] = {
    crc("STAT_CRC"), counter("STAT_Counter"),
    data("STAT_Mode", 12, 4, false, 1.0, 0.0, 3.0, ""),
    u32("STAT_Cycle", 16), u32("STAT_Overruns", 48), u32("STAT_Faults", 80),
    data("STAT_ActuatorAxes", 112, 3, false, 1.0, 0.0, 7.0, ""),
    data("STAT_ActuatorAction", 115, 2, false, 1.0, 0.0, 2.0, ""),
    data("STAT_Checkpoint", 120, 4, false, 1.0, 0.0, 9.0, ""),
    data("STAT_Calibration", 124, 4, false, 1.0, 0.0, 15.0, "")};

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

}  // namespace table

/// All messages, in identifier order.
[[nodiscard]] constexpr const std::array<MessageDef, kMessageCount>& messages() {
  return table::kMessages;
}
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
    f(m.actuator_axes);
    f(m.actuator_action);
    f(m.checkpoint);
    f(m.calibration);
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
[[nodiscard]] constexpr const MessageDef& def_of() {
  return table::kMessages[MessageTraits<M>::index];
}

// ---- Codec over the table (no E2E): frame fields id/len/flags set, E2E bytes zero -----------
/// Most data signals in one message.
inline constexpr std::size_t kMaxDataSignals = 8;
/// A message's data signals as physical values, in table order (E2E signals left out).
using SignalValues = std::array<double, kMaxDataSignals>;

namespace detail {
// Where message I's data signals sit in its signal table, in table order.
template <std::size_t I>
constexpr auto data_signal_positions() {
  constexpr const MessageDef& d = table::kMessages[I];
  constexpr std::size_t n = [] {
    std::size_t c = 0;
    for (std::uint8_t i = 0; i < table::kMessages[I].signal_count; ++i) {
      if (table::kMessages[I].signals[i].role == SignalRole::kData) ++c;
    }
    return c;
  }();
  std::array<std::uint8_t, n> pos{};
  std::size_t k = 0;
  for (std::uint8_t i = 0; i < d.signal_count; ++i) {
    if (d.signals[i].role == SignalRole::kData) pos[k++] = i;
  }
  return pos;
}

// Keeps the first error of a message's signals (in table order) in r.
inline void keep_first(CodecResult& r, CodecError e, std::uint8_t signal) {
  if (r.ok() && e != CodecError::kNone) r = {e, static_cast<std::int8_t>(signal)};
}
}  // namespace detail

/// Encodes the data signals of table entry I (messages()[I]) from values. Every signal is
/// range-checked; on error the frame content is unspecified and the result names the failing
/// signal. The loop over the table runs at compile time (one instantiation per message), so
/// each signal's start bit, length, scale and limits are constants in the code.
template <std::size_t I>
[[nodiscard]] CodecResult encode_values(const SignalValues& values, CanFrame& out) {
  constexpr const MessageDef& d = table::kMessages[I];
  constexpr auto pos = detail::data_signal_positions<I>();
  out = CanFrame{};
  out.id = d.id;
  out.len = d.len;
  out.flags = d.fd ? std::uint8_t{kFlagFd} : std::uint8_t{0};
  PayloadWords w{};
  CodecResult r{};
  // Every signal, in table order (the first error is the one reported).
  [&]<std::size_t... K>(std::index_sequence<K...>) {
    (detail::keep_first(r, encode_signal(d.signals[pos[K]], values[K], w), pos[K]), ...);
  }(std::make_index_sequence<pos.size()>{});
  to_bytes(w, d.len, out.data);
  return r;
}

/// Checks identifier, length and format, then decodes every data signal of table entry I
/// (raw value against its limits: enumerations against their defined values) into values.
/// On error values is unspecified.
template <std::size_t I>
[[nodiscard]] CodecResult decode_values(const CanFrame& f, SignalValues& values) {
  constexpr const MessageDef& d = table::kMessages[I];
  constexpr auto pos = detail::data_signal_positions<I>();
  if (f.id != d.id || f.is_extended()) return {CodecError::kWrongId, -1};
  if (f.len != d.len) return {CodecError::kWrongLength, -1};
  if (f.is_fd() != d.fd) return {CodecError::kWrongFormat, -1};
  const PayloadWords w = to_words(f.data, d.len);
  CodecResult r{};
  [&]<std::size_t... K>(std::index_sequence<K...>) {
    (detail::keep_first(r, decode_signal(d.signals[pos[K]], w, values[K]), pos[K]), ...);
  }(std::make_index_sequence<pos.size()>{});
  return r;
}

/// encode_values<I> for the table entry d (an element of messages(); any other MessageDef is
/// kWrongId), for code that walks the table at run time.
[[nodiscard]] CodecResult encode_values(const MessageDef& d, const SignalValues& values,
                                        CanFrame& out);
/// decode_values<I> for the table entry d (as encode_values).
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
  return encode_values<MessageTraits<M>::index>(v, out);
}

/// A frame into m (see decode_values). m is written only when every signal is valid, so a
/// bad frame never leaves half-updated data behind.
template <Message M>
[[nodiscard]] CodecResult decode(const CanFrame& f, M& m) {
  SignalValues v{};
  const CodecResult r = decode_values<MessageTraits<M>::index>(f, v);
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
inline E2eStatus check(const MessageDef& def, E2eP01CheckState& state, const CanFrame* frame) {
  if (frame == nullptr) return e2e_p01_check(def.e2e, state, nullptr, false);
  if (frame->len < def.e2e.data_length_bits / 8) return E2eStatus::kBadArgument;
  return e2e_p01_check(def.e2e, state, frame->data.data(), true);
}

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
