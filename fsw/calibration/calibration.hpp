#pragma once
// Calibration manoeuvre (docs/sdd/calibration.md, CAL-xx): before drilling, known torque
// pulses about each body axis, each reversed so the spin returns where it was, identify the
// body's inertia about G (the six elements of I_G0) and the gyro bias across the spin, with
// their covariance from the gyro noise.
//
// Schedule (CAL-01): seven quiet windows W0..W6 of zero torque with the six pulses between
// them, +x, -x, +y, -y, +z, -z; each pulse is followed by a settle time (thruster latency)
// that belongs to no window:
//   W0 [+x] S W1 [-x] S W2 [+y] S W3 [-y] S W4 [+z] S W5 [-z] S W6
// A pulse is tau e_i for n_i cycles, n_i chosen so that |Delta omega| = |tau| n_i dt |I0^-1 e_i|
// is the configured fraction of |omega| (I0 the prior).
//
// Model (CAL-02): with the measured rate y = omega + b (b: the gyro bias left after the
// ground calibration, constant) Euler's equation integrated from t_a to t_b is
//   I (y(t_b) - y(t_a)) + int g(y - b) dt = int tau dt,   g(w) = w x I w,
// linear in theta = (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) for a given b. Averaged over every pair of
// samples of windows W_k and W_k+1 (CAL-03):
//   r_k = [M(dy_k) + dPhi_k - [dY_k]x M(b) - [b]x M(dY_k) + dt_k [b]x M(b)] theta - J_k = 0
// with M(v) theta = I v, Phi(t) = int [y]x M(y) dt and Y(t) = int y dt (trapezoid over the
// samples), dy_k, dPhi_k, dY_k, dt_k the differences of the windows' means of y, Phi, Y and
// t, and J_k the commanded impulse of pulse k. Nothing is differentiated.
//
// Estimate (CAL-04): Gauss-Newton on (theta, b), weighted by the covariance of the window
// means (white gyro noise sigma estimated from the windows' scatter, bias walk q from the
// configuration) mapped through I, with the prior b ~ N(0, sigma_b0^2 1) of the ground
// calibration. The bias across the spin is observable (a steady spin is principal); along
// the spin only at second order, so there the prior stays (CAL-06). Covariance
// P = (H^T W H + prior)^-1 at the solution.
//
// Fixed size, no heap, no exceptions, bounded loops.
#include <array>
#include <cstdint>

#include "fsw/common/linalg.hpp"

namespace spinhold::calibration {

inline constexpr int kPulses = 6;
inline constexpr int kWindows = kPulses + 1;
inline constexpr int kEquations = 3 * kPulses;   ///< 18 scalar equations
inline constexpr int kUnknowns = 9;              ///< 6 inertia elements + 3 bias components
inline constexpr int kIterations = 4;            ///< Gauss-Newton steps (linear in theta)
inline constexpr int kMaxWindowCycles = 6000;    ///< a quiet window: at most 600 s at 10 Hz
inline constexpr int kMaxPulseCycles = 6000;
inline constexpr int kMinWindowSamples = 10;     ///< fewer in any window: kNoData

using Theta = Eigen::Matrix<double, 6, 1>;
using Unknowns = Eigen::Matrix<double, kUnknowns, 1>;
using Covariance = Eigen::Matrix<double, kUnknowns, kUnknowns>;
// Unaligned: kept in the task state, which must not become over-aligned.
using Mat36 = Eigen::Matrix<double, 3, 6, Eigen::DontAlign>;

struct Config {
  bool enabled{false};
  double torque_Nm{100.0};            ///< pulse torque about each axis, (0, torque limit]
  double excursion_fraction{2.5e-4};  ///< |Delta omega| of each pulse / |omega|, (0, 0.1]
  double quiet_s{30.0};               ///< each quiet window
  double settle_s{1.0};               ///< zero torque after each pulse, outside any window
  double residual_sigmas{5.0};        ///< residual test: chi2 <= dof + this sqrt(2 dof)
  double bias_prior_sigma_radps{1e-7};///< 1-sigma of the ground-calibrated bias, > 0
  double thruster_scale_sigma{0.03};  ///< 1-sigma per-axis thruster scale error, [0, 0.5]
  double thruster_misalignment_sigma_rad{0.007};  ///< 1-sigma per component, [0, 0.2]
};

/// True if the configuration is usable at cycle period dt_s with this actuator limit (checked
/// whether the calibration is enabled or not).
bool valid(const Config& cfg, double dt_s, const Vec3& torque_limit_Nm);

/// The calibration's state and outcome, as reported in STAT_Calibration (4 bits, docs/icd.md).
enum class Outcome : std::uint8_t {
  kOff = 0,           ///< not started (disabled, or waiting for the capture)
  kRunning = 1,       ///< manoeuvre under way
  kIdentified = 2,    ///< identified and in use
  kDrillMoved = 3,    ///< the extraction (or an arm command) came before the end: prior kept
  kInterrupted = 4,   ///< an untrustworthy fault or a disarm stopped it: prior kept
  kNoData = 5,        ///< a window had fewer than kMinWindowSamples gyro samples: prior kept
  kResidual = 6,      ///< the residual test failed (model or thrusters wrong): prior kept
  kUnphysical = 7,    ///< no solution, or not a physical inertia: prior kept
};

/// Sums over one quiet window (rates relative to the first sample of the manoeuvre).
struct Window {
  int count{0};
  double sum_t_s{0.0};
  double sum_tt_s2{0.0};
  Vec3 sum_y_radps{Vec3::Zero()};
  Vec3 sum_ty_rad{Vec3::Zero()};
  Vec3 sum_yy_rad2ps2{Vec3::Zero()};
  Mat36 sum_phi{Mat36::Zero()};
  Vec3 sum_cum_y_rad{Vec3::Zero()};
};

struct Result {
  Mat3 inertia_kgm2{Mat3::Zero()};      ///< identified I_G0 (symmetric)
  Vec3 bias_radps{Vec3::Zero()};        ///< identified gyro bias (beyond the ground bias)
  Covariance covariance{Covariance::Zero()};  ///< of (theta, b)
  double noise_sigma_radps{0.0};        ///< gyro white noise per sample: the scatter about
                                        ///< a straight line in each window
  double chi2{0.0};                     ///< weighted residual sum of squares
  int dof{kEquations + 3 - kUnknowns};  ///< the bias prior counts as three observations
};

struct Calibration {
  Config cfg{};
  Outcome outcome{Outcome::kOff};
  double dt_s{0.1};
  double bias_walk_radps_per_sqrts{0.0};
  Mat3 prior_inertia_kgm2{Mat3::Identity()};
  std::array<int, kPulses> pulse_cycles{};
  int quiet_cycles{0};
  int settle_cycles{0};
  int segment{0};          ///< 0..3 kPulses: window, pulse, settle, window, ...
  int segment_cycle{0};    ///< cycles done in the segment
  // Integrals over the samples so far (trapezoid), relative to the first sample.
  bool have_sample{false};
  double last_t_s{0.0};
  Vec3 first_y_radps{Vec3::Zero()};
  Vec3 last_y_radps{Vec3::Zero()};
  Mat36 last_h{Mat36::Zero()};
  Mat36 phi{Mat36::Zero()};
  Vec3 cum_y_rad{Vec3::Zero()};
  std::array<Window, kWindows> windows{};
  Result result{};
};

/// Starts the manoeuvre from the captured rate and the prior inertia (pulse lengths, CAL-01).
/// bias_walk: the gyro's bias random walk [rad/s/sqrt(s)]. Returns false (outcome
/// kUnphysical, no torque) if the inputs cannot define a schedule.
bool start(Calibration& c, const Config& cfg, const Mat3& prior_inertia_kgm2,
           const Vec3& rate_radps, double bias_walk_radps_per_sqrts, double dt_s);

/// One cycle while running: rate_radps is this cycle's new bias-corrected gyro sample taken
/// t_s after the start (nullptr if none); returns the torque to command this cycle (zero
/// outside pulses and once finished). After the last cycle the problem is solved and the
/// outcome set (kIdentified or a fault).
Vec3 step(Calibration& c, const Vec3* rate_radps, double t_s);

/// Stops a running manoeuvre with this outcome (no further torque).
void abort(Calibration& c, Outcome why);

inline bool running(const Calibration& c) { return c.outcome == Outcome::kRunning; }
inline bool identified(const Calibration& c) { return c.outcome == Outcome::kIdentified; }

/// Cycles the whole schedule takes (valid after start).
int total_cycles(const Calibration& c);

/// Solves the accumulated problem (CAL-03, CAL-04). Exposed for the tests; step() calls it.
Outcome solve(Calibration& c);

/// M(v): the 3x6 matrix with M(v) theta = I(theta) v.
Mat36 inertia_times(const Vec3& v);
/// theta <-> I.
Mat3 inertia_of(const Theta& theta);
Theta theta_of(const Mat3& inertia_kgm2);

}  // namespace spinhold::calibration
