// Tests for fsw/estimator (requirements EST-xx in docs/sdd/estimator.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "test/unit/fsw/estimator/truth.hpp"

namespace spinhold::estimator {
namespace {

using testing::Noise;
using testing::rel_error;
using testing::scaled_prior;
using testing::Truth;

constexpr double kDt = 0.1;
constexpr double kDuration = 1200.0;

struct RunResult {
  double before_peak{0.0};  // peak relative I_G error of the uncorrected prior
  double after_peak{0.0};   // peak relative I_G error of the estimate, t >= 120 s
  double after_final{0.0};  // at the end of the extraction
  double h_peak{0.0};       // peak |h_est - h_true| / peak |h_true|, t >= 120 s
  double scale{0.0};        // crossed-zone density scale at the end
  bool inconsistent{false};
  bool final_inconsistent{false};  // at the end of the extraction
};

RunResult run(double prior_factor, double load_cell_sigma, double cell_bias_kg = 0.0,
              int only_box = -1) {
  Truth truth;
  EXPECT_TRUE(truth.init(massprops::reference_config(), kDuration));
  Truth prior_only;  // the prior model driven by the true state: the error without correction
  const massprops::Config prior = scaled_prior(prior_factor, only_box);
  EXPECT_TRUE(prior_only.init(prior, kDuration));
  Estimator est;
  Config cfg;
  cfg.load_cell_sigma_kg = std::max(load_cell_sigma, 1e-3);
  EXPECT_TRUE(est.init(prior, cfg, kDt).ok());
  Noise noise;
  RunResult r;
  double h_max = 0.0, h_err = 0.0;
  const int n = static_cast<int>(kDuration / kDt);
  for (int k = 1; k <= n; ++k) {
    const double t = k * kDt;
    DrillSample s = truth.sample(t);
    s.stored_kg += load_cell_sigma * noise.normal() + cell_bias_kg;
    s.discarded_kg += load_cell_sigma * noise.normal();
    EXPECT_EQ(est.update(&s), Status::kOk);
    r.inconsistent = r.inconsistent || est.inconsistent();
    const massprops::MassProperties p = truth.props(t);
    r.before_peak = std::max(r.before_peak, rel_error(prior_only.props(t).inertia_G_kgm2,
                                                      p.inertia_G_kgm2));
    h_max = std::max(h_max, p.h_rel_Nms.norm());
    if (t >= 120.0) {
      r.after_peak = std::max(r.after_peak, rel_error(est.properties().inertia_G_kgm2,
                                                      p.inertia_G_kgm2));
      h_err = std::max(h_err, (est.properties().h_rel_Nms - p.h_rel_Nms).norm());
    }
    if (k == n) {
      r.after_final = rel_error(est.properties().inertia_G_kgm2, p.inertia_G_kgm2);
      r.final_inconsistent = est.inconsistent();
    }
  }
  r.h_peak = h_err / h_max;
  r.scale = est.crossed_density_scale();
  for (int z = 0; z < est.zone_count(); ++z) std::printf("  zone %d scale %.6f\n", z, est.zone_scale(z));
  std::printf("prior x%.2f, load-cell sigma %.1f kg: I_G error before %.3e, after (t>=120 s) "
              "peak %.3e final %.3e; h error %.3e of peak; crossed scale %.5f\n",
              prior_factor, load_cell_sigma, r.before_peak, r.after_peak, r.after_final,
              r.h_peak, r.scale);
  return r;
}

// EST-01: with the correct prior the estimate follows the truth model closely.
TEST(Estimator, CorrectPriorTracksTruth) {
  const RunResult r = run(1.0, 1.0);
  EXPECT_FALSE(r.inconsistent);
  EXPECT_LT(r.after_peak, 1e-3);
  EXPECT_LT(r.h_peak, 5e-3);
  EXPECT_NEAR(r.scale, 1.0, 1e-3);
}

// EST-02: a prior 30 % too dense is corrected from the load cells: the inertia error drops
// from tens of per cent to well below one per cent.
TEST(Estimator, CorrectsPriorThirtyPercentHigh) {
  const RunResult r = run(1.3, 1.0);
  EXPECT_FALSE(r.inconsistent);
  EXPECT_GT(r.before_peak, 0.2);
  EXPECT_LT(r.after_peak, 3e-3);
  EXPECT_LT(r.after_final, 2e-3);
  EXPECT_NEAR(r.scale, 1.0 / 1.3, 2e-3);
}

// EST-03: the same for a prior 30 % too light.
TEST(Estimator, CorrectsPriorThirtyPercentLow) {
  const RunResult r = run(0.7, 1.0);
  EXPECT_FALSE(r.inconsistent);
  EXPECT_GT(r.before_peak, 0.2);
  EXPECT_LT(r.after_peak, 3e-3);
  EXPECT_LT(r.after_final, 2e-3);
  EXPECT_NEAR(r.scale, 1.0 / 0.7, 3e-3);
}

// EST-02/03, one zone: only R1 (Fe-Ni rich) 30 % too dense. The out-flow from the upper
// layer measures only the sum over the three zones meeting on the drill axis, so the
// correction is shared among them by the prior covariance: the error shrinks, but less.
TEST(Estimator, PartlyCorrectsOneZoneWrong) {
  const RunResult r = run(1.3, 1.0, 0.0, 0);
  EXPECT_FALSE(r.inconsistent);
  EXPECT_GT(r.before_peak, 0.1);
  EXPECT_LT(r.after_final, 0.5 * r.before_peak);
}

// EST-04: load cells that disagree grossly with the out-flow flag the estimate inconsistent;
// after kQuarantineAfter_s of it they stay distrusted: the offset never moves the densities,
// although late in the extraction the predicted spread of the uncorrected prior grows past it
// (before the quarantine, the 200 t offset was absorbed there as a density error).
TEST(Estimator, FlagsLoadCellsInconsistentWithOutflow) {
  const RunResult r = run(1.0, 1.0, 2.0e5);  // a 200 t offset on the store cell
  EXPECT_TRUE(r.inconsistent);
  EXPECT_TRUE(r.final_inconsistent);
  EXPECT_NEAR(r.scale, 1.0, 1e-12);  // the correct prior's densities, untouched
}

// EST-04: after release_load_cells() (the ground's reset-faults) the cells correct again.
TEST(Estimator, ReleasedLoadCellsCorrectAgain) {
  Truth truth;
  ASSERT_TRUE(truth.init(massprops::reference_config(), kDuration));
  Estimator est;
  ASSERT_TRUE(est.init(scaled_prior(1.3, -1), Config{}, kDt).ok());
  const int n = static_cast<int>(kDuration / kDt);
  for (int k = 1; k <= n; ++k) {
    const double t = k * kDt;
    DrillSample s = truth.sample(t);
    if (t < 200.0) s.stored_kg += 2.0e5;  // gross offset, then the cell recovers
    ASSERT_EQ(est.update(&s), Status::kOk);
    if (t < 200.0 && t > 100.0) {
      ASSERT_TRUE(est.load_cells_quarantined()) << t;
    }
    if (k == static_cast<int>(300.0 / kDt)) {
      EXPECT_TRUE(est.inconsistent());  // still distrusted until the ground says so
      est.release_load_cells();
    }
  }
  EXPECT_FALSE(est.load_cells_quarantined());
  EXPECT_FALSE(est.inconsistent());
  EXPECT_NEAR(est.crossed_density_scale(), 1.0 / 1.3, 3e-3);
}

// EST-30: a 4.9 s load-cell step of +100 t is rejected while it lasts and moves nothing: the
// split, the densities and the inertia afterwards are those of a run that never saw it.
TEST(Estimator, RejectedSampleMovesNothing) {
  Truth truth;
  ASSERT_TRUE(truth.init(massprops::reference_config(), kDuration));
  Estimator clean, hit;
  ASSERT_TRUE(clean.init(scaled_prior(1.3, -1), Config{}, kDt).ok());
  ASSERT_TRUE(hit.init(scaled_prior(1.3, -1), Config{}, kDt).ok());
  for (int k = 1; k <= static_cast<int>(400.0 / kDt); ++k) {
    const double t = k * kDt;
    const DrillSample s = truth.sample(t);
    DrillSample bad = s;
    const bool step = t > 300.0 && t <= 304.95;
    if (step) bad.stored_kg += 1.0e5;
    ASSERT_EQ(clean.update(&s), Status::kOk);
    ASSERT_EQ(hit.update(&bad), Status::kOk);
    if (step) {
      ASSERT_TRUE(hit.inconsistent()) << t;
    }
  }
  EXPECT_FALSE(hit.inconsistent());
  EXPECT_FALSE(hit.load_cells_quarantined());
  EXPECT_NEAR(hit.stored_fraction(), clean.stored_fraction(), 1e-3);
  EXPECT_NEAR(hit.crossed_density_scale(), clean.crossed_density_scale(), 1e-3);
  EXPECT_LT(rel_error(hit.properties().inertia_G_kgm2, clean.properties().inertia_G_kgm2), 1e-4);
}

// EST-31: a warm start at t = 600 s from that one sample: the next update is consistent and
// the mass and inertia estimates agree with a run that saw the whole extraction (prior
// correct: within 1e-3; prior 30 % too dense: the densities learned in that one update).
TEST(Estimator, WarmStartFromOneSample) {
  for (const double factor : {1.0, 1.3}) {
    Truth truth;
    ASSERT_TRUE(truth.init(massprops::reference_config(), kDuration));
    Estimator whole, warm;
    ASSERT_TRUE(whole.init(scaled_prior(factor, -1), Config{}, kDt).ok());
    ASSERT_TRUE(warm.init(scaled_prior(factor, -1), Config{}, kDt).ok());
    const int restart = static_cast<int>(600.0 / kDt);
    for (int k = 1; k <= restart + 100; ++k) {
      const DrillSample s = truth.sample(k * kDt);
      ASSERT_EQ(whole.update(&s), Status::kOk);
      if (k < restart) continue;
      if (k == restart) {
        ASSERT_TRUE(warm.warm_start(s, 0.01));
      }
      ASSERT_EQ(warm.update(&s), Status::kOk);
      EXPECT_FALSE(warm.inconsistent()) << factor << " k " << k;
      if (k == restart) {
        std::printf("warm start, prior x%.1f: mass %.6e (whole run %.6e), I_G error %.3e\n", factor,
                    warm.properties().mass_kg, whole.properties().mass_kg,
                    rel_error(warm.properties().inertia_G_kgm2, whole.properties().inertia_G_kgm2));
      }
    }
    const massprops::MassProperties p = truth.props((restart + 100) * kDt);
    EXPECT_NEAR(warm.properties().mass_kg, whole.properties().mass_kg, 1e-3 * p.mass_kg) << factor;
    EXPECT_LT(rel_error(warm.properties().inertia_G_kgm2, p.inertia_G_kgm2), 3e-3) << factor;
    EXPECT_LT(rel_error(whole.properties().inertia_G_kgm2, p.inertia_G_kgm2), 3e-3) << factor;
  }
  Estimator cold;
  ASSERT_TRUE(cold.init(massprops::reference_config(), Config{}, kDt).ok());
  EXPECT_FALSE(cold.warm_start(DrillSample{-22.0, 0.0, 0.0, 0.0}, 0.01));  // nothing drilled yet
}

// EST-32: a drill sensor at 1 Hz (samples every tenth cycle, none between): the core and the
// arrived masses are dead-reckoned between samples, so the inertia estimate follows the truth
// as closely as at 10 Hz and never steps by more than the 10 Hz estimate does in a second.
TEST(Estimator, SlowSensorIsDeadReckoned) {
  Truth truth;
  ASSERT_TRUE(truth.init(massprops::reference_config(), kDuration));
  Estimator fast, slow;
  ASSERT_TRUE(fast.init(massprops::reference_config(), Config{}, kDt).ok());
  ASSERT_TRUE(slow.init(massprops::reference_config(), Config{}, kDt).ok());
  double worst_fast = 0.0, worst_slow = 0.0;
  const int n = static_cast<int>(kDuration / kDt);
  for (int k = 1; k <= n; ++k) {
    const double t = k * kDt;
    const DrillSample s = truth.sample(t);
    ASSERT_EQ(fast.update(&s), Status::kOk);
    ASSERT_EQ(slow.update(k % 10 == 0 ? &s : nullptr), Status::kOk) << t;
    EXPECT_FALSE(slow.inconsistent()) << t;
    if (t < 120.0) continue;
    const Mat3 truth_I = truth.props(t).inertia_G_kgm2;
    worst_fast = std::max(worst_fast, rel_error(fast.properties().inertia_G_kgm2, truth_I));
    worst_slow = std::max(worst_slow, rel_error(slow.properties().inertia_G_kgm2, truth_I));
  }
  std::printf("I_G error (t >= 120 s): 10 Hz %.3e, 1 Hz %.3e\n", worst_fast, worst_slow);
  EXPECT_LT(worst_slow, 1e-3);
  EXPECT_LT(worst_slow, 3.0 * worst_fast + 1e-4);
}

// EST-33: load cells that cannot read below zero (noise clipped at 0, as real cells report):
// while the arrived mass is within a few tens of sigmas of zero the cells mostly weigh their
// own noise, and the densities must not learn from it. With the correct prior the zone scales
// stay within 10 % of 1 through the first arrivals (44 % when the cells' noise floor was
// learned from; what is left is the first readings' own statistics); with the rock 30 %
// lighter than the prior they still learn it by the end.
TEST(Estimator, ClippedLoadCellsDoNotLearnNoise) {
  for (const double factor : {1.0, 1.0 / 0.7}) {
    Truth truth;
    ASSERT_TRUE(truth.init(massprops::reference_config(), kDuration));
    Estimator est;
    ASSERT_TRUE(est.init(scaled_prior(factor, -1), Config{}, kDt).ok());
    Noise noise;
    double worst_early = 0.0;
    const int n = static_cast<int>(kDuration / kDt);
    for (int k = 1; k <= n; ++k) {
      const double t = k * kDt;
      DrillSample s = truth.sample(t);
      s.stored_kg = std::max(0.0, s.stored_kg + noise.normal());
      s.discarded_kg = std::max(0.0, s.discarded_kg + noise.normal());
      ASSERT_EQ(est.update(&s), Status::kOk);
      if (t <= 60.0) {
        for (int z = 0; z < est.zone_count(); ++z)
          worst_early = std::max(worst_early, std::abs(est.zone_scale(z) * factor - 1.0));
      }
    }
    std::printf("prior x%.3f, clipped cells: worst zone-scale error t <= 60 s %.3e, crossed scale at end %.5f\n",
                factor, worst_early, est.crossed_density_scale());
    if (factor == 1.0) {
      EXPECT_LT(worst_early, 0.1);
    }
    EXPECT_NEAR(est.crossed_density_scale() * factor, 1.0, 3e-3) << factor;
  }
}

// EST-05: the per-zone prior mass extracted matches the model's core mass bookkeeping.
TEST(Estimator, ExtractedPriorMassMatchesModel) {
  Estimator est;
  ASSERT_TRUE(est.init(massprops::reference_config(), Config{}, kDt).ok());
  massprops::Model m;
  ASSERT_TRUE(m.init(massprops::reference_config()).ok());
  for (double z : {-22.0, -21.0, -19.5, -10.0, -2.0, 0.0}) {
    const double out = m.initial_core_mass_kg() - m.core_mass_at_kg(z);
    EXPECT_NEAR(est.extracted_prior_mass_kg(z).sum(), out, 1e-9 * m.initial_core_mass_kg()) << z;
  }
  EXPECT_EQ(est.zone_count(), 3);  // R3's two boxes share a density: one zone
}

// EST-06: without samples the core position is dead-reckoned and the model stays valid.
TEST(Estimator, DeadReckonsWithoutSamples) {
  Estimator est;
  ASSERT_TRUE(est.init(massprops::reference_config(), Config{}, kDt).ok());
  DrillSample s{-21.0, 0.01, 0.0, 0.0};
  ASSERT_EQ(est.update(&s), Status::kOk);
  const double lift = est.lift_m();
  ASSERT_EQ(est.update(nullptr), Status::kOk);
  EXPECT_NEAR(est.lift_m() - lift, 0.01 * kDt, 1e-12);
}

// EST-07: bad tuning is refused at init.
TEST(Estimator, RejectsBadTuning) {
  Estimator est;
  Config cfg;
  cfg.capture_gain = 0.0;
  EXPECT_FALSE(est.init(massprops::reference_config(), cfg, kDt).ok());
  EXPECT_EQ(est.update(nullptr), Status::kNotInitialised);
}

// A drill sensor at rate_hz seen through the cycle: each cycle gets the newest sample taken
// by then (or none), dated by its true age when `aligned`, else taken as the cycle's. Returns
// the rms cycle-to-cycle change of what the feed-forward uses, |d(h')| + |d(I_G')| w0 with
// |w0| = 1e-3 rad/s [N m], over 120 s to the end.
double feedforward_roughness_Nm(double rate_hz, bool aligned) {
  Truth truth;
  EXPECT_TRUE(truth.init(massprops::reference_config(), kDuration));
  Estimator est;
  EXPECT_TRUE(est.init(massprops::reference_config(), Config{}, kDt).ok());
  const double period = 1.0 / rate_hz;
  long last = -1;
  double sum2 = 0.0;
  int n = 0;
  massprops::MassProperties prev;
  for (int k = 1; k <= static_cast<int>(kDuration / kDt); ++k) {
    const double t = k * kDt;
    const long newest = static_cast<long>(std::floor(t / period + 1e-9));
    DrillSample s{};
    const bool fresh = newest > last;
    if (fresh) {
      last = newest;
      const double taken = static_cast<double>(newest) * period;
      s = truth.sample(taken);
      s.age_s = aligned ? t - taken : 0.0;
    }
    EXPECT_EQ(est.update(fresh ? &s : nullptr), Status::kOk);
    const massprops::MassProperties& p = est.properties();
    if (t > 120.0) {
      const double d = (p.h_rel_rate_Nm - prev.h_rel_rate_Nm).norm() +
                       1e-3 * (p.inertia_G_rate_kgm2ps - prev.inertia_G_rate_kgm2ps).norm();
      sum2 += d * d;
      ++n;
    }
    prev = p;
  }
  return std::sqrt(sum2 / std::max(n, 1));
}

// EST-34: a drill sensor whose rate does not divide the cycle's (7.3, 13.7 Hz), its samples
// dated by their ages, gives the feed-forward's inputs as smooth as a sensor in step with the
// cycle (10 Hz); taken as the cycle's samples they are far rougher.
TEST(Estimator, SampleAgesAlignIncommensurateSensors) {
  const double in_step = feedforward_roughness_Nm(10.0, true);
  for (const double rate_hz : {7.3, 13.7}) {
    const double aligned = feedforward_roughness_Nm(rate_hz, true);
    const double as_cycle = feedforward_roughness_Nm(rate_hz, false);
    std::printf("%.1f Hz: feed-forward input roughness %.3g N m aligned, %.3g as the cycle's "
                "(10 Hz: %.3g)\n", rate_hz, aligned, as_cycle, in_step);
    EXPECT_LE(aligned, 3.0 * in_step + 0.05) << rate_hz;
    EXPECT_GE(as_cycle, 10.0 * aligned) << rate_hz;
  }
}

}  // namespace
}  // namespace spinhold::estimator
