#include "fsw/can/dictionary.hpp"

namespace spinhold::can {
namespace {

static_assert([] {
  for (const MessageDef& d : table::kMessages) {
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

const MessageDef* find_message(std::uint32_t id) {
  for (const MessageDef& d : table::kMessages) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

std::array<std::uint32_t, kMessageCount> message_ids() {
  std::array<std::uint32_t, kMessageCount> ids{};
  for (std::size_t i = 0; i < kMessageCount; ++i) ids[i] = table::kMessages[i].id;
  return ids;
}

namespace {
// The table entry d by its address: the instantiation for its index, or kWrongId.
template <class F, std::size_t... I>
CodecResult for_entry(const MessageDef& d, F&& f, std::index_sequence<I...>) {
  CodecResult r{CodecError::kWrongId, -1};
  static_cast<void>(
      ((&d == &table::kMessages[I] ? (r = f.template operator()<I>(), true) : false) || ...));
  return r;
}
}  // namespace

CodecResult encode_values(const MessageDef& d, const SignalValues& values, CanFrame& out) {
  return for_entry(d, [&]<std::size_t I>() { return encode_values<I>(values, out); },
                   std::make_index_sequence<kMessageCount>{});
}

CodecResult decode_values(const MessageDef& d, const CanFrame& f, SignalValues& values) {
  return for_entry(d, [&]<std::size_t I>() { return decode_values<I>(f, values); },
                   std::make_index_sequence<kMessageCount>{});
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


}  // namespace spinhold::can
