#include "sim/simulator/link.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fsw/can/dictionary.hpp"

namespace spinhold::simulator {

bool PortLink::send(const can::CanFrame& frame) { return port_.send(frame) == bsp::TxStatus::kOk; }

bool PortLink::receive(can::CanFrame& out, std::int64_t timeout_ns) {
  if (timeout_ns <= 0) return port_.receive(out) == bsp::RxStatus::kFrame;
  // Willing to wait: wait first. In lockstep the answer is rarely queued yet, and a read
  // that finds nothing would cost a system call on the tick-to-command path. A wake-up that
  // brought only an error frame (the port counts it) waits again for the time left.
  const auto end = std::chrono::steady_clock::now() + std::chrono::nanoseconds(timeout_ns);
  for (;;) {
    const std::int64_t left =
        std::chrono::duration_cast<std::chrono::nanoseconds>(end - std::chrono::steady_clock::now())
            .count();
    if (left <= 0 || port_.wait_readable(left) != bsp::WaitStatus::kReadable) return false;
    const bsp::RxStatus st = port_.receive(out);
    if (st == bsp::RxStatus::kFrame) return true;
    if (st == bsp::RxStatus::kError) return false;
  }
}

InprocLink::InprocLink(const task::FswConfig& config, const hinf::Design& design)
    : state_(std::make_unique<task::State>()), config_(config), design_(&design) {
  const task::InitResult r = task::init(*state_, config, design);
  if (r.status != task::InitStatus::kOk)
    throw std::invalid_argument("flight task refused its configuration (init status " +
                                std::to_string(static_cast<int>(r.status)) + ")");
  checkpoint_period_cycles_ = static_cast<std::uint32_t>(
      std::max(1.0, std::round(checkpoint::kDefaultPeriod_s / config.sample_time_s)));
}

bool InprocLink::set_fsw_down(bool down, RestartCheckpoint checkpoint) {
  if (down && !down_) {
    // A processor reset: whatever the task held is gone, and it starts again from init with
    // what the store kept (CKP-30).
    const task::InitResult r = task::init(*state_, config_, *design_);
    if (r.status != task::InitStatus::kOk)
      throw std::logic_error("flight task refused on restart the configuration it accepted");
    std::array<std::uint8_t, bsp::kMaxCheckpointBytes> buf{};
    std::size_t n = 0;
    bsp::FileResult io;
    if (checkpoint != RestartCheckpoint::kNone &&
        checkpoints_.read(buf.data(), buf.size(), n, io) == bsp::StoreRead::kRecord) {
      if (checkpoint == RestartCheckpoint::kCorrupted) buf[n / 2] ^= 0x10u;
      (void)task::offer_checkpoint(*state_, buf.data(), n);  // its status goes out in telemetry
    }
    cycles_since_checkpoint_ = 0;
    pending_count_ = 0;
    out_count_ = out_next_ = 0;
  }
  down_ = down;
  return true;
}

bool InprocLink::send(const can::CanFrame& frame) {
  if (down_) return true;  // nobody listens: the frame is lost on the FSW's side
  if (frame.id != can::kIdLockstepTick) {
    // As spinhold-fsw: at most task::kMaxRxFrames inputs per cycle, the rest dropped.
    if (pending_count_ < task::kMaxRxFrames)
      pending_[static_cast<std::size_t>(pending_count_++)] = frame;
    else
      ++dropped_;
    return true;
  }
  can::LockstepTick tick;
  if (!can::decode(frame, tick).ok()) return true;  // the FSW ignores a malformed tick too
  run_cycle(tick.step, 0);
  return true;
}

void InprocLink::run_cycle(std::uint32_t cycle, std::uint32_t missed_cycles) {
  // Frames of an earlier cycle nobody read are lost, as in a receive queue that overflows.
  dropped_ += static_cast<std::uint64_t>(out_count_ - out_next_);
  (void)task::cycle(*state_, pending_.data(), pending_count_, cycle, missed_cycles, false, out_,
                    out_count_);
  // After the cycle, at the bounded rate: the learned state to the store.
  if (++cycles_since_checkpoint_ >= checkpoint_period_cycles_) {
    checkpoint::Bytes bytes{};
    if (task::save_checkpoint(*state_, bytes)) {
      (void)checkpoints_.write(bytes.data(), bytes.size());  // memory: cannot fail at this size
      cycles_since_checkpoint_ = 0;
    }
  }
  out_next_ = 0;
  pending_count_ = 0;
}

bool InprocLink::receive(can::CanFrame& out, std::int64_t) {
  if (out_next_ >= out_count_) return false;
  out = out_[static_cast<std::size_t>(out_next_++)];
  return true;
}

}  // namespace spinhold::simulator
