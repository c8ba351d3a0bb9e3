#include "fsw/modes/actuator.hpp"

#include <cmath>

namespace spinhold::modes {
namespace {

double alpha_of(const ActuatorConfig& c) { return 1.0 / static_cast<double>(c.filter_cycles); }

void clear_axis(ActuatorMonitor& m, int i) {
  m.filtered_Nms(i) = 0.0;
  m.filtered_expected_Nms(i) = 0.0;
  m.cusum_high_Nms(i) = 0.0;
  m.cusum_low_Nms(i) = 0.0;
  m.run_high_residual_Nms(i) = 0.0;
  m.run_high_expected_Nms(i) = 0.0;
  m.run_low_residual_Nms(i) = 0.0;
  m.run_low_expected_Nms(i) = 0.0;
}

// An alarm on axis i over a CUSUM run with these sums (MOD-35): estimate the axis's gain
// relative to the one expected, reconfigure when it is a usable degradation, else SAFE.
void isolate(ActuatorMonitor& m, const ActuatorConfig& cfg, int i, double run_residual_Nms,
             double run_expected_Nms, double threshold_Nms) {
  const std::uint8_t bit = static_cast<std::uint8_t>(1u << i);
  const double g_rel = std::abs(run_expected_Nms) > 0.0
                           ? 1.0 + run_residual_Nms / run_expected_Nms
                           : 0.0;  // nothing commanded on the axis: no gain to estimate
  const double gain = m.gain(i) * g_rel;
  const bool usable = std::abs(run_expected_Nms) >= threshold_Nms &&
                      gain >= cfg.usable_gain_min && gain <= 1.0;
  m.estimated_gain(i) = g_rel;
  m.isolated_axes = static_cast<std::uint8_t>(m.isolated_axes | bit);
  if (usable) {
    m.gain(i) = gain;
    if (m.action == ActuatorAction::kNone) m.action = ActuatorAction::kReconfigured;
  } else {
    m.action = ActuatorAction::kSafe;
  }
  clear_axis(m, i);
}

// One side of the CUSUM, G = max(0, G + x - nu); the run's sums of f and c restart with it.
void cusum_side(double& g, double& run_f, double& run_c, double x, double nu, double f,
                double fc) {
  g += x - nu;
  if (g <= 0.0) {
    g = 0.0;
    run_f = 0.0;
    run_c = 0.0;
  } else {
    run_f += f;
    run_c += fc;
  }
}

// One residual e [N m s] over an interval with drift allowance nu [N m s] and expected
// impulse c [N m s] (MOD-33).
void judge(ActuatorMonitor& m, const ActuatorConfig& cfg, const Vec3& e, double nu,
           const Vec3& c, const Vec3& threshold_Nms) {
  const double a = alpha_of(cfg);
  m.filtered_Nms += a * (e - m.filtered_Nms);
  m.filtered_expected_Nms += a * (c - m.filtered_expected_Nms);
  if (m.residuals < 0xFFFFFFFFu) ++m.residuals;
  for (int i = 0; i < 3; ++i) {
    const double f = m.filtered_Nms(i);
    const double fc = m.filtered_expected_Nms(i);
    cusum_side(m.cusum_high_Nms(i), m.run_high_residual_Nms(i), m.run_high_expected_Nms(i), f,
               nu, f, fc);
    cusum_side(m.cusum_low_Nms(i), m.run_low_residual_Nms(i), m.run_low_expected_Nms(i), -f,
               nu, f, fc);
    if (m.cusum_high_Nms(i) > threshold_Nms(i))
      isolate(m, cfg, i, m.run_high_residual_Nms(i), m.run_high_expected_Nms(i), threshold_Nms(i));
    else if (m.cusum_low_Nms(i) > threshold_Nms(i))
      isolate(m, cfg, i, m.run_low_residual_Nms(i), m.run_low_expected_Nms(i), threshold_Nms(i));
  }
}

void forget_anchor(ActuatorMonitor& m) {
  m.have_anchor = false;
  m.since_anchor_s = 0.0;
  m.since_anchor_cycles = 0;
  m.expected_Nms.setZero();
  m.allowance_Nms = 0.0;
}

}  // namespace

bool valid(const ActuatorConfig& c) {
  return c.gyro_noise_radps > 0.0 && c.gyro_noise_radps < 1e-3 && c.filter_cycles >= 1 &&
         c.filter_cycles <= 100 && c.threshold_sigmas >= 3.0 && c.threshold_sigmas <= 100.0 &&
         c.gain_tolerance >= 0.0 && c.gain_tolerance < 1.0 && c.floor_Nm >= 0.0 &&
         std::isfinite(c.floor_Nm) && c.usable_gain_min > 0.0 && c.usable_gain_min < 1.0 &&
         c.settle_cycles >= 0 && c.settle_cycles <= 10000;
}

Vec3 actuator_threshold_Nms(const ActuatorConfig& c, const Mat3& inertia_kgm2) {
  const double a = alpha_of(c);
  return (c.threshold_sigmas * c.gyro_noise_radps * std::sqrt(a / (2.0 - a))) *
         inertia_kgm2.rowwise().norm();
}

void actuator_reset(ActuatorMonitor& m) {
  forget_anchor(m);
  m.have_previous = false;
  m.previous_expected_Nm.setZero();
  m.settled_cycles = 0;
  for (int i = 0; i < 3; ++i) clear_axis(m, i);
}

void actuator_restart_anchor(ActuatorMonitor& m) { forget_anchor(m); }

void actuator_update(ActuatorMonitor& m, const ActuatorConfig& cfg, const BodyState& b,
                     const Vec3* rate_radps, const Vec3& sent_Nm, const double dt_s) {
  // The impulse the previous cycle's command should have given, at the gains it was sent with.
  if (m.have_previous && m.have_anchor) {
    m.expected_Nms += dt_s * m.previous_expected_Nm;
    m.allowance_Nms += dt_s * (cfg.gain_tolerance * m.previous_expected_Nm.norm() + cfg.floor_Nm);
    m.since_anchor_s += dt_s;
    ++m.since_anchor_cycles;
  }
  m.previous_expected_Nm = m.gain.cwiseProduct(sent_Nm);
  m.have_previous = sent_Nm.allFinite();
  if (!m.have_previous || !b.inertia_kgm2.allFinite()) {
    actuator_reset(m);
    return;
  }
  if (rate_radps == nullptr) {
    if (m.since_anchor_cycles > kActuatorMaxGapCycles) forget_anchor(m);
    return;
  }
  const Vec3& w = *rate_radps;
  const Vec3 terms_Nm =
      b.inertia_rate_kgm2ps * w + b.h_rate_Nm + w.cross(b.inertia_kgm2 * w + b.h_Nms);
  if (!terms_Nm.allFinite()) {
    actuator_reset(m);
    return;
  }
  if (m.settled_cycles < cfg.settle_cycles) ++m.settled_cycles;
  else if (m.have_anchor && m.since_anchor_cycles > 0) {
    const Mat3 inertia_mid = 0.5 * (b.inertia_kgm2 + m.anchor_inertia_kgm2);
    const Vec3 e = inertia_mid * (w - m.anchor_rate_radps) +
                   0.5 * m.since_anchor_s * (terms_Nm + m.anchor_terms_Nm) - m.expected_Nms;
    judge(m, cfg, e, m.allowance_Nms, m.expected_Nms, actuator_threshold_Nms(cfg, b.inertia_kgm2));
  }
  forget_anchor(m);
  m.have_anchor = true;
  m.anchor_inertia_kgm2 = b.inertia_kgm2;
  m.anchor_rate_radps = w;
  m.anchor_terms_Nm = terms_Nm;
}

}  // namespace spinhold::modes
