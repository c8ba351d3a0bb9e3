#pragma once
// The scenario's [[event]] list (docs/scenario.md "Events"; SIM-18 in docs/sdd/sim.md): faults of
// the simulator's sensors, thrusters and flight task in a window of scenario time. Read by
// parse_scenario() after the simulator's other sections.
#include <vector>

#include "sim/scenario/reader.hpp"
#include "sim/simulator/params.hpp"

namespace spinhold::scenario {

/// At most this many events in one scenario.
inline constexpr int kMaxEvents = 64;

/// Reads [[event]] tables into `events` (file order). `gyro` gives gyro_saturated's default
/// limit (the gyro's range, 0.01 rad/s when it has none). Problems go to the diagnostics.
void read_events(TableReader& root, const simulator::GyroParams& gyro,
                 std::vector<simulator::Event>& events);

}  // namespace spinhold::scenario
