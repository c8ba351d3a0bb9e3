#include "sim/simulator/session.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <unistd.h>

#include "bsp/socketcan.hpp"
#include "fsw/can/dictionary.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"
#include "fsw/massprops/status.hpp"
#include "fsw/task/config_parser.hpp"
#include "fsw/task/task.hpp"
#include "sim/simulator/record.hpp"

namespace spinhold::simulator {
namespace {

// A link that reports progress on stderr as the FSW's torque commands (one a cycle) arrive:
// a line at each whole percent, rewritten in place on a terminal.
class ProgressLink final : public FswLink {
 public:
  ProgressLink(FswLink& inner, std::int64_t cycles, double cycle_s)
      : inner_(inner), cycles_(cycles), cycle_s_(cycle_s), tty_(isatty(STDERR_FILENO) != 0) {}
  ~ProgressLink() override {
    if (shown_ >= 0) std::fputc('\n', stderr);
  }
  bool send(const can::CanFrame& frame) override { return inner_.send(frame); }
  bool receive(can::CanFrame& out, std::int64_t timeout_ns) override {
    if (!inner_.receive(out, timeout_ns)) return false;
    if (out.id == can::kIdTorqueCommand) {
      ++commands_;
      // Real time: the free-running FSW may answer a cycle more than the run has.
      const auto percent = static_cast<int>(
          std::min<std::int64_t>(100, 100 * commands_ / std::max<std::int64_t>(cycles_, 1)));
      if (percent != shown_) {
        shown_ = percent;
        std::fprintf(stderr, "%sspinhold sim: cycle %lld of %lld (%.1f of %.1f s simulated, %d %%)%s",
                     tty_ ? "\r" : "", static_cast<long long>(commands_),
                     static_cast<long long>(cycles_), static_cast<double>(commands_) * cycle_s_,
                     static_cast<double>(cycles_) * cycle_s_, percent, tty_ ? "" : "\n");
        std::fflush(stderr);
      }
    }
    return true;
  }
  std::uint64_t rx_dropped() const override { return inner_.rx_dropped(); }
  bool answers_within_send() const override { return inner_.answers_within_send(); }
  bool set_fsw_down(bool down, RestartCheckpoint checkpoint) override {
    return inner_.set_fsw_down(down, checkpoint);
  }

 private:
  FswLink& inner_;
  std::int64_t cycles_;
  double cycle_s_;
  bool tty_;
  std::int64_t commands_{0};
  int shown_{-1};
};

// The run through the progress reporter when asked for, else directly.
nlohmann::json run_loop(const scenario::Scenario& s, FswLink& link, const RunOptions& run,
                        const RunSinks& sinks, bool progress) {
  if (!progress) return run_closed_loop(s, s.sim.params, link, run, sinks);
  const double duration = run.duration_s > 0.0 ? run.duration_s : s.run.duration_s;
  ProgressLink shown(link, run_cycles(duration, s.sim.params.standby_s, run.cycle_s), run.cycle_s);
  return run_closed_loop(s, s.sim.params, shown, run, sinks);
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// The 1-based line of the first `key = value` entry whose key is `key`, or begins with it when
// it ends with '.' (a section such as "estimator."); 0 when the file does not set it.
int line_of_key(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto b = line.find_first_not_of(" \t");
    const auto eq = line.find('=');
    if (b == std::string::npos || eq == std::string::npos || eq < b || line[b] == '#') continue;
    const auto e = line.find_last_not_of(" \t", eq - 1);
    const std::string k = line.substr(b, e == std::string::npos || e < b ? 0 : e - b + 1);
    if (key.back() == '.' ? k.rfind(key, 0) == 0 : k == key) return n;
  }
  return 0;
}

std::string absolute(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::absolute(path, ec);
  return ec ? path : p.lexically_normal().string();
}

// "file:line: key: why" for a configuration task::init refused (`text`: the file's contents).
std::string init_refusal(const task::InitResult& r, const task::FswConfig& c,
                         const hinf::Design& design, const std::string& path,
                         const std::string& text) {
  std::string key, why;
  switch (r.status) {
    case task::InitStatus::kPeriodMismatch:
      key = "sample_time_s";
      why = "must equal the controller design's sample time, " + number(design.sample_time_s) +
            " s (got " + number(c.sample_time_s) + ")";
      break;
    case task::InitStatus::kBadPrior:
      key = r.prior.box >= 0 ? "body.box." + std::to_string(r.prior.box) + "." : std::string();
      why = std::string("the flight task rejects the on-board prior: ") +
            massprops::status_text(r.prior.status);
      if (r.prior.other_box >= 0) why += " (with body.box." + std::to_string(r.prior.other_box) + ")";
      break;
    case task::InitStatus::kBadTuning:  // parse_config checks these ranges first
      why = "the flight task finds the estimator, fault or mode tuning out of range";
      break;
    case task::InitStatus::kBadDesign:
      why = "the flight task rejects the controller design it is built with (hinf::check_design)";
      break;
    default:
      why = "the flight task refuses the configuration (init status " +
            std::to_string(static_cast<int>(r.status)) + ")";
      break;
  }
  const int line = key.empty() ? 0 : line_of_key(text, key);
  std::string out = path;
  if (line > 0) out += ":" + std::to_string(line);
  if (!key.empty()) out += ": " + (key.back() == '.' ? key + "*" : key);
  return out + ": " + why;
}

}  // namespace

task::FswConfig load_fsw_config(const std::string& path, const hinf::Design& design) {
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
  // What the task's init would refuse is bad input too, reported as a parse error is.
  const auto trial = std::make_unique<task::State>();
  const task::InitResult r = task::init(*trial, cfg, design);
  if (r.status != task::InitStatus::kOk) throw SessionError(init_refusal(r, cfg, design, path, s));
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
  try {
    (void)run_cycles(run.duration_s > 0.0 ? run.duration_s : s.run.duration_s,
                     s.sim.params.standby_s, run.cycle_s);
  } catch (const std::invalid_argument& e) {
    throw SessionError((run.duration_s > 0.0 ? "--duration: " : s.file + ": [run].duration_s: ") +
                       e.what());
  }

  for (const Event& e : s.sim.params.events)
    if (e.kind == EventKind::kFswRestart && !o.inproc)
      throw SessionError(s.file + ": [[event]] kind \"fsw_restart\" is supported in process only "
                         "(--inproc); over CAN the flight software is another process: restart "
                         "spinhold-fsw by hand");
  // The CAN interface first: a host without CAN gets its answer before any output exists.
  bsp::SocketCanPort port;
  if (!o.inproc) {
    static const std::uint32_t from_fsw[] = {can::kIdTorqueCommand, can::kIdFswStatus,
                                             can::kIdMassPropsA, can::kIdMassPropsB};
    bsp::SocketCanConfig pc;
    pc.iface = o.iface.c_str();
    pc.ids = from_fsw;
    pc.id_count = 4;
    pc.fd = true;
    pc.rcvbuf_bytes = 1 << 20;
    pc.arrival_time = true;  // real time: command arrival as the bus saw it (jitter figures)
    const bsp::OpenResult r = port.open(pc);
    if (!r.ok())
      throw SessionError("cannot open CAN interface " + o.iface + ": " + r.message +
                         ". Without CAN on this host, run in process (--inproc) or in the VM "
                         "(test/hil/vm/run-in-vm.sh, docs/hil.md)");
  }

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
    summary = run_loop(s, link, run, sinks, o.progress);
  } else {
    PortLink link(port);
    summary = run_loop(s, link, run, sinks, o.progress);
  }
  // Absolute, so that `spinhold replay` finds them from any directory.
  summary["scenario"] = absolute(s.file);
  summary["fsw_config"] = absolute(cfg_path);
  summary["link"] = o.inproc ? "inproc" : "can:" + o.iface;
  csv.close();
  log.close();
  std::ofstream(dir + "/summary.json") << summary.dump(2) << '\n';
  if (o.plots) write_plots(dir);
  summary["out_dir"] = dir;
  return summary;
}

}  // namespace spinhold::simulator
