// Zero transit (the thesis's teleport, issue 15): the closed loop against the floor that
// anticipation of the interface jump allows, computed from the truth (docs/sdd/feedforward.md
// FF-15, docs/robustness.md "Zero transit").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "fsw/feedforward/anticipation.hpp"
#include "sim/profiles/profiles.hpp"
#include "sim/simulator/simulator.hpp"
#include "test/integration/sim/loop_fixture.hpp"

namespace sim = spinhold::simulator;
namespace st = spinhold::simulator::testing;
namespace mp = spinhold::massprops;
using spinhold::Mat3;
using spinhold::Vec3;

namespace {

constexpr const char* kScenario = SPINHOLD_SOURCE_DIR "/sim/scenarios/zero-transit.toml";

struct TruthJump {
  double t_s{0.0};
  Vec3 dh_Nms{Vec3::Zero()};
  double spin_jump_radps{0.0};  // |I_G^-1 dh|: the spin's jump at constant H
};

// The truth plant's jump of h at a profile time: its two one-sided limits (docs/model.md §3),
// at the true I_G there (continuous).
TruthJump truth_jump(const mp::Model& model, const mp::Profiles& prof, double t_s) {
  mp::MassProperties before, after;
  EXPECT_EQ(prof.evaluate(model, t_s, mp::Side::kBefore, before), mp::Status::kOk);
  EXPECT_EQ(prof.evaluate(model, t_s, mp::Side::kAfter, after), mp::Status::kOk);
  TruthJump j;
  j.t_s = t_s;
  j.dh_Nms = after.h_rel_Nms - before.h_rel_Nms;
  j.spin_jump_radps = before.inertia_G_kgm2.ldlt().solve(j.dh_Nms).norm();
  return j;
}

}  // namespace

// FF-15: the zero-transit reference extraction peaks within 1.2x of the floor 1/2 |I^-1 dh|/|w0|
// (the largest over the truth's interface jumps), with no SAFE entry and no actuator alarm.
TEST(ZeroTransit, PeakWithinTwelveTenthsOfTheAnticipationFloor) {
  const auto s = spinhold::scenario::load_scenario(kScenario);
  ASSERT_EQ(s.config.transfer.transit_time_s, 0.0);

  // The floor from the truth: the scenario's own body and profiles.
  mp::Model model;
  ASSERT_TRUE(model.init(s.config).ok());
  mp::Profiles prof;
  ASSERT_TRUE(prof.init(model, s.profile).ok());
  ASSERT_GE(prof.interface_count(), 1);
  TruthJump worst;
  for (int i = 0; i < prof.interface_count(); ++i) {
    const TruthJump j = truth_jump(model, prof, prof.interface_time_s(i));
    std::printf("VALIDATION zero_transit interface %d at %.2f s: |dh| = %.4g N m s, "
                "|I^-1 dh| = %.4g rad/s\n",
                i, j.t_s + s.profile_start_s, j.dh_Nms.norm(), j.spin_jump_radps);
    if (j.spin_jump_radps > worst.spin_jump_radps) worst = j;
  }
  // From rest there is no start-up jump (the flow starts at zero); a start at speed would
  // add one no plan can anticipate (the FSW does not know when the drill starts).
  EXPECT_LT(truth_jump(model, prof, 0.0).dh_Nms.norm(), 1e-9 * worst.dh_Nms.norm());
  // The thesis's scaled start, v0 = 1e-2 (120/T) m/s, a0 = 1.5e-4 (120/T)^2 m/s^2: its
  // start-up jump's floor is all of |I^-1 dh0|/|w0| (reported in docs/robustness.md).
  mp::ProfileParams moving = s.profile;
  const double k = 120.0 / moving.duration_s;
  moving.start_rate_mps = 1e-2 * k;
  moving.start_accel_mps2 = 1.5e-4 * k * k;
  mp::Profiles moving_prof;
  ASSERT_TRUE(moving_prof.init(model, moving).ok());
  const TruthJump start = truth_jump(model, moving_prof, 0.0);

  const auto cfg = sim::load_fsw_config(s.sim.fsw_config);
  sim::InprocLink link(cfg, st::reference_design());
  sim::RunOptions o;
  o.cycle_s = cfg.sample_time_s;
  std::ostringstream csv, log;
  const nlohmann::json summary = sim::run_closed_loop(s, s.sim.params, link, o, {&csv, &log});
  const double w0 = summary["omega0_norm_radps"].get<double>();
  const double floor = 0.5 * worst.spin_jump_radps / w0;
  const double peak = summary["rate_error"]["peak_rel"].get<double>();
  std::printf("VALIDATION zero_transit peak |w - w_ref,true|/|w0| = %.4g at %.1f s, "
              "floor 1/2 |I^-1 dh|/|w0| = %.4g, ratio %.4f; impulse %.4g N m s (ideal ff %.4g), "
              "peak torque %.4g N m\n",
              peak, summary["rate_error"]["peak_t_s"].get<double>(), floor, peak / floor,
              summary["angular_impulse_Nms"]["applied"].get<double>(),
              summary["angular_impulse_Nms"]["ideal_feedforward"].get<double>(),
              summary["peak_applied_torque_Nm"].get<double>());
  std::printf("VALIDATION zero_transit dh = (%.4g, %.4g, %.4g) N m s: ramp %.3g s at "
              "anticipation.torque_fraction %.2f\n",
              worst.dh_Nms.x(), worst.dh_Nms.y(), worst.dh_Nms.z(),
              spinhold::feedforward::ramp_s(cfg.anticipation, worst.dh_Nms,
                                            cfg.limits.torque_limit_Nm),
              cfg.anticipation.torque_fraction);
  std::printf("VALIDATION zero_transit start from v0 = %.3g m/s: |dh0| = %.4g N m s, "
              "|I^-1 dh0|/|w0| = %.4g (not anticipated: the drill's start is not known)\n",
              moving.start_rate_mps, start.dh_Nms.norm(), start.spin_jump_radps / w0);
  EXPECT_LE(peak, 1.2 * floor);
  EXPECT_LE(summary["peak_applied_torque_Nm"].get<double>(), 1000.0);
  bool active = false;
  for (const auto& t : summary["mode_transitions"]) {
    if (t["to"].get<int>() == 1) active = true;
    EXPECT_NE(t["to"].get<int>(), 2) << "safe mode at t = " << t["t_s"].get<double>();
  }
  EXPECT_TRUE(active);
  // The FDI raised nothing, active or latched (kFaultActuator, STAT_Faults' two halves).
  const auto bits = summary["final_fault_bits"].get<std::uint32_t>();
  EXPECT_EQ(bits & ((1u << 14) | (1u << 30)), 0u) << "fault bits " << bits;
}
