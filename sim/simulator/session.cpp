#include "sim/simulator/session.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "bsp/socketcan.hpp"
#include "fsw/can/dictionary.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"
#include "fsw/task/config_parser.hpp"
#include "sim/simulator/record.hpp"

namespace spinhold::simulator {

task::FswConfig load_fsw_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SessionError("cannot read FSW configuration '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  task::FswConfig cfg;
  task::ConfigError err;
  if (!task::parse_config(s.data(), s.size(), cfg, err)) {
    throw SessionError(path + ":" + std::to_string(err.line) + ": " +
                       (err.key[0] != '\0' ? std::string(err.key) + ": " : std::string()) +
                       err.reason);
  }
  return cfg;
}

nlohmann::json run_session(const SessionOptions& o) {
  const scenario::Scenario s = scenario::load_scenario(o.scenario_file);
  std::string cfg_path = o.fsw_config_file;
  if (cfg_path.empty()) {
    cfg_path = s.sim.fsw_config;
    if (cfg_path.empty()) throw SessionError("no FSW configuration: give --fsw-config FILE or "
                                             "[sim].fsw_config in " + s.file);
  }
  const task::FswConfig cfg = load_fsw_config(cfg_path);
  RunOptions run = o.run;
  run.cycle_s = cfg.sample_time_s;
  run.iface = o.inproc ? std::string("vcan0") : o.iface;

  const std::string dir = o.out_dir.empty() ? "out/" + s.name : o.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw SessionError("cannot create output folder '" + dir + "': " + ec.message());
  std::ofstream csv(dir + "/timeseries.csv");
  std::ofstream log(dir + "/bus.log");
  if (!csv || !log) throw SessionError("cannot write into output folder '" + dir + "'");
  RunSinks sinks{&csv, &log};

  nlohmann::json summary;
  if (o.inproc) {
    InprocLink link(cfg, hinf::generated::kReference);
    summary = run_closed_loop(s, s.sim.params, link, run, sinks);
  } else {
    const auto ids = can::message_ids();
    static const std::uint32_t from_fsw[] = {can::kIdTorqueCommand, can::kIdFswStatus,
                                             can::kIdMassPropsA, can::kIdMassPropsB};
    (void)ids;
    bsp::SocketCanConfig pc;
    pc.iface = o.iface.c_str();
    pc.ids = from_fsw;
    pc.id_count = 4;
    pc.fd = true;
    pc.rcvbuf_bytes = 1 << 20;
    pc.arrival_time = true;  // real time: command arrival as the bus saw it (jitter figures)
    bsp::SocketCanPort port;
    const bsp::OpenResult r = port.open(pc);
    if (!r.ok()) throw SessionError("cannot open CAN interface " + o.iface + ": " + r.message);
    PortLink link(port);
    summary = run_closed_loop(s, s.sim.params, link, run, sinks);
  }
  summary["scenario"] = s.file;
  summary["fsw_config"] = cfg_path;
  summary["link"] = o.inproc ? "inproc" : "can:" + o.iface;
  csv.close();
  log.close();
  std::ofstream(dir + "/summary.json") << summary.dump(2) << '\n';
  if (o.plots) write_plots(dir);
  summary["out_dir"] = dir;
  return summary;
}

}  // namespace spinhold::simulator
