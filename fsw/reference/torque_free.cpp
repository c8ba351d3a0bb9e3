#include "fsw/reference/torque_free.hpp"

#include <cmath>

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

// One implicit-midpoint step H1 = H0 - h * (I^-1 Hm) x Hm, Hm = (H0 + H1)/2, solved by
// fixed-point iteration from an explicit Euler guess. The map's Lipschitz constant is at most
// lip = |h| ||I^-1|| |Hm| (about h|w|, 1e-4 at 10 Hz), so after an iterate that moved by
// `change` the fixed point is within lip / (1 - lip) * change of it: once that is below a
// quarter of an ulp of the largest component the iterate is accepted, without the extra
// iteration that would only confirm it. inv_norm bounds ||I^-1|| (2-norm) from above.
// `guess`: a first iterate (the previous substep's increment, scaled to this one's length,
// is as close as an Euler step and costs no evaluation); null: the Euler step.
Vec3 midpoint_step(const Mat3& inv, double inv_norm, const Vec3& h0, double h,
                   const Vec3* guess) {
  const double scale = h0.cwiseAbs().maxCoeff();
  // |Hm| <= sqrt(3) max|Hm_i| and Hm stays within a fraction lip of H0: 1.75 covers both.
  const double lip = std::abs(h) * inv_norm * 1.75 * scale;
  // lip / (1 - lip) <= 2 lip while lip <= 1/2; beyond that only the exact test applies.
  const double gain = lip <= 0.5 ? 2.0 * 1.75 * lip : HUGE_VAL;  // 1.75 >= sqrt(3): 2- to max-norm
  const double quarter_ulp = 0x1.0p-55 * scale;
  Vec3 h1 = guess != nullptr ? Vec3(h0 + *guess) : Vec3(h0 - h * (inv * h0).cross(h0));
  for (int i = 0; i < kMaxIterations; ++i) {
    const Vec3 hm = 0.5 * (h0 + h1);
    const Vec3 next = h0 - h * (inv * hm).cross(hm);
    const double change = (next - h1).cwiseAbs().maxCoeff();
    h1 = next;
    if (change <= 1e-17 * scale || gain * change <= quarter_ulp) break;
  }
  return h1;
}

// Upper bound of the 2-norm of a symmetric matrix: its largest absolute row sum.
double norm_bound(const Mat3& m) { return m.cwiseAbs().rowwise().sum().maxCoeff(); }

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
  // Yoshida's triple jump: w1, w0, w1 with 2 w1 + w0 = 1 raises the symmetric second-order
  // midpoint rule to fourth order and keeps it symplectic.
  const double cbrt2 = std::cbrt(2.0);
  const double w1 = 1.0 / (2.0 - cbrt2);
  const double w0 = -cbrt2 * w1;
  const double inv_norm = norm_bound(ref.inertia_inv_perkgm2);
  // The increments of the three substeps are nearly proportional to their lengths (the body
  // turns by ~dt|w| in all of them): each one guesses the next.
  const Vec3 h0 = ref.momentum_Nms;
  const Vec3 h1 = midpoint_step(ref.inertia_inv_perkgm2, inv_norm, h0, w1 * dt_s, nullptr);
  const Vec3 g1 = (w0 / w1) * (h1 - h0);
  const Vec3 h2 = midpoint_step(ref.inertia_inv_perkgm2, inv_norm, h1, w0 * dt_s, &g1);
  const Vec3 g2 = (w1 / w0) * (h2 - h1);
  const Vec3 h = midpoint_step(ref.inertia_inv_perkgm2, inv_norm, h2, w1 * dt_s, &g2);
  if (!h.allFinite()) return false;
  ref.momentum_Nms = h;
  return true;
}

double kinetic_energy_J(const TorqueFree& ref) {
  return 0.5 * ref.momentum_Nms.dot(ref.inertia_inv_perkgm2 * ref.momentum_Nms);
}

}  // namespace spinhold::reference
