#include "fsw/calibration/calibration.hpp"

#include <algorithm>
#include <cmath>

namespace spinhold::calibration {
namespace {

using Mat66 = Eigen::Matrix<double, kPulses, kPulses>;
using Mat77 = Eigen::Matrix<double, kWindows, kWindows>;
using Mat1818 = Eigen::Matrix<double, kEquations, kEquations>;

// Segments in order: window 0, pulse 0, settle 0, window 1, ..., settle 5, window 6.
constexpr int kSegments = 3 * kPulses + 1;
enum class Kind : std::uint8_t { kWindow, kPulse, kSettle };
Kind kind_of(int segment) {
  return segment % 3 == 0 ? Kind::kWindow : segment % 3 == 1 ? Kind::kPulse : Kind::kSettle;
}

int length_of(const Calibration& c, int segment) {
  switch (kind_of(segment)) {
    case Kind::kWindow: return c.quiet_cycles;
    case Kind::kPulse: return c.pulse_cycles[static_cast<std::size_t>(segment / 3)];
    case Kind::kSettle: break;
  }
  return c.settle_cycles;
}

// Pulse k: axis k / 2, sign + for even k (each reversed by the next).
Vec3 pulse_torque_Nm(const Calibration& c, int pulse) {
  Vec3 t = Vec3::Zero();
  t(pulse / 2) = pulse % 2 == 0 ? c.cfg.torque_Nm : -c.cfg.torque_Nm;
  return t;
}

// The integrand of Phi: g(y) = y x I y = [y]x M(y) theta.
Mat36 gyroscopic(const Vec3& y) { return skew(y) * inertia_times(y); }

// Moves to the next segment with cycles (a settle may be empty); past the last: kSegments.
void advance(Calibration& c) {
  c.segment_cycle = 0;
  ++c.segment;
  for (int i = 0; i < 2 && c.segment < kSegments && length_of(c, c.segment) == 0; ++i)
    ++c.segment;
}

}  // namespace

Mat36 inertia_times(const Vec3& v) {
  Mat36 m;
  // I v with I = [[a, d, e], [d, b, f], [e, f, c]], theta = (a, b, c, d, e, f).
  m << v.x(), 0.0, 0.0, v.y(), v.z(), 0.0,
       0.0, v.y(), 0.0, v.x(), 0.0, v.z(),
       0.0, 0.0, v.z(), 0.0, v.x(), v.y();
  return m;
}

Mat3 inertia_of(const Theta& t) {
  Mat3 m;
  m << t(0), t(3), t(4),
       t(3), t(1), t(5),
       t(4), t(5), t(2);
  return m;
}

Theta theta_of(const Mat3& i) {
  Theta t;
  t << i(0, 0), i(1, 1), i(2, 2), 0.5 * (i(0, 1) + i(1, 0)), 0.5 * (i(0, 2) + i(2, 0)),
      0.5 * (i(1, 2) + i(2, 1));
  return t;
}

bool valid(const Config& c, double dt_s, const Vec3& limit) {
  // Checked whether enabled or not: a bad value is bad input either way.
  const bool finite = std::isfinite(c.torque_Nm) && std::isfinite(c.excursion_fraction) &&
                      std::isfinite(c.quiet_s) && std::isfinite(c.settle_s) &&
                      std::isfinite(c.residual_sigmas) && std::isfinite(c.bias_prior_sigma_radps) &&
                      std::isfinite(c.thruster_scale_sigma) &&
                      std::isfinite(c.thruster_misalignment_sigma_rad);
  return finite && dt_s > 0.0 && c.torque_Nm > 0.0 && c.torque_Nm <= limit.minCoeff() &&
         c.excursion_fraction > 0.0 && c.excursion_fraction <= 0.1 &&
         c.quiet_s >= kMinWindowSamples * dt_s && c.quiet_s <= kMaxWindowCycles * dt_s &&
         c.settle_s >= 0.0 && c.settle_s <= 60.0 && c.residual_sigmas > 0.0 &&
         c.bias_prior_sigma_radps > 0.0 && c.bias_prior_sigma_radps < 1e-3 &&
         c.thruster_scale_sigma >= 0.0 && c.thruster_scale_sigma <= 0.5 &&
         c.thruster_misalignment_sigma_rad >= 0.0 && c.thruster_misalignment_sigma_rad <= 0.2;
}

bool start(Calibration& c, const Config& cfg, const Mat3& prior, const Vec3& rate,
           double walk, double dt_s) {
  c = Calibration{};
  c.cfg = cfg;
  c.dt_s = dt_s;
  c.bias_walk_radps_per_sqrts = walk;
  c.prior_inertia_kgm2 = prior;
  c.outcome = Outcome::kUnphysical;
  const double w = rate.norm();
  Eigen::LLT<Mat3> llt(prior);
  if (!prior.allFinite() || llt.info() != Eigen::Success || !(w > 0.0) || !std::isfinite(w) ||
      !(dt_s > 0.0) || !(walk >= 0.0) || !std::isfinite(walk))
    return false;
  const Mat3 inv = prior.inverse();
  // CAL-01: n_i dt |tau| |I0^-1 e_i| = f |omega|.
  for (int k = 0; k < kPulses; ++k) {
    const double per_cycle = cfg.torque_Nm * dt_s * inv.col(k / 2).norm();
    const double n = std::round(cfg.excursion_fraction * w / per_cycle);
    if (!std::isfinite(n)) return false;
    c.pulse_cycles[static_cast<std::size_t>(k)] =
        static_cast<int>(std::clamp(n, 1.0, static_cast<double>(kMaxPulseCycles)));
  }
  c.quiet_cycles = static_cast<int>(std::clamp(std::round(cfg.quiet_s / dt_s),
                                               static_cast<double>(kMinWindowSamples),
                                               static_cast<double>(kMaxWindowCycles)));
  c.settle_cycles = static_cast<int>(std::clamp(std::round(cfg.settle_s / dt_s), 0.0, 600.0));
  c.outcome = Outcome::kRunning;
  return true;
}

int total_cycles(const Calibration& c) {
  int n = 0;
  for (int s = 0; s < kSegments; ++s) n += length_of(c, s);
  return n;
}

void abort(Calibration& c, Outcome why) {
  if (running(c)) c.outcome = why;
}

Vec3 step(Calibration& c, const Vec3* rate, double t_s) {
  if (!running(c) || c.segment >= kSegments) return Vec3::Zero();
  if (rate != nullptr && rate->allFinite() && std::isfinite(t_s) &&
      (!c.have_sample || t_s > c.last_t_s)) {
    const Vec3& y = *rate;
    const Mat36 h = gyroscopic(y);
    if (!c.have_sample) {
      c.have_sample = true;
      c.first_y_radps = y;
    } else {
      // Trapezoid: Phi(t) = int g(y) dt, Y(t) = int y dt (CAL-03).
      const double dt = t_s - c.last_t_s;
      c.phi += 0.5 * dt * (c.last_h + h);
      c.cum_y_rad += 0.5 * dt * (c.last_y_radps + y);
    }
    c.last_t_s = t_s;
    c.last_y_radps = y;
    c.last_h = h;
    if (kind_of(c.segment) == Kind::kWindow) {
      Window& win = c.windows[static_cast<std::size_t>(c.segment / 3)];
      const Vec3 d = y - c.first_y_radps;
      ++win.count;
      win.sum_t_s += t_s;
      win.sum_tt_s2 += t_s * t_s;
      win.sum_y_radps += d;
      win.sum_ty_rad += t_s * d;
      win.sum_yy_rad2ps2 += d.cwiseProduct(d);
      win.sum_phi += c.phi;
      win.sum_cum_y_rad += c.cum_y_rad;
    }
  }
  const Vec3 torque =
      kind_of(c.segment) == Kind::kPulse ? pulse_torque_Nm(c, c.segment / 3) : Vec3::Zero();
  if (++c.segment_cycle >= length_of(c, c.segment)) advance(c);
  if (c.segment >= kSegments) c.outcome = solve(c);
  return torque;
}

Outcome solve(Calibration& c) {
  Result& res = c.result;
  res = Result{};
  // ---- Window means and the gyro noise (pooled scatter about a line) ---------------------
  std::array<Vec3, kWindows> y_mean{}, cum_mean{};
  std::array<Mat36, kWindows> phi_mean{};
  std::array<double, kWindows> t_mean{};
  double ss = 0.0;
  int dof_noise = 0;
  for (int k = 0; k < kWindows; ++k) {
    const Window& w = c.windows[static_cast<std::size_t>(k)];
    if (w.count < kMinWindowSamples) return Outcome::kNoData;
    const double n = static_cast<double>(w.count);
    const Vec3 d = w.sum_y_radps / n;
    y_mean[static_cast<std::size_t>(k)] = c.first_y_radps + d;
    cum_mean[static_cast<std::size_t>(k)] = w.sum_cum_y_rad / n;
    phi_mean[static_cast<std::size_t>(k)] = w.sum_phi / n;
    t_mean[static_cast<std::size_t>(k)] = w.sum_t_s / n;
    // Residuals of a straight line per axis: the nutation a pulse leaves drifts the rate
    // slowly across a window, and that is not noise.
    const double tm = w.sum_t_s / n;
    const double stt = w.sum_tt_s2 - n * tm * tm;
    const Vec3 sty = w.sum_ty_rad - tm * w.sum_y_radps;
    const Vec3 syy = w.sum_yy_rad2ps2 - n * d.cwiseProduct(d);
    if (!(stt > 0.0)) return Outcome::kNoData;
    ss += (syy - sty.cwiseProduct(sty) / stt).cwiseMax(0.0).sum();
    dof_noise += 3 * (w.count - 2);
  }
  // A noise-free record still has rounding and the windows' slow drift: floor the noise.
  const double floor_radps = 1e-9 * y_mean[0].norm();
  const double sigma = std::max(std::sqrt(ss / static_cast<double>(dof_noise)), floor_radps);
  res.noise_sigma_radps = sigma;

  // ---- Covariance of the differences of the window means (CAL-05) ------------------------
  // Per axis, of the means: C_jk = delta_jk sigma^2 / N_j + q^2 (min(t_j, t_k) - delta_jk T_j / 6)
  // (white noise, and a random walk's mean over a window of length T_j); the axes are
  // independent and alike, so Cov(dy) = Sigma (x) 1_3 with Sigma = D C D^T.
  const double q2 = c.bias_walk_radps_per_sqrts * c.bias_walk_radps_per_sqrts;
  const double window_s = static_cast<double>(c.quiet_cycles) * c.dt_s;
  Mat77 cov_means;
  for (int j = 0; j < kWindows; ++j)
    for (int k = 0; k < kWindows; ++k) {
      const double tj = t_mean[static_cast<std::size_t>(j)];
      const double tk = t_mean[static_cast<std::size_t>(k)];
      double v = q2 * std::min(tj, tk);
      if (j == k)
        v += sigma * sigma / static_cast<double>(c.windows[static_cast<std::size_t>(j)].count) -
             q2 * window_s / 6.0;
      cov_means(j, k) = v;
    }
  Eigen::Matrix<double, kPulses, kWindows> diff = Eigen::Matrix<double, kPulses, kWindows>::Zero();
  for (int k = 0; k < kPulses; ++k) {
    diff(k, k) = -1.0;
    diff(k, k + 1) = 1.0;
  }
  const Mat66 sigma_d = diff * cov_means * diff.transpose();
  if (!sigma_d.allFinite()) return Outcome::kUnphysical;

  // ---- Equations (CAL-03) -----------------------------------------------------------------
  std::array<Vec3, kPulses> dy{}, dcum{}, impulse{};
  std::array<Mat36, kPulses> dphi{};
  std::array<double, kPulses> dt{};
  for (int k = 0; k < kPulses; ++k) {
    const auto a = static_cast<std::size_t>(k), b = static_cast<std::size_t>(k + 1);
    dy[a] = y_mean[b] - y_mean[a];
    dcum[a] = cum_mean[b] - cum_mean[a];
    dphi[a] = phi_mean[b] - phi_mean[a];
    dt[a] = t_mean[b] - t_mean[a];
    impulse[a] = pulse_torque_Nm(c, k) * (static_cast<double>(c.pulse_cycles[a]) * c.dt_s);
  }
  // ---- Covariance of the thrusters' impulses (CAL-12) ------------------------------------
  // The thrusters apply R(delta) (1 + S) J of the commanded J: a per-axis scale error s_i
  // (sigma_s each, common to the axis's +/- pair) and one small rotation delta of the thrust
  // frame (sigma_m per component, common to all pulses). The impulse error s_i J + delta x J
  // has Cov(dJ_k, dJ_l) = sigma_s^2 J_k J_l^T [same axis] + sigma_m^2 [J_k]x [J_l]x^T.
  const double ss2 = c.cfg.thruster_scale_sigma * c.cfg.thruster_scale_sigma;
  const double sm2 = c.cfg.thruster_misalignment_sigma_rad * c.cfg.thruster_misalignment_sigma_rad;
  Mat1818 cov_impulse;
  for (int k = 0; k < kPulses; ++k)
    for (int l = 0; l < kPulses; ++l) {
      const Vec3& jk = impulse[static_cast<std::size_t>(k)];
      const Vec3& jl = impulse[static_cast<std::size_t>(l)];
      const double same_axis = k / 2 == l / 2 ? 1.0 : 0.0;
      cov_impulse.block<3, 3>(3 * k, 3 * l) =
          same_axis * ss2 * jk * jl.transpose() + sm2 * skew(jk) * skew(jl).transpose();
    }

  // ---- Gauss-Newton on (theta, b) (CAL-04) ------------------------------------------------
  // The 18 residuals r_k = H_k x - J_k stacked, weighted by the inverse of their covariance
  // C = Sigma (x) I I^T (the gyro's, through I) + the impulses'.
  const double prior_w = 1.0 / (c.cfg.bias_prior_sigma_radps * c.cfg.bias_prior_sigma_radps);
  Unknowns x = Unknowns::Zero();
  x.head<6>() = theta_of(c.prior_inertia_kgm2);
  Covariance normal = Covariance::Zero();
  Unknowns grad = Unknowns::Zero();
  double chi2 = 0.0;
  // kIterations steps, then one more pass to evaluate N, chi2 at the solution.
  for (int it = 0; it <= kIterations; ++it) {
    const Theta theta = x.head<6>();
    const Vec3 bias = x.tail<3>();
    const Mat3 inertia = inertia_of(theta);
    const Eigen::LDLT<Mat3> i_ldlt(inertia);
    if (i_ldlt.info() != Eigen::Success || !i_ldlt.isPositive()) return Outcome::kUnphysical;
    Eigen::Matrix<double, kEquations, kUnknowns> h;
    Eigen::Matrix<double, kEquations, 1> r;
    const Mat36 m_b = inertia_times(bias);
    const Mat3 skew_b = skew(bias);
    for (int k = 0; k < kPulses; ++k) {
      const auto a = static_cast<std::size_t>(k);
      const Mat36 kk = inertia_times(dy[a]) + dphi[a] - skew(dcum[a]) * m_b -
                       skew_b * inertia_times(dcum[a]) + dt[a] * (skew_b * m_b);
      const Mat3 d_bias = -skew(dcum[a]) * inertia + skew(inertia * dcum[a]) +
                          dt[a] * (skew_b * inertia - skew(inertia * bias));
      h.block<3, 6>(3 * k, 0) = kk;
      h.block<3, 3>(3 * k, 6) = d_bias;
      r.segment<3>(3 * k) = kk * theta - impulse[a];
    }
    Mat1818 cov = cov_impulse;
    const Mat3 ii = inertia * inertia;
    for (int k = 0; k < kPulses; ++k)
      for (int l = 0; l < kPulses; ++l) cov.block<3, 3>(3 * k, 3 * l) += sigma_d(k, l) * ii;
    const Eigen::LDLT<Mat1818> c_ldlt(cov);
    if (c_ldlt.info() != Eigen::Success || !c_ldlt.isPositive()) return Outcome::kUnphysical;
    const Eigen::Matrix<double, kEquations, kUnknowns> wh = c_ldlt.solve(h);
    const Eigen::Matrix<double, kEquations, 1> wr = c_ldlt.solve(r);
    normal = h.transpose() * wh;
    grad = h.transpose() * wr;
    chi2 = prior_w * bias.squaredNorm() + r.dot(wr);
    normal.bottomRightCorner<3, 3>() += prior_w * Mat3::Identity();
    grad.tail<3>() += prior_w * bias;
    if (it == kIterations) break;
    const Eigen::LDLT<Covariance> n_ldlt(normal);
    if (n_ldlt.info() != Eigen::Success || !n_ldlt.isPositive()) return Outcome::kUnphysical;
    const Unknowns delta = n_ldlt.solve(-grad);
    if (!delta.allFinite()) return Outcome::kUnphysical;
    x += delta;
  }
  const Eigen::LDLT<Covariance> n_ldlt(normal);
  if (n_ldlt.info() != Eigen::Success || !n_ldlt.isPositive()) return Outcome::kUnphysical;
  res.covariance = n_ldlt.solve(Covariance::Identity());
  res.inertia_kgm2 = inertia_of(x.head<6>());
  res.bias_radps = x.tail<3>();
  res.chi2 = chi2;
  if (!res.covariance.allFinite() || !res.inertia_kgm2.allFinite() || !std::isfinite(chi2))
    return Outcome::kUnphysical;
  // A physical inertia: positive principal moments obeying the triangle inequality (CAL-07).
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(res.inertia_kgm2, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return Outcome::kUnphysical;
  const Vec3 l = eig.eigenvalues();  // ascending
  if (!(l(0) > 0.0) || !(l(2) <= l(0) + l(1))) return Outcome::kUnphysical;
  const double dof = static_cast<double>(res.dof);
  if (!(chi2 <= dof + c.cfg.residual_sigmas * std::sqrt(2.0 * dof))) return Outcome::kResidual;
  return Outcome::kIdentified;
}

}  // namespace spinhold::calibration
