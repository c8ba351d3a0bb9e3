// Flight runtime of the H∞ controller (docs/sdd/hinf.md), driven by the committed reference
// design. Frequency-response equality with the ground synthesis is tested on the ground side
// (test/unit/sim/synth/test_runtime_vs_ground.cpp, HINF-07).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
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
// classic windup) overshoots by most of the initial error.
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
  // With the saturated torque fed back it converges; wound up, it may still be swinging
  // between the limits after 8000 s (a limit cycle at the reference design's crossover).
  if (anti_windup) {
    EXPECT_LT(std::abs(h.x() / inertia.x()), 1e-8);
  }
  return worst / 1e-4;
}

TEST(HinfRuntime, NoWindupUnderSaturation) {
  const double with_aw = overshoot(true);
  const double without = overshoot(false);
  std::printf("overshoot: anti-windup %g, windup %g\n", with_aw, without);
  EXPECT_LT(with_aw, 0.05);
  EXPECT_GT(without, 0.5);  // the wound-up loop swings through to half the error the other way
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

// HINF-08: every input position, each non-finite value (the check runs over all of them at
// once, so each one must be able to trip it), and every kind of bad limit on every axis.
TEST(HinfRuntime, FaultsOnEveryNonFinitePosition) {
  State s;
  ASSERT_EQ(bumpless_init(ref(), Vec3(1.0, 2.0, 3.0), s), Status::kOk);
  const double inf = std::numeric_limits<double>::infinity();
  const double bad_values[] = {std::numeric_limits<double>::quiet_NaN(), inf, -inf};
  State next;
  Output o;
  for (const double v : bad_values) {
    for (int i = 0; i < 3; ++i) {
      Vec3 e = Vec3::Zero();
      e[i] = v;
      EXPECT_EQ(step(ref(), s, e, kBig, next, o), Status::kNonFiniteInput) << "rate " << i;
      State w = s;
      w.w1[i] = v;
      EXPECT_EQ(step(ref(), w, Vec3::Zero(), kBig, next, o), Status::kNonFiniteInput) << "w1 " << i;
      Vec3 lim = kBig;
      lim[i] = v;
      EXPECT_EQ(step(ref(), s, Vec3::Zero(), lim, next, o), Status::kBadLimit) << "limit " << i;
      lim[i] = -1.0;
      EXPECT_EQ(step(ref(), s, Vec3::Zero(), lim, next, o), Status::kBadLimit) << "limit " << i;
    }
    for (int j = 0; j < kMaxOrder; ++j) {  // the zero padding included
      State x = s;
      x.observer[static_cast<std::size_t>(j)] = v;
      EXPECT_EQ(step(ref(), x, Vec3::Zero(), kBig, next, o), Status::kNonFiniteInput) << "x " << j;
    }
  }
  // Finite extremes are not faults: the largest doubles and negative zeros pass.
  State big = s;
  big.observer[0] = -0.0;
  EXPECT_EQ(step(ref(), big, Vec3(-0.0, 0.0, 0.0), Vec3(0.0, -0.0, 1e300), next, o), Status::kOk);
  EXPECT_EQ(step(ref(), s, Vec3::Zero(), Vec3::Constant(std::numeric_limits<double>::max()), next, o),
            Status::kOk);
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

// HINF-09: stepping in place (next is the state itself) gives bit for bit what a separate
// next state gives, through saturation, and on a fault leaves the state as it was.
TEST(HinfRuntime, InPlaceStepEqualsSeparateNext) {
  State sep = reset();
  State inplace = reset();
  for (int k = 0; k < 300; ++k) {
    const Vec3 e(3e-5 * std::sin(0.1 * k), 2e-5 * std::cos(0.07 * k), -1e-5);
    const Vec3 lim = k % 50 < 10 ? Vec3(1.0, 2.0, 0.5) : Vec3(1e3, 1e3, 1e3);
    State next;
    Output o_sep;
    Output o_in;
    ASSERT_EQ(step(ref(), sep, e, lim, next, o_sep), Status::kOk);
    ASSERT_EQ(step(ref(), inplace, e, lim, inplace, o_in), Status::kOk);
    sep = next;
    ASSERT_EQ(std::memcmp(sep.observer.data(), inplace.observer.data(), sizeof sep.observer), 0);
    ASSERT_EQ(std::memcmp(sep.w1.data(), inplace.w1.data(), sizeof sep.w1), 0);
    ASSERT_EQ(std::memcmp(o_sep.torque_Nm.data(), o_in.torque_Nm.data(), sizeof(Vec3)), 0);
    ASSERT_EQ(o_sep.saturated_axes, o_in.saturated_axes);
  }
  const State before = inplace;
  Output o;
  EXPECT_EQ(step(ref(), inplace, Vec3(std::nan(""), 0, 0), Vec3(1, 1, 1), inplace, o),
            Status::kNonFiniteInput);
  EXPECT_EQ(std::memcmp(&before.observer, &inplace.observer, sizeof before.observer), 0);
  EXPECT_EQ(o.torque_Nm, Vec3::Zero());
}

// HINF-11: the runtime's step against an independent evaluation of the design equations in
// long double (element by element, over the full zero-padded matrices), on a run that
// saturates and recovers, for the committed design and for every lower order (the design
// truncated, its padding zero). Stated tolerance per step: 1e-14 of the torque scale, and of the magnitude of the
// terms summed for each observer state (what bounds the rounding of a sum). The
// runtime's own state is carried, the reference route restarts from it each step.
long double ld(const double v) { return static_cast<long double>(v); }

long double dot_ld(const double* row, const long double* v, const int n) {
  long double s = 0.0L;
  for (int j = 0; j < n; ++j) s += static_cast<long double>(row[j]) * v[j];
  return s;
}

// The committed design truncated to its first `order` states (the rest zero padding).
Design truncated(const int order) {
  Design d = ref();
  d.order = order;
  for (int i = 0; i < kMaxOrder; ++i) {
    for (int j = 0; j < kMaxOrder; ++j)
      if (i >= order || j >= order) d.obs_a[static_cast<std::size_t>(i * kMaxOrder + j)] = 0.0;
    if (i < order) continue;
    for (int a = 0; a < 3; ++a) {
      d.obs_b[static_cast<std::size_t>(i * 3 + a)] = 0.0;
      d.obs_h[static_cast<std::size_t>(i * 3 + a)] = 0.0;
      d.init_obs_from_w1[static_cast<std::size_t>(i * 3 + a)] = 0.0;
      d.obs_c[static_cast<std::size_t>(a * kMaxOrder + i)] = 0.0;
      d.fb_f[static_cast<std::size_t>(a * kMaxOrder + i)] = 0.0;
    }
  }
  return d;
}

void check_against_long_double(const Design& d, double& worst_torque, double& worst_state) {
  ASSERT_EQ(check_design(d), Status::kOk);
  State s = reset();
  for (int k = 0; k < 400; ++k) {
    const Vec3 e(3e-5 * std::sin(0.05 * k), 2e-5 * std::cos(0.031 * k), 1e-5 * std::sin(0.2 * k));
    const Vec3 limit = k % 100 < 30 ? Vec3(5.0, 5.0, 5.0) : kBig;  // saturates for a while
    State next;
    Output o;
    ASSERT_EQ(step(d, s, e, limit, next, o), Status::kOk);
    // Reference route: all kMaxOrder states, long double.
    constexpr int N = kMaxOrder;
    long double x[N];
    for (int j = 0; j < N; ++j) x[j] = ld(s.observer[static_cast<std::size_t>(j)]);
    const long double ev[3] = {ld(e[0]), ld(e[1]), ld(e[2])};
    const long double w1[3] = {ld(s.w1[0]), ld(s.w1[1]), ld(s.w1[2])};
    long double r[3], us[3], tau[3], tsat[3], ach[3], usa[3];
    for (int i = 0; i < 3; ++i) r[i] = dot_ld(&d.obs_c[static_cast<std::size_t>(i * N)], x, N) -
                                       dot_ld(&d.w2[static_cast<std::size_t>(i * 3)], ev, 3);
    for (int i = 0; i < 3; ++i) us[i] = dot_ld(&d.fb_f[static_cast<std::size_t>(i * N)], x, N) +
                                        dot_ld(&d.fb_l[static_cast<std::size_t>(i * 3)], r, 3);
    for (int i = 0; i < 3; ++i) {
      tau[i] = dot_ld(&d.w1_c[static_cast<std::size_t>(i * 3)], w1, 3) +
               dot_ld(&d.w1_d[static_cast<std::size_t>(i * 3)], us, 3);
      const long double lim = ld(limit[i]);
      tsat[i] = tau[i] > lim ? lim : (tau[i] < -lim ? -lim : tau[i]);
      ach[i] = tsat[i] - dot_ld(&d.w1_c[static_cast<std::size_t>(i * 3)], w1, 3);
    }
    for (int i = 0; i < 3; ++i) usa[i] = dot_ld(&d.w1_d_inv[static_cast<std::size_t>(i * 3)], ach, 3);
    double tscale = 1e-300;
    double xscale = 1e-300;
    for (int i = 0; i < 3; ++i) tscale = std::max(tscale, std::fabs(static_cast<double>(tau[i])));
    for (int i = 0; i < N; ++i) xscale = std::max(xscale, std::fabs(s.observer[static_cast<std::size_t>(i)]));
    for (int i = 0; i < 3; ++i) {
      // Same saturation decision unless the request sits on the limit within rounding.
      worst_torque = std::max(worst_torque,
                              std::fabs(o.torque_Nm[i] - static_cast<double>(tsat[i])) / tscale);
      worst_torque = std::max(worst_torque, std::fabs(o.unsaturated_torque_Nm[i] -
                                                      static_cast<double>(tau[i])) / tscale);
      const long double w1n = dot_ld(&d.hanus_a[static_cast<std::size_t>(i * 3)], w1, 3) +
                              dot_ld(&d.hanus_b[static_cast<std::size_t>(i * 3)], tsat, 3);
      long double w1_terms = 0.0L;
      for (int j = 0; j < 3; ++j) {
        w1_terms += std::fabs(ld(d.hanus_a[static_cast<std::size_t>(i * 3 + j)]) * w1[j]) +
                    std::fabs(ld(d.hanus_b[static_cast<std::size_t>(i * 3 + j)]) * tsat[j]);
      }
      worst_state = std::max(worst_state, std::fabs(next.w1[i] - static_cast<double>(w1n)) /
                                              std::max(1e-300, static_cast<double>(w1_terms)));
    }
    for (int i = 0; i < N; ++i) {
      const long double xn = dot_ld(&d.obs_a[static_cast<std::size_t>(i * N)], x, N) +
                             dot_ld(&d.obs_b[static_cast<std::size_t>(i * 3)], usa, 3) +
                             dot_ld(&d.obs_h[static_cast<std::size_t>(i * 3)], r, 3);
      // Rounding of a sum is bounded by its terms' magnitudes, not by its value.
      long double terms = 0.0L;
      for (int j = 0; j < N; ++j) terms += std::fabs(ld(d.obs_a[static_cast<std::size_t>(i * N + j)]) * x[j]);
      for (int j = 0; j < 3; ++j) {
        terms += std::fabs(ld(d.obs_b[static_cast<std::size_t>(i * 3 + j)]) * usa[j]) +
                 std::fabs(ld(d.obs_h[static_cast<std::size_t>(i * 3 + j)]) * r[j]);
      }
      worst_state = std::max(worst_state,
                             std::fabs(next.observer[static_cast<std::size_t>(i)] - static_cast<double>(xn)) /
                                 std::max(static_cast<double>(terms), xscale * 1e-300));
      if (i >= d.order) {
        EXPECT_EQ(next.observer[static_cast<std::size_t>(i)], 0.0);
      }
    }
    s = next;
  }
}

TEST(HinfRuntime, MatchesLongDoubleDesignEquations) {
  double worst_torque = 0.0;
  double worst_state = 0.0;
  for (int order = 1; order <= ref().order; ++order) {
    check_against_long_double(order == ref().order ? ref() : truncated(order), worst_torque,
                              worst_state);
  }
  std::printf("step vs long-double design equations, orders 1..%d: torque %.2e, state %.2e "
              "(relative)\n", ref().order, worst_torque, worst_state);
  EXPECT_LE(worst_torque, 1e-14);
  EXPECT_LE(worst_state, 1e-14);
}

// HINF-01: check_design refuses a design whose padding beyond its order is not zero.
TEST(HinfRuntime, RejectsNonZeroPadding) {
  Design d = truncated(4);
  ASSERT_EQ(check_design(d), Status::kOk);
  d.obs_a[static_cast<std::size_t>(5 * kMaxOrder + 1)] = 1e-300;
  EXPECT_EQ(check_design(d), Status::kBadDesign);
  d = truncated(4);
  d.fb_f[static_cast<std::size_t>(2 * kMaxOrder + 4)] = -1.0;
  EXPECT_EQ(check_design(d), Status::kBadDesign);
}

}  // namespace
}  // namespace spinhold::hinf
