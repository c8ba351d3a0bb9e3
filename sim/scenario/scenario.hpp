#pragma once
// A scenario: everything a ground run needs (body, lander, drill, transfer points, extraction
// profiles, initial spin, run length), read from a TOML file. The schema is documented in
// docs/scenario.md; the requirements are SC-xx in docs/sdd/scenario.md.
#include <optional>
#include <string>
#include <string_view>

#include "fsw/common/linalg.hpp"
#include "fsw/massprops/config.hpp"
#include "sim/simulator/params.hpp"
#include "sim/profiles/profiles.hpp"

namespace spinhold::scenario {

/// Transit time from hole mouth to store/discard point when [transfer] does not give one: the
/// physical case (a finite conveyor), not the thesis's instantaneous transfer.
inline constexpr double kDefaultTransitTime_s = 30.0;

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

/// The simulator's sections ([sim], [sensors.*], [thrusters]; sim/scenario/sim_sections.hpp).
struct SimSection {
  simulator::SimParams params{};
  std::string fsw_config;  ///< [sim].fsw_config resolved against the scenario's folder, or empty
};

struct Scenario {
  std::string file;         ///< the path it was read from (or the name given to parse_scenario)
  std::string name;         ///< [scenario].name, default: the file name without directory
  std::string description;  ///< [scenario].description, default empty
  massprops::Config config{};
  /// Drill-bottom quintic and stored-fraction cubic ([profile.core], [profile.alpha]), in
  /// profile time tau = t - profile_start_s: they run over tau in [0, duration_s].
  massprops::ProfileParams profile{};
  double profile_start_s{0.0};
  Spin spin{};
  Run run{};
  SimSection sim{};
};

/// Reads and validates a scenario file. Throws ScenarioError (sim/scenario/error.hpp) listing
/// every problem (file, key, line:column, reason) when the file cannot be read, is not valid
/// TOML, or does not describe a valid scenario. Never returns a partly valid scenario.
Scenario load_scenario(const std::string& path);

/// As load_scenario, from text; `source_name` names the text in messages.
Scenario parse_scenario(std::string_view toml_text, const std::string& source_name);

}  // namespace spinhold::scenario
