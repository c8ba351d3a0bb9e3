// XC-14: the flight task of this build fed with a recorded lockstep bus log, printing the bus
// log it would have produced (docs/sdd/cross.md, docs/flight-build.md).
//
// Reads a candump log of a lockstep run (`spinhold sim --lockstep` or `--inproc`: bus.log) and
// the FSW configuration, and does what spinhold-fsw --lockstep does with the frames its socket
// filter lets through (tick, rate, drill, ground command): keep them, and on each tick whose
// CRC and content are right run one cycle (task::cycle: receive, step, transmit_command,
// prepare_next, transmit_telemetry). Writes the log back with every FSW frame (torque command,
// status, mass properties A and B) replaced by the one this build produced, so a host log and a
// target's output compare byte for byte (`cmp`), timestamps included: they are the log's.
//
// In lockstep the simulator's frames depend only on the FSW frames before them, so equal FSW
// frames for the same inputs, cycle after cycle, mean the closed loops over the bus are equal
// too (induction over the cycles); a mismatch is reported at the first cycle where it occurs.
//
// Usage: spinhold_fsw_replay LOG FSW_CONFIG OUT_LOG [--cycle-times FILE]
//   --cycle-times FILE   one line per cycle: wall time of task::cycle in ns (CLOCK_MONOTONIC)
// Exit: 0 every FSW frame equals the logged one; 1 a mismatch or a missing frame (the first is
//       described on stderr); 2 bad usage or unreadable input.
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "sim/can/candump.hpp"
#include "fsw/can/dictionary.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"
#include "fsw/task/config_parser.hpp"
#include "fsw/task/task.hpp"

namespace {

namespace can = spinhold::can;
namespace task = spinhold::task;

bool from_fsw(std::uint32_t id) {
  return id == can::kIdTorqueCommand || id == can::kIdFswStatus || id == can::kIdMassPropsA ||
         id == can::kIdMassPropsB;
}
// spinhold-fsw's socket filter (fsw/app/main.cpp kRxIds).
bool to_fsw(std::uint32_t id) {
  return id == can::kIdLockstepTick || id == can::kIdRateTelemetry ||
         id == can::kIdDrillTelemetry || id == can::kIdGroundCommand;
}

bool read_file(const char* path, std::vector<char>& out) {
  FILE* f = std::fopen(path, "rb");
  if (f == nullptr) return false;
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.insert(out.end(), buf, buf + n);
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  return ok;
}

std::int64_t monotonic_ns() {
  timespec ts{};
  if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) return 0;
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

int usage(const char* why) {
  std::fprintf(stderr, "spinhold_fsw_replay: %s\nusage: spinhold_fsw_replay LOG FSW_CONFIG OUT_LOG [--cycle-times FILE]\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && !(argc == 6 && std::strcmp(argv[4], "--cycle-times") == 0))
    return usage("wrong arguments");
  const char* log_path = argv[1];
  const char* cfg_path = argv[2];
  std::vector<char> cfg_text;
  if (!read_file(cfg_path, cfg_text) || cfg_text.empty()) return usage("cannot read the FSW configuration");
  task::FswConfig cfg;
  task::ConfigError err;
  if (!task::parse_config(cfg_text.data(), cfg_text.size(), cfg, err)) {
    std::fprintf(stderr, "spinhold_fsw_replay: %s: line %d %s: %s\n", cfg_path, err.line, err.key, err.reason);
    return 2;
  }
  auto state = std::make_unique<task::State>();
  if (task::init(*state, cfg, spinhold::hinf::generated::kReference).status != task::InitStatus::kOk) {
    std::fprintf(stderr, "spinhold_fsw_replay: the flight task refused %s\n", cfg_path);
    return 2;
  }
  FILE* in = std::fopen(log_path, "r");
  if (in == nullptr) return usage("cannot open the log");
  FILE* out = std::fopen(argv[3], "w");
  if (out == nullptr) {
    std::fclose(in);
    return usage("cannot write the output log");
  }
  FILE* times = argc == 6 ? std::fopen(argv[5], "w") : nullptr;
  if (argc == 6 && times == nullptr) {
    std::fclose(in);
    std::fclose(out);
    return usage("cannot write the cycle-times file");
  }

  can::E2eP01CheckState tick_e2e{};
  std::array<can::CanFrame, task::kMaxRxFrames> rx{};
  int n_rx = 0;
  std::array<can::CanFrame, task::kTxFrames> tx{};
  int tx_count = 0;
  int tx_next = 0;
  std::uint64_t line_no = 0, cycles = 0, compared = 0, mismatches = 0;
  char line[512];
  char text[can::kMaxCandumpLine + 1];
  int rc = 0;
  while (std::fgets(line, sizeof line, in) != nullptr) {
    ++line_no;
    const std::size_t len = std::strlen(line);
    if (std::strspn(line, " \t\r\n") == len) continue;
    can::CandumpRecord r;
    const can::CandumpParse p = can::parse_candump_line(line, len, r);
    if (!p.ok()) {
      std::fprintf(stderr, "spinhold_fsw_replay: %s:%llu:%zu: %s\n", log_path,
                   static_cast<unsigned long long>(line_no), p.column + 1, can::to_string(p.error));
      rc = 2;
      break;
    }
    const can::CanFrame& f = r.frame;
    can::CanFrame written = f;
    if (from_fsw(f.id)) {
      ++compared;
      if (tx_next < tx_count) {
        written = tx[static_cast<std::size_t>(tx_next++)];
        written.time_ns = f.time_ns;
      }
      if (!can::same_content(written, f) || written.id != f.id) {
        if (mismatches++ == 0) {
          std::fprintf(stderr, "spinhold_fsw_replay: first difference at %s:%llu (cycle %llu): logged %s",
                       log_path, static_cast<unsigned long long>(line_no),
                       static_cast<unsigned long long>(cycles), line);
          if (can::format_candump_line(written, f.time_ns, r.iface, text, sizeof text) > 0)
            std::fprintf(stderr, "spinhold_fsw_replay:   this build %s\n", text);
        }
      }
    } else if (to_fsw(f.id)) {
      if (f.id != can::kIdLockstepTick) {
        if (n_rx < task::kMaxRxFrames) rx[static_cast<std::size_t>(n_rx)] = f;
        if (n_rx < 0x7FFFFFFF) ++n_rx;
      } else {
        can::LockstepTick tick;
        const can::RxResult t = can::receive(&f, tick_e2e, tick);
        if (t.e2e != can::E2eStatus::kWrongCrc && t.codec.ok()) {
          const std::int64_t t0 = monotonic_ns();
          (void)task::cycle(*state, rx.data(), n_rx, tick.step, 0, false, tx, tx_count);
          const std::int64_t t1 = monotonic_ns();
          if (times != nullptr) std::fprintf(times, "%lld\n", static_cast<long long>(t1 - t0));
          tx_next = 0;
          n_rx = 0;
          ++cycles;
        }
      }
    }
    if (can::format_candump_line(written, written.time_ns, r.iface, text, sizeof text) == 0) {
      std::fprintf(stderr, "spinhold_fsw_replay: %s:%llu: cannot format the frame\n", log_path,
                   static_cast<unsigned long long>(line_no));
      rc = 2;
      break;
    }
    std::fprintf(out, "%s\n", text);
  }
  std::fclose(in);
  const bool closed = std::fclose(out) == 0 && (times == nullptr || std::fclose(times) == 0);
  if (rc != 0) return rc;
  if (!closed) return usage("cannot finish writing the output");
  std::printf("spinhold_fsw_replay: %llu cycles, %llu FSW frames compared, %llu differ\n",
              static_cast<unsigned long long>(cycles), static_cast<unsigned long long>(compared),
              static_cast<unsigned long long>(mismatches));
  return mismatches == 0 && compared > 0 ? 0 : 1;
}
