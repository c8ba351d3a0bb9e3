// HINF-07 / SYN-13: the flight runtime (fsw/hinf step, driven by the committed generated
// header) implements the ground controller: its impulse response equals the Markov parameters
// of W1_d · Ks · W2 with Ks from SLICOT SB10ZD (an independent realisation of the design).
#include <gtest/gtest.h>

#include "fsw/hinf/controller.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"
#include "sim/synth/design.hpp"

namespace spinhold::synth {
namespace {

using Eigen::MatrixXd;

MatrixXd rm(const double* p, int rows, int cols, int stride) {
  MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      m(i, j) = p[i * stride + j];
    }
  }
  return m;
}

TEST(HinfRuntimeVsGround, ImpulseResponseEqualsSlicotController) {
  const SynthResult r = synthesize(parse_design_file(std::string(SPINHOLD_SOURCE_DIR) + "/sim/design/reference.toml"));
  const hinf::Design& d = hinf::generated::kReference;
  ASSERT_EQ(d.order, r.runtime.order);

  // Ground: δω → W2 → Ks (SB10ZD) → W1_d (x_w⁺ = x_w + T u_s, τ = W1c x_w + W1d u_s).
  StateSpace w2;
  w2.ts = d.sample_time_s;
  w2.a = MatrixXd::Zero(0, 0);
  w2.b = MatrixXd::Zero(0, 3);
  w2.c = MatrixXd::Zero(3, 0);
  w2.d = rm(d.w2.data(), 3, 3, 3);
  StateSpace w1;
  w1.ts = d.sample_time_s;
  w1.a = MatrixXd::Identity(3, 3);
  w1.b = d.sample_time_s * MatrixXd::Identity(3, 3);
  w1.c = rm(d.w1_c.data(), 3, 3, 3);
  w1.d = rm(d.w1_d.data(), 3, 3, 3);
  const StateSpace k = series(series(w2, r.disc.ks_slicot), w1);

  for (int j = 0; j < 3; ++j) {
    hinf::State s = hinf::reset();
    MatrixXd xk = MatrixXd::Zero(k.order(), 1);
    const Vec3 big(1e15, 1e15, 1e15);
    double worst = 0.0;
    double peak = 0.0;
    for (int step = 0; step < 3000; ++step) {
      const Vec3 in = step == 0 ? Vec3(1e-6 * Vec3::Unit(j)) : Vec3::Zero();
      hinf::State next;
      hinf::Output o;
      ASSERT_EQ(hinf::step(d, s, in, big, next, o), hinf::Status::kOk);
      s = next;
      const MatrixXd ground = k.c * xk + k.d * in;
      xk = k.a * xk + k.b * in;
      worst = std::max(worst, (o.torque_Nm - Vec3(ground.col(0))).norm());
      peak = std::max(peak, o.torque_Nm.norm());
    }
    EXPECT_GT(peak, 0.0);
    EXPECT_LT(worst, 1e-9 * peak) << "input axis " << j;
  }
}

// The same, in the frequency domain: a steady sinusoid through the runtime has the gain and
// phase of the ground controller's frequency response at that frequency.
TEST(HinfRuntimeVsGround, SinusoidGainMatchesFrequencyResponse) {
  const SynthResult r = synthesize(parse_design_file(std::string(SPINHOLD_SOURCE_DIR) + "/sim/design/reference.toml"));
  const hinf::Design& d = hinf::generated::kReference;
  const double w = 2.0 * M_PI * 80.0 / (10000 * 0.1);   // 80 whole periods in the window
  const Eigen::MatrixXcd kj = freq(r.k_disc, w);
  hinf::State s = hinf::reset();
  const Vec3 big(1e15, 1e15, 1e15);
  const int n = 20000;
  Eigen::Vector3cd acc = Eigen::Vector3cd::Zero();
  int count = 0;
  for (int k = 0; k < n; ++k) {
    const double t = k * d.sample_time_s;
    const Vec3 in(1e-6 * std::cos(w * t), 0.0, 0.0);
    hinf::State next;
    hinf::Output o;
    ASSERT_EQ(hinf::step(d, s, in, big, next, o), hinf::Status::kOk);
    s = next;
    if (k >= n / 2) {   // demodulate the second half
      acc += o.torque_Nm.cast<std::complex<double>>() * std::exp(std::complex<double>(0.0, -w * t));
      ++count;
    }
  }
  const Eigen::Vector3cd measured = 2.0 * acc / static_cast<double>(count) / 1e-6;
  const Eigen::Vector3cd expected = kj.col(0);
  EXPECT_LT((measured - expected).norm(), 2e-3 * expected.norm());
}

}  // namespace
}  // namespace spinhold::synth
