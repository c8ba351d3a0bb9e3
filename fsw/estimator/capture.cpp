#include "fsw/estimator/capture.hpp"

namespace spinhold::estimator {

void capture_reset(SpinCapture& c) { c = SpinCapture{}; }

bool capture_update(SpinCapture& c, const Mat3& inertia_kgm2, const Vec3* rate_radps,
                    bool fresh, double gain, double dt_s) {
  if (c.cycles == 0) {
    if (rate_radps == nullptr) return true;  // nothing to start from yet
    const reference::TorqueFree m = reference::make_reference(inertia_kgm2, *rate_radps);
    if (!m.valid) return false;
    c.model = m;
    c.cycles = 1;
    c.since_first_s = 0.0;
    // A full window only ends the identification's data, never the capture.
    if (fresh) (void)reference::add_sample(c.samples, 0.0, *rate_radps);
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
  c.since_first_s += dt_s;
  // Past the window (or for a non-finite time) the sample is not used; the capture goes on.
  if (rate_radps != nullptr && fresh)
    (void)reference::add_sample(c.samples, c.since_first_s, *rate_radps);
  return true;
}

void capture_identify(SpinCapture& c, const Mat3& inertia_kgm2, double sigmas,
                      double bias_walk_radps_per_sqrts) {
  c.ident = sigmas > 0.0 ? reference::test_spin(c.samples, inertia_kgm2, sigmas,
                                                bias_walk_radps_per_sqrts)
                         : reference::SpinTest{};
}

Vec3 captured_rate_radps(const SpinCapture& c) {
  if (c.cycles == 0) return Vec3::Zero();
  if (c.ident.verdict == reference::SpinVerdict::kSteady) return c.ident.mean_rate_radps;
  return reference::rate_radps(c.model);
}

}  // namespace spinhold::estimator
