#include "sim/simulator/replay.hpp"

#include <cstdio>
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

// Physical value of a signal as the DBC defines it (raw little-endian field, sign, scaling).
double physical(const can::SignalDef& sig, const can::CanFrame& f) {
  const std::uint64_t raw = can::get_raw(can::to_words(f.data), sig.start_bit, sig.length);
  std::int64_t v = static_cast<std::int64_t>(raw);
  if (sig.is_signed && sig.length < 64 && (raw >> (sig.length - 1)) != 0)
    v = static_cast<std::int64_t>(raw | (~std::uint64_t{0} << sig.length));
  return static_cast<double>(v) * sig.factor + sig.offset;
}

// "<message> at t = <logged time> s: <signal> logged <a> replayed <b> [unit], ..." for the
// signals that differ (with the raw frames when the message is unknown or none differs).
std::string difference(std::size_t line, const can::CanFrame& logged, const can::CanFrame* replayed) {
  char head[96];
  std::snprintf(head, sizeof head, "log frame %zu (logged at t = %.6f s)", line,
                static_cast<double>(logged.time_ns) * 1e-9);
  std::string out = head;
  if (replayed == nullptr) return out + ": logged " + describe(logged) + ", replayed nothing";
  const can::MessageDef* def = can::find_message(logged.id);
  std::string signals;
  if (def != nullptr && replayed->id == logged.id && replayed->len == logged.len) {
    for (std::uint8_t i = 0; i < def->signal_count; ++i) {
      const can::SignalDef& sig = def->signals[i];
      const double a = physical(sig, logged);
      const double b = physical(sig, *replayed);
      if (a == b) continue;
      char item[160];
      std::snprintf(item, sizeof item, "%s%s logged %.9g replayed %.9g%s%s", signals.empty() ? "" : ", ",
                    sig.name, a, b, sig.unit[0] != '\0' ? " " : "", sig.unit);
      signals += item;
    }
  }
  out += std::string(": ") + (def != nullptr ? def->name : "unknown message");
  if (!signals.empty()) out += ": " + signals;
  return out + "; logged " + describe(logged) + ", replayed " + describe(*replayed);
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
      if (res.first_mismatch.empty()) res.first_mismatch = difference(i + 1, f, have ? &produced : nullptr);
    }
  }
  return res;
}

}  // namespace spinhold::simulator
