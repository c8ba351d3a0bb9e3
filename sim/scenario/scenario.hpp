#pragma once
// A scenario: everything a ground run needs (body, lander, drill, transfer points, extraction
// profiles, initial spin, run length), read from a TOML file. The schema is documented in
// docs/scenario.md; the requirements are SC-xx in docs/sdd/scenario.md.
#include <optional>
#include <string>
#include <string_view>

#include "fsw/common/linalg.hpp"
#include "fsw/massprops/config.hpp"

namespace spinhold::scenario {

/// Transit time from hole mouth to store/discard point when [transfer] does not give one: the
/// physical case (a finite conveyor), not the thesis's instantaneous transfer.
inline constexpr double kDefaultTransitTime_s = 30.0;

/// Quintic core-bottom profile: z(t_start) = bottom_z, ż = v0, z̈ = a0, and
/// z = ż = z̈ = 0 at t_start + duration ([profile.core]).
struct CoreProfileSpec {
  double t_start_s{0.0};
  double duration_s{0.0};
  double v0_mps{0.0};
  double a0_mps2{0.0};
};

/// Cubic stored-fraction profile from alpha0 to 1 with zero end rates ([profile.alpha]).
struct AlphaProfileSpec {
  double t_start_s{0.0};
  double duration_s{0.0};
  double alpha0{0.0};
};

/// Which principal axis of the initial inertia about G the spin is about.
enum class PrincipalAxis { kMin, kIntermediate, kMax };

/// Initial spin ([spin]). omega0_radps is always set (resolved from the principal-axis form
/// when that was given); principal_axis says which form the file used.
struct Spin {
  Vec3 omega0_radps{Vec3::Zero()};
  std::optional<PrincipalAxis> principal_axis;
};

/// Length of a run ([run]): simulated time from t = 0.
struct Run {
  double duration_s{0.0};
};

struct Scenario {
  std::string file;         ///< the path it was read from (or the name given to parse_scenario)
  std::string name;         ///< [scenario].name, default: the file name without directory
  std::string description;  ///< [scenario].description, default empty
  massprops::Config config{};
  CoreProfileSpec core{};
  AlphaProfileSpec alpha{};
  Spin spin{};
  Run run{};
};

/// Reads and validates a scenario file. Throws ScenarioError (sim/scenario/error.hpp) listing
/// every problem (file, key, line:column, reason) when the file cannot be read, is not valid
/// TOML, or does not describe a valid scenario. Never returns a partly valid scenario.
Scenario load_scenario(const std::string& path);

/// As load_scenario, from text; `source_name` names the text in messages.
Scenario parse_scenario(std::string_view toml_text, const std::string& source_name);

}  // namespace spinhold::scenario
