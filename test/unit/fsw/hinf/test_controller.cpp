// Flight runtime of the H∞ controller (docs/sdd/hinf.md), driven by the committed reference
// design. Frequency-response equality with the ground synthesis is tested on the ground side
// (test/unit/sim/synth/test_runtime_vs_ground.cpp, HINF-07).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "fsw/hinf/controller.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"

namespace spinhold::hinf {
namespace {

const Design& ref() { return generated::kReference; }
const Vec3 kBig{1e12, 1e12, 1e12};

// HINF-01: the committed design is consistent.
TEST(HinfRuntime, ReferenceDesignIsConsistent) {
  EXPECT_EQ(check_design(ref()), Status::kOk);
  EXPECT_DOUBLE_EQ(ref().sample_time_s, 0.1);
  Design bad = ref();
  bad.order = kMaxOrder + 1;
  EXPECT_EQ(check_design(bad), Status::kBadDesign);
  bad = ref();
  bad.obs_a[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_design(bad), Status::kBadDesign);
}

// HINF-02: zero error from the zero state gives zero torque and stays at zero.
TEST(HinfRuntime, ZeroInZeroOut) {
  State s = reset();
  for (int k = 0; k < 10; ++k) {
    State next;
    Output o;
    ASSERT_EQ(step(ref(), s, Vec3::Zero(), kBig, next, o), Status::kOk);
    EXPECT_EQ(o.torque_Nm, Vec3::Zero());
    s = next;
  }
}

// HINF-03: sign convention. A positive rate error must produce a torque that reduces it:
// with δω = +e_i held, the torque on axis i becomes negative (the plant is ω' ≈ I⁻¹ τ).
TEST(HinfRuntime, TorqueOpposesRateError) {
  for (int i = 0; i < 3; ++i) {
    State s = reset();
    Output o;
    const Vec3 e = 1e-6 * Vec3::Unit(i);
    for (int k = 0; k < 20; ++k) {
      State next;
      ASSERT_EQ(step(ref(), s, e, kBig, next, o), Status::kOk);
      s = next;
    }
    EXPECT_LT(o.torque_Nm[i], 0.0) << "axis " << i;
    EXPECT_LT(o.torque_Nm.dot(e), 0.0) << "axis " << i;   // the error's kinetic energy decreases
  }
}

// HINF-04: per-axis saturation, mask, and the unsaturated request reported.
TEST(HinfRuntime, SaturatesPerAxis) {
  State s = reset();
  State next;
  Output o;
  const Vec3 limit(1.0, 1e9, 0.0);
  ASSERT_EQ(step(ref(), s, Vec3(1e-4, 1e-4, 1e-4), limit, next, o), Status::kOk);
  EXPECT_EQ(std::abs(o.torque_Nm[0]), 1.0);
  EXPECT_EQ(o.torque_Nm[1], o.unsaturated_torque_Nm[1]);
  EXPECT_EQ(o.torque_Nm[2], 0.0);
  EXPECT_EQ(o.saturated_axes, 0b101);
  EXPECT_GT(std::abs(o.unsaturated_torque_Nm[0]), 1.0);
}

// HINF-05: anti-windup. Closed loop on the rate plant I ω' = τ with a large initial error and
// a tight torque limit: the runtime (saturated torque fed back) recovers with little overshoot,
// while the same controller fed its own unsaturated request (saturation done outside, the
// classic windup) overshoots many times more.
double overshoot(bool anti_windup) {
  const Vec3 inertia(5.52e8, 5.754e8, 1.496e8);   // close to the reference principal moments
  const Vec3 limit(50.0, 50.0, 50.0);
  Vec3 h = inertia.cwiseProduct(Vec3(1e-4, 0.0, 0.0));   // angular-momentum error
  State s = reset();
  double worst = 0.0;
  for (int k = 0; k < 80000; ++k) {   // 8000 s
    const Vec3 dw = h.cwiseQuotient(inertia);
    State next;
    Output o;
    EXPECT_EQ(step(ref(), s, dw, anti_windup ? limit : kBig, next, o), Status::kOk);
    const Vec3 applied = o.torque_Nm.cwiseMax(-limit).cwiseMin(limit);
    h += ref().sample_time_s * applied;
    s = next;
    worst = std::max(worst, -dw.x());
  }
  EXPECT_LT(std::abs(h.x() / inertia.x()), 1e-8);   // it does converge in both cases
  return worst / 1e-4;
}

TEST(HinfRuntime, NoWindupUnderSaturation) {
  const double with_aw = overshoot(true);
  const double without = overshoot(false);
  std::printf("overshoot: anti-windup %g, windup %g\n", with_aw, without);
  EXPECT_LT(with_aw, 0.05);
  EXPECT_GT(without, 5.0 * with_aw);
}

// HINF-06: bumpless start: first output equals the requested torque.
TEST(HinfRuntime, BumplessInit) {
  const Vec3 t0(12.5, -3.0, 0.75);
  State s;
  ASSERT_EQ(bumpless_init(ref(), t0, s), Status::kOk);
  State next;
  Output o;
  ASSERT_EQ(step(ref(), s, Vec3::Zero(), kBig, next, o), Status::kOk);
  EXPECT_NEAR((o.torque_Nm - t0).norm(), 0.0, 1e-9 * t0.norm());
  EXPECT_EQ(bumpless_init(ref(), Vec3(std::nan(""), 0, 0), s), Status::kNonFiniteInput);
}

// HINF-08: bad inputs raise a fault, leave the state untouched and output zero torque.
TEST(HinfRuntime, FaultsOnBadInput) {
  State s;
  ASSERT_EQ(bumpless_init(ref(), Vec3(1.0, 2.0, 3.0), s), Status::kOk);
  State next;
  Output o;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(step(ref(), s, Vec3(nan, 0, 0), kBig, next, o), Status::kNonFiniteInput);
  EXPECT_EQ(next.w1, s.w1);
  EXPECT_EQ(o.torque_Nm, Vec3::Zero());
  EXPECT_EQ(step(ref(), s, Vec3::Zero(), Vec3(1, -1, 1), next, o), Status::kBadLimit);
  EXPECT_EQ(step(ref(), s, Vec3::Zero(), Vec3(1, inf, 1), next, o), Status::kBadLimit);
  EXPECT_EQ(step(ref(), s, Vec3::Zero(), Vec3(1, nan, 1), next, o), Status::kBadLimit);
  State corrupt = s;
  corrupt.observer[2] = inf;
  EXPECT_EQ(step(ref(), corrupt, Vec3::Zero(), kBig, next, o), Status::kNonFiniteInput);
  Design bad = ref();
  bad.order = 0;
  EXPECT_EQ(step(bad, s, Vec3::Zero(), kBig, next, o), Status::kBadDesign);
}

// HINF-09: bit-identical for identical inputs.
TEST(HinfRuntime, Deterministic) {
  State a = reset();
  State b = reset();
  for (int k = 0; k < 200; ++k) {
    const Vec3 e(1e-6 * std::sin(0.1 * k), 2e-6 * std::cos(0.07 * k), -1e-6);
    State na;
    State nb;
    Output oa;
    Output ob;
    ASSERT_EQ(step(ref(), a, e, Vec3(30, 30, 30), na, oa), Status::kOk);
    ASSERT_EQ(step(ref(), b, e, Vec3(30, 30, 30), nb, ob), Status::kOk);
    ASSERT_EQ(oa.torque_Nm, ob.torque_Nm);
    a = na;
    b = nb;
  }
  EXPECT_EQ(a.observer, b.observer);
}

}  // namespace
}  // namespace spinhold::hinf
