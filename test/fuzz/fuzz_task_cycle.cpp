// REL-02 (docs/reliability.md): the whole flight task cycle (receive, estimator, reference,
// controller, modes, transmit) fed arbitrary frame sequences, from the reference configuration.
// Asserts every cycle the command invariants of task.hpp (TSK, docs/sdd/task.md): the torque
// command is finite, within the configured limit on every axis, and zero unless the mode is
// ACTIVE; the TorqueCommand frame sent says the same. Input: cycles of frames; a frame is
// either built from fuzzed field values and protected (E2E counter and CRC right, so the
// fuzzer reaches the estimator and an ARM command) or raw bytes.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <fuzzer/FuzzedDataProvider.h>

#include "fsw/can/dictionary.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"
#include "fsw/task/config_parser.hpp"
#include "fsw/task/task.hpp"

using namespace spinhold;

namespace {

task::FswConfig reference_config() {
  std::ifstream in(SPINHOLD_SOURCE_DIR "/sim/fsw-config/reference.cfg", std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  task::FswConfig c;
  task::ConfigError err;
  if (!task::parse_config(text.data(), text.size(), c, err)) std::abort();
  return c;
}

const task::FswConfig& config() {
  static const task::FswConfig c = reference_config();
  return c;
}

double value(FuzzedDataProvider& in, double scale) {
  // Mostly in range, sometimes anything (the codec rejects what does not fit).
  return in.ConsumeBool() ? scale * (in.ConsumeProbability<double>() * 2.0 - 1.0)
                          : in.ConsumeFloatingPoint<double>();
}

Vec3 vec(FuzzedDataProvider& in, double scale) {
  return Vec3{value(in, scale), value(in, scale), value(in, scale)};
}

struct Senders {
  can::E2eP01ProtectState rate{}, drill{}, ground{};
  std::uint32_t rate_sample{0}, drill_sample{0}, sequence{0};
};

can::CanFrame next_frame(FuzzedDataProvider& in, Senders& s) {
  can::CanFrame f;
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: {
      can::RateTelemetry m;
      s.rate_sample += in.ConsumeIntegralInRange<std::uint32_t>(0, 2);
      m.sample = s.rate_sample;
      m.sensor_ok = in.ConsumeIntegralInRange<int>(0, 7) != 0;
      m.rate_radps = vec(in, 0.02);
      (void)can::encode_protected(m, s.rate, f);
      break;
    }
    case 1: {
      can::DrillTelemetry m;
      s.drill_sample += in.ConsumeIntegralInRange<std::uint32_t>(0, 2);
      m.sample = s.drill_sample;
      m.state = static_cast<can::DrillState>(in.ConsumeIntegralInRange<int>(0, 4));
      m.core_bottom_pos_m = value(in, 25.0);
      m.core_bottom_rate_mps = value(in, 0.1);
      m.stored_mass_kg = value(in, 2e5);
      m.discarded_mass_kg = value(in, 2e5);
      (void)can::encode_protected(m, s.drill, f);
      break;
    }
    case 2: {
      can::GroundCommand m;
      m.command = static_cast<can::GroundCommandCode>(in.ConsumeIntegralInRange<int>(0, 3));
      m.sequence = in.ConsumeBool() ? ++s.sequence : in.ConsumeIntegral<std::uint32_t>();
      (void)can::encode_protected(m, s.ground, f);
      break;
    }
    default: {
      f.id = in.ConsumeBool() ? can::messages()[in.ConsumeIntegralInRange<std::size_t>(0, 7)].id
                              : in.ConsumeIntegralInRange<std::uint32_t>(0, 0x7ff);
      f.len = in.ConsumeIntegralInRange<std::uint8_t>(0, 64);
      f.flags = can::kFlagFd;
      const auto bytes = in.ConsumeBytes<std::uint8_t>(f.len);
      for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
      break;
    }
  }
  return f;
}

void check_command(const task::Outputs& out, const std::array<can::CanFrame, task::kTxFrames>& tx,
                   int tx_count) {
  const Vec3& limit = config().limits.torque_limit_Nm;
  const bool active = out.mode == modes::Mode::kActive;
  for (int i = 0; i < 3; ++i) {
    const double t = out.torque_Nm(i);
    if (!std::isfinite(t) || std::fabs(t) > limit(i) || (!active && t != 0.0)) std::abort();
  }
  bool sent = false;
  for (int i = 0; i < tx_count; ++i) {
    if (tx[static_cast<std::size_t>(i)].id != can::kIdTorqueCommand) continue;
    can::TorqueCommand c;
    if (!can::decode(tx[static_cast<std::size_t>(i)], c).ok()) std::abort();
    const bool frame_active = c.mode == can::FswMode::kActive;
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(c.torque_Nm(k)) || std::fabs(c.torque_Nm(k)) > limit(k) * (1 + 1e-9) ||
          (!frame_active && c.torque_Nm(k) != 0.0))
        std::abort();
    sent = true;
  }
  if (!sent) std::abort();  // a command every cycle (ICD: 0x130 every cycle)
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto state = std::make_unique<task::State>();
  if (task::init(*state, config(), hinf::generated::kReference).status != task::InitStatus::kOk)
    std::abort();
  FuzzedDataProvider in(data, size);
  Senders senders;
  std::array<can::CanFrame, task::kMaxRxFrames> frames{};
  std::array<can::CanFrame, task::kTxFrames> tx{};
  std::uint32_t cycle = 0;
  while (in.remaining_bytes() > 0) {
    const int count = in.ConsumeIntegralInRange<int>(0, 4);
    for (int i = 0; i < count; ++i) frames[static_cast<std::size_t>(i)] = next_frame(in, senders);
    cycle += in.ConsumeIntegralInRange<std::uint32_t>(1, 2);
    const auto missed = in.ConsumeIntegralInRange<std::uint32_t>(0, 255) < 250
                            ? 0u
                            : in.ConsumeIntegral<std::uint32_t>();
    const bool bus_off = in.ConsumeIntegralInRange<int>(0, 63) == 0;
    int tx_count = 0;
    const task::Outputs out =
        task::cycle(*state, frames.data(), count, cycle, missed, bus_off, tx, tx_count);
    check_command(out, tx, tx_count);
  }
  return 0;
}
