// Closed-form anchors and SLICOT documentation examples (docs/sdd/synth.md SYN-04, SYN-05,
// SYN-06, SYN-08). Independent routes: analytic solutions and SLICOT's published results.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/synth/design.hpp"
#include "sim/synth/slicot.hpp"

namespace spinhold::synth {
namespace {

using Eigen::MatrixXd;

StateSpace ss(MatrixXd a, MatrixXd b, MatrixXd c, double ts = 0.0) {
  StateSpace g;
  g.d = MatrixXd::Zero(c.rows(), b.cols());
  g.a = std::move(a);
  g.b = std::move(b);
  g.c = std::move(c);
  g.ts = ts;
  return g;
}

MatrixXd m(int r, int c, std::initializer_list<double> v) {
  MatrixXd x(r, c);
  auto it = v.begin();
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < c; ++j) {
      x(i, j) = *it++;
    }
  }
  return x;
}

double tf_diff(const StateSpace& a, const StateSpace& b) {
  double worst = 0.0;
  for (const double w : log_grid(1e-3, a.discrete() ? M_PI / a.ts * 0.999 : 1e3, 200)) {
    const Eigen::MatrixXcd fa = freq(a, w);
    worst = std::max(worst, (fa - freq(b, w)).norm() / fa.norm());
  }
  return worst;
}

// SYN-04: k/s has γ_min = √2 whatever k. (k/s with k far from 1 is an I/O scaling that the
// state balancing cannot remove: at k = 1e4 SB02OD's residual is 1e-10 and the design is refused,
// as it should be; loop shaping normalises Gs(jωc) ≈ 1, which is the range tested here.)
TEST(SynthAnchors, IntegratorGammaMinIsSqrt2ForAnyGain) {
  for (const double k : {1e-3, 0.1, 1.0, 7.0, 50.0}) {
    StateSpace g = ss(m(1, 1, {0.0}), m(1, 1, {1.0}), m(1, 1, {k}));
    slicot::balance(g.a, g.b, g.c);   // as synthesize() does: scale before solving
    const LoopShaping d = design_continuous(g, 1.1);
    EXPECT_NEAR(d.gamma_min, std::sqrt(2.0), 1e-12) << "k = " << k;
    EXPECT_GE(d.n_norm.norm, d.gamma_min);
    EXPECT_LE(d.n_norm.norm, d.gamma);
  }
}

// SYN-04: the double integrator 1/s² has γ_min = √(4 + 2√2) (NCF margin sin(π/8)).
TEST(SynthAnchors, DoubleIntegratorGammaMin) {
  const LoopShaping d =
      design_continuous(ss(m(2, 2, {0, 1, 0, 0}), m(2, 1, {0, 1}), m(1, 2, {1, 0})), 1.1);
  EXPECT_NEAR(d.gamma_min, std::sqrt(4.0 + 2.0 * std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(d.eps_max, std::sin(M_PI / 8.0), 1e-12);
}

// SYN-04: discrete T/(z − 1): the control DARE has X = (1 + √(1 + 4/T²))/2.
TEST(SynthAnchors, DiscreteIntegratorDare) {
  for (const double t : {1e-3, 0.01, 0.1, 1.0, 5.0}) {
    const auto x = slicot::dare(m(1, 1, {1.0}), m(1, 1, {t}), m(1, 1, {1.0}), "anchor");
    const double expect = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 / (t * t)));
    // Forward error ≈ condition × eps; the DARE's condition grows like 1/T.
    EXPECT_NEAR(x.x(0, 0), expect, 1e-10 * expect) << "T = " << t;
  }
}

// SYN-04: the ZOH of an integrator is exact: 1/s → T/(z − 1).
TEST(SynthAnchors, ZohOfIntegrator) {
  const StateSpace d = c2d_zoh(ss(m(1, 1, {0.0}), m(1, 1, {1.0}), m(1, 1, {1.0})), 0.25);
  EXPECT_EQ(d.a(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(d.b(0, 0), 0.25);
}

// SYN-08: ‖·‖∞ anchors: 1/(s+1) → 1 at ω = 0; a lightly damped resonance → 1/(2ζ√(1−ζ²));
// the discrete map by the bilinear transform: 0.5/(z − 0.5) → 1 at z = 1.
TEST(SynthAnchors, HinfNormClosedForms) {
  EXPECT_NEAR(hinf_norm(ss(m(1, 1, {-1}), m(1, 1, {1}), m(1, 1, {1}))).norm, 1.0, 1e-12);
  const double z = 0.05;
  const NormResult r = hinf_norm(ss(m(2, 2, {0, 1, -1, -2 * z}), m(2, 1, {0, 1}), m(1, 2, {1, 0})));
  EXPECT_NEAR(r.norm, 1.0 / (2 * z * std::sqrt(1 - z * z)), 3e-10 * r.norm);   // certified gap 2e-10
  EXPECT_NEAR(r.peak_radps, std::sqrt(1 - 2 * z * z), 1e-4);
  const NormResult rd = hinf_norm(ss(m(1, 1, {0.5}), m(1, 1, {0.5}), m(1, 1, {1}), 0.1));
  EXPECT_NEAR(rd.norm, 1.0, 1e-12);
  // Peak at Nyquist: −0.5/(z + 0.5) has |G(−1)| = 1.
  const NormResult rn = hinf_norm(ss(m(1, 1, {-0.5}), m(1, 1, {-0.5}), m(1, 1, {1}), 0.1));
  EXPECT_NEAR(rn.norm, 1.0, 1e-12);
}

// SYN-06: SLICOT SB02OD documentation example (continuous, A = [0 1; 0 0], B = [0; 1],
// Q = I, R = 1): X = [√3 1; 1 √3].
TEST(SynthSlicotExamples, Sb02od) {
  const auto x = slicot::care(m(2, 2, {0, 1, 0, 0}), m(2, 1, {0, 1}), MatrixXd::Identity(2, 2), "example");
  EXPECT_NEAR(x.x(0, 0), std::sqrt(3.0), 1e-13);
  EXPECT_NEAR(x.x(0, 1), 1.0, 1e-13);
  EXPECT_NEAR(x.x(1, 1), std::sqrt(3.0), 1e-13);
}

// SYN-06: SB10ID documentation example (data and printed result of
// /usr/share/doc/libslicot-doc/examples/fortran77/SB10ID.{dat,res}).
TEST(SynthSlicotExamples, Sb10id) {
  StateSpace g = ss(m(6, 6, {-1, 0, 4, 5, -3, -2, -2, 4, -7, -2, 0, 3, -6, 9, -5, 0, 2, -1,
                             -8, 4, 7, -1, -3, 0, 2, 5, 8, -9, 1, -4, 3, -5, 8, 0, 2, -6}),
                    m(6, 2, {-3, -4, 2, 0, -5, -7, 4, -6, -3, 9, 1, -2}),
                    m(3, 6, {1, -1, 2, -4, 0, -3, -3, 0, 5, -1, 1, 1, -7, 5, 0, -8, 2, -2}));
  g.d = m(3, 2, {1, -2, 0, 4, 5, -3});
  const StateSpace k = slicot::sb10id(g, 1.0);
  ASSERT_EQ(k.order(), 5);
  const MatrixXd ak = m(5, 5, {-39.0671, 9.9293, 22.2322, -27.4113, 43.8655, -6.6117, 3.0006, 11.0878,
                               -11.4130, 15.4269, 33.6805, -6.6934, -23.9953, 14.1438, -33.4358,
                               -32.3191, 9.7316, 25.4033, -24.0473, 42.0517, -44.1655, 18.7767,
                               34.8873, -42.4369, 50.8437});
  const MatrixXd dk = m(2, 3, {0.8466, 0.4979, -0.6993, -1.2226, -4.8689, -4.5056});
  EXPECT_LT((k.a - ak).cwiseAbs().maxCoeff(), 6e-5);
  EXPECT_LT((k.d - dk).cwiseAbs().maxCoeff(), 6e-5);
  EXPECT_NEAR(k.c(1, 4), 10.6768, 6e-5);
  EXPECT_NEAR(k.b(4, 1), -22.7309, 6e-5);
}

// SYN-06: SB10KD documentation example (discrete, D = 0, factor 1.1). SB10KD implements
// Walker's formulas with the opposite sign of the Kalman gain, so its printed realisation is
// ours with B and C negated (the same transfer function), entry by entry to the 4 printed
// decimals; SB10ZD must agree as a transfer function.
TEST(SynthSlicotExamples, Sb10kdExampleMatchesWalkerForm) {
  const StateSpace g = ss(m(6, 6, {0.2, 0.0, 0.3, 0.0, -0.3, -0.1, -0.3, 0.2, -0.4, -0.3, 0.0, 0.0,
                                   -0.1, 0.1, -0.1, 0.0, 0.0, -0.3, 0.1, 0.0, 0.0, -0.1, -0.1, 0.0,
                                   0.0, 0.3, 0.6, 0.2, 0.1, -0.4, 0.2, -0.4, 0.0, 0.0, 0.2, -0.2}),
                          m(6, 2, {-1, -2, 1, 3, -3, -4, 1, -2, 0, 1, 1, 5}),
                          m(2, 6, {1, -1, 2, -2, 0, -3, -3, 0, 1, -1, 1, -1}), 1.0);
  const LoopShaping d = design_discrete(g, 1.1);
  const MatrixXd ak = m(6, 6, {0.0337, 0.0222, 0.0858, 0.1264, -0.1872, 0.1547, 0.4457, 0.0668, -0.2255,
                               -0.3204, -0.4548, -0.0691, -0.2419, -0.2506, -0.0982, -0.1321, -0.0130,
                               -0.0838, -0.4402, 0.3654, -0.0335, -0.2444, 0.6366, -0.6469, -0.3623,
                               0.3854, 0.4162, 0.4502, 0.0065, 0.1261, -0.0121, -0.4377, 0.0604,
                               0.2265, -0.3389, 0.4542});
  const MatrixXd bk = m(6, 2, {0.0931, -0.0269, -0.0872, 0.1599, 0.0956, -0.1469, -0.1728, 0.0129,
                               0.2022, -0.1154, 0.2419, -0.1737});
  const MatrixXd ck = m(2, 6, {-0.3677, 0.2188, 0.0403, -0.0854, 0.3564, -0.3535, 0.1624, -0.0708,
                               0.0058, 0.0606, -0.2163, 0.1802});
  const MatrixXd dk = m(2, 2, {-0.0857, -0.0246, 0.0460, 0.0074});
  EXPECT_LT((d.ks_closed_form.a - ak).cwiseAbs().maxCoeff(), 6e-5);
  EXPECT_LT((d.ks_closed_form.b + bk).cwiseAbs().maxCoeff(), 6e-5);
  EXPECT_LT((d.ks_closed_form.c + ck).cwiseAbs().maxCoeff(), 6e-5);
  EXPECT_LT((d.ks_closed_form.d - dk).cwiseAbs().maxCoeff(), 6e-5);
  EXPECT_LT(tf_diff(d.ks, d.ks_closed_form), 1e-9);
  EXPECT_LT(tf_diff(d.ks, d.ks_slicot), 1e-9);
  // SB10KD reports INFO=6 on this very example with its wrong-sign test; the +K loop is stable.
  EXPECT_LT(stability_abscissa(StateSpace{closed_loop_a(g, d.ks), {}, {}, {}, 1.0}), 1.0);
}

// SYN-06: SB10ZD documentation example (discrete, D ≠ 0): the wrapper returns the printed result.
TEST(SynthSlicotExamples, Sb10zd) {
  StateSpace g = ss(m(6, 6, {0.2, 0.0, 3.0, 0.0, -0.3, -0.1, -3.0, 0.2, -0.4, -0.3, 0.0, 0.0,
                             -0.1, 0.1, -1.0, 0.0, 0.0, -3.0, 1.0, 0.0, 0.0, -1.0, -1.0, 0.0,
                             0.0, 0.3, 0.6, 2.0, 0.1, -0.4, 0.2, -4.0, 0.0, 0.0, 0.2, -2.0}),
                    m(6, 2, {-1, -2, 1, 3, -3, -4, 1, -2, 0, 1, 1, 5}),
                    m(3, 6, {1, -1, 2, -2, 0, -3, -3, 0, 1, -1, 1, -1, 2, 4, -3, 0, 5, 1}), 1.0);
  g.d = m(3, 2, {10, -6, -7, 8, 2, -4});
  const StateSpace k = slicot::sb10zd(g, 1.1);
  const MatrixXd dk = m(2, 3, {0.0629, -0.0022, 0.0363, -0.0228, 0.0195, 0.0600});
  EXPECT_LT((k.d - dk).cwiseAbs().maxCoeff(), 6e-5);
  EXPECT_NEAR(k.a(0, 0), 1.0128, 6e-5);
  EXPECT_NEAR(k.a(5, 5), 0.7435, 6e-5);
  EXPECT_NEAR(k.b(0, 2), -0.8077, 6e-5);
  EXPECT_NEAR(k.c(1, 4), -0.3108, 6e-5);
}

}  // namespace
}  // namespace spinhold::synth

namespace spinhold::synth {
namespace {

// SYN-14: a shaped plant with an unstable mode the input cannot move, or one the output cannot
// see, is refused with a message saying which (PBH test), before any Riccati solve.
TEST(SynthBadPlant, UnstabilisableAndUndetectableAreRefused) {
  StateSpace g;
  g.a = m(2, 2, {1.0, 0.0, 0.0, -1.0});
  g.b = m(2, 1, {0.0, 1.0});
  g.c = m(1, 2, {1.0, 1.0});
  g.d = MatrixXd::Zero(1, 1);
  try {
    (void)design_continuous(g, 1.1);
    ADD_FAILURE() << "accepted an unstabilisable plant";
  } catch (const SynthError& e) {
    EXPECT_NE(std::string(e.what()).find("not stabilisable"), std::string::npos) << e.what();
  }
  g.b = m(2, 1, {1.0, 1.0});
  g.c = m(1, 2, {0.0, 1.0});
  g.ts = 0.1;
  g.a = m(2, 2, {1.5, 0.0, 0.0, 0.5});
  try {
    (void)design_discrete(g, 1.1);
    ADD_FAILURE() << "accepted an undetectable plant";
  } catch (const SynthError& e) {
    EXPECT_NE(std::string(e.what()).find("not detectable"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spinhold::synth
