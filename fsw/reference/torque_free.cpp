#include "fsw/reference/torque_free.hpp"

#include <cmath>
#include <limits>

namespace spinhold::reference {
namespace {

bool is_spd(const Mat3& m) {
  if (!m.allFinite()) return false;
  const double scale = m.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return false;
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  // Sylvester's criterion on the leading minors.
  const double m1 = m(0, 0);
  const double m2 = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
  return m1 > 0.0 && m2 > 0.0 && m.determinant() > 0.0;
}

// One implicit-midpoint step (docs/sdd/reference.md, "Method"):
// H1 = H0 - h (I^-1 Hm) x Hm, Hm = (H0 + H1) / 2, solved by fixed-point iteration from the
// explicit Euler step. The map contracts by about |h| |w| (1e-4 at 10 Hz), so once an
// iteration moves the iterate by at most an ulp of its largest component the fixed point
// is within rounding of it.
Vec3 midpoint_step(const Mat3& inv, const Vec3& h0, const double h) {
  const double tol = std::numeric_limits<double>::epsilon() * h0.cwiseAbs().maxCoeff();
  Vec3 h1 = h0 - h * (inv * h0).cross(h0);
  for (int i = 0; i < kMaxIterations; ++i) {
    const Vec3 hm = 0.5 * (h0 + h1);
    const Vec3 next = h0 - h * (inv * hm).cross(hm);
    const double change = (next - h1).cwiseAbs().maxCoeff();
    h1 = next;
    if (change <= tol) break;
  }
  return h1;
}

}  // namespace

TorqueFree make_reference(const Mat3& inertia_kgm2, const Vec3& rate_radps) {
  TorqueFree ref;
  if (!is_spd(inertia_kgm2) || !rate_radps.allFinite()) return ref;
  // Symmetrise so that the energy is an exact quadratic form of H.
  ref.inertia_kgm2 = 0.5 * (inertia_kgm2 + inertia_kgm2.transpose());
  const Mat3 inv = ref.inertia_kgm2.inverse();
  ref.inertia_inv_perkgm2 = 0.5 * (inv + inv.transpose());
  ref.momentum_Nms = ref.inertia_kgm2 * rate_radps;
  ref.valid = true;
  return ref;
}

bool propagate(TorqueFree& ref, double dt_s) {
  if (!ref.valid || !std::isfinite(dt_s)) return false;
  const double rate = rate_radps(ref).norm();
  if (std::abs(dt_s) * rate > 0.1) return false;
  // Yoshida's triple jump: substeps w1, w0, w1 with 2 w1 + w0 = 1 raise the symmetric
  // second-order midpoint rule to fourth order and keep it symplectic.
  const double cbrt2 = std::cbrt(2.0);
  const double w1 = 1.0 / (2.0 - cbrt2);
  const double w0 = -cbrt2 * w1;
  Vec3 h = ref.momentum_Nms;
  h = midpoint_step(ref.inertia_inv_perkgm2, h, w1 * dt_s);
  h = midpoint_step(ref.inertia_inv_perkgm2, h, w0 * dt_s);
  h = midpoint_step(ref.inertia_inv_perkgm2, h, w1 * dt_s);
  if (!h.allFinite()) return false;
  ref.momentum_Nms = h;
  return true;
}

double kinetic_energy_J(const TorqueFree& ref) {
  return 0.5 * ref.momentum_Nms.dot(ref.inertia_inv_perkgm2 * ref.momentum_Nms);
}

}  // namespace spinhold::reference
