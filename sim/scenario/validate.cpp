#include "sim/scenario/validate.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace spinhold::scenario {

namespace {

// PROVISIONAL until fsw/massprops lands: system inertia about G at t = 0 from the boxes and
// the lander in closed form.
Mat3 initial_inertia_G(const massprops::Config& c) {
  double m = 0.0;
  Vec3 S = Vec3::Zero();
  Mat3 P = Mat3::Zero();
  for (int i = 0; i < c.body.box_count; ++i) {
    const auto& b = c.body.boxes[static_cast<std::size_t>(i)];
    const Vec3 lo = b.min_m, hi = b.max_m;
    const Vec3 len = hi - lo;
    const double mb = b.density_kgpm3 * len.prod();
    const Vec3 ctr = 0.5 * (lo + hi);
    m += mb;
    S += mb * ctr;
    Mat3 Pb = mb * ctr * ctr.transpose();
    for (int k = 0; k < 3; ++k) Pb(k, k) += mb * len(k) * len(k) / 12.0;
    P += Pb;
  }
  const auto& l = c.lander;
  m += l.mass_kg;
  S += l.mass_kg * l.center_m;
  P += l.mass_kg * l.center_m * l.center_m.transpose();
  Mat3 ID = P.trace() * Mat3::Identity() - P + l.inertia_about_center_kgm2;
  const Vec3 g = S / m;
  return ID - m * (g.squaredNorm() * Mat3::Identity() - g * g.transpose());
}

}  // namespace

void validate(const Scenario&, Diagnostics&) {}

void resolve_principal_spin(Scenario& s, const SpinRequest& request, Diagnostics& diag) {
  const Mat3 I = initial_inertia_G(s.config);
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);  // eigenvalues ascending
  const Vec3 moments = eig.eigenvalues();
  const int k = *s.spin.principal_axis == PrincipalAxis::kMin ? 0
                : *s.spin.principal_axis == PrincipalAxis::kIntermediate ? 1 : 2;
  // The axis is defined only when its moment is separated from its neighbours.
  const double tol = 1e-9 * moments(2);
  if ((k > 0 && moments(k) - moments(k - 1) <= tol) ||
      (k < 2 && moments(k + 1) - moments(k) <= tol)) {
    diag.add("spin.principal_axis", request.where,
             "the initial inertia about G has a repeated principal moment, so this axis is "
             "not unique; give omega0_radps instead");
    return;
  }
  Vec3 axis = eig.eigenvectors().col(k).normalized();
  if (request.toward) {
    const double c = axis.dot(request.toward->normalized());
    if (std::abs(c) < 1e-6) {
      diag.add("spin.toward", request.where,
               "is perpendicular to the chosen principal axis, so it cannot fix its sign");
      return;
    }
    if (c < 0.0) axis = -axis;
  } else {
    Eigen::Index big = 0;
    axis.cwiseAbs().maxCoeff(&big);
    if (axis(big) < 0.0) axis = -axis;
  }
  s.spin.omega0_radps = request.rate_radps * axis;
}

}  // namespace spinhold::scenario
