#pragma once
// Fixed-size linear algebra types used throughout flight code. SI units everywhere.
#include <cstring>

#include <Eigen/Dense>

namespace spinhold {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;

/// Skew matrix: skew(a) * b == a.cross(b).
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(),
       a.z(), 0.0, -a.x(),
       -a.y(), a.x(), 0.0;
  return s;
}

/// Two doubles side by side (GCC vector extension: one SSE2 / NEON register where the target
/// has one, two scalars elsewhere). Arithmetic is lane by lane and IEEE as on scalars: code
/// that keeps each lane's operations in a scalar formula's order gets that formula's bits,
/// two elements per instruction (the H∞ step's rows, the mass model's sums).
using Pair = double __attribute__((vector_size(16)));

/// p[0], p[1] as a Pair (p need not be 16-byte aligned).
[[gnu::always_inline]] inline Pair load2(const double* p) {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// Stores v's lanes to p[0], p[1].
[[gnu::always_inline]] inline void store2(double* p, const Pair v) { std::memcpy(p, &v, sizeof v); }

}  // namespace spinhold
