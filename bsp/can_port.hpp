#pragma once
// The CAN port interface the flight task and the simulator use: one implementation on
// SocketCAN (bsp/socketcan.hpp), one in memory for host tests (bsp/memory_bus.hpp).
// Non-blocking; errors are counted, never thrown. Requirements: docs/sdd/bsp.md (BSP-xx).
#include <cstdint>

#include "bsp/can_frame.hpp"

namespace spinhold::bsp {

enum class TxStatus : std::uint8_t {
  kOk = 0,
  kWouldBlock,  ///< queue full right now (EAGAIN): counted, frame dropped
  kNoBuffer,    ///< driver queue full (ENOBUFS): counted, frame dropped
  kInvalid,     ///< frame not sendable (length, identifier, FD on a classic port)
  kError,       ///< any other failure (interface down, ...): counted
};

enum class RxStatus : std::uint8_t {
  kFrame = 0,  ///< out holds a data frame
  kEmpty,      ///< nothing to read now
  kError,      ///< read failed: counted
};

enum class WaitStatus : std::uint8_t { kReadable = 0, kTimeout, kError };

/// Counters since open. Monotone non-decreasing.
struct PortCounters {
  std::uint64_t tx_frames{0};
  std::uint64_t tx_would_block{0};
  std::uint64_t tx_no_buffer{0};
  std::uint64_t tx_errors{0};
  std::uint64_t rx_frames{0};
  std::uint64_t rx_errors{0};
  std::uint64_t rx_dropped{0};       ///< receive-queue overflows (SO_RXQ_OVFL / bounded queue)
  std::uint64_t rx_filtered{0};      ///< frames the port saw but its filter rejected (memory bus)
  std::uint64_t error_frames{0};     ///< controller error frames received
  std::uint64_t bus_off_events{0};
};

/// Controller state as learnt from error frames.
struct BusState {
  bool bus_off{false};
  bool error_passive{false};
  bool error_warning{false};
};

class CanPort {
 public:
  virtual ~CanPort() = default;
  CanPort() = default;
  CanPort(const CanPort&) = delete;
  CanPort& operator=(const CanPort&) = delete;

  /// Queues one frame for sending. Never blocks.
  virtual TxStatus send(const can::CanFrame& frame) = 0;
  /// Takes the oldest received data frame that passed the filter. Never blocks. Error
  /// frames are consumed here too (they update bus_state() and the counters, never out).
  /// out.time_ns is the receive time on the monotonic clock.
  virtual RxStatus receive(can::CanFrame& out) = 0;
  /// Waits up to timeout_ns (0: poll) for something to read.
  virtual WaitStatus wait_readable(std::int64_t timeout_ns) = 0;
  [[nodiscard]] virtual const PortCounters& counters() const = 0;
  [[nodiscard]] virtual BusState bus_state() const = 0;
};

}  // namespace spinhold::bsp
