#include "sim/simulator/replay.hpp"

#include <deque>
#include <fstream>
#include <stdexcept>

#include "fsw/can/dictionary.hpp"
#include "sim/simulator/link.hpp"

namespace spinhold::simulator {
namespace {

bool from_fsw(std::uint32_t id) {
  return id == can::kIdTorqueCommand || id == can::kIdFswStatus || id == can::kIdMassPropsA ||
         id == can::kIdMassPropsB;
}

std::string describe(const can::CanFrame& f) {
  char line[can::kMaxCandumpLine + 1];
  if (can::format_candump_line(f, f.time_ns, "log", line, sizeof line) == 0) return "(malformed)";
  return line;
}

}  // namespace

std::vector<can::CandumpRecord> read_candump_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open candump log '" + path + "'");
  std::vector<can::CandumpRecord> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    can::CandumpRecord r;
    const can::CandumpParse p = can::parse_candump_line(line.c_str(), line.size(), r);
    if (!p.ok())
      throw std::invalid_argument(path + ":" + std::to_string(n) + ":" +
                                  std::to_string(p.column + 1) + ": " + can::to_string(p.error) +
                                  " in '" + line + "'");
    out.push_back(r);
  }
  if (out.empty()) throw std::invalid_argument(path + ": no frames in the log");
  return out;
}

ReplayResult replay(const std::vector<can::CandumpRecord>& log, const task::FswConfig& config,
                    const hinf::Design& design) {
  ReplayResult res;
  for (const auto& r : log)
    if (r.frame.id == can::kIdLockstepTick) res.lockstep = true;

  InprocLink fsw(config, design);
  std::uint32_t last_cycle = 0;
  bool any_cycle = false;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const can::CanFrame& f = log[i].frame;
    if (!from_fsw(f.id)) {
      fsw.send(f);  // a tick runs the cycle
      if (f.id == can::kIdLockstepTick) ++res.cycles;
      continue;
    }
    if (!res.lockstep && f.id == can::kIdTorqueCommand) {
      can::TorqueCommand cmd;
      if (can::decode(f, cmd).ok()) {
        const std::uint32_t missed = any_cycle && cmd.cycle > last_cycle + 1
                                         ? cmd.cycle - last_cycle - 1
                                         : 0;
        fsw.run_cycle(cmd.cycle, missed);
        last_cycle = cmd.cycle;
        any_cycle = true;
        ++res.cycles;
      }
    }
    ++res.compared;
    if (f.id == can::kIdTorqueCommand) ++res.torque_commands;
    can::CanFrame produced;
    const bool have = fsw.receive(produced, 0);
    if (!have || !can::same_content(produced, f)) {
      ++res.mismatches;
      if (res.first_mismatch.empty())
        res.first_mismatch = "log frame " + std::to_string(i + 1) + ": logged " + describe(f) +
                             ", replayed " + (have ? describe(produced) : std::string("nothing"));
    }
  }
  return res;
}

}  // namespace spinhold::simulator
