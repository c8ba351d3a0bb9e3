#pragma once
// Internal to the scenario loader: the physical checks run once a file is well formed (by
// the mass-property model's own validation, its status codes mapped to scenario keys), and
// the resolution of a principal-axis spin into an angular velocity.
#include <optional>

#include "sim/toml/toml.hpp"

#include "sim/scenario/reader.hpp"
#include "sim/scenario/scenario.hpp"

namespace spinhold::scenario {

/// The principal-axis form of [spin], kept until the initial inertia is known.
struct SpinRequest {
  double rate_radps{0.0};      ///< > 0 when the principal-axis form was given
  std::optional<Vec3> toward;  ///< sign hint: omega0 . toward > 0
  double nutation_rad{0.0};    ///< tilt of omega0 off the axis (a nutating spin), [0, 1.5]
  double nutation_phase_rad{0.0};  ///< direction of the tilt about the axis (see resolve_spin)
};

/// Runs massprops::Model::init and massprops::Profiles::init on the scenario and reports
/// what they reject under the scenario key responsible. If both accept and `spin` asks for
/// a principal axis, sets s.spin.omega0_radps = rate * (unit principal axis of I_G at t = 0):
/// the sign makes omega0 . toward > 0, or without `toward` makes the largest-magnitude
/// component positive. A repeated principal moment (axis not unique) or a `toward`
/// perpendicular to the axis is reported.
void check_physics(Scenario& s, const SpinRequest& spin, Diagnostics& diag);

}  // namespace spinhold::scenario
