#pragma once
// How the simulator reaches the flight software: over a CAN port (SocketCAN on vcan0, or the
// in-memory bus), or in process, calling the flight task's cycle directly on the same frames.
#include <array>
#include <cstdint>
#include <memory>

#include "bsp/can_port.hpp"
#include "bsp/checkpoint_store.hpp"
#include "bsp/can_frame.hpp"
#include "fsw/hinf/controller.hpp"
#include "fsw/task/config.hpp"
#include "fsw/task/task.hpp"
#include "sim/simulator/params.hpp"

namespace spinhold::simulator {

class FswLink {
 public:
  virtual ~FswLink() = default;
  /// Sends one frame to the FSW. False if the port refused it (counted by the port).
  virtual bool send(const can::CanFrame& frame) = 0;
  /// The next frame from the FSW, waiting at most timeout_ns (0: poll). False: none.
  virtual bool receive(can::CanFrame& out, std::int64_t timeout_ns) = 0;
  /// Receive-side drops the port counted (queue overflow), for "frames lost".
  virtual std::uint64_t rx_dropped() const = 0;
  /// True if the FSW's answer to a tick is queued by the time send() returns (in process):
  /// receive never waits, and the lockstep loop needs no clock for the time left.
  virtual bool answers_within_send() const { return false; }
  /// An fsw_restart event (SIM-18): down = true re-initialises the flight task (task::init with
  /// its configuration) and from then on it takes no frame and sends none; down = false lets it
  /// run again. checkpoint: what the re-initialised task is offered (CKP-30). False when this
  /// link cannot do it (over CAN: the FSW is another process).
  virtual bool set_fsw_down(bool down, RestartCheckpoint checkpoint) {
    (void)down;
    (void)checkpoint;
    return false;
  }
};

/// A CAN port shared with an FSW on the other end (another process on vcan0, or a thread on
/// the in-memory bus).
class PortLink final : public FswLink {
 public:
  explicit PortLink(bsp::CanPort& port) : port_(port) {}
  bool send(const can::CanFrame& frame) override;
  bool receive(can::CanFrame& out, std::int64_t timeout_ns) override;
  std::uint64_t rx_dropped() const override { return port_.counters().rx_dropped; }

 private:
  bsp::CanPort& port_;
};

/// The flight task in this process (SIM-04). Frames sent are queued as the FSW's receive
/// queue would hold them; a tick frame runs exactly one task::cycle on the frames that came
/// before it, as spinhold-fsw does in lockstep, and the cycle's frames become receivable
/// until the next cycle runs (frames left unread then are counted in rx_dropped()). Every
/// checkpoint::kDefaultPeriod_s of cycles the task's checkpoint goes to a store in memory,
/// after the cycle, as spinhold-fsw --checkpoint does to its file; it survives an fsw_restart.
class InprocLink final : public FswLink {
 public:
  /// Throws std::invalid_argument when the task refuses the configuration or design.
  InprocLink(const task::FswConfig& config, const hinf::Design& design);
  bool send(const can::CanFrame& frame) override;
  bool receive(can::CanFrame& out, std::int64_t timeout_ns) override;
  std::uint64_t rx_dropped() const override { return dropped_; }
  bool answers_within_send() const override { return true; }
  bool set_fsw_down(bool down, RestartCheckpoint checkpoint) override;
  /// Runs one task::cycle on the frames sent since the previous one (what a tick does).
  void run_cycle(std::uint32_t cycle, std::uint32_t missed_cycles);
  const task::State& state() const { return *state_; }

 private:
  std::unique_ptr<task::State> state_;
  task::FswConfig config_;       // for a restart
  const hinf::Design* design_;   // idem; the caller's, which outlives the link
  bool down_{false};
  bsp::MemoryCheckpointStore checkpoints_{};
  std::uint32_t checkpoint_period_cycles_{1};
  std::uint32_t cycles_since_checkpoint_{0};
  std::array<can::CanFrame, task::kMaxRxFrames> pending_{};  // frames sent since the last cycle
  int pending_count_{0};
  std::array<can::CanFrame, task::kTxFrames> out_{};  // the last cycle's frames
  int out_count_{0};
  int out_next_{0};  // next of out_ to hand out
  std::uint64_t dropped_{0};
};

}  // namespace spinhold::simulator
