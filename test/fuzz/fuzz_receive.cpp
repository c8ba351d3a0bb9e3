// REL-01 (docs/reliability.md): the receive path of every message — E2E Profile 1 check and
// decode — on arbitrary frames. Asserts: no crash or undefined behaviour (ASan, UBSan); a
// decoded frame's values survive encode and decode again unchanged (the codec is a bijection
// on what it accepts); a usable result holds finite numbers. Input: a sequence of frames, each
// an identifier choice, a length, bytes and whether to protect it (correct counter and CRC,
// so that the fuzzer gets past the CRC into the decoder).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include <fuzzer/FuzzedDataProvider.h>

#include "fsw/can/dictionary.hpp"

using namespace spinhold;

namespace {

template <can::Message M>
void receive_as(const can::CanFrame& f, can::E2eP01CheckState& state) {
  M m{};
  const can::RxResult r = can::receive(&f, state, m);
  can::SignalValues v{}, again{};
  const can::MessageDef& def = can::def_of<M>();
  if (r.codec.ok() && f.id == def.id && can::decode_values(def, f, v).ok()) {
    for (const double x : v)  // the data signals; unused entries stay 0
      if (!std::isfinite(x)) std::abort();
    can::CanFrame g;
    if (!can::encode_values(def, v, g).ok()) std::abort();
    if (!can::decode_values(def, g, again).ok() || again != v) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const auto& defs = can::messages();
  can::E2eP01CheckState rx[8]{};
  can::E2eP01ProtectState tx[can::kMessageCount]{};
  while (in.remaining_bytes() > 0) {
    can::CanFrame f;
    const auto which = in.ConsumeIntegral<std::uint8_t>();
    const std::size_t k = which % can::kMessageCount;
    f.id = which < 240 ? defs[k].id : in.ConsumeIntegralInRange<std::uint32_t>(0, 0x7ff);
    const bool natural_length = in.ConsumeBool();
    f.len = natural_length ? defs[k].len : in.ConsumeIntegralInRange<std::uint8_t>(0, 64);
    f.flags = can::kFlagFd;
    const auto bytes = in.ConsumeBytes<std::uint8_t>(f.len);
    for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
    if (in.ConsumeBool()) (void)can::protect(tx[k], f);
    receive_as<can::LockstepTick>(f, rx[0]);
    receive_as<can::RateTelemetry>(f, rx[1]);
    receive_as<can::DrillTelemetry>(f, rx[2]);
    receive_as<can::TorqueCommand>(f, rx[3]);
    receive_as<can::FswStatus>(f, rx[4]);
    receive_as<can::MassPropsA>(f, rx[5]);
    receive_as<can::MassPropsB>(f, rx[6]);
    receive_as<can::GroundCommand>(f, rx[7]);
  }
  return 0;
}
