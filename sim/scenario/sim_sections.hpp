#pragma once
// The simulator's scenario sections ([sim], [sensors.gyro], [sensors.drill], [thrusters]),
// read by parse_scenario(); schema in docs/scenario.md, owned by the simulator (SIM-xx).
#include <string>

#include "sim/scenario/reader.hpp"
#include "sim/scenario/scenario.hpp"

namespace spinhold::scenario {

/// The sensor sample rates the ICD carries ([sensors.gyro] and [sensors.drill] rate_hz).
inline constexpr double kMinSensorRate_Hz = 1.0;
inline constexpr double kMaxSensorRate_Hz = 20.0;

/// Reads the sections into `sim`; a relative [sim].fsw_config is taken from the folder of
/// scenario_file. [sim].standby_s must not exceed run_duration_s (when that is > 0). Problems
/// go to the reader's diagnostics.
void read_sim_sections(TableReader& root, SimSection& sim, const std::string& scenario_file,
                       double run_duration_s);

}  // namespace spinhold::scenario
