#pragma once
// Deterministic random numbers for the simulator's sensor models.
//
// The engine is std::mt19937_64, whose output sequence the C++ standard fixes exactly. The
// distributions are implemented here rather than taken from <random>, because the standard
// leaves std::normal_distribution's algorithm to the library: results would change with the
// libstdc++ version. With these, a seed gives the same numbers everywhere (SIM-05).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>

namespace spinhold::simulator {

namespace detail {
inline constexpr int kZigguratLayers = 128;
/// The ziggurat's layer table (built in rng.cpp on first use): x[i] the layers' edges,
/// ratio[i] = x[i+1] / x[i] (|u| below it is inside layer i's box).
struct Ziggurat {
  Ziggurat();
  std::array<double, kZigguratLayers + 1> x{};
  std::array<double, kZigguratLayers> ratio{};
};
const Ziggurat& ziggurat();
}  // namespace detail

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed), zig_(&detail::ziggurat()) {}

  /// Uniform on [0, 1): the top 53 bits of one engine output, exactly representable.
  double uniform01();
  /// Standard normal (mean 0, variance 1) by the ziggurat method (Marsaglia & Tsang, in
  /// Doornik's form with 128 layers): one engine output per deviate on ~98.5 % of draws (its
  /// low 7 bits pick the layer, the top 53 the abscissa), exact rejection in the wedges and
  /// Marsaglia's exact tail beyond r = 3.4426.
  double normal() {  // inline: the common case is a few instructions (5 draws a cycle)
    // Top 53 bits: u uniform in [-1, 1); low 7 bits (disjoint from them): the layer. Inside
    // the layer's box (~98.5 % of draws) the deviate is u x_i.
    const std::uint64_t bits = engine_();
    const double u = static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;
    const auto i = static_cast<std::size_t>(bits & (detail::kZigguratLayers - 1));
    if (std::fabs(u) < zig_->ratio[i]) return u * zig_->x[i];
    return normal_outside_box(bits);
  }
  /// Raw engine output.
  std::uint64_t next_u64() { return engine_(); }

 private:
  /// normal() for a draw outside its layer's box: the tail or wedge test, then new draws.
  double normal_outside_box(std::uint64_t bits);
  std::mt19937_64 engine_;
  const detail::Ziggurat* zig_;
};

/// Seed of an independent stream `stream` derived from a scenario seed (SplitMix64 finaliser),
/// so adding a sensor never shifts the noise of another.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace spinhold::simulator
