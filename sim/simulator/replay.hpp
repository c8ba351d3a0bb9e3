#pragma once
// Replay (SIM-13): a recorded candump log fed to the flight task, whose outputs are compared
// with the logged ones frame by frame.
//
// The log's frames from the simulator side (sensor telemetry, ground commands) are the task's
// inputs, in logged order. Cycle boundaries: each tick frame (lockstep logs) runs one cycle
// on the inputs before it, exactly as spinhold-fsw does; a log without tick frames (real time)
// runs a cycle before each logged torque command, numbered as the command says. Every frame
// the FSW logged (torque command, status, mass properties) must then equal, in content, the
// next frame the replayed task produced.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/can/candump.hpp"
#include "fsw/hinf/controller.hpp"
#include "fsw/task/config.hpp"

namespace spinhold::simulator {

/// Reads a candump log file. Throws std::invalid_argument naming file, line, column and
/// what is wrong.
std::vector<can::CandumpRecord> read_candump_file(const std::string& path);

struct ReplayResult {
  std::uint64_t cycles{0};       ///< cycles run
  std::uint64_t compared{0};     ///< logged FSW frames compared
  std::uint64_t mismatches{0};
  std::uint64_t torque_commands{0};  ///< of the compared frames, torque commands
  bool lockstep{false};          ///< the log had tick frames
  /// The first difference: log line, logged time, message, the decoded signals that differ
  /// (logged and replayed values with units) and both frames; empty if none.
  std::string first_mismatch;
};

ReplayResult replay(const std::vector<can::CandumpRecord>& log, const task::FswConfig& config,
                    const hinf::Design& design);

}  // namespace spinhold::simulator
