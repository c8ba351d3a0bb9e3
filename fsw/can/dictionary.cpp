#include "fsw/can/dictionary.hpp"

namespace spinhold::can {
namespace {

constexpr double kU32Max = 4294967295.0;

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
constexpr SignalDef kTick[] = {
    crc("TICK_CRC"), counter("TICK_Counter"), u32("TICK_Step", 16)};

constexpr SignalDef kRate[] = {
    crc("RATE_CRC"), counter("RATE_Counter"),
    data("RATE_SensorOk", 12, 1, false, 1.0, 0.0, 1.0, ""),
    u32("RATE_Sample", 16),
    data("RATE_X", 48, 32, true, 1e-9, -2.0, 2.0, "rad/s"),
    data("RATE_Y", 80, 32, true, 1e-9, -2.0, 2.0, "rad/s"),
    data("RATE_Z", 112, 32, true, 1e-9, -2.0, 2.0, "rad/s")};

constexpr SignalDef kDrill[] = {
    crc("DRILL_CRC"), counter("DRILL_Counter"),
    data("DRILL_State", 12, 4, false, 1.0, 0.0, 4.0, ""),
    u32("DRILL_Sample", 16),
    data("DRILL_CoreBottomPos", 48, 32, true, 1e-5, -20000.0, 20000.0, "m"),
    data("DRILL_CoreBottomRate", 80, 32, true, 1e-8, -20.0, 20.0, "m/s"),
    data("DRILL_StoredMass", 112, 32, false, 0.01, 0.0, 4e7, "kg"),
    data("DRILL_DiscardedMass", 144, 32, false, 0.01, 0.0, 4e7, "kg")};

constexpr SignalDef kTorque[] = {
    crc("TRQ_CRC"), counter("TRQ_Counter"),
    data("TRQ_Mode", 12, 4, false, 1.0, 0.0, 2.0, ""),
    u32("TRQ_Cycle", 16),
    data("TRQ_X", 48, 32, true, 1e-3, -2e6, 2e6, "N.m"),
    data("TRQ_Y", 80, 32, true, 1e-3, -2e6, 2e6, "N.m"),
    data("TRQ_Z", 112, 32, true, 1e-3, -2e6, 2e6, "N.m"),
    data("TRQ_Saturated", 144, 3, false, 1.0, 0.0, 7.0, "")};

constexpr SignalDef kStatus[] = {
    crc("STAT_CRC"), counter("STAT_Counter"),
    data("STAT_Mode", 12, 4, false, 1.0, 0.0, 2.0, ""),
    u32("STAT_Cycle", 16), u32("STAT_Overruns", 48), u32("STAT_Faults", 80)};

constexpr SignalDef kMassA[] = {
    crc("MPA_CRC"), counter("MPA_Counter"),
    u32("MPA_Cycle", 16),
    data("MPA_Mass", 48, 32, false, 0.1, 0.0, 4e8, "kg"),
    data("MPA_CgX", 80, 32, true, 1e-6, -2000.0, 2000.0, "m"),
    data("MPA_CgY", 112, 32, true, 1e-6, -2000.0, 2000.0, "m"),
    data("MPA_CgZ", 144, 32, true, 1e-6, -2000.0, 2000.0, "m"),
    data("MPA_DensityScale", 176, 16, false, 1e-4, 0.0, 6.5535, "")};

constexpr SignalDef kMassB[] = {
    crc("MPB_CRC"), counter("MPB_Counter"),
    u32("MPB_Cycle", 16),
    data("MPB_Ixx", 48, 32, true, 10.0, -2e10, 2e10, "kg.m2"),
    data("MPB_Iyy", 80, 32, true, 10.0, -2e10, 2e10, "kg.m2"),
    data("MPB_Izz", 112, 32, true, 10.0, -2e10, 2e10, "kg.m2"),
    data("MPB_Ixy", 144, 32, true, 10.0, -2e10, 2e10, "kg.m2"),
    data("MPB_Ixz", 176, 32, true, 10.0, -2e10, 2e10, "kg.m2"),
    data("MPB_Iyz", 208, 32, true, 10.0, -2e10, 2e10, "kg.m2")};

constexpr SignalDef kGcmd[] = {
    crc("GCMD_CRC"), counter("GCMD_Counter"),
    data("GCMD_Command", 16, 8, false, 1.0, 0.0, 3.0, ""),
    u32("GCMD_Sequence", 32)};

template <std::size_t N>
constexpr std::uint8_t count(const SignalDef (&)[N]) { return static_cast<std::uint8_t>(N); }

// Ground command: sporadic, with a 1 Hz heartbeat, so up to 14 cycles without new data are
// normal and no re-synchronisation phase (a command must act on its first valid frame).
constexpr std::array<MessageDef, kMessageCount> kMessages = {{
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
    std::size_t data_signals = 0;
    for (std::uint8_t i = 0; i < d.signal_count; ++i) {
      if (d.signals[i].role == SignalRole::kData) ++data_signals;
    }
    if (data_signals > kMaxDataSignals) return false;
  }
  return true;
}(), "every E2E configuration is valid and inside its frame; SignalValues holds every message");

}  // namespace

const std::array<MessageDef, kMessageCount>& messages() { return kMessages; }

const MessageDef* find_message(std::uint32_t id) {
  for (const MessageDef& d : kMessages) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

std::array<std::uint32_t, kMessageCount> message_ids() {
  std::array<std::uint32_t, kMessageCount> ids{};
  for (std::size_t i = 0; i < kMessageCount; ++i) ids[i] = kMessages[i].id;
  return ids;
}

// Signals in table order; the first error stops the message and names its signal.
CodecResult encode_values(const MessageDef& d, const SignalValues& values, CanFrame& out) {
  out = CanFrame{};
  out.id = d.id;
  out.len = d.len;
  out.flags = d.fd ? std::uint8_t{kFlagFd} : std::uint8_t{0};
  std::size_t k = 0;
  for (std::uint8_t i = 0; i < d.signal_count; ++i) {
    const SignalDef& s = d.signals[i];
    if (s.role != SignalRole::kData) continue;  // written by protect()
    const CodecError e = encode_signal(s, values[k++], out.data.data());
    if (e != CodecError::kNone) return {e, static_cast<std::int8_t>(i)};
  }
  return {};
}

CodecResult decode_values(const MessageDef& d, const CanFrame& f, SignalValues& values) {
  if (f.id != d.id || f.is_extended()) return {CodecError::kWrongId, -1};
  if (f.len != d.len) return {CodecError::kWrongLength, -1};
  if (f.is_fd() != d.fd) return {CodecError::kWrongFormat, -1};
  std::size_t k = 0;
  for (std::uint8_t i = 0; i < d.signal_count; ++i) {
    const SignalDef& s = d.signals[i];
    if (s.role != SignalRole::kData) continue;
    const CodecError e = decode_signal(s, f.data.data(), values[k++]);
    if (e != CodecError::kNone) return {e, static_cast<std::int8_t>(i)};
  }
  return {};
}

void split(const MassPropsEstimate& e, MassPropsA& a, MassPropsB& b) {
  a.cycle = e.cycle;
  a.mass_kg = e.mass_kg;
  a.cg_m = e.cg_m;
  a.density_scale = e.density_scale;
  b.cycle = e.cycle;
  b.inertia_kgm2 = e.inertia_kgm2;
}

bool fuse(const MassPropsA& a, const MassPropsB& b, MassPropsEstimate& out) {
  if (a.cycle != b.cycle) return false;
  out.cycle = a.cycle;
  out.mass_kg = a.mass_kg;
  out.cg_m = a.cg_m;
  out.density_scale = a.density_scale;
  out.inertia_kgm2 = b.inertia_kgm2;
  return true;
}

bool protect(E2eP01ProtectState& state, CanFrame& frame) {
  const MessageDef* d = find_message(frame.id);
  if (d == nullptr || frame.len != d->len) return false;
  return e2e_p01_protect(d->e2e, state, frame.data.data());
}

E2eStatus check(const MessageDef& def, E2eP01CheckState& state, const CanFrame* frame) {
  if (frame == nullptr) return e2e_p01_check(def.e2e, state, nullptr, false);
  if (frame->len < def.e2e.data_length_bits / 8) return E2eStatus::kBadArgument;
  return e2e_p01_check(def.e2e, state, frame->data.data(), true);
}

}  // namespace spinhold::can
