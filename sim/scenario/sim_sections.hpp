#pragma once
// The simulator's scenario sections ([sim], [sensors.gyro], [sensors.drill], [thrusters]),
// read by parse_scenario(); schema in docs/scenario.md, owned by the simulator (SIM-xx).
#include <string>

#include "sim/scenario/reader.hpp"
#include "sim/scenario/scenario.hpp"

namespace spinhold::scenario {

/// Reads the sections into `sim`; a relative [sim].fsw_config is taken from the folder of
/// scenario_file. Problems go to the reader's diagnostics.
void read_sim_sections(TableReader& root, SimSection& sim, const std::string& scenario_file);

}  // namespace spinhold::scenario
