#include "fsw/modes/actuator.hpp"

#include <cmath>

namespace spinhold::modes {

bool valid(const ActuatorConfig& c) {
  return c.window_cycles >= 10 && c.window_cycles <= 10000 && c.gain_tolerance > 0.0 &&
         c.gain_tolerance < 1.0 && c.floor_Nms > 0.0 && std::isfinite(c.floor_Nms);
}

void actuator_reset(ActuatorMonitor& m) {
  const std::uint8_t faulty = m.faulty_axes;
  const std::uint32_t windows = m.windows;
  m = ActuatorMonitor{};
  m.faulty_axes = faulty;  // a verdict stands until the next complete window
  m.windows = windows;
}

void actuator_update(ActuatorMonitor& m, const ActuatorConfig& cfg, const BodyState& b,
                             const Vec3& rate_radps, const Vec3& command_Nm, const double dt_s) {
  const Vec3& w = rate_radps;
  const Vec3 terms_Nm =
      b.inertia_rate_kgm2ps * w + b.h_rate_Nm + w.cross(b.inertia_kgm2 * w + b.h_Nms);
  if (!terms_Nm.allFinite() || !b.inertia_kgm2.allFinite() || !command_Nm.allFinite()) {
    actuator_reset(m);
    return;
  }
  if (m.have_previous) {
    const Mat3 inertia_mid = 0.5 * (b.inertia_kgm2 + m.previous_inertia_kgm2);
    m.observed_Nms += inertia_mid * (w - m.previous_rate_radps) +
                      0.5 * dt_s * (terms_Nm + m.previous_terms_Nm);
    m.commanded_Nms += dt_s * m.previous_command_Nm;
    ++m.cycles;
  }
  m.have_previous = true;
  m.previous_inertia_kgm2 = b.inertia_kgm2;
  m.previous_rate_radps = w;
  m.previous_terms_Nm = terms_Nm;
  m.previous_command_Nm = command_Nm;
  if (m.cycles < cfg.window_cycles) return;

  std::uint8_t faulty = 0;
  for (int i = 0; i < 3; ++i) {
    const double allowed = cfg.gain_tolerance * std::abs(m.commanded_Nms(i)) + cfg.floor_Nms;
    if (std::abs(m.observed_Nms(i) - m.commanded_Nms(i)) > allowed)
      faulty = static_cast<std::uint8_t>(faulty | (1u << i));
  }
  m.faulty_axes = faulty;
  if (m.windows < 0xFFFFFFFFu) ++m.windows;
  m.cycles = 0;
  m.observed_Nms.setZero();
  m.commanded_Nms.setZero();
}

}  // namespace spinhold::modes
