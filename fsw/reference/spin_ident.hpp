#pragma once
// Standby spin identification (docs/sdd/reference.md, "Spin identification", REF-1x): is the
// torque-free standby spin steady — a principal axis of the true body — or does it nutate as
// the prior inertia predicts? A steady spin identifies its axis u as a principal axis of I_G0,
// and the reference is then built with P_u(I_G0), the prior with its u/perpendicular coupling
// removed. The eigenvalues are not identified (a principal spin shows none of them), nor is a
// constant gyro bias (it adds to a constant rate).
//
// The test: over the window (at most kMaxWindowSeconds) each axis of the gyro rate is fitted
// with a straight line y = m + s (t - t_mean) by least squares. With white noise of sigma per
// sample (estimated from the fit's residuals) and a bias random walk of q [rad/s/sqrt(s)]
// over the window T the slope has sigma_s^2 = sigma^2 / S_tt + 1.2 q^2 / T.
// Against the prior's predicted slope s_p = -I0^-1 (m x I0 m), along e = s_p / |s_p|:
//   z = (s . e) / sigma_s,   d = |s_p| / sigma_s,   p = |s - (s . e) e| / sigma_s,
// steady  (z ~ N(0, 1)):  z <= k, p <= k + 2   (the steady hypothesis is not rejected);
// nutating (z ~ N(d, 1)): z > k, |z - d| <= k, p <= k + 2;
// otherwise undecided (neither hypothesis fits). k = sigmas. When both fit (d < 2k) the
// verdict is steady: an asteroid in relaxed rotation spins about a principal axis, and the
// prior's nutation, though too slow to resolve in the window, would turn the reference away
// over the extraction; the price is a steady verdict for a nutating spin with probability
// Phi(k - d).
#include <cstdint>

#include "fsw/common/linalg.hpp"

namespace spinhold::reference {

/// Longest window of samples the test uses [s]: over it the prior's nutation is a straight
/// line in the rate to (w_n T)^2 ~ 3e-3 relative (w_n ~ 2.6e-4 rad/s in the reference case).
inline constexpr double kMaxWindowSeconds = 200.0;
/// The across test's bound is k + this: p ~ chi(2) under both hypotheses, so it only guards
/// against a slope neither explains and must not reject a steady spin by chance.
inline constexpr double kAcrossMarginSigmas = 2.0;
/// Fewest samples for a decision (the noise is estimated from 3 (n - 2) residuals).
inline constexpr std::uint32_t kMinSamples = 10;

/// Running sums of the rate samples, relative to the first sample (no cancellation).
struct SpinSamples {
  std::uint32_t count{0};
  Vec3 first_radps{Vec3::Zero()};
  double last_t_s{0.0};               ///< the window so far: time of the latest sample
  double sum_t_s{0.0};
  double sum_tt_s2{0.0};
  Vec3 sum_d_radps{Vec3::Zero()};     ///< sum of (y - first)
  Vec3 sum_td_rad{Vec3::Zero()};      ///< sum of t (y - first)
  Vec3 sum_dd_rad2ps2{Vec3::Zero()};   ///< per axis, sum of (y - first)^2
};

/// Adds the rate sample taken t_s after the first one (the first sample has t_s = 0).
/// Returns false (samples unchanged) if the sample is non-finite or t_s is outside
/// [0, kMaxWindowSeconds] (the window is full: later samples are not used).
bool add_sample(SpinSamples& s, double t_s, const Vec3& rate_radps);

enum class SpinVerdict : std::uint8_t { kUndecided = 0, kSteady, kNutating };

struct SpinTest {
  SpinVerdict verdict{SpinVerdict::kUndecided};
  Vec3 mean_rate_radps{Vec3::Zero()};       ///< m: the fitted rate at the window's mean time
  Vec3 slope_radps2{Vec3::Zero()};          ///< s
  Vec3 predicted_slope_radps2{Vec3::Zero()};///< s_p, from the prior at m
  double noise_sigma_radps{0.0};            ///< estimated gyro noise per sample
  double slope_sigma_radps2{0.0};           ///< sigma_s
  double separation{0.0};                   ///< d: the two hypotheses' distance in sigma_s
  double z{0.0};                            ///< slope along s_p, in sigma_s
  double across{0.0};                       ///< p: slope across s_p, in sigma_s
};

/// The test above with threshold k = sigmas (> 0) and the gyro's bias walk q >= 0. Undecided
/// with fewer than kMinSamples samples, a zero time spread, a non-finite result or a prior
/// that predicts no nutation.
SpinTest test_spin(const SpinSamples& s, const Mat3& prior_inertia_kgm2, double sigmas,
                   double bias_walk_radps_per_sqrts);

/// P_u(I) = I - (u v^T + v u^T), u = axis / |axis|, v = I u - (u^T I u) u: the nearest
/// symmetric matrix (Frobenius) with u as an eigenvector (eigenvalue u^T I u); the
/// perpendicular block is unchanged, so an SPD I stays SPD, and P_u is idempotent.
/// Returns false (out untouched) if I is not finite or axis is not finite and non-zero.
bool principal_projection(const Mat3& inertia_kgm2, const Vec3& axis, Mat3& out_kgm2);

/// The inertia the reference is built with: P_u(I0) with u the steady spin's axis if the
/// verdict is steady, else I0 unchanged.
Mat3 identified_inertia(const SpinTest& t, const Mat3& inertia_kgm2);

}  // namespace spinhold::reference
