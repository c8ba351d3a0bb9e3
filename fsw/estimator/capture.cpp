#include "fsw/estimator/capture.hpp"

namespace spinhold::estimator {

void capture_reset(SpinCapture& c) { c = SpinCapture{}; }

bool capture_update(SpinCapture& c, const Mat3& inertia_kgm2, const Vec3* rate_radps,
                    double gain, double dt_s) {
  if (c.cycles == 0) {
    if (rate_radps == nullptr) return true;  // nothing to start from yet
    const reference::TorqueFree m = reference::make_reference(inertia_kgm2, *rate_radps);
    if (!m.valid) return false;
    c.model = m;
    c.cycles = 1;
    return true;
  }
  reference::TorqueFree next = c.model;
  if (!reference::propagate(next, dt_s)) return false;
  if (rate_radps != nullptr) {
    const Vec3 w = reference::rate_radps(next);
    next.momentum_Nms = next.inertia_kgm2 * (w + gain * (*rate_radps - w));
    if (!next.momentum_Nms.allFinite()) return false;
    if (c.cycles < 0xFFFFFFFFu) ++c.cycles;
  }
  c.model = next;
  return true;
}

Vec3 captured_rate_radps(const SpinCapture& c) {
  return c.cycles == 0 ? Vec3::Zero() : reference::rate_radps(c.model);
}

}  // namespace spinhold::estimator
