// Tests for fsw/feedforward/anticipation (requirements FF-10..FF-14 in docs/sdd/feedforward.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fsw/feedforward/anticipation.hpp"
#include "fsw/task/config_parser.hpp"

namespace spinhold::feedforward {
namespace {

task::FswConfig load(const char* name, double transit_time_s) {
  std::ifstream f(std::string(SPINHOLD_SOURCE_DIR "/sim/fsw-config/") + name);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  task::FswConfig c;
  task::ConfigError err;
  EXPECT_TRUE(task::parse_config(text.data(), text.size(), c, err)) << err.line << " " << err.key;
  c.prior.transfer.transit_time_s = transit_time_s;
  return c;
}

struct Fixture {
  explicit Fixture(double transit_time_s) : cfg(load("zero-transit.cfg", transit_time_s)) {
    EXPECT_TRUE(model.init(cfg.prior).ok());
    // The -20 m interface reaches the mouth when the core bottom is at zeta_low + 20 = -2 m.
    face_z_m = model.core_bottom_min_z_m() - model.zeta_boundary_m(1);
  }
  // The state with the core bottom at z, moving at rate, on the initial body's I_G and d_G.
  MouthState at(double z_m, double rate_mps, double accel_mps2 = 0.0) const {
    MouthState s;
    s.core_bottom_z_m = z_m;
    s.core_bottom_rate_mps = rate_mps;
    s.core_bottom_accel_mps2 = accel_mps2;
    s.stored_fraction = 0.7;
    s.barycenter_m = model.initial().barycenter_m;
    s.inertia_kgm2 = model.initial().inertia_G_kgm2;
    return s;
  }
  task::FswConfig cfg;
  massprops::Model model;
  double face_z_m{0.0};
};

constexpr double kDt = 0.1;
constexpr double kRate = 0.0184;  // the reference profile's core rate at the interface [m/s]

struct Cycle {
  Offset off;
  Vec3 h_jumps_Nms;  // the model's jump of h so far (what the estimator's h carries)
  MouthState state;
};

// The core at a constant rate from 60 s before the face to 60 s after it.
std::vector<Cycle> run(const Fixture& fx, Anticipation& a) {
  std::vector<Cycle> out;
  Vec3 h = Vec3::Zero();
  int seg = -1;
  for (int k = 0; k <= 1200; ++k) {
    const double z = fx.face_z_m + kRate * (k * kDt - 60.0 + 0.037);  // the face mid-cycle
    const MouthState s = fx.at(z, kRate);
    const int now = fx.model.segment_at(fx.model.core_bottom_min_z_m() - z);
    if (seg >= 0 && now < seg) h += jump_of_h_Nms(fx.model, seg, now, s);
    seg = now;
    out.push_back({plan(a, fx.model, s, fx.cfg.anticipation, fx.cfg.limits.torque_limit_Nm, kDt),
                   h, s});
  }
  return out;
}

}  // namespace

// FF-11: the closed-form jump equals the model's own one-sided limits of h (evaluate() with the
// segment above and below the face at the mouth), an independent route through the model.
TEST(Anticipation, JumpMatchesTheModelsOneSidedLimits) {
  const Fixture fx(0.0);
  massprops::ExtractionState st{};
  st.core_bottom_z_m = fx.face_z_m;
  st.core_bottom_rate_mps = kRate;
  st.core_bottom_accel_mps2 = -8.7e-5;
  st.stored_fraction = 0.7;
  st.stored_fraction_rate_ps = 1e-3;
  st.store.arrived_kg = 3.0e5;
  st.discard.arrived_kg = 2.0e5;
  massprops::MassProperties before, after;
  st.mouth_segment = 1;
  ASSERT_EQ(fx.model.evaluate(st, before), massprops::Status::kOk);
  st.mouth_segment = 0;
  ASSERT_EQ(fx.model.evaluate(st, after), massprops::Status::kOk);
  MouthState s = fx.at(fx.face_z_m, kRate);
  s.barycenter_m = before.barycenter_m;
  const Vec3 want = after.h_rel_Nms - before.h_rel_Nms;
  const Vec3 got = jump_of_h_Nms(fx.model, 1, 0, s);
  std::printf("VALIDATION anticipation jump |dh| = %.5g N m s, closed form vs model %.2e\n",
              want.norm(), (got - want).norm() / want.norm());
  EXPECT_GT(want.norm(), 1e3);
  EXPECT_LE((got - want).norm(), 1e-12 * want.norm());
}

// FF-12: through the face the plan's torque gives the jump's impulse, the momentum the
// feedback tracks (offset + the model's h) has no step, the offset peaks at dh/2 (the spin's
// at |I^-1 dh|/2) with +dh/2 before and -dh/2 after, the ramp's torque stays within the
// configured share of the limit, and the FDI window is the configured one.
TEST(Anticipation, PlanGivesTheJumpsImpulseAndHalfItsSpinChange) {
  const Fixture fx(0.0);
  Anticipation a;
  const std::vector<Cycle> cycles = run(fx, a);
  const Vec3 dh = cycles.back().h_jumps_Nms;
  ASSERT_GT(dh.norm(), 1e3);
  const double ramp = ramp_s(fx.cfg.anticipation, dh, fx.cfg.limits.torque_limit_Nm);
  const Vec3 spin_jump = fx.model.initial().inertia_G_kgm2.ldlt().solve(dh);
  Vec3 impulse = Vec3::Zero();
  double peak_c = 0.0, peak_d = 0.0, worst_step = 0.0, worst_torque_share = 0.0;
  int near = 0;
  for (std::size_t k = 0; k < cycles.size(); ++k) {
    const Offset& o = cycles[k].off;
    peak_c = std::max(peak_c, o.momentum_Nms.norm());
    peak_d = std::max(peak_d, o.rate_radps.norm());
    near += o.near_jump ? 1 : 0;
    const Vec3 torque = fx.model.initial().inertia_G_kgm2 * o.accel_radps2;  // c' (I' = 0)
    impulse += kDt * torque;
    worst_torque_share = std::max(
        worst_torque_share, torque.cwiseAbs().cwiseQuotient(fx.cfg.limits.torque_limit_Nm).maxCoeff());
    if (k > 0) {
      const Vec3 before = cycles[k - 1].off.momentum_Nms + cycles[k - 1].h_jumps_Nms;
      const Vec3 now = o.momentum_Nms + cycles[k].h_jumps_Nms;
      worst_step = std::max(worst_step, (now - before).norm());
    }
    // Sign: +dh/2 side before the face, -dh/2 side after it.
    if (!o.momentum_Nms.isZero(0.0)) {
      EXPECT_EQ(o.momentum_Nms.dot(dh) > 0.0, cycles[k].h_jumps_Nms.isZero(0.0)) << k;
    }
  }
  std::printf("VALIDATION anticipation ramp %.3g s, impulse error %.2e, peak offset %.5f of dh/2, "
              "spin %.5f of |I^-1 dh|/2, largest step of c + h %.2e of |dh|, torque share %.3f\n",
              ramp, (impulse - dh).norm() / dh.norm(), peak_c / (0.5 * dh.norm()),
              peak_d / (0.5 * spin_jump.norm()), worst_step / dh.norm(), worst_torque_share);
  // Sampled at the cycles, the linear ramps are off by at most a cycle at their ends.
  EXPECT_LE((impulse - dh).norm(), 2.0 * kDt / ramp * dh.norm());
  EXPECT_LE(peak_c, 0.5 * dh.norm() * (1.0 + 1e-9));
  EXPECT_GE(peak_c, 0.5 * dh.norm() * (1.0 - kDt / ramp));
  EXPECT_NEAR(peak_d, 0.5 * spin_jump.norm(), 0.5 * spin_jump.norm() * kDt / ramp);
  EXPECT_LE(worst_step, 1.5 * kDt / (2.0 * ramp) * dh.norm());  // a ramp increment, no step
  EXPECT_LE(worst_torque_share, fx.cfg.anticipation.torque_fraction * (1.0 + 1e-12));
  EXPECT_GE(ramp, fx.cfg.anticipation.min_ramp_s);
  const int window = static_cast<int>(2.0 * fx.cfg.anticipation.jump_window_s / kDt);
  EXPECT_GE(near, window);
  EXPECT_LE(near, window + 2);
  // Before the ramp and after it nothing is planned.
  EXPECT_TRUE(cycles.front().off.momentum_Nms.isZero(0.0));
  EXPECT_TRUE(cycles.back().off.momentum_Nms.isZero(0.0));
  EXPECT_EQ(a.passed_ramp_s, 0.0);
}

// FF-16: a plan started afresh at any cycle (a restart) gives the offset of the plan that ran
// through: before the face it is recomputed every cycle anyway, after it the ramp back is
// recomputed from the face above the mouth and the present rate.
TEST(Anticipation, RestartRecomputesThePlanFromTheState) {
  const Fixture fx(0.0);
  Anticipation a;
  const std::vector<Cycle> cycles = run(fx, a);
  const double scale = 0.5 * cycles.back().h_jumps_Nms.norm();
  double worst = 0.0;
  for (const Cycle& c : cycles) {
    Anticipation fresh;
    const Offset o = plan(fresh, fx.model, c.state, fx.cfg.anticipation,
                          fx.cfg.limits.torque_limit_Nm, kDt);
    worst = std::max(worst, (o.momentum_Nms - c.off.momentum_Nms).norm() / scale);
    EXPECT_LE((o.accel_radps2 - c.off.accel_radps2).norm(), 1e-9 * c.off.accel_radps2.norm() + 1e-30);
  }
  std::printf("VALIDATION anticipation restart: offset differs by %.2e of dh/2\n", worst);
  EXPECT_LE(worst, 1e-9);
}

// FF-13: with a transit time h is continuous: nothing is planned, nothing is ahead.
TEST(Anticipation, NothingPlannedWithTransit) {
  const Fixture fx(30.0);
  Anticipation a;
  for (const Cycle& c : run(fx, a)) {
    EXPECT_TRUE(c.off.momentum_Nms.isZero(0.0));
    EXPECT_TRUE(c.off.rate_radps.isZero(0.0));
    EXPECT_TRUE(c.off.accel_radps2.isZero(0.0));
    EXPECT_FALSE(c.off.near_jump);
  }
  EXPECT_FALSE(next_jump(fx.model, fx.at(fx.face_z_m - 0.1, kRate), fx.cfg.anticipation,
                         fx.cfg.limits.torque_limit_Nm)
                   .ahead);
}

// FF-10: the prediction: time to go from the lift left at the rate and acceleration, the
// rate there from them; a core that stops before the face, or stands, has nothing ahead; the
// lowest segment has no face below it.
TEST(Anticipation, PredictsTheNextFaceFromTheCoresMotion) {
  const Fixture fx(0.0);
  const Vec3 lim = fx.cfg.limits.torque_limit_Nm;
  const AnticipationConfig& cfg = fx.cfg.anticipation;
  const double lift = 0.3, v = kRate, acc = -8.7e-5;
  const Jump j = next_jump(fx.model, fx.at(fx.face_z_m - lift, v, acc), cfg, lim);
  ASSERT_TRUE(j.ahead);
  // Independent route: the quadratic's root by its textbook form, the rate by v + a t.
  const double t = (-v + std::sqrt(v * v + 2.0 * acc * lift)) / acc;
  EXPECT_NEAR(j.time_to_go_s, t, 1e-9 * t);
  const Jump at_rate_then = next_jump(fx.model, fx.at(fx.face_z_m - 1e-12, v + acc * t), cfg, lim);
  EXPECT_LE((j.dh_Nms - at_rate_then.dh_Nms).norm(), 1e-6 * j.dh_Nms.norm());
  // dh is proportional to the rate there: a core slowing down carries a smaller jump.
  EXPECT_NEAR(j.dh_Nms.norm() / at_rate_then.dh_Nms.norm(), 1.0, 1e-6);
  EXPECT_FALSE(next_jump(fx.model, fx.at(fx.face_z_m - lift, v, -v * v / lift), cfg, lim).ahead);
  EXPECT_FALSE(next_jump(fx.model, fx.at(fx.face_z_m - lift, 0.0), cfg, lim).ahead);
  EXPECT_FALSE(next_jump(fx.model, fx.at(fx.face_z_m + 0.5, v), cfg, lim).ahead);
  // A singular inertia gives no offset rather than a non-finite one.
  Anticipation a;
  MouthState bad = fx.at(fx.face_z_m - 0.01, v);
  bad.inertia_kgm2.setZero();
  const Offset o = plan(a, fx.model, bad, cfg, lim, kDt);
  EXPECT_TRUE(o.rate_radps.isZero(0.0));
  EXPECT_TRUE(o.accel_radps2.isZero(0.0));
}

// FF-14: the keys anticipation.* are range-checked by the parser, naming the key.
TEST(Anticipation, ConfigKeysAreRangeChecked) {
  EXPECT_TRUE(valid(AnticipationConfig{}));
  const char* bad[] = {"anticipation.torque_fraction = 0", "anticipation.torque_fraction = 1.5",
                       "anticipation.min_ramp_s = 0.01", "anticipation.min_ramp_s = 601",
                       "anticipation.jump_window_s = -1", "anticipation.jump_window_s = 11"};
  std::ifstream f(SPINHOLD_SOURCE_DIR "/sim/fsw-config/zero-transit.cfg");
  std::stringstream ss;
  ss << f.rdbuf();
  for (const char* line : bad) {
    const std::string text = ss.str() + line + "\n";
    task::FswConfig c;
    task::ConfigError err;
    EXPECT_FALSE(task::parse_config(text.data(), text.size(), c, err)) << line;
    const std::string key(line, std::strchr(line, ' ') - line);
    EXPECT_EQ(std::string(err.key), key) << line;
  }
  const std::string good = ss.str() + "anticipation.torque_fraction = 0.5\n";
  task::FswConfig c;
  task::ConfigError err;
  ASSERT_TRUE(task::parse_config(good.data(), good.size(), c, err));
  EXPECT_EQ(c.anticipation.torque_fraction, 0.5);
}

}  // namespace spinhold::feedforward
