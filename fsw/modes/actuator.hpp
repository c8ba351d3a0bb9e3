#pragma once
// Actuator fault detection and isolation (FDI): compares the angular impulse the thrusters
// were expected to give with the impulse the observed motion needed, per axis, and acts on an
// axis that does not deliver. Euler's equation about G in the body frame for a body with
// changing mass properties (docs/model.md §3, the feed-forward's equation):
//   tau = I_G domega/dt + dI_G/dt omega + dh/dt + omega x (I_G omega + h).
// Between two usable rate samples a and b (one cycle apart, or more across a rate gap):
//   e = I_mid (omega_b - omega_a) + t_ab (T_b + T_a) / 2 - sum dt g .* tau_sent,
//   T = dI_G/dt omega + dh/dt + omega x (I_G omega + h),
// the impulse residual [N m s], g the axis gains the command is scaled by (1 when healthy).
// I_G and h are never differenced, so a re-estimated density is not mistaken for an impulse.
// The gyro noise n (1-sigma sigma_g per sample) enters e as I (n_b - n_a): the sum of the
// residuals telescopes, so its noise stays sigma_e,i = sigma_g |row_i(I_G)| however long it
// runs, while an axis that delivers D N m less gives a sum that grows by D dt per cycle.
//
// Detector (per axis, two-sided CUSUM on the low-passed residual, docs/sdd/modes.md MOD-33):
//   f_k = f_k-1 + alpha (e_k - f_k-1),        alpha = 1 / filter_cycles,
//   G+_k = max(0, G+_k-1 + f_k - nu_k),        G-_k = max(0, G-_k-1 - f_k - nu_k),
//   nu_k = t_k (gain_tolerance |tau| + floor_Nm)          (model and thruster allowance),
//   alarm when G+ or G- > h_i = threshold_sigmas sigma_f,i, sigma_f = sigma_e sqrt(alpha/(2-alpha)).
// A loss of D N m on an axis is found after about h / ((D - nu/dt) dt) + (filter_cycles - 1)
// cycles (MOD-34). Isolation (MOD-35): the alarmed axis's gain relative to the expected one
// is estimated over the CUSUM's run (since it last left zero), g_rel = 1 + sum f / sum c with
// c the low-passed expected impulse; when the new gain g' = g g_rel is in [usable_gain_min, 1]
// and the run expected at least h of impulse, the axis is reconfigured (its command divided
// by g'); otherwise the actuators are unusable and the task goes SAFE. Residuals are judged
// from settle_cycles after a reset on.
// Requirements MOD-3x in docs/sdd/modes.md.
#include <cstdint>

#include "fsw/common/linalg.hpp"

namespace spinhold::modes {

struct ActuatorConfig {
  double gyro_noise_radps{1e-7};   ///< gyro noise bound, 1-sigma per sample [rad/s], in (0, 1e-3)
  int filter_cycles{10};           ///< residual low-pass time constant [cycles], in [1, 100]
  double threshold_sigmas{12.0};   ///< h in sigma_f of the filtered residual, in [3, 100]
  double gain_tolerance{0.4};      ///< drift allowance per |tau| (model, scale, misalignment), [0, 1)
  double floor_Nm{60.0};           ///< drift allowance always given [N m], >= 0
  double usable_gain_min{0.05};     ///< lowest axis gain reconfigured rather than SAFE, (0, 1)
  /// ACTIVE cycles after (re-)entering ACTIVE before residuals are judged: the estimate's
  /// catch-up after an outage is not an actuator fault [cycles], in [0, 10000]
  int settle_cycles{150};
};

/// True if the configuration is usable.
bool valid(const ActuatorConfig& cfg);

/// What the estimator knows of the body this cycle.
struct BodyState {
  Mat3 inertia_kgm2{Mat3::Zero()};        ///< I_G
  Mat3 inertia_rate_kgm2ps{Mat3::Zero()}; ///< dI_G/dt
  Vec3 h_Nms{Vec3::Zero()};               ///< relative angular momentum of moving mass
  Vec3 h_rate_Nm{Vec3::Zero()};           ///< dh/dt
};

/// What the FDI has done (the FswStatus field STAT_ActuatorAction, docs/icd.md).
enum class ActuatorAction : std::uint8_t {
  kNone = 0,          ///< every axis healthy
  kReconfigured = 1,  ///< an isolated axis's command is scaled by its estimated gain
  kSafe = 2,          ///< an isolated axis is unusable: the task stays SAFE
};

/// Rate gaps longer than this forget the anchor sample [cycles].
inline constexpr int kActuatorMaxGapCycles = 20;

struct ActuatorMonitor {
  // The anchor: the last cycle with a usable rate.
  bool have_anchor{false};
  Mat3 anchor_inertia_kgm2{Mat3::Zero()};
  Vec3 anchor_rate_radps{Vec3::Zero()};
  Vec3 anchor_terms_Nm{Vec3::Zero()};   ///< T at the anchor
  double since_anchor_s{0.0};           ///< time from the anchor to this cycle
  int since_anchor_cycles{0};
  Vec3 expected_Nms{Vec3::Zero()};      ///< dt sum g .* tau_sent since the anchor
  double allowance_Nms{0.0};            ///< sum nu since the anchor (one value for all axes)
  Vec3 previous_expected_Nm{Vec3::Zero()};  ///< g .* tau_sent of the previous cycle, acting until this one
  bool have_previous{false};
  // The detector.
  Vec3 filtered_Nms{Vec3::Zero()};          ///< f
  Vec3 filtered_expected_Nms{Vec3::Zero()}; ///< c
  Vec3 cusum_high_Nms{Vec3::Zero()};        ///< G+
  Vec3 cusum_low_Nms{Vec3::Zero()};         ///< G-
  Vec3 run_high_residual_Nms{Vec3::Zero()}; ///< sum f over G+'s run
  Vec3 run_high_expected_Nms{Vec3::Zero()}; ///< sum c over G+'s run
  Vec3 run_low_residual_Nms{Vec3::Zero()};
  Vec3 run_low_expected_Nms{Vec3::Zero()};
  // The verdict: stands until the ground's RESET_FAULTS (a fresh monitor).
  Vec3 gain{Vec3::Ones()};          ///< per axis: the command is divided by it
  Vec3 estimated_gain{Vec3::Ones()};///< g_rel at the last alarm of each axis (telemetry, tests)
  std::uint8_t isolated_axes{0};    ///< bit i: axis i alarmed
  ActuatorAction action{ActuatorAction::kNone};
  std::uint32_t residuals{0};       ///< residuals judged (saturating)
  int settled_cycles{0};            ///< monitored cycles since the last reset (to settle_cycles)
};

/// Forgets the anchor and the detector's sums (after a cycle that cannot be monitored: not
/// active, or an invalid command), not the verdict.
void actuator_reset(ActuatorMonitor& m);

/// Forgets the anchor only (not the detector's sums, the settling nor the verdict): the next
/// residual starts at the next usable rate. For the cycles around a planned jump of h, whose
/// instant in the truth the model knows only to within a cycle or two (FF-14).
void actuator_restart_anchor(ActuatorMonitor& m);

/// One active cycle: the body as estimated, the measured rate (nullptr: none usable this
/// cycle; the residual then spans the gap), and the command sent this cycle (already scaled,
/// acting until the next cycle). Updates the detector and, on an alarm, the verdict.
void actuator_update(ActuatorMonitor& m, const ActuatorConfig& cfg, const BodyState& body,
                     const Vec3* rate_radps, const Vec3& sent_Nm, double dt_s);

/// The command to send for the torque wanted: each axis divided by its gain (MOD-35).
inline Vec3 actuator_command(const ActuatorMonitor& m, const Vec3& torque_Nm) {
  return torque_Nm.cwiseQuotient(m.gain);
}

/// True when the actuators cannot be trusted: the task must stay SAFE (MOD-35).
inline bool actuator_unusable(const ActuatorMonitor& m) {
  return m.action == ActuatorAction::kSafe;
}

/// The detection threshold h_i [N m s] of axis i for an inertia (MOD-33).
Vec3 actuator_threshold_Nms(const ActuatorConfig& cfg, const Mat3& inertia_kgm2);

}  // namespace spinhold::modes
