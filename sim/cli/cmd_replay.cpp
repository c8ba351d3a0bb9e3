// spinhold replay LOG [--fsw-config FILE]
// Feeds a recorded candump log to the flight task and checks that it reproduces the logged
// FSW frames bit for bit (docs/sim.md, SIM-13). Exit 0: all reproduced; 1: a difference.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "fsw/hinf/generated/reference_controller.hpp"
#include "sim/cli/commands.hpp"
#include "sim/simulator/replay.hpp"
#include "sim/simulator/session.hpp"

namespace spinhold::cli {

namespace {

struct ReplayCliOptions {
  std::string log;
  std::string fsw_config;  ///< empty: the one summary.json next to the log names, else the reference
};

// The FSW configuration the log was recorded with: --fsw-config, else the (absolute) path in
// the summary.json that `spinhold sim` wrote next to the log, else the source tree's reference.
std::string config_for(const ReplayCliOptions& o) {
  if (!o.fsw_config.empty()) return o.fsw_config;
  const std::filesystem::path summary = std::filesystem::path(o.log).parent_path() / "summary.json";
  std::ifstream in(summary);
  if (in) {
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_discarded() && j.contains("fsw_config") && j["fsw_config"].is_string())
      return j["fsw_config"].get<std::string>();
  }
  return SPINHOLD_SOURCE_DIR "/sim/fsw-config/reference.cfg";
}

int run_replay(const ReplayCliOptions& o) {
  task::FswConfig cfg;
  std::vector<can::CandumpRecord> log;
  try {
    cfg = simulator::load_fsw_config(config_for(o));
    log = simulator::read_candump_file(o.log);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  const simulator::ReplayResult r = simulator::replay(log, cfg, hinf::generated::kReference);
  std::cout << "spinhold replay: " << o.log << ": " << log.size() << " frames, " << r.cycles
            << (r.lockstep ? " cycles (tick frames)" : " cycles (from the torque commands)")
            << ", " << r.compared << " FSW frames compared (" << r.torque_commands
            << " torque commands), " << r.mismatches << " different\n";
  if (r.compared == 0) {
    std::cout << "  the log holds no FSW frames to compare\n";
    return 1;
  }
  if (r.mismatches != 0) {
    std::cout << "  first difference: " << r.first_mismatch << '\n';
    return 1;
  }
  std::cout << "  all reproduced bit for bit\n";
  return 0;
}

}  // namespace

void register_replay(CLI::App& app) {
  auto o = std::make_shared<ReplayCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "replay", "Feed a recorded candump log to the flight task and check that it reproduces "
                "the logged commands bit for bit");
  sub->add_option("log", o->log, "candump log (e.g. bus.log of spinhold sim)")->required();
  sub->add_option("--fsw-config", o->fsw_config,
                  "FSW configuration the log was recorded with (default: the one named in "
                  "summary.json next to the log, else the source tree's "
                  "sim/fsw-config/reference.cfg)");
  sub->callback([o] {
    const int rc = run_replay(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace spinhold::cli
