#pragma once
// CanPort on Linux SocketCAN: CAN_RAW, non-blocking, receive filter on the given
// identifiers, CAN FD frames, error frames (bus-off, controller state), receive-queue drop
// counter (SO_RXQ_OVFL), receive time from CLOCK_MONOTONIC. Requirements: docs/sdd/bsp.md.
#include <cstddef>
#include <cstdint>

#include "bsp/can_port.hpp"

namespace spinhold::bsp {

inline constexpr std::size_t kMaxFilterIds = 32;

struct SocketCanConfig {
  const char* iface{"vcan0"};
  /// Standard (11-bit) identifiers to receive; none = receive nothing but error frames.
  const std::uint32_t* ids{nullptr};
  std::size_t id_count{0};
  bool fd{true};                 ///< enable CAN_RAW_FD_FRAMES
  int rcvbuf_bytes{0};           ///< SO_RCVBUF; 0 = kernel default
  /// time_ns = when the frame reached the socket (the kernel's SO_TIMESTAMPNS stamp, moved
  /// onto CLOCK_MONOTONIC) instead of when receive() took it from the queue (BSP-27).
  bool arrival_time{false};
};

enum class OpenStatus : std::uint8_t {
  kOk = 0,
  kNoCanSupport,  ///< socket(AF_CAN) failed: kernel without CAN (EAFNOSUPPORT, ...)
  kNoInterface,   ///< the interface does not exist
  kNoFd,          ///< the interface's MTU cannot carry CAN FD frames
  kBadConfig,     ///< too many filter ids, empty name, ...
  kError,         ///< any other failure (bind, setsockopt)
};

struct OpenResult {
  OpenStatus status{OpenStatus::kOk};
  int err{0};
  char message[160]{};  ///< what failed and why
  [[nodiscard]] bool ok() const { return status == OpenStatus::kOk; }
};

class SocketCanPort final : public CanPort {
 public:
  SocketCanPort() = default;
  ~SocketCanPort() override;

  /// Opens and binds the socket. Calling open on an open port closes it first.
  OpenResult open(const SocketCanConfig& cfg);
  void close();
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }

  TxStatus send(const can::CanFrame& frame) override;
  RxStatus receive(can::CanFrame& out) override;
  WaitStatus wait_readable(std::int64_t timeout_ns) override;
  [[nodiscard]] const PortCounters& counters() const override { return counters_; }
  [[nodiscard]] BusState bus_state() const override { return bus_; }
  [[nodiscard]] int native_handle() const { return fd_; }

 private:
  void on_error_frame(std::uint32_t can_id, const std::uint8_t* data, std::uint8_t len);

  int fd_{-1};
  bool fd_frames_{false};
  bool arrival_time_{false};
  std::uint32_t last_ovfl_{0};
  PortCounters counters_{};
  BusState bus_{};
};

}  // namespace spinhold::bsp
