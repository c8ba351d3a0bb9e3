// Integration tests of the simulator on the host: the closed loop in process and in lockstep
// over the in-memory bus, determinism, replay (docs/sdd/sim.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "sim/simulator/replay.hpp"
#include "sim/simulator/simulator.hpp"
#include "test/integration/sim/loop_fixture.hpp"

namespace sim = spinhold::simulator;
namespace st = spinhold::simulator::testing;
using spinhold::Vec3;

namespace {

struct LoopRun {
  nlohmann::json summary;
  std::string csv;
  std::string log;
};

LoopRun run_inproc(const spinhold::scenario::Scenario& s, double duration_s) {
  const auto cfg = st::reference_fsw_config();
  sim::InprocLink link(cfg, st::reference_design());
  sim::RunOptions o;
  o.cycle_s = cfg.sample_time_s;
  o.duration_s = duration_s;
  std::ostringstream csv, log;
  LoopRun r;
  r.summary = sim::run_closed_loop(s, s.sim.params, link, o, {&csv, &log});
  r.csv = csv.str();
  r.log = log.str();
  return r;
}

// Cycles of a run to t_end_s: it starts standby_s before t = 0, one cycle per 0.1 s.
int cycles_of(const spinhold::scenario::Scenario& s, double t_end_s) {
  return static_cast<int>(std::llround((t_end_s + s.sim.params.standby_s) / 0.1));
}

}  // namespace

// SIM-15 (host part), SIM-02, SIM-08: the reference extraction in process meets the control
// target with the thrusters limited to 1000 N m per axis.
TEST(SimLoop, ReferenceExtractionInProcessMeetsControlTarget) {
  const auto s = st::reference_scenario();
  const LoopRun r = run_inproc(s, 0.0);
  const auto& e = r.summary["rate_error"];
  std::printf("reference in process: peak |w - w_ref|/|w0| = %.3g, rms %.3g, peak torque %.4g N m, "
              "impulse %.4g N m s (ideal ff %.4g), %.3g s wall\n",
              e["peak_rel"].get<double>(), e["rms_rel"].get<double>(),
              r.summary["peak_applied_torque_Nm"].get<double>(),
              r.summary["angular_impulse_Nms"]["applied"].get<double>(),
              r.summary["angular_impulse_Nms"]["ideal_feedforward"].get<double>(),
              r.summary["wall_time_s"].get<double>());
  EXPECT_LE(e["peak_rel"].get<double>(), 1e-3);
  EXPECT_LE(r.summary["peak_applied_torque_Nm"].get<double>(), 1000.0);
  EXPECT_EQ(r.summary["frames_lost"].get<long long>(), 0);
  EXPECT_EQ(r.summary["e2e_errors"].get<long long>(), 0);
  EXPECT_EQ(r.summary["cycles"].get<int>(), cycles_of(s, s.run.duration_s));
  // The FSW engaged (standby -> active) and never fell into safe mode.
  bool active = false;
  for (const auto& t : r.summary["mode_transitions"]) {
    if (t["to"].get<int>() == 1) active = true;
    EXPECT_NE(t["to"].get<int>(), 2) << "safe mode at t = " << t["t_s"].get<double>();
  }
  EXPECT_TRUE(active);
}

// SIM-11: without a time series the loop leaves out the attitude angles its bound shows to be
// below the peak so far (SummaryBuilder gets NaN for them): the summary is the same bit for bit
// as that of a run that computes every angle for its CSV. Over these 300 s about 1200 of the
// 3150 angles are left out.
TEST(SimLoop, SummaryWithoutTimeSeriesEqualsSummaryWithIt) {
  const auto s = st::reference_scenario();
  const LoopRun with_csv = run_inproc(s, 300.0);
  const auto cfg = st::reference_fsw_config();
  sim::InprocLink link(cfg, st::reference_design());
  sim::RunOptions o;
  o.cycle_s = cfg.sample_time_s;
  o.duration_s = 300.0;
  nlohmann::json bare = sim::run_closed_loop(s, s.sim.params, link, o, {});
  nlohmann::json full = with_csv.summary;
  for (auto* j : {&bare, &full}) {
    j->erase("wall_time_s");
    j->erase("realtime_factor");
  }
  EXPECT_EQ(bare.dump(), full.dump());
  // The case is exercised: many angles lie clearly below the peak before them (column 13 of
  // the time series, attitude_error_deg), where the bound (within 1e-12 + angle^2 / 12 of the angle) leaves them
  // out.
  std::istringstream rows(with_csv.csv);
  std::string line;
  std::getline(rows, line);  // header
  double peak = 0.0;
  int below = 0;
  while (std::getline(rows, line)) {
    std::istringstream fields(line);
    std::string f;
    for (int i = 0; i < 13; ++i) std::getline(fields, f, ',');
    const double a = std::stod(f);
    if (a * (1.0 + 1e-9) < peak) ++below;
    peak = std::max(peak, a);
  }
  EXPECT_GT(below, 50);  // 103 of the 3000 rows with the reference scenario today
}

// SIM-03, SIM-05: two runs with the same seed are identical bit for bit; another seed differs.
TEST(SimLoop, SameSeedSameRunOtherSeedOtherNoise) {
  auto s = st::reference_scenario();
  const LoopRun a = run_inproc(s, 30.0);
  const LoopRun b = run_inproc(s, 30.0);
  EXPECT_EQ(a.csv, b.csv);
  EXPECT_EQ(a.log, b.log);
  s.sim.params.seed += 1;
  const LoopRun c = run_inproc(s, 30.0);
  ASSERT_GT(s.sim.params.gyro.noise_sigma_radps, 0.0);
  EXPECT_NE(a.csv, c.csv);
}

// SIM-03, SIM-04: lockstep over a bus (the in-memory one, with the flight task in its own
// thread as spinhold-fsw runs it) gives the in-process trajectory and bus log bit for bit.
TEST(SimLoop, LockstepOverMemoryBusEqualsInProcess) {
  const auto s = st::reference_scenario();
  const auto cfg = st::reference_fsw_config();
  spinhold::bsp::MemoryBus bus;
  spinhold::bsp::MemoryPortConfig pc;
  pc.accept_all = true;
  pc.depth = 256;
  auto* sim_port = bus.open_port(pc);
  auto* fsw_port = bus.open_port(pc);
  ASSERT_NE(sim_port, nullptr);
  ASSERT_NE(fsw_port, nullptr);
  std::ostringstream csv, log;
  nlohmann::json summary;
  {
    st::LockstepFswThread fsw(*fsw_port, cfg);
    sim::PortLink link(*sim_port);
    sim::RunOptions o;
    o.cycle_s = cfg.sample_time_s;
    o.duration_s = 60.0;
    summary = sim::run_closed_loop(s, s.sim.params, link, o, {&csv, &log});
  }
  const LoopRun inproc = run_inproc(s, 60.0);
  EXPECT_EQ(csv.str(), inproc.csv);
  EXPECT_EQ(log.str(), inproc.log);
  EXPECT_EQ(summary["round_trip_us"]["count"].get<int>(), cycles_of(s, 60.0));
}

// SIM-13: the bus log of a run replays through the flight task bit for bit, and a changed
// logged command is found.
TEST(SimLoop, ReplayReproducesLoggedCommandsAndFindsAChange) {
  const auto s = st::reference_scenario();
  const LoopRun r = run_inproc(s, 60.0);
  const auto dir = std::filesystem::temp_directory_path() / "spinhold_sim_replay_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bus.log").string();
  std::ofstream(path) << r.log;
  const auto log = sim::read_candump_file(path);
  const auto cfg = st::reference_fsw_config();
  const sim::ReplayResult ok = sim::replay(log, cfg, st::reference_design());
  EXPECT_TRUE(ok.lockstep);
  const auto n = static_cast<std::uint64_t>(cycles_of(s, 60.0));
  EXPECT_EQ(ok.cycles, n);
  EXPECT_EQ(ok.compared, 4u * n);
  EXPECT_EQ(ok.torque_commands, n);
  EXPECT_EQ(ok.mismatches, 0u) << ok.first_mismatch;

  // Change one payload byte of the 300th torque command (its CRC no longer matches either).
  auto changed = log;
  int seen = 0;
  for (auto& rec : changed) {
    if (rec.frame.id == spinhold::can::kIdTorqueCommand && ++seen == 300) {
      rec.frame.data[5] ^= 0x01;
      break;
    }
  }
  const sim::ReplayResult bad = sim::replay(changed, cfg, st::reference_design());
  EXPECT_EQ(bad.mismatches, 1u);
  EXPECT_NE(bad.first_mismatch.find("logged"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// SIM-12, CAN-25: with --log-epoch the bus log is the same log shifted by the epoch; it
// replays as before, also with candump -x's direction token after every line; and can-utils'
// log2asc writes its header once (from 0 it writes one per line of the first second).
TEST(SimLoop, EpochLogIsShiftedReplaysWithDirectionTokensAndSuitsLog2asc) {
  const auto s = st::reference_scenario();
  const auto cfg = st::reference_fsw_config();
  const LoopRun zero = run_inproc(s, 5.0);
  sim::InprocLink link(cfg, st::reference_design());
  sim::RunOptions o;
  o.cycle_s = cfg.sample_time_s;
  o.duration_s = 5.0;
  o.log_epoch_ns = 1'700'000'000'000'000'000;
  std::ostringstream csv, log;
  (void)sim::run_closed_loop(s, s.sim.params, link, o, {&csv, &log});
  std::istringstream a(zero.log), b(log.str());
  std::string la, lb, with_token;
  std::size_t lines = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    // (0000000012.300000) -> (1700000012.300000): the same line with the seconds shifted.
    ASSERT_EQ(std::stoll(lb.substr(1, 10)) - std::stoll(la.substr(1, 10)), 1'700'000'000) << lb;
    ASSERT_EQ(lb.substr(11), la.substr(11));
    with_token += lb + (lines % 2 == 0 ? " R\n" : " T\n");
    ++lines;
  }
  EXPECT_FALSE(std::getline(b, lb)) << "the epoch log is longer";
  ASSERT_GT(lines, 100u);

  const auto dir = std::filesystem::temp_directory_path() / "spinhold_sim_epoch_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bus.log").string();
  std::ofstream(path) << with_token;
  const sim::ReplayResult r = sim::replay(sim::read_candump_file(path), cfg, st::reference_design());
  EXPECT_EQ(r.cycles, static_cast<std::uint64_t>(cycles_of(s, 5.0)));
  EXPECT_EQ(r.mismatches, 0u) << r.first_mismatch;

  if (std::filesystem::exists("/usr/bin/log2asc")) {
    auto headers = [&](const std::string& content) {
      const std::string in = (dir / "in.log").string(), out = (dir / "out.asc").string();
      std::ofstream(in) << content;
      const std::string cmd = "/usr/bin/log2asc -I " + in + " -O " + out + " vcan0";
      EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
      std::ifstream asc(out);
      int n = 0;
      for (std::string l; std::getline(asc, l);) n += l.rfind("date ", 0) == 0 ? 1 : 0;
      return n;
    };
    EXPECT_EQ(headers(log.str()), 1);
  }
  std::filesystem::remove_all(dir);
}

// SIM-12: a malformed log line is reported with file, line and column.
TEST(SimLoop, MalformedLogIsReportedWithItsLine) {
  const auto dir = std::filesystem::temp_directory_path() / "spinhold_sim_badlog_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bad.log").string();
  std::ofstream(path) << "(0000000000.000000) vcan0 110##0" << std::string(40, '0') << "\n"
                      << "(0000000000.100000) vcan0 11X#00\n";
  try {
    (void)sim::read_candump_file(path);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.log:2:"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// SIM-06, SIM-09: a gyro slower than the FSW still has a rate frame in every cycle (its last
// sample repeated, docs/icd.md), so the FSW never sees stale rate data; a faster one sends all
// its samples.
TEST(SimLoop, GyroAtItsOwnRateKeepsEveryCycleFed) {
  for (const double rate_hz : {5.0, 20.0}) {
    auto s = st::reference_scenario();
    s.sim.params.gyro.rate_hz = rate_hz;
    const LoopRun r = run_inproc(s, 20.0);
    const int cycles = cycles_of(s, 20.0);
    std::istringstream log(r.log);
    std::string line;
    int rate_frames = 0;
    while (std::getline(log, line))
      if (line.find(" 110##") != std::string::npos) ++rate_frames;
    EXPECT_EQ(rate_frames, rate_hz < 10.0 ? cycles : 2 * cycles - 1) << rate_hz << " Hz";
    for (const auto& t : r.summary["mode_transitions"])
      EXPECT_NE(t["to"].get<int>(), 2) << rate_hz << " Hz: safe mode at t = " << t["t_s"];
    EXPECT_EQ(r.summary["e2e_errors"].get<long long>(), 0);
  }
}

namespace {

// Column index of `name` in the header line of a time-series CSV (-1: absent).
int column(const std::string& header, const std::string& name) {
  std::istringstream in(header);
  std::string field;
  for (int i = 0; std::getline(in, field, ','); ++i)
    if (field == name) return i;
  return -1;
}

// rms over consecutive ACTIVE cycles of |tau_cmd(k) - tau_cmd(k-1)| (vector norm) [N m].
double rms_command_change_Nm(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  const int tx = column(line, "torque_command_Nm_x"), mode = column(line, "mode");
  EXPECT_GE(tx, 0);
  EXPECT_GE(mode, 0);
  double sum2 = 0.0;
  int n = 0;
  bool prev_active = false;
  Vec3 prev = Vec3::Zero();
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) v.push_back(std::strtod(f.c_str(), nullptr));
    if (static_cast<int>(v.size()) <= std::max(tx + 2, mode)) continue;
    const Vec3 cmd{v[static_cast<std::size_t>(tx)], v[static_cast<std::size_t>(tx + 1)],
                   v[static_cast<std::size_t>(tx + 2)]};
    const bool active = v[static_cast<std::size_t>(mode)] == 1.0;
    if (active && prev_active) {
      sum2 += (cmd - prev).squaredNorm();
      ++n;
    }
    prev = cmd;
    prev_active = active;
  }
  EXPECT_GT(n, 10000);
  return n > 0 ? std::sqrt(sum2 / n) : 0.0;
}

}  // namespace

// EST-34, TSK-28, MOD-23 (issue 15's sample-time test): a drill sensor at any rate the ICD
// allows, dividing the cycle or not, with and without 10 % frame loss, gives a smooth command
// (rms cycle-to-cycle change <= 10 N m; the sample taken as the cycle's gave 80-130 N m at
// 5-14.5 Hz) and an impulse within 2 % of the ideal feed-forward's, with no SAFE episode.
TEST(SimLoop, DrillSensorAtAnyIcdRateGivesASmoothCommand) {
  for (const double loss_p : {0.0, 0.1}) {
    for (const double rate_hz : {1.0, 5.0, 7.0, 10.0, 13.0, 20.0}) {
      auto s = st::reference_scenario();
      s.sim.params.drill.rate_hz = rate_hz;
      s.sim.params.bus.loss_p = loss_p;
      const LoopRun r = run_inproc(s, 0.0);
      const double rms = rms_command_change_Nm(r.csv);
      const auto& imp = r.summary["angular_impulse_Nms"];
      const double ratio = imp["applied"].get<double>() / imp["ideal_feedforward"].get<double>();
      std::printf("drill %4.1f Hz, loss %.0f %%: rms cycle-to-cycle command change %.2f N m, "
                  "impulse ratio %.4f, peak error %.3g\n",
                  rate_hz, 100.0 * loss_p, rms, ratio,
                  r.summary["rate_error"]["peak_rel"].get<double>());
      EXPECT_LE(rms, 10.0) << rate_hz << " Hz, loss " << loss_p;
      EXPECT_LE(ratio, 1.02) << rate_hz << " Hz, loss " << loss_p;
      for (const auto& t : r.summary["mode_transitions"])
        EXPECT_NE(t["to"].get<int>(), 2) << rate_hz << " Hz: safe mode at t = " << t["t_s"];
    }
  }
}
