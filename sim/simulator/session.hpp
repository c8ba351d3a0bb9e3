#pragma once
// Everything `spinhold sim` does around the closed loop: reading the FSW configuration,
// choosing the link (SocketCAN, in-process), writing the output folder (SIM-01, SIM-10..12).
#include <string>

#include <nlohmann/json.hpp>

#include "fsw/hinf/generated/reference_controller.hpp"
#include "fsw/task/config.hpp"
#include "sim/scenario/scenario.hpp"
#include "sim/simulator/simulator.hpp"

namespace spinhold::simulator {

/// Bad input found while preparing a run (unreadable or invalid FSW configuration, an
/// interface that cannot be opened): the command line reports it and exits with status 2.
class SessionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and checks an FSW configuration file (fsw/task/config_parser.hpp), then checks it as
/// the flight task's init does with `design`. Throws SessionError "file:line: key: why" for
/// either (a refusal names the key it maps to, sample_time_s or body.box.N.*, and the line
/// where the file sets it).
task::FswConfig load_fsw_config(const std::string& path,
                                const hinf::Design& design = hinf::generated::kReference);

struct SessionOptions {
  std::string scenario_file;
  std::string fsw_config_file;   ///< empty: the scenario's [sim].fsw_config
  std::string out_dir;           ///< empty: out/<scenario name>
  std::string iface{"vcan0"};
  bool inproc{false};
  bool plots{true};
  bool progress{false};          ///< a progress line on stderr (one a percent of the run)
  RunOptions run{};
};

/// Runs the simulation and writes timeseries.csv, summary.json (scenario and FSW configuration
/// as absolute paths), bus.log (candump) and the plots into the output folder. Returns the
/// summary. Over CAN the interface is opened before the output folder is created.
nlohmann::json run_session(const SessionOptions& options);

}  // namespace spinhold::simulator
