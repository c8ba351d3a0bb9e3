#pragma once
// Fixed-size Gauss-Legendre quadrature. The 5-point rule integrates polynomials of degree <= 9
// exactly, which covers every integrand of the mass-property model on a smooth piece
// (quintic drill profile derivative times cubic alpha times u^2).
#include <array>

namespace spinhold {

struct GaussLegendre5 {
  // Nodes on [-1, 1] and their weights.
  static constexpr std::array<double, 5> kNode{
      -0.906179845938663992797626878299, -0.538469310105683091036314420700, 0.0,
      0.538469310105683091036314420700, 0.906179845938663992797626878299};
  static constexpr std::array<double, 5> kWeight{
      0.236926885056189087514264040720, 0.478628670499366468041291514836,
      0.568888888888888888888888888889, 0.478628670499366468041291514836,
      0.236926885056189087514264040720};

  /// Node i mapped onto [a, b].
  static constexpr double node(const double a, const double b, const int i) {
    return 0.5 * (a + b) + 0.5 * (b - a) * kNode[static_cast<std::size_t>(i)];
  }
  /// Weight i for the interval [a, b].
  static constexpr double weight(const double a, const double b, const int i) {
    return 0.5 * (b - a) * kWeight[static_cast<std::size_t>(i)];
  }
};

}  // namespace spinhold
