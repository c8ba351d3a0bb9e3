#pragma once
// Internal to the scenario loader: the physical checks run once a file is well formed, and
// the resolution of a principal-axis spin into an angular velocity.
#include <optional>

#include <toml++/toml.h>

#include "sim/scenario/reader.hpp"
#include "sim/scenario/scenario.hpp"

namespace spinhold::scenario {

/// The principal-axis form of [spin], kept until the initial inertia is known.
struct SpinRequest {
  double rate_radps{0.0};      ///< > 0 when the principal-axis form was given
  std::optional<Vec3> toward;  ///< sign hint: omega0 . toward > 0
  toml::source_region where{};
};

/// Reports what the mass-property model rejects (body, lander, drill, transfer, profiles),
/// as diagnostics naming the scenario keys.
void validate(const Scenario& s, Diagnostics& diag);

/// Sets s.spin.omega0_radps = rate * (unit principal axis of I_G at t = 0). The sign makes
/// omega0 . toward > 0, or without `toward` makes the largest-magnitude component positive.
/// Reports an axis that is not unique (repeated principal moment) or a `toward` hint
/// perpendicular to it.
void resolve_principal_spin(Scenario& s, const SpinRequest& request, Diagnostics& diag);

}  // namespace spinhold::scenario
