// Campaign runs in process: determinism across job counts and run subsets, --run K, open loop
// (docs/sdd/campaign.md, docs/sdd/sim.md SIM-16).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fsw/hinf/generated/reference_controller.hpp"
#include "sim/campaign/report.hpp"
#include "sim/campaign/runner.hpp"
#include "sim/campaign/spec.hpp"
#include "sim/scenario/scenario.hpp"
#include "sim/simulator/link.hpp"
#include "sim/simulator/session.hpp"
#include "sim/simulator/simulator.hpp"
#include "sim/simulator/truth.hpp"

namespace cp = spinhold::campaign;
namespace sim = spinhold::simulator;

namespace {

const std::string kDir = std::string(SPINHOLD_SOURCE_DIR) + "/sim/campaigns/";

// A short campaign over a few of robust.toml's dispersions (60 s of extraction).
cp::Campaign short_campaign() {
  return cp::parse_campaign(
      "[campaign]\nname = \"short\"\nseed = 99\nruns = 6\nduration_s = 60\n"
      "scenario = \"../scenarios/reference.toml\"\n"
      "[patch.scenario.sim]\nstandby_s = 15.0\n"  // the run is shorter than the calibration
      "[[dispersion]]\nscenario = \"body.box[0].density_kgpm3\"\napply = \"scale\"\n"
      "dist = \"uniform\"\nmin = 0.7\nmax = 1.3\n"
      "[[dispersion]]\nscenario = \"sensors.gyro.bias_radps\"\ndist = \"normal\"\n"
      "mean = 0\nsigma = 1e-7\nmin = -3e-7\nmax = 3e-7\n"
      "[[dispersion]]\nscenario = \"thrusters.latency_cycles\"\ndist = \"uniform-int\"\n"
      "min = 1\nmax = 3\n"
      "[[dispersion]]\nscenario = \"sensors.drill.rate_hz\"\ndist = \"uniform\"\n"
      "min = 5\nmax = 20\n",
      kDir + "short.toml");
}

}  // namespace

// CMP-04, CMP-08, CMP-13: the same rows bit for bit for 1 and 3 threads, and for a run done in
// a subset of the indices (a shard) as in the whole.
TEST(CampaignRuns, ResultsAreIdenticalForAnyJobCountAndSubset) {
  const cp::Campaign c = short_campaign();
  const auto info = cp::info_of(c);
  const std::vector<int> all = {0, 1, 2, 3, 4, 5};
  const auto one = cp::run_many(c, all, 1);
  const auto three = cp::run_many(c, all, 3);
  for (const auto& r : one) ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(cp::format_jsonl(info, one), cp::format_jsonl(info, three));
  const auto odd = cp::run_many(c, {1, 3, 5}, 2);
  EXPECT_EQ(cp::format_jsonl(info, odd), cp::format_jsonl(info, {one[1], one[3], one[5]}));
  // Runs differ from one another (the draws reach the runs).
  EXPECT_NE(one[0].metrics[cp::kPeakErrorRel], one[1].metrics[cp::kPeakErrorRel]);
  // Through runs.jsonl and back: the same results (what merge and MPI rely on).
  for (const auto& r : one) {
    const auto back = cp::result_from_json(cp::to_json(r, info.drawn), info.drawn);
    EXPECT_EQ(cp::to_json(back, info.drawn).dump(), cp::to_json(r, info.drawn).dump());
    // NaN (a figure without a value, e.g. cycles_to_recover without a fault window) stays NaN.
    for (std::size_t i = 0; i < r.metrics.size(); ++i) {
      if (std::isnan(back.metrics[i]) && std::isnan(r.metrics[i])) continue;
      EXPECT_EQ(back.metrics[i], r.metrics[i]) << cp::metric_names()[i];
    }
  }
}

// CMP-09: run K alone (resolved again, from its resolved scenario text through the ordinary
// scenario reader and `spinhold sim`'s loop) gives the campaign's numbers.
TEST(CampaignRuns, RunAloneReproducesTheCampaignsRow) {
  const cp::Campaign c = short_campaign();
  const auto in_campaign = cp::run_many(c, {0, 1, 2, 3, 4}, 2);
  const cp::ResolvedRun run = cp::resolve_run(c, 4);
  const auto alone = cp::run_one(c, run);
  const auto info = cp::info_of(c);
  EXPECT_EQ(cp::to_json(alone, info.drawn).dump(), cp::to_json(in_campaign[4], info.drawn).dump());
  // The resolved scenario through the simulator directly, as `spinhold sim --inproc` runs it.
  const auto s = spinhold::scenario::parse_scenario(run.scenario_toml, kDir + "run4.toml");
  sim::InprocLink link(run.config, spinhold::hinf::generated::kReference);
  sim::RunOptions o;
  o.cycle_s = run.config.sample_time_s;
  const auto summary = sim::run_closed_loop(s, s.sim.params, link, o, {});
  EXPECT_EQ(summary["rate_error"]["peak_rel"].get<double>(),
            in_campaign[4].metrics[cp::kPeakErrorRel]);
}

// SIM-16: open loop, nothing drilled (the profile starts after the run): the body's motion is
// the torque-free motion, so the error against the truth reference (integrated separately) is
// at rounding level; the FSW ran all along (it reports its modes).
TEST(OpenLoop, WithoutExtractionTheBodyFollowsTheTorqueFreeReference) {
  auto s = spinhold::scenario::load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
  s.profile_start_s = 1000.0;
  const auto cfg = sim::load_fsw_config(SPINHOLD_SOURCE_DIR "/sim/fsw-config/reference.cfg");
  sim::InprocLink link(cfg, spinhold::hinf::generated::kReference);
  sim::RunOptions o;
  o.cycle_s = cfg.sample_time_s;
  o.duration_s = 600.0;
  o.open_loop = true;
  const auto summary = sim::run_closed_loop(s, s.sim.params, link, o, {});
  EXPECT_LT(summary["rate_error"]["peak_rel"].get<double>(), 1e-9);
  EXPECT_EQ(summary["peak_applied_torque_Nm"].get<double>(), 0.0);
  EXPECT_TRUE(summary["open_loop"].get<bool>());
}

// SIM-16: open loop of the reference extraction: the perturbation the controller removes
// (peak ~0.163 of |omega0|), and the same motion as the truth plant integrated alone with zero
// torque on a finer step with exact mass properties (another route through the plant).
TEST(OpenLoop, ReferenceExtractionMatchesThePlantsTorqueFreeIntegration) {
  const auto s =
      spinhold::scenario::load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
  const auto cfg = sim::load_fsw_config(SPINHOLD_SOURCE_DIR "/sim/fsw-config/reference.cfg");
  sim::InprocLink link(cfg, spinhold::hinf::generated::kReference);
  sim::RunOptions o;
  o.cycle_s = cfg.sample_time_s;
  o.open_loop = true;
  const auto summary = sim::run_closed_loop(s, s.sim.params, link, o, {});
  const double peak = summary["rate_error"]["peak_rel"].get<double>();
  std::printf("open loop: peak |w - w_ref|/|w0| = %.6g at t = %.1f s\n", peak,
              summary["rate_error"]["peak_t_s"].get<double>());
  EXPECT_NEAR(peak, 0.163, 0.002);

  // The plant alone: 0.025 s steps, exact mass properties at every step end and middle.
  sim::Truth truth(s, s.sim.params.plant, 0.025, -s.sim.params.standby_s,
                   spinhold::plant::Midpoint::kExact, 0.0);
  double alone = 0.0;
  const double w0 = truth.omega0_norm();
  const int cycles = static_cast<int>(std::lround((s.run.duration_s + s.sim.params.standby_s) / 0.1));
  for (int k = 0; k < cycles; ++k) {
    const sim::TruthSample t = truth.sample();
    alone = std::max(alone, (t.omega_radps - t.omega_ref_radps).norm() / w0);
    truth.advance_to(-s.sim.params.standby_s + 0.1 * (k + 1), spinhold::Vec3::Zero());
  }
  std::printf("plant alone: peak %.9g, difference %.3g of |w0|\n", alone, peak - alone);
  EXPECT_NEAR(peak, alone, 1e-8);
}
