// spinhold sim SCENARIO [--can IFACE] [--lockstep | --realtime [--speed X]] [--inproc]
//                       [--out DIR] [--fsw-config FILE] [--duration S] [--timeout-ms N]
//                       [--no-plots] [--progress] [--rt-priority N] [--log-epoch S|now]
// The closed loop against the flight software (docs/sim.md, SIM-01).
#include <charconv>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "bsp/realtime.hpp"

#include "sim/cli/commands.hpp"
#include "sim/simulator/record.hpp"
#include "sim/simulator/session.hpp"

namespace spinhold::cli {

namespace {

struct SimCliOptions {
  simulator::SessionOptions session;
  bool lockstep{false};
  bool realtime{false};
  double speed{1.0};
  double duration_s{0.0};
  const CLI::Option* duration_option{nullptr};  ///< to tell a given --duration from the default
  int timeout_ms{2000};
  bool no_plots{false};
  bool progress{false};
  int rt_priority{0};
  std::string log_epoch{"0"};
};

// --log-epoch: whole seconds since the Unix epoch, or "now".
std::int64_t parse_log_epoch_ns(const std::string& v) {
  constexpr std::int64_t kMaxEpochS = 9'000'000'000;  // the log's 10-digit seconds, in int64 ns
  if (v == "now") {
    return std::chrono::duration_cast<std::chrono::seconds>(
               std::chrono::system_clock::now().time_since_epoch()).count() * 1'000'000'000;
  }
  std::int64_t s = -1;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), s);
  if (ec != std::errc{} || end != v.data() + v.size() || s < 0 || s > kMaxEpochS)
    throw InputError("--log-epoch must be whole seconds since 1970 (0.." +
                     std::to_string(kMaxEpochS) + ") or 'now' (got '" + v + "')");
  return s * 1'000'000'000;
}

void run_sim(SimCliOptions& o) {
  if (!(o.speed > 0.0) || !std::isfinite(o.speed))
    throw InputError("--speed must be a positive number (got " + std::to_string(o.speed) + ")");
  if (o.duration_option->count() > 0 && !(o.duration_s > 0.0 && std::isfinite(o.duration_s)))
    throw InputError("--duration must be a finite number of seconds > 0 (got " +
                     std::to_string(o.duration_s) + ")");
  if (o.timeout_ms <= 0) throw InputError("--timeout-ms must be positive");
  o.session.run.log_epoch_ns = parse_log_epoch_ns(o.log_epoch);
  if (o.rt_priority < 0 || o.rt_priority > 99)
    throw InputError("--rt-priority must be 0..99 (got " + std::to_string(o.rt_priority) + ")");
  if (o.rt_priority > 0) {
    // Asked for, so required: a rig that silently runs without its priority would measure
    // something else than it says.
    bsp::RtConfig rc;
    rc.priority = o.rt_priority;
    rc.required = true;
    const bsp::RtResult r = bsp::setup_realtime(rc);
    if (r.status != bsp::RtStatus::kOk)
      throw std::runtime_error(std::string("--rt-priority ") + std::to_string(o.rt_priority) +
                               ": " + r.message);
  }
  auto& s = o.session;
  s.run.time = o.realtime ? simulator::TimeMode::kRealtime : simulator::TimeMode::kLockstep;
  s.run.speed = o.speed;
  s.run.duration_s = o.duration_s;
  s.run.timeout_ns = static_cast<std::int64_t>(o.timeout_ms) * 1000000;
  s.plots = !o.no_plots;
  s.progress = o.progress || o.realtime;
  nlohmann::json summary;
  try {
    summary = simulator::run_session(s);
  } catch (const simulator::SessionError& e) {
    throw InputError(e.what());
  }
  std::cout << "spinhold sim: " << summary["scenario"].get<std::string>() << " ("
            << summary["mode"].get<std::string>() << ", " << summary["link"].get<std::string>()
            << ", plant " << summary["plant"].get<std::string>() << ")\n"
            << simulator::format_summary_table(summary)
            << "  outputs in " << summary["out_dir"].get<std::string>()
            << "/: timeseries.csv summary.json bus.log"
            << (s.plots ? " rate_error.png torque.png inertia.png" : "") << '\n';
}

}  // namespace

void register_sim(CLI::App& app) {
  auto o = std::make_shared<SimCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "sim", "Closed loop: truth plant, sensors and thrusters against the flight software, "
             "over CAN (spinhold-fsw on IFACE) or in process");
  sub->add_option("scenario", o->session.scenario_file, "scenario file (docs/scenario.md)")
      ->required();
  auto* can = sub->add_option("--can", o->session.iface, "CAN interface (default vcan0)");
  auto* ls = sub->add_flag("--lockstep", o->lockstep,
                           "one FSW cycle per tick frame, bit-reproducible (the default)");
  auto* rt = sub->add_flag("--realtime", o->realtime,
                           "wall-clock pacing; the FSW free-runs on its own clock");
  ls->excludes(rt);
  sub->add_option("--speed", o->speed, "real time: simulated seconds per wall second (default 1)")
      ->needs(rt);
  auto* ip = sub->add_flag("--inproc", o->session.inproc,
                           "run the flight task in this process (no bus; same trajectory as "
                           "lockstep over CAN)");
  ip->excludes(rt);
  ip->excludes(can);
  sub->add_option("--out", o->session.out_dir, "output folder (default out/<scenario name>)");
  sub->add_option("--fsw-config", o->session.fsw_config_file,
                  "FSW configuration (default: the scenario's [sim].fsw_config)");
  o->duration_option =
      sub->add_option("--duration", o->duration_s, "simulated seconds (default: the scenario's run)");
  sub->add_option("--timeout-ms", o->timeout_ms,
                  "lockstep: longest wait for the FSW's answer to a tick (default 2000)");
  sub->add_flag("--no-plots", o->no_plots, "skip the PNG plots");
  sub->add_option("--log-epoch", o->log_epoch,
                  "bus.log timestamps from this Unix time: whole seconds, or 'now' (default 0: "
                  "from 0, which log2asc of can-utils before 2025.01 cannot take)");
  sub->add_flag("--progress", o->progress,
                "a progress line on stderr (always on with --realtime)");
  sub->add_flag("--open-loop", o->session.run.open_loop,
                "the FSW runs and estimates, the thrusters get zero (the perturbation the "
                "controller removes)");
  sub->add_option("--rt-priority", o->rt_priority,
                  "SCHED_FIFO priority 1..99 and locked memory for the simulator (0: none, the "
                  "default); fails if not permitted");
  sub->callback([o] { run_sim(*o); });
}

}  // namespace spinhold::cli
