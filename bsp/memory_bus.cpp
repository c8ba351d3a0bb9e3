#include "bsp/memory_bus.hpp"

#include <chrono>

namespace spinhold::bsp {

MemoryBus::MemoryBus(const Clock* clock) : clock_(clock) {}

std::int64_t MemoryBus::now() const { return clock_ != nullptr ? clock_->now_ns() : monotonic_ns(); }

MemoryPort* MemoryBus::open_port(const MemoryPortConfig& cfg) {
  if (cfg.depth == 0 || cfg.depth > kMemoryPortMaxDepth || cfg.id_count > kMemoryPortMaxIds ||
      (cfg.id_count > 0 && cfg.ids == nullptr)) {
    return nullptr;
  }
  std::lock_guard<std::mutex> lock(mu_);
  for (MemoryPort& p : ports_) {
    if (p.open_) continue;
    p.bus_ = this;
    p.open_ = true;
    p.cfg_ = cfg;
    for (std::size_t i = 0; i < cfg.id_count; ++i) p.ids_[i] = cfg.ids[i] & can::kSffMask;
    p.cfg_.ids = nullptr;  // copied: the caller's array need not outlive the port
    return &p;
  }
  return nullptr;
}

void MemoryBus::inject_bus_off() {
  std::lock_guard<std::mutex> lock(mu_);
  for (MemoryPort& p : ports_) {
    if (!p.open_) continue;
    ++p.counters_.error_frames;
    if (!p.state_.bus_off) ++p.counters_.bus_off_events;
    p.state_.bus_off = true;
  }
}

void MemoryBus::inject_restart() {
  std::lock_guard<std::mutex> lock(mu_);
  for (MemoryPort& p : ports_) {
    if (!p.open_) continue;
    ++p.counters_.error_frames;
    p.state_ = BusState{};
  }
}

bool MemoryPort::accepts(const can::CanFrame& f) const {
  if (f.is_fd() && !cfg_.fd) return false;  // CAN_RAW without FD frames never sees them
  if (cfg_.accept_all) return true;
  if (f.is_extended()) return false;
  for (std::size_t i = 0; i < cfg_.id_count; ++i) {
    if (ids_[i] == f.id) return true;
  }
  return false;
}

void MemoryPort::deliver(const can::CanFrame& f, std::int64_t t_ns) {
  if (!accepts(f)) {
    ++counters_.rx_filtered;
    return;
  }
  if (size_ == cfg_.depth) {
    ++counters_.rx_dropped;  // like a full socket receive buffer: the new frame is lost
    return;
  }
  can::CanFrame& slot = ring_[(head_ + size_) % cfg_.depth];
  slot = f;
  slot.time_ns = t_ns;
  ++size_;
}

TxStatus MemoryPort::send(const can::CanFrame& frame) {
  if (bus_ == nullptr) return TxStatus::kError;
  const bool ext = frame.is_extended();
  if ((frame.id & ~(ext ? can::kEffMask : can::kSffMask)) != 0) return TxStatus::kInvalid;
  if (frame.is_fd() ? (!cfg_.fd || !can::is_valid_fd_len(frame.len))
                    : frame.len > can::kMaxClassicLen) {
    return TxStatus::kInvalid;
  }
  {
    std::lock_guard<std::mutex> lock(bus_->mu_);
    if (fail_count_ > 0) {
      --fail_count_;
      switch (fail_status_) {
        case TxStatus::kWouldBlock: ++counters_.tx_would_block; break;
        case TxStatus::kNoBuffer: ++counters_.tx_no_buffer; break;
        default: ++counters_.tx_errors; break;
      }
      return fail_status_;
    }
    const std::int64_t t = bus_->now();
    for (MemoryPort& p : bus_->ports_) {
      if (!p.open_ || (&p == this && !cfg_.receive_own)) continue;
      p.deliver(frame, t);
    }
    ++counters_.tx_frames;
  }
  bus_->cv_.notify_all();
  return TxStatus::kOk;
}

RxStatus MemoryPort::receive(can::CanFrame& out) {
  if (bus_ == nullptr) return RxStatus::kError;
  std::lock_guard<std::mutex> lock(bus_->mu_);
  if (size_ == 0) return RxStatus::kEmpty;
  out = ring_[head_];
  head_ = (head_ + 1) % cfg_.depth;
  --size_;
  ++counters_.rx_frames;
  return RxStatus::kFrame;
}

WaitStatus MemoryPort::wait_readable(std::int64_t timeout_ns) {
  if (bus_ == nullptr) return WaitStatus::kError;
  std::unique_lock<std::mutex> lock(bus_->mu_);
  if (size_ > 0) return WaitStatus::kReadable;
  if (timeout_ns <= 0) return WaitStatus::kTimeout;
  const bool got = bus_->cv_.wait_for(lock, std::chrono::nanoseconds(timeout_ns),
                                      [this] { return size_ > 0; });
  return got ? WaitStatus::kReadable : WaitStatus::kTimeout;
}

const PortCounters& MemoryPort::counters() const { return counters_; }

BusState MemoryPort::bus_state() const {
  if (bus_ == nullptr) return BusState{};
  std::lock_guard<std::mutex> lock(bus_->mu_);
  return state_;
}

std::size_t MemoryPort::pending() const {
  if (bus_ == nullptr) return 0;
  std::lock_guard<std::mutex> lock(bus_->mu_);
  return size_;
}

void MemoryPort::inject_tx_failure(TxStatus status, std::uint32_t count) {
  if (bus_ == nullptr) return;
  std::lock_guard<std::mutex> lock(bus_->mu_);
  fail_status_ = status;
  fail_count_ = status == TxStatus::kOk ? 0 : count;
}

}  // namespace spinhold::bsp
