#include "sim/simulator/rng.hpp"

#include <array>
#include <cmath>

namespace spinhold::simulator {
namespace {

// Ziggurat of the standard normal density f(x) = exp(-x^2/2) (unnormalised) with kLayers
// layers of equal area kArea: layer 0 is the base strip [0, x_1] x [0, f(r)] plus the tail
// beyond r = x_1, layer i > 0 spans heights f(x_i) .. f(x_{i+1}), x_kLayers = 0 (Doornik,
// "An improved ziggurat method to generate normal random samples", 2005).
constexpr int kLayers = detail::kZigguratLayers;
constexpr double kR = 3.442619855899;
constexpr double kArea = 9.91256303526217e-3;

}  // namespace

namespace detail {

Ziggurat::Ziggurat() {
  double f = std::exp(-0.5 * kR * kR);
  x[0] = kArea / f;  // the base strip's width as if it were a box of area kArea
  x[1] = kR;
  x[kLayers] = 0.0;
  for (int i = 2; i < kLayers; ++i) {
    x[static_cast<std::size_t>(i)] =
        std::sqrt(-2.0 * std::log(kArea / x[static_cast<std::size_t>(i - 1)] + f));
    f = std::exp(-0.5 * x[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)]);
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(kLayers); ++i) ratio[i] = x[i + 1] / x[i];
}

const Ziggurat& ziggurat() {
  static const Ziggurat z;
  return z;
}

}  // namespace detail

double Rng::uniform01() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double Rng::normal_outside_box(std::uint64_t bits) {
  const detail::Ziggurat& z = *zig_;
  // Rejection: each pass accepts with probability > 0.98, so the loop ends after a few passes
  // with overwhelming probability.
  for (bool first = true;; first = false) {
    if (!first) bits = engine_();
    const double u = static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;
    const auto i = static_cast<std::size_t>(bits & (kLayers - 1));
    if (!first && std::fabs(u) < z.ratio[i]) return u * z.x[i];  // inside the layer's box
    if (i == 0) {
      // The tail beyond r (Marsaglia 1964): exact.
      double t, y;
      do {
        t = std::log(1.0 - uniform01()) / kR;  // 1 - U in (0, 1]: log is finite
        y = std::log(1.0 - uniform01());
      } while (-2.0 * y < t * t);
      return u < 0.0 ? t - kR : kR - t;
    }
    // The wedge between the box and the curve: accept under f, relative to f(x).
    const double xx = u * z.x[i];
    const double f0 = std::exp(-0.5 * (z.x[i] * z.x[i] - xx * xx));
    const double f1 = std::exp(-0.5 * (z.x[i + 1] * z.x[i + 1] - xx * xx));
    if (f1 + uniform01() * (f0 - f1) < 1.0) return xx;
  }
}

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace spinhold::simulator
