#include "fsw/can/dictionary.hpp"

#include <cstddef>

namespace spinhold::can {
using namespace dict;  // the tables and the per-message codec (dictionary_codec.hpp)

bool same_content(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.len != b.len || a.flags != b.flags || a.len > kMaxFdLen) return false;
  for (std::size_t i = 0; i < a.len; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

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

// ---- encode ----
// Kept out of line (also from encode_protected): inlined, GCC carries the bytes just stored
// in shifted registers into the CRC that follows, which costs more than reading them back.
// Success returns the constant result, not the Packer's (equal, but built from its fields).
[[gnu::noinline]] CodecResult encode(const LockstepTick& m, CanFrame& out) {
  start_frame<LockstepTick>(out);
  Packer<kTick> p(out.data.data());
  if (p.integer<2>(m.step)) return {};
  return p.result();
}
[[gnu::noinline]] CodecResult encode(const RateTelemetry& m, CanFrame& out) {
  start_frame<RateTelemetry>(out);
  Packer<kRate> p(out.data.data());
  if (p.integer<2>(m.sensor_ok ? 1u : 0u) && p.integer<3>(m.sample) &&
      p.real<4>(m.rate_radps.x()) && p.real<5>(m.rate_radps.y()) &&
      p.real<6>(m.rate_radps.z())) return {};
  return p.result();
}
[[gnu::noinline]] CodecResult encode(const DrillTelemetry& m, CanFrame& out) {
  start_frame<DrillTelemetry>(out);
  Packer<kDrill> p(out.data.data());
  if (p.integer<2>(static_cast<std::uint8_t>(m.state)) && p.integer<3>(m.sample) &&
      p.real<4>(m.core_bottom_pos_m) && p.real<5>(m.core_bottom_rate_mps) &&
      p.real<6>(m.stored_mass_kg) && p.real<7>(m.discarded_mass_kg)) return {};
  return p.result();
}
[[gnu::noinline]] CodecResult encode(const TorqueCommand& m, CanFrame& out) {
  start_frame<TorqueCommand>(out);
  Packer<kTorque> p(out.data.data());
  if (p.integer<2>(static_cast<std::uint8_t>(m.mode)) && p.integer<3>(m.cycle) &&
      p.real<4>(m.torque_Nm.x()) && p.real<5>(m.torque_Nm.y()) &&
      p.real<6>(m.torque_Nm.z()) && p.integer<7>(m.saturated_axes)) return {};
  return p.result();
}
[[gnu::noinline]] CodecResult encode(const FswStatus& m, CanFrame& out) {
  start_frame<FswStatus>(out);
  Packer<kStatus> p(out.data.data());
  if (p.integer<2>(static_cast<std::uint8_t>(m.mode)) && p.integer<3>(m.cycle) &&
      p.integer<4>(m.overruns) && p.integer<5>(m.faults)) return {};
  return p.result();
}
[[gnu::noinline]] CodecResult encode(const MassPropsA& m, CanFrame& out) {
  start_frame<MassPropsA>(out);
  Packer<kMassA> p(out.data.data());
  if (p.integer<2>(m.cycle) && p.real<3>(m.mass_kg) && p.real<4>(m.cg_m.x()) &&
      p.real<5>(m.cg_m.y()) && p.real<6>(m.cg_m.z()) && p.real<7>(m.density_scale)) return {};
  return p.result();
}
[[gnu::noinline]] CodecResult encode(const MassPropsB& m, CanFrame& out) {
  const Mat3& i = m.inertia_kgm2;
  start_frame<MassPropsB>(out);
  Packer<kMassB> p(out.data.data());
  if (p.integer<2>(m.cycle) && p.real<3>(i(0, 0)) && p.real<4>(i(1, 1)) &&
      p.real<5>(i(2, 2)) && p.real<6>(i(0, 1)) && p.real<7>(i(0, 2)) && p.real<8>(i(1, 2)))
    return {};
  return p.result();
}
[[gnu::noinline]] CodecResult encode(const GroundCommand& m, CanFrame& out) {
  start_frame<GroundCommand>(out);
  Packer<kGcmd> p(out.data.data());
  if (p.integer<2>(static_cast<std::uint8_t>(m.command)) && p.integer<3>(m.sequence)) return {};
  return p.result();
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
  return check_inline(def, state, frame);
}

}  // namespace spinhold::can
