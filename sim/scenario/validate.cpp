#include "sim/scenario/validate.hpp"

#include <cmath>
#include <memory>

#include <Eigen/Eigenvalues>

#include "fsw/massprops/model.hpp"
#include "sim/profiles/profiles.hpp"

namespace spinhold::scenario {

namespace {

using massprops::Status;

std::string got(double v) { return " (got " + format_number(v) + ")"; }
std::string vec(const Vec3& v) {
  std::string out = "[";
  out.append(format_number(v.x())).append(", ").append(format_number(v.y())).append(", ");
  return out.append(format_number(v.z())).append("]");
}
std::string box_key(int i) { return "body.box[" + std::to_string(i) + "]"; }

// Model::init rejected the configuration: say which key and why.
void report_model(const Scenario& s, const massprops::InitResult& r, Diagnostics& diag) {
  const massprops::Config& c = s.config;
  const std::string why = massprops::status_text(r.status);
  const auto box = [&](int i) -> const massprops::Box& {
    return c.body.boxes[static_cast<std::size_t>(i < 0 ? 0 : i)];
  };
  const std::string at_depth = " at depth z = " + format_number(r.depth_m) + " m";
  switch (r.status) {
    case Status::kBadBoxCount:
      diag.add_at_key("body.box", why + got(c.body.box_count));
      return;
    case Status::kEmptyBox:
      diag.add_at_key(box_key(r.box) + ".max_m",
                      why + " (min_m = " + vec(box(r.box).min_m) + ", max_m = " +
                          vec(box(r.box).max_m) + ")");
      return;
    case Status::kBadDensity:
      diag.add_at_key(box_key(r.box) + ".density_kgpm3", why + got(box(r.box).density_kgpm3));
      return;
    case Status::kBoxesOverlap:
      diag.add_at_key(box_key(r.other_box > r.box ? r.other_box : r.box),
                      why + ": " + box_key(r.box) + " and " + box_key(r.other_box) +
                          " share volume");
      return;
    case Status::kBoxAboveMouth:
      diag.add_at_key(box_key(r.box) + ".max_m",
                      why + "; max_m = " + vec(box(r.box).max_m));
      return;
    case Status::kBadRadius:
      diag.add_at_key("drill.radius_m", why + got(c.drill.radius_m));
      return;
    case Status::kBottomNotBelowSurface:
      diag.add_at_key("drill.bottom_z_m", why + got(c.drill.bottom_z_m));
      return;
    case Status::kDrillLeavesBody:
      diag.add_at_key("drill.radius_m", why + ": a disc of radius " +
                                            format_number(c.drill.radius_m) +
                                            " m about the z axis is not inside the boxes" +
                                            at_depth);
      return;
    case Status::kNoMaterialAtMouth:
      diag.add_at_key("body", why + " (the drill mouth is at the origin, on the top face z = 0)");
      return;
    case Status::kVoidInCore:
      diag.add_at_key("drill.bottom_z_m", why + at_depth);
      return;
    case Status::kBadLanderMass:
      diag.add_at_key("lander.mass_kg", why + got(c.lander.mass_kg));
      return;
    case Status::kBadLanderInertia:
      diag.add_at_key("lander.inertia_kgm2", why);
      return;
    case Status::kBadTransitTime:
      diag.add_at_key("transfer.transit_time_s", why + got(c.transfer.transit_time_s));
      return;
    default:
      diag.add_at_key("", "mass-property model rejected the scenario: " + why);
      return;
  }
}

// Profiles::init rejected the profile parameters.
void report_profiles(const Scenario& s, const massprops::InitResult& r, Diagnostics& diag) {
  const massprops::ProfileParams& p = s.profile;
  const std::string why = massprops::status_text(r.status);
  switch (r.status) {
    case Status::kBadDuration:
      diag.add_at_key("profile.core.duration_s", why + got(p.duration_s));
      return;
    case Status::kBadStoredFraction: {
      const bool start_bad = !(p.alpha_start >= 0.0 && p.alpha_start <= 1.0);
      diag.add_at_key(start_bad ? "profile.alpha.alpha0" : "profile.alpha.alpha1",
                      why + got(start_bad ? p.alpha_start : p.alpha_end));
      return;
    }
    case Status::kProfileOvershoot:
    case Status::kProfileBackwards:
      diag.add_at_key("profile.core",
                      why + ": the quintic from z_b0 = " + format_number(s.config.drill.bottom_z_m) +
                          " m with v0_mps = " + format_number(p.start_rate_mps) +
                          ", a0_mps2 = " + format_number(p.start_accel_mps2) + " over " +
                          format_number(p.duration_s) +
                          " s; start from rest or lower v0/a0 for this duration");
      return;
    default:
      diag.add_at_key("profile", "profile rejected by the mass-property model: " + why);
      return;
  }
}

void resolve_spin(Scenario& s, const SpinRequest& request, const Mat3& inertia_G0,
                  Diagnostics& diag) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia_G0);  // eigenvalues ascending
  const Vec3 moments = eig.eigenvalues();
  const int k = *s.spin.principal_axis == PrincipalAxis::kMin            ? 0
                : *s.spin.principal_axis == PrincipalAxis::kIntermediate ? 1
                                                                          : 2;
  // The axis is defined only when its moment is separated from its neighbours.
  const double tol = 1e-9 * moments(2);
  if ((k > 0 && moments(k) - moments(k - 1) <= tol) ||
      (k < 2 && moments(k + 1) - moments(k) <= tol)) {
    diag.add_at_key("spin.principal_axis",
                    "the initial inertia about G has a repeated principal moment, so this axis "
                    "is not unique; give omega0_radps instead");
    return;
  }
  Vec3 axis = eig.eigenvectors().col(k).normalized();
  if (request.toward) {
    const double c = axis.dot(request.toward->normalized());
    if (std::abs(c) < 1e-6) {
      diag.add_at_key("spin.toward", "is perpendicular to the chosen principal axis " + vec(axis) +
                                         ", so it cannot choose its sign");
      return;
    }
    if (c < 0.0) axis = -axis;
  } else {
    Eigen::Index big = 0;
    axis.cwiseAbs().maxCoeff(&big);
    if (axis(big) < 0.0) axis = -axis;
  }
  // A nutating spin: omega0 tilted by nutation_rad off the axis toward
  // cos(phase) e_a + sin(phase) e_b, e_a and e_b the other principal axes in ascending order
  // of their moments, each signed so that its largest-magnitude component is positive.
  Vec3 others[2];
  for (int i = 0, n = 0; i < 3; ++i) {
    if (i == k) continue;
    Vec3 e = eig.eigenvectors().col(i).normalized();
    Eigen::Index big = 0;
    e.cwiseAbs().maxCoeff(&big);
    others[n++] = e(big) < 0.0 ? Vec3(-e) : e;
  }
  const Vec3 tilt = std::cos(request.nutation_phase_rad) * others[0] +
                    std::sin(request.nutation_phase_rad) * others[1];
  const Vec3 direction = request.nutation_rad == 0.0
                             ? axis
                             : Vec3(std::cos(request.nutation_rad) * axis +
                                    std::sin(request.nutation_rad) * tilt);
  s.spin.omega0_radps = request.rate_radps * direction;
}

}  // namespace

void check_physics(Scenario& s, const SpinRequest& spin, Diagnostics& diag) {
  auto model = std::make_unique<massprops::Model>();
  const massprops::InitResult m = model->init(s.config);
  if (!m.ok()) {
    report_model(s, m, diag);
    return;
  }
  auto profiles = std::make_unique<massprops::Profiles>();
  const massprops::InitResult p = profiles->init(*model, s.profile);
  if (!p.ok()) report_profiles(s, p, diag);
  if (s.spin.principal_axis) resolve_spin(s, spin, model->initial().inertia_G_kgm2, diag);
}

}  // namespace spinhold::scenario
