#pragma once
// A plain stabilising design in the generated-header format, for tests that need a
// controller whose behaviour they can reason about: W1 = k I (s + a)/s (PI with the inertia
// as diagonaliser) in Hanus form, Ks = -1 (static), no observer dynamics.
#include "fsw/hinf/design.hpp"
#include "fsw/common/linalg.hpp"

namespace spinhold::testing {

inline hinf::Design pi_design(const Mat3& inertia, double crossover_radps, double corner_radps,
                              double dt_s) {
  hinf::Design d;
  d.order = 1;  // one unused observer state (A = B = C = H = F = 0)
  d.sample_time_s = dt_s;
  const double k = crossover_radps * crossover_radps /
                   std::sqrt(crossover_radps * crossover_radps + corner_radps * corner_radps);
  const Mat3 w1d = k * inertia;
  const Mat3 w1c = corner_radps * w1d;
  const Mat3 w1d_inv = w1d.inverse();
  const Mat3 ha = (1.0 - dt_s * corner_radps) * Mat3::Identity();
  const Mat3 hb = dt_s * w1d_inv;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const auto i = static_cast<std::size_t>(3 * r + c);
      d.fb_l[i] = r == c ? 1.0 : 0.0;  // u_s = L (C x - y) = -y
      d.w2[i] = r == c ? 1.0 : 0.0;
      d.w1_c[i] = w1c(r, c);
      d.w1_d[i] = w1d(r, c);
      d.w1_d_inv[i] = w1d_inv(r, c);
      d.hanus_a[i] = ha(r, c);
      d.hanus_b[i] = hb(r, c);
    }
  }
  return d;
}

}  // namespace spinhold::testing
