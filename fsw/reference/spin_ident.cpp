#include "fsw/reference/spin_ident.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace spinhold::reference {

bool add_sample(SpinSamples& s, double t_s, const Vec3& rate_radps) {
  if (!rate_radps.allFinite() || !(t_s >= 0.0) || !(t_s <= kMaxWindowSeconds)) return false;
  if (s.count == 0) {
    s = SpinSamples{};
    s.first_radps = rate_radps;
  }
  const Vec3 d = rate_radps - s.first_radps;
  s.last_t_s = std::max(s.last_t_s, t_s);
  s.sum_t_s += t_s;
  s.sum_tt_s2 += t_s * t_s;
  s.sum_d_radps += d;
  s.sum_td_rad += t_s * d;
  s.sum_dd_rad2ps2 += d.cwiseProduct(d);
  ++s.count;
  return true;
}

SpinTest test_spin(const SpinSamples& s, const Mat3& prior_inertia_kgm2, double sigmas,
                   double bias_walk_radps_per_sqrts) {
  SpinTest r;
  const double walk = bias_walk_radps_per_sqrts;
  if (s.count < kMinSamples || !(sigmas > 0.0) || !(walk >= 0.0) || !std::isfinite(walk) ||
      !prior_inertia_kgm2.allFinite())
    return r;
  const double n = static_cast<double>(s.count);
  const double t_mean = s.sum_t_s / n;
  const double s_tt = s.sum_tt_s2 - n * t_mean * t_mean;
  if (!(s_tt > 0.0) || !(s.last_t_s > 0.0)) return r;
  const Vec3 d_mean = s.sum_d_radps / n;
  const Vec3 slope = (s.sum_td_rad - t_mean * s.sum_d_radps) / s_tt;
  // Residual sum of squares per axis: S_yy - s^2 S_tt (clipped at zero against rounding).
  const Vec3 s_yy = s.sum_dd_rad2ps2 - n * d_mean.cwiseProduct(d_mean);
  const double rss = (s_yy - s_tt * slope.cwiseProduct(slope)).cwiseMax(0.0).sum();
  const Vec3 mean = s.first_radps + d_mean;
  // A noise-free record still has rounding: floor the noise at a few ulps of the rate.
  const double floor_radps = 16.0 * std::numeric_limits<double>::epsilon() * mean.norm();
  const double sigma = std::max(std::sqrt(rss / (3.0 * (n - 2.0))), floor_radps);
  const Mat3 inv = prior_inertia_kgm2.inverse();
  const Vec3 predicted = -(inv * mean.cross(prior_inertia_kgm2 * mean));
  r.mean_rate_radps = mean;
  r.slope_radps2 = slope;
  r.predicted_slope_radps2 = predicted;
  r.noise_sigma_radps = sigma;
  // A random walk's least-squares slope over T has variance 1.2 q^2 / T (integrate the
  // slope's weights against min(t, t')).
  r.slope_sigma_radps2 = std::sqrt(sigma * sigma / s_tt + 1.2 * walk * walk / s.last_t_s);
  const double sp = predicted.norm();
  if (!(r.slope_sigma_radps2 > 0.0) || !(sp > 0.0) || !std::isfinite(sp) || !slope.allFinite())
    return r;
  const Vec3 e = predicted / sp;
  const double along = slope.dot(e);
  r.separation = sp / r.slope_sigma_radps2;
  r.z = along / r.slope_sigma_radps2;
  r.across = (slope - along * e).norm() / r.slope_sigma_radps2;
  if (!std::isfinite(r.separation) || !std::isfinite(r.z) || !std::isfinite(r.across)) return r;
  const double k = sigmas;
  // A slope across the prediction fits neither hypothesis (a torque, a gyro fault). Both put
  // p^2 ~ chi-square(2), so p does not tell them apart: its bound k + 2 leaves a steady spin
  // undecided only with probability exp(-(k + 2)^2 / 2) (3e-7 at k = 3.5; at k itself 0.2 %).
  if (r.across > k + kAcrossMarginSigmas) return r;
  // Steady whenever the data do not reject it: a relaxed rotator spins about a principal
  // axis, and a prior nutation too slow to resolve in the window still turns the reference
  // away over the extraction (REF-11).
  if (r.z <= k)
    r.verdict = SpinVerdict::kSteady;
  else if (std::abs(r.z - r.separation) <= k)
    r.verdict = SpinVerdict::kNutating;
  return r;
}

bool principal_projection(const Mat3& inertia_kgm2, const Vec3& axis, Mat3& out_kgm2) {
  const double len = axis.norm();
  if (!inertia_kgm2.allFinite() || !(len > 0.0) || !std::isfinite(len)) return false;
  const Vec3 u = axis / len;
  const Vec3 iu = inertia_kgm2 * u;
  const Vec3 v = iu - u.dot(iu) * u;
  out_kgm2 = inertia_kgm2 - (u * v.transpose() + v * u.transpose());
  return true;
}

Mat3 identified_inertia(const SpinTest& t, const Mat3& inertia_kgm2) {
  Mat3 projected;
  if (t.verdict == SpinVerdict::kSteady &&
      principal_projection(inertia_kgm2, t.mean_rate_radps, projected))
    return projected;
  return inertia_kgm2;
}

}  // namespace spinhold::reference
