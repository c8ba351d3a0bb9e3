// Reference scenario, open loop: the spin change the extraction causes in each model (PL-07),
// and I_G's physical validity along every trajectory of the thesis matrix (MP-13).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/profiles/reference_case.hpp"
#include "sim/plant/plant.hpp"

namespace spinhold::plant {
namespace {

using massprops::MassProperties;
using massprops::Model;
using massprops::Profiles;
using massprops::Side;

struct SpinChange {
  double mean_rel;    // 6-h mean of |w| after extraction over |w0|, minus 1
  double h_peak_Nms;  // peak |h| during the extraction
  double e_peak_rel;  // peak |w - w0| / |w0| over the extraction
  double e_peak_after_rel;  // ... over the 6 h after it
};

SpinChange spin_change(const Variant v, const double tau, const double t_end_profile = 1200.0) {
  Model m;
  EXPECT_TRUE(m.init(massprops::reference_config(1.5, -22.0, tau)).ok());
  Profiles pr;
  EXPECT_TRUE(pr.init(m, massprops::reference_profile(t_end_profile, true)).ok());
  const Eigen::SelfAdjointEigenSolver<Mat3> es(m.initial().inertia_G_kgm2);
  Vec3 e = es.eigenvectors().col(2);
  if (e.dot(massprops::thesis_spin_radps()) < 0.0) e = -e;
  const Vec3 w0 = massprops::thesis_spin_radps().norm() * e;
  PlantOptions o;
  o.variant = v;
  o.breakpoints = profile_breakpoints(pr);
  Plant p(o, profile_source(m, pr), 0.0, w0);
  SpinChange out{0.0, 0.0, 0.0, 0.0};
  const double t_end = t_end_profile + tau;
  const double dt = t_end_profile / 1200.0;
  while (p.t_s() < t_end - 1e-9) {
    p.step(dt, Vec3::Zero());
    out.h_peak_Nms = std::fmax(out.h_peak_Nms, p.mass_properties().h_rel_Nms.norm());
    out.e_peak_rel = std::fmax(out.e_peak_rel, (p.omega_radps() - w0).norm() / w0.norm());
  }
  // 6-h mean after extraction (trapezoid at 10 s).
  const int n = 6 * 360;
  double sum = 0.5 * p.omega_radps().norm();
  for (int i = 1; i <= n; ++i) {
    p.step(10.0, Vec3::Zero());
    sum += (i == n ? 0.5 : 1.0) * p.omega_radps().norm();
    out.e_peak_after_rel = std::fmax(out.e_peak_after_rel, (p.omega_radps() - w0).norm() / w0.norm());
  }
  out.mean_rel = sum / n / w0.norm() - 1.0;
  return out;
}

// PL-07: open-loop spin change of the reference scenario (principal-axis spin), 20-min and
// 2-min extractions from rest, against the reference note's figures (FULL -13.4 %, QS -13.7 %,
// THESIS +6.2 %, all durations) and the peak spin error during the extraction.
TEST(ReferenceScenario, OpenLoopSpinChange) {
  for (const double t_end : {1200.0, 120.0}) {
    for (const double tau : {30.0 * t_end / 1200.0, 0.0}) {
      const SpinChange full = spin_change(Variant::kFull, tau, t_end);
      const SpinChange qs = spin_change(Variant::kQuasiStatic, tau, t_end);
      const SpinChange th = spin_change(Variant::kThesis, tau, t_end);
      std::printf("VALIDATION reference_spin T=%g tau=%g final_mean: FULL=%.3f%% QS=%.3f%% THESIS=%.3f%% | "
                  "peak_e_rel during (after): FULL=%.3f (%.3f) QS=%.3f (%.3f) THESIS=%.3f (%.3f) | "
                  "h_peak=%.3e N m s\n",
                  t_end, tau, 100 * full.mean_rel, 100 * qs.mean_rel, 100 * th.mean_rel,
                  full.e_peak_rel, full.e_peak_after_rel, qs.e_peak_rel, qs.e_peak_after_rel,
                  th.e_peak_rel, th.e_peak_after_rel, full.h_peak_Nms);
      EXPECT_NEAR(full.mean_rel, -0.134, 0.001) << tau;
      EXPECT_NEAR(qs.mean_rel, -0.137, 0.001) << tau;
      EXPECT_NEAR(th.mean_rel, 0.062, 0.001) << tau;
      // Peak |w - w0| / |w0| during the extraction (note section 10: FULL 0.163 / 1.29,
      // QS 0.137, THESIS 0.074 / 0.071).
      EXPECT_NEAR(full.e_peak_rel, t_end > 600.0 ? 0.163 : 1.29, t_end > 600.0 ? 0.003 : 0.05);
      EXPECT_NEAR(qs.e_peak_rel, 0.137, 0.002);
      EXPECT_NEAR(th.e_peak_rel, t_end > 600.0 ? 0.074 : 0.071, 0.01);
    }
  }
}


// PL-08: FULL tends to QS as the extraction slows down (note section 11: at T = 12 h the peak
// |w - w0|/|w0| is 0.141 for FULL against 0.145 for QS; at 2 min 1.29 against 0.137).
TEST(ReferenceScenario, FullTendsToQuasiStaticForSlowExtraction) {
  const double t_end = 12.0 * 3600.0;
  const SpinChange full = spin_change(Variant::kFull, 0.0, t_end);
  const SpinChange qs = spin_change(Variant::kQuasiStatic, 0.0, t_end);
  std::printf("VALIDATION slow_extraction T=12h peak_e_rel FULL=%.4f QS=%.4f\n", full.e_peak_rel,
              qs.e_peak_rel);
  EXPECT_NEAR(full.e_peak_rel, 0.141, 0.002);
  EXPECT_NEAR(qs.e_peak_rel, 0.145, 0.002);
}

// PL-09: the thesis's (non-principal) spin on the undrilled reference body is a long-axis-mode
// nutation with a 5.21 h polhode period and |w| between 8.63e-4 and 9.00e-4 rad/s (note
// section 9), integrated by the plant with constant mass properties.
TEST(ReferenceScenario, ThesisSpinIsLongAxisModeNutation) {
  Model m;
  ASSERT_TRUE(m.init(massprops::reference_config(1.5, -22.0, 0.0)).ok());
  const Mat3 ig = m.initial().inertia_G_kgm2;
  const Eigen::SelfAdjointEigenSolver<Mat3> es(ig);
  const Vec3 w0 = massprops::thesis_spin_radps();
  const double energy2 = w0.dot(ig * w0);             // 2T
  const double dyn = (ig * w0).squaredNorm() / energy2;  // H^2 / 2T
  EXPECT_LT(dyn, es.eigenvalues()(1)) << "long-axis mode";
  PlantOptions o;
  o.variant = Variant::kQuasiStatic;
  Plant p(o, constant_source(m.initial()), 0.0, w0);
  double wmin = 1e9, wmax = 0.0;
  std::vector<double> crossings;  // zero crossings of the intermediate-axis component
  double prev = es.eigenvectors().col(1).dot(p.omega_radps());
  for (int k = 0; k < 24 * 3600 / 5; ++k) {
    p.step(5.0, Vec3::Zero());
    const Vec3 w = p.omega_radps();
    wmin = std::fmin(wmin, w.norm());
    wmax = std::fmax(wmax, w.norm());
    const double c = es.eigenvectors().col(1).dot(w);
    if ((c < 0.0) != (prev < 0.0)) {
      crossings.push_back(p.t_s() - 5.0 * c / (c - prev));  // linear interpolation
    }
    prev = c;
  }
  ASSERT_GE(crossings.size(), 5u);
  const double period_h =
      2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1) / 3600.0;
  std::printf("VALIDATION thesis_spin polhode_period=%.3f h |w| in [%.4e, %.4e] rad/s\n", period_h,
              wmin, wmax);
  EXPECT_NEAR(period_h, 5.21, 0.01);
  EXPECT_NEAR(wmin, 8.63e-4, 0.005e-4);
  EXPECT_NEAR(wmax, 9.00e-4, 0.005e-4);
}

}  // namespace
}  // namespace spinhold::plant
