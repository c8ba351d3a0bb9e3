// spinhold-fsw: the flight task on a CAN interface. Thin wiring of fsw/ (configuration, task,
// rate group) and bsp/ (file, CAN port, clock, real-time setup); docs/fsw.md describes the
// cycle, the modes and the lockstep protocol.
//
//   spinhold-fsw --can IFACE --config FILE [--lockstep] [--rt-priority N] [--timing-log FILE]
//                [--checkpoint FILE [--checkpoint-period-s S]]
//   (options also as --opt=value; --version, --help)
//
// Exit status: 2 for bad arguments or configuration, a timing log that cannot be created, a
// checkpoint path that cannot be used or a CAN interface that cannot be opened (as `spinhold
// sim`), 1 if the required real-time setup fails or the timing log cannot be written at the
// end; otherwise it runs until SIGTERM or SIGINT, ends after the cycle in progress and exits 0.
#include <array>
#include <charconv>
#include <cstdint>
#include <cstring>

#include "bsp/checkpoint_store.hpp"
#include "bsp/clock.hpp"
#include "bsp/file.hpp"
#include "bsp/options.hpp"
#include "bsp/realtime.hpp"
#include "bsp/socketcan.hpp"
#include "bsp/stop.hpp"
#include "fsw/can/dictionary.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"
#include "fsw/rategroup/rategroup.hpp"
#include "fsw/task/config_parser.hpp"
#include "fsw/task/task.hpp"

namespace {

using namespace spinhold;

// A message assembled in a fixed buffer (no heap, no iostream).
struct Msg {
  char text[512]{};
  std::size_t n{0};
  Msg& add(const char* s) {
    while (*s != '\0' && n + 1 < sizeof text) text[n++] = *s++;
    text[n] = '\0';
    return *this;
  }
  Msg& add(long v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf - 1, v);
    *r.ptr = '\0';
    return add(buf);
  }
};

constexpr const char* kUsage =
    "usage: spinhold-fsw --can IFACE --config FILE [--lockstep] [--rt-priority N]\n"
    "                    [--timing-log FILE] [--checkpoint FILE [--checkpoint-period-s S]]\n"
    "                    | --version | --help\n"
    "  (each option also as --opt=value)\n"
    "  --can IFACE        SocketCAN interface (CAN FD), e.g. vcan0\n"
    "  --config FILE      flight configuration (key = value lines, docs/fsw.md)\n"
    "  --lockstep         run one cycle per lockstep tick frame from the simulator\n"
    "  --rt-priority N    SCHED_FIFO priority 1..99 and locked memory (0: none, default)\n"
    "  --timing-log FILE  free-running: each cycle's start and command latency from its\n"
    "                     release, written to FILE when stopped (SIGTERM or SIGINT)\n"
    "  --checkpoint FILE  keep the task's learned state in FILE (replaced atomically after\n"
    "                     a cycle's frames are sent) and offer it to the task at start-up\n"
    "  --checkpoint-period-s S  seconds between checkpoints, [1, 3600] (default 10)\n"
    "  --version          print the version and exit\n";

int usage_error(const char* what) {
  bsp::write_stderr(Msg().add("spinhold-fsw: ").add(what).add("\n").text);
  bsp::write_stderr(kUsage);
  return 2;
}

struct Args {
  const char* iface{nullptr};
  const char* config{nullptr};
  bool lockstep{false};
  int rt_priority{0};
  const char* timing_log{nullptr};
  const char* checkpoint{nullptr};
  double checkpoint_period_s{checkpoint::kDefaultPeriod_s};
};

int parse_args(int argc, char** argv, Args& a) {
  enum : int { kCan = 1, kConfig, kLockstep, kRtPriority, kTimingLog, kCheckpoint,
               kCheckpointPeriod, kHelp, kVersion };
  static constexpr bsp::LongOption kOptions[] = {
      {"can", true, kCan},           {"config", true, kConfig},
      {"lockstep", false, kLockstep}, {"rt-priority", true, kRtPriority},
      {"timing-log", true, kTimingLog}, {"checkpoint", true, kCheckpoint},
      {"checkpoint-period-s", true, kCheckpointPeriod}, {"help", false, kHelp},
      {"version", false, kVersion}};
  bsp::OptionParser p(argc, argv, kOptions, sizeof kOptions / sizeof kOptions[0]);
  const char* value = nullptr;
  const char* word = nullptr;
  for (int c = p.next(value, word); c != bsp::kOptionsEnd; c = p.next(value, word)) {
    switch (c) {
      case kCan: a.iface = value; break;
      case kConfig: a.config = value; break;
      case kLockstep: a.lockstep = true; break;
      case kRtPriority: {
        const char* end = value + std::strlen(value);
        const auto r = std::from_chars(value, end, a.rt_priority);
        if (r.ec != std::errc{} || r.ptr != end || a.rt_priority < 0 || a.rt_priority > 99)
          return usage_error("--rt-priority: expected an integer in [0, 99]");
        break;
      }
      case kTimingLog: a.timing_log = value; break;
      case kCheckpoint: a.checkpoint = value; break;
      case kCheckpointPeriod: {
        const char* end = value + std::strlen(value);
        const auto r = std::from_chars(value, end, a.checkpoint_period_s);
        if (r.ec != std::errc{} || r.ptr != end || !(a.checkpoint_period_s >= 1.0) ||
            !(a.checkpoint_period_s <= 3600.0))
          return usage_error("--checkpoint-period-s: expected seconds in [1, 3600]");
        break;
      }
      case kHelp: bsp::write_stdout(kUsage); return 0;
      case kVersion: bsp::write_stdout("spinhold-fsw " SPINHOLD_VERSION "\n"); return 0;
      default:  // unknown, or missing its value
        return usage_error(Msg().add("unknown or incomplete argument '").add(word).add("'").text);
    }
  }
  if (p.first_operand() < argc)
    return usage_error(Msg().add("unexpected argument '").add(argv[p.first_operand()]).add("'").text);
  if (a.iface == nullptr) return usage_error("--can IFACE is required");
  if (a.config == nullptr) return usage_error("--config FILE is required");
  if (a.checkpoint == nullptr && a.checkpoint_period_s != checkpoint::kDefaultPeriod_s)
    return usage_error("--checkpoint-period-s needs --checkpoint FILE");
  return -1;  // go on
}

// Large objects in static storage, built once before the loop.
task::State g_state;
char g_config_text[task::kMaxConfigBytes];
std::array<can::CanFrame, task::kMaxRxFrames> g_rx;

// --checkpoint: the store, and the cycles since the last record was kept.
bsp::FileCheckpointStore g_checkpoints;
bool g_checkpointing = false;
std::uint32_t g_checkpoint_period_cycles = 1;
std::uint32_t g_cycles_since_checkpoint = 0;
std::uint32_t g_checkpoint_failures = 0;

// Opens the store and offers what it holds to the freshly initialised task (CKP-21, CKP-22).
// A record the task rejects is reported and the task warm-starts from the telemetry; a path
// that cannot be used is a bad argument.
int open_checkpoint(const Args& a) {
  if (a.checkpoint == nullptr) return -1;
  const bsp::FileResult o = g_checkpoints.open(a.checkpoint);
  if (!o.ok) return usage_error(Msg().add("--checkpoint: ").add(o.message).text);
  static std::array<std::uint8_t, bsp::kMaxCheckpointBytes> buf;
  std::size_t n = 0;
  bsp::FileResult io;
  const bsp::StoreRead r = g_checkpoints.read(buf.data(), buf.size(), n, io);
  if (r == bsp::StoreRead::kError && io.err != 0)
    return usage_error(Msg().add("--checkpoint: ").add(io.message).text);
  if (r != bsp::StoreRead::kAbsent) {  // a file too large for any record: offered as empty
    const checkpoint::Status st = task::offer_checkpoint(g_state, buf.data(), n);
    bsp::write_stderr(Msg().add("spinhold-fsw: --checkpoint ").add(a.checkpoint).add(": ")
                          .add(checkpoint::to_string(st)).add("\n").text);
  }
  g_checkpointing = true;
  const double cycles = a.checkpoint_period_s / g_state.config.sample_time_s;
  g_checkpoint_period_cycles = cycles < 1.0 ? 1u : static_cast<std::uint32_t>(cycles + 0.5);
  return -1;
}

// After a cycle's frames are sent: the learned state to the store, every period. A failing
// medium is reported (the first failure, then every 100th) and never stops the cycles.
void keep_checkpoint() {
  if (!g_checkpointing) return;
  if (g_cycles_since_checkpoint < g_checkpoint_period_cycles) ++g_cycles_since_checkpoint;
  if (g_cycles_since_checkpoint < g_checkpoint_period_cycles) return;
  static checkpoint::Bytes bytes;
  if (!task::save_checkpoint(g_state, bytes)) return;
  g_cycles_since_checkpoint = 0;
  const bsp::FileResult w = g_checkpoints.write(bytes.data(), bytes.size());
  if (w.ok) return;
  if (g_checkpoint_failures % 100 == 0)
    bsp::write_stderr(Msg().add("spinhold-fsw: --checkpoint: ").add(w.message).add("\n").text);
  if (g_checkpoint_failures < 0xFFFFFFFFu) ++g_checkpoint_failures;
}

int load(const Args& a) {
  std::size_t len = 0;
  const bsp::FileResult f = bsp::read_file(a.config, g_config_text, sizeof g_config_text, len);
  if (!f.ok) return usage_error(Msg().add("--config: ").add(f.message).text);
  task::FswConfig cfg;
  task::ConfigError err;
  if (!task::parse_config(g_config_text, len, cfg, err)) {
    Msg m;
    m.add("spinhold-fsw: ").add(a.config);
    if (err.line > 0) m.add(":").add(static_cast<long>(err.line));
    if (err.key[0] != '\0') m.add(": ").add(err.key);
    m.add(": ").add(err.reason).add("\n");
    bsp::write_stderr(m.text);
    return 2;
  }
  const task::InitResult r = task::init(g_state, cfg, hinf::generated::kReference);
  if (r.status != task::InitStatus::kOk) {
    Msg m;
    m.add("spinhold-fsw: ").add(a.config).add(": ");
    if (r.status == task::InitStatus::kBadPrior) {
      m.add("on-board prior rejected: ").add(massprops::status_text(r.prior.status));
      if (r.prior.box >= 0) {
        m.add(" (body.box.").add(static_cast<long>(r.prior.box));
        if (r.prior.other_box >= 0) m.add(" and body.box.").add(static_cast<long>(r.prior.other_box));
        m.add(")");
      }
    } else if (r.status == task::InitStatus::kBadTuning) {
      m.add("estimator, fault or mode tuning out of range");
    } else if (r.status == task::InitStatus::kPeriodMismatch) {
      m.add("sample_time_s differs from the controller design's sample time");
    } else {
      m.add("the compiled-in controller design is inconsistent");
    }
    bsp::write_stderr(m.add("\n").text);
    return 2;
  }
  return -1;
}

// Timing of the free-running cycles, for --timing-log: how long after its release each cycle
// started and sent its command (the cycle-start latency is what cyclictest measures for a
// bare thread). The first kTimingCapacity cycles are kept (3.4 min at 10 Hz), the rest counted.
constexpr std::size_t kTimingCapacity = 2048;
struct CycleTiming {
  std::uint64_t release_index{0};
  std::int64_t start_latency_ns{0};
  std::int64_t command_latency_ns{0};
};
std::array<CycleTiming, kTimingCapacity> g_timing;
std::size_t g_timing_count = 0;  // cycles run

constexpr const char* kTimingHeader =
    "# spinhold-fsw cycle timing: release_index start_latency_ns command_latency_ns (from the "
    "release, CLOCK_MONOTONIC)\n";

// Text written in pieces of at most 128 lines (64 bytes each at most).
struct TextChunk {
  char text[128 * 64];
  std::size_t n{0};
  void add(long long v, char end) {
    const auto r = std::to_chars(text + n, text + sizeof text - 1, v);
    if (r.ec != std::errc{}) return;  // cannot happen: the caller flushes at 128 lines
    n = static_cast<std::size_t>(r.ptr - text);
    text[n++] = end;
  }
};
TextChunk g_chunk;

// Appends the kept timings to path (created with its header at start-up), one cycle a line,
// then a line with the counts.
bool write_timing_log(const char* path) {
  const std::size_t kept = g_timing_count < kTimingCapacity ? g_timing_count : kTimingCapacity;
  bool ok = true;
  const auto flush = [&] {
    if (g_chunk.n == 0 || !ok) return;
    const bsp::FileResult w = bsp::append_file(path, g_chunk.text, g_chunk.n);
    if (!w.ok) {
      bsp::write_stderr(Msg().add("spinhold-fsw: --timing-log: ").add(w.message).add("\n").text);
      ok = false;
    }
    g_chunk.n = 0;
  };
  for (std::size_t i = 0; i < kept; ++i) {
    g_chunk.add(static_cast<long long>(g_timing[i].release_index), ' ');
    g_chunk.add(g_timing[i].start_latency_ns, ' ');
    g_chunk.add(g_timing[i].command_latency_ns, '\n');
    if ((i + 1) % 128 == 0) flush();
  }
  flush();
  const Msg counts = Msg().add("# cycles ").add(static_cast<long>(g_timing_count)).add(", kept ")
                         .add(static_cast<long>(kept)).add("\n");
  const bsp::FileResult w = ok ? bsp::append_file(path, counts.text, counts.n) : bsp::FileResult{};
  return ok && w.ok;
}

// Sends tx[0..n); a refused frame is counted by the port.
void send_all(bsp::CanPort& port, const can::CanFrame* tx, int n) {
  for (int i = 0; i < n; ++i) (void)port.send(tx[i]);
}

// One cycle, its frames sent as they are made: the torque command first, then the telemetry
// (task::cycle's order and numbers). A lockstep
// simulator reads the command while the rest is computed, and it waits for all four frames
// before its next tick, so nothing moves onto the tick-to-command path.
// command_sent_ns (if given) gets the time the command was handed to the port.
void run_cycle(bsp::CanPort& port, int n, std::uint32_t cycle, std::uint32_t missed,
               std::int64_t* command_sent_ns = nullptr) {
  std::array<can::CanFrame, task::kTxFrames> tx{};
  const task::Inputs in = task::receive(g_state, g_rx.data(), n, cycle, missed, port.bus_state().bus_off);
  const task::Outputs out = task::step(g_state, in);
  send_all(port, tx.data(), task::transmit_command(g_state, out, tx.data()));
  if (command_sent_ns != nullptr) *command_sent_ns = bsp::monotonic_ns();
  send_all(port, tx.data(), task::transmit_telemetry(g_state, out, tx.data()));
  keep_checkpoint();  // outside the step, after the cycle's outputs (CKP-22)
}

// Lockstep: collect frames until a tick arrives, run the cycle numbered by the tick, reply.
// Returns when a stop was requested.
void run_lockstep(bsp::CanPort& port) {
  can::E2eP01CheckState tick_e2e{};
  bsp::MonotonicClock clock;
  int n = 0;  // frames seen since the last tick; the first kMaxRxFrames are kept, the rest
              // are counted as dropped by task::receive
  while (!bsp::stop_requested()) {
    const bsp::WaitStatus w = port.wait_readable(1'000'000'000);
    if (w == bsp::WaitStatus::kError) (void)clock.sleep_until_ns(clock.now_ns() + 10'000'000);
    if (w != bsp::WaitStatus::kReadable) continue;
    can::CanFrame f;
    while (port.receive(f) == bsp::RxStatus::kFrame) {
      if (f.id != can::kIdLockstepTick) {
        if (n < task::kMaxRxFrames) g_rx[static_cast<std::size_t>(n)] = f;
        if (n < 0x7FFFFFFF) ++n;
        continue;
      }
      can::LockstepTick tick;
      const can::RxResult r = can::receive(&f, tick_e2e, tick);
      // The tick only schedules: any frame whose CRC and content are right counts (its first
      // frame is INITIAL, a lost tick makes the next one OK-SOME-LOST or a re-sync).
      if (r.e2e == can::E2eStatus::kWrongCrc || !r.codec.ok()) continue;
      run_cycle(port, n, tick.step, 0);
      n = 0;
    }
  }
}

// Free-running: absolute releases on the monotonic clock; skipped releases are reported to
// the task as missed cycles. Returns when a stop was requested.
void run_free(bsp::CanPort& port, double period_s, bool keep_timing) {
  bsp::MonotonicClock clock;
  rategroup::Config rc;
  rc.period_ns = static_cast<std::int64_t>(period_s * 1e9 + 0.5);
  rategroup::RateGroup rg(rc, clock.now_ns() + rc.period_ns);
  std::uint64_t skipped_seen = 0;
  for (;;) {
    (void)clock.sleep_until_ns(rg.next_release_ns());
    if (bsp::stop_requested()) return;
    const rategroup::CycleInfo info = rg.begin_cycle(clock.now_ns());
    int n = 0;
    can::CanFrame f;
    while (n < task::kMaxRxFrames && port.receive(f) == bsp::RxStatus::kFrame)
      g_rx[static_cast<std::size_t>(n++)] = f;
    const auto missed = static_cast<std::uint32_t>(rg.skipped() - skipped_seen);
    skipped_seen = rg.skipped();
    std::int64_t sent_ns = 0;
    run_cycle(port, n, static_cast<std::uint32_t>(info.release_index), missed,
              keep_timing ? &sent_ns : nullptr);
    if (keep_timing) {
      if (g_timing_count < kTimingCapacity)
        g_timing[g_timing_count] = {info.release_index, info.latency_ns, sent_ns - info.release_ns};
      ++g_timing_count;
    }
    (void)rg.end_cycle(clock.now_ns());
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (const int rc = parse_args(argc, argv, args); rc >= 0) return rc;
  if (const int rc = load(args); rc >= 0) return rc;
  if (const int rc = open_checkpoint(args); rc >= 0) return rc;

  if (args.timing_log != nullptr) {  // a path that cannot be written fails now, not at the end
    const bsp::FileResult w = bsp::write_file(args.timing_log, kTimingHeader, std::strlen(kTimingHeader));
    if (!w.ok) return usage_error(Msg().add("--timing-log: ").add(w.message).text);
  }
  if (!bsp::install_stop_handler()) {
    bsp::write_stderr("spinhold-fsw: cannot install the SIGTERM/SIGINT handler\n");
    return 1;
  }

  static const std::array<std::uint32_t, 4> kRxIds = {
      can::kIdLockstepTick, can::kIdRateTelemetry, can::kIdDrillTelemetry, can::kIdGroundCommand};
  bsp::SocketCanConfig cc;
  cc.iface = args.iface;
  cc.ids = kRxIds.data();
  cc.id_count = kRxIds.size();
  static bsp::SocketCanPort port;
  const bsp::OpenResult o = port.open(cc);
  if (!o.ok()) {
    bsp::write_stderr(Msg().add("spinhold-fsw: --can ").add(args.iface).add(": ").add(o.message).add("\n").text);
    return 2;
  }
  bsp::RtConfig rt;
  rt.priority = args.rt_priority;
#ifdef SPINHOLD_RT_REQUIRED
  rt.required = args.rt_priority > 0;  // on the target a requested priority is mandatory
#endif
  const bsp::RtResult r = bsp::setup_realtime(rt);
  if (r.status == bsp::RtStatus::kFailed) {
    bsp::write_stderr(Msg().add("spinhold-fsw: real-time setup: ").add(r.message).add("\n").text);
    return 1;
  }
  if (args.lockstep) {
    run_lockstep(port);
    return 0;
  }
  run_free(port, g_state.config.sample_time_s, args.timing_log != nullptr);
  return args.timing_log != nullptr && !write_timing_log(args.timing_log) ? 1 : 0;
}
