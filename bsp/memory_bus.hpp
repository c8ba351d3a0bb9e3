#pragma once
// An in-memory CAN bus for host tests, with SocketCAN's frame semantics: every frame sent by
// one port reaches every other port on the bus whose filter accepts it (not the sender
// itself, like CAN_RAW's default of no own-message reception), FD frames only reach ports
// opened for FD, each port's receive queue is bounded and counts what overflows, and
// error conditions (bus-off, restart) can be injected. Thread-safe (one mutex per bus), so
// a simulator thread and a flight-task thread can share it. No allocation after
// construction. Requirements: docs/sdd/bsp.md.
#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>

#include "bsp/can_port.hpp"
#include "bsp/clock.hpp"

namespace spinhold::bsp {

inline constexpr std::size_t kMemoryBusMaxPorts = 8;
inline constexpr std::size_t kMemoryPortMaxDepth = 256;
inline constexpr std::size_t kMemoryPortMaxIds = 32;

struct MemoryPortConfig {
  /// 11-bit identifiers to accept (exact match, standard data frames).
  const std::uint32_t* ids{nullptr};
  std::size_t id_count{0};
  bool accept_all{false};         ///< no filter: accept every frame (ignores ids)
  bool fd{true};                  ///< like CAN_RAW_FD_FRAMES
  bool receive_own{false};        ///< like CAN_RAW_RECV_OWN_MSGS
  std::size_t depth{64};          ///< receive queue depth, 1..kMemoryPortMaxDepth
};

class MemoryBus;

class MemoryPort final : public CanPort {
 public:
  /// Ports come from MemoryBus::open_port(); a default-constructed one is closed and
  /// answers every call with an error.
  MemoryPort() = default;
  TxStatus send(const can::CanFrame& frame) override;
  RxStatus receive(can::CanFrame& out) override;
  /// Blocks up to timeout_ns for a frame from another thread (0: poll).
  WaitStatus wait_readable(std::int64_t timeout_ns) override;
  /// Not locked: read it while no other thread uses the bus (e.g. after joining).
  [[nodiscard]] const PortCounters& counters() const override;
  [[nodiscard]] BusState bus_state() const override;
  /// Frames waiting in the receive queue.
  [[nodiscard]] std::size_t pending() const;
  /// The next `count` sends fail with `status` (kWouldBlock, kNoBuffer or kError), counted
  /// as the real port would count them.
  void inject_tx_failure(TxStatus status, std::uint32_t count);

 private:
  friend class MemoryBus;
  bool accepts(const can::CanFrame& f) const;
  void deliver(const can::CanFrame& f, std::int64_t t_ns);  // bus mutex held

  MemoryBus* bus_{nullptr};
  bool open_{false};
  MemoryPortConfig cfg_{};
  std::array<std::uint32_t, kMemoryPortMaxIds> ids_{};
  std::array<can::CanFrame, kMemoryPortMaxDepth> ring_{};
  std::size_t head_{0};
  std::size_t size_{0};
  PortCounters counters_{};
  BusState state_{};
  TxStatus fail_status_{TxStatus::kOk};
  std::uint32_t fail_count_{0};
};

class MemoryBus {
 public:
  /// clock stamps receive times (nullptr: CLOCK_MONOTONIC); it must outlive the bus.
  explicit MemoryBus(const Clock* clock = nullptr);
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;

  /// A new port on this bus, or nullptr if all kMemoryBusMaxPorts are taken or cfg is
  /// invalid (depth 0 or too large, too many ids, ids missing). Ports live as long as the bus.
  MemoryPort* open_port(const MemoryPortConfig& cfg);

  /// Every port sees a bus-off error frame (bus_state().bus_off, counters).
  void inject_bus_off();
  /// Every port sees a controller-restarted error frame (bus state cleared).
  void inject_restart();

 private:
  friend class MemoryPort;
  std::int64_t now() const;

  const Clock* clock_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::array<MemoryPort, kMemoryBusMaxPorts> ports_;
};

}  // namespace spinhold::bsp
