// Bare SocketCAN echo round trip on a real CAN interface (vcan0): the baseline every HIL
// latency figure is compared with (docs/sdd/hil.md HIL-06..HIL-08). Test code: it talks to
// Linux directly, so other HIL tests can measure the same baseline in their own run.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace spinhold::hil {

// Interface the HIL tests use: $SPINHOLD_CAN_IFACE, else "vcan0".
std::string can_iface();

// Empty when CAN_RAW sockets work on `iface`; otherwise why not (no CAN in this kernel, no
// such interface, interface down), in words meant for a test's SKIPPED or FAILED line.
std::string can_unavailable_reason(const std::string& iface);

// True when the run promised real CAN ($SPINHOLD_HIL_REQUIRE_CAN=1, set by
// test/hil/vm/run-in-vm.sh): then missing CAN is a failure, never a skip (HIL-04).
bool can_required();

// Nearest-rank percentiles of a sample set, in microseconds.
struct LatencyStats {
  std::size_t count = 0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};
LatencyStats summarize(std::vector<double> samples_us);

struct EchoOptions {
  std::size_t frames = 2000;  // frames sent
  bool fd = false;            // CAN FD frames (12..64 bytes, bit-rate switch) instead of classic
  std::size_t window = 1;     // frames in flight; 1 = ping-pong, the round-trip figure
  int timeout_ms = 2000;      // a reply later than this counts as lost and ends the run
  // Echo side in a child process instead of a thread: the topology of the two-process HIL
  // loop (simulator and spinhold-fsw), where every hand-over also switches address space.
  bool echo_in_child_process = false;
};

// One echo run: this thread sends request frames (id 0x7A0) on one CAN_RAW socket, an echo
// thread (or child process) on a second socket returns each one with id 0x7A1 and the same
// flags and payload.
struct EchoRun {
  std::string error;              // non-empty: the run could not be done (socket, thread)
  std::size_t sent = 0;
  std::size_t received = 0;       // replies that arrived in time
  std::size_t corrupted = 0;      // replies whose id, length, flags or payload differ
  std::size_t out_of_order = 0;   // replies not carrying the next expected sequence number
  std::size_t lost = 0;           // replies that did not arrive within timeout_ms
  std::vector<double> rtt_us;     // send-to-reply time of every intact reply
};
EchoRun run_echo(const std::string& iface, const EchoOptions& options);

// Writes {"what":..., "iface":..., "frames":..., "p50_us":..., ...} to `path`; false on error.
bool write_stats_json(const std::string& path, const std::string& what, const std::string& iface,
                      const LatencyStats& stats);

}  // namespace spinhold::hil
