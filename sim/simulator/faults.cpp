#include "sim/simulator/faults.hpp"

#include <algorithm>
#include <cmath>

#include "fsw/can/dictionary.hpp"

namespace spinhold::simulator {

FaultyLink::FaultyLink(FswLink& inner, const BusFaultParams& p, std::uint64_t seed,
                       double cycle_s, double t0_s)
    : inner_(inner), p_(p), rng_(seed), cycle_s_(cycle_s), t0_s_(t0_s) {}

bool FaultyLink::forward(const can::CanFrame& f) { return inner_.send(f); }

void FaultyLink::on_tick() {
  // Before the tick of cycle k: a frame held for reordering goes out (nothing came after it
  // in its cycle), then the delayed frames due in cycle k, then the flood.
  if (have_held_) {
    (void)forward(held_);
    have_held_ = false;
  }
  while (!delayed_.empty() && delayed_.front().due_cycle <= cycle_) {
    (void)forward(delayed_.front().frame);
    delayed_.pop_front();
  }
  const double t = t0_s_ + static_cast<double>(cycle_) * cycle_s_;
  if (p_.flood_frames_per_cycle > 0 && t >= p_.start_s && t < p_.end_s) {
    can::CanFrame junk;
    junk.id = p_.flood_id;
    junk.len = 8;
    for (int i = 0; i < p_.flood_frames_per_cycle; ++i) {
      junk.data[0] = static_cast<std::uint8_t>(i);
      (void)forward(junk);
      ++c_.flood_frames;
    }
  }
}

bool FaultyLink::send(const can::CanFrame& frame) {
  if (frame.id == can::kIdLockstepTick) {
    on_tick();
    const bool ok = forward(frame);
    ++cycle_;
    return ok;
  }
  // Frames sent before the tick of cycle k are that cycle's inputs: their time is t_k.
  const double t = t0_s_ + static_cast<double>(cycle_) * cycle_s_;
  if (!(t >= p_.start_s && t < p_.end_s)) return forward(frame);
  ++c_.frames;
  if (p_.bus_off_s > 0.0 && t >= p_.bus_off_start_s && t < p_.bus_off_start_s + p_.bus_off_s) {
    ++c_.bus_off_dropped;
    return true;
  }
  // One uniform draw per decision, always in the same order, so a frame's fate depends only
  // on the frames before it and the seed.
  if (p_.burst_mean_frames > 0.0) {
    if (!bad_ && chance(p_.burst_p)) {
      bad_ = true;
      ++c_.bursts;
    }
    if (bad_) {
      ++c_.burst_lost;
      // Leaving after this frame with probability 1/mean: the bad run's length is geometric
      // on {1, 2, ...} with that mean.
      if (rng_.uniform01() < 1.0 / p_.burst_mean_frames) bad_ = false;
      return true;
    }
  }
  if (chance(p_.loss_p)) {
    ++c_.lost;
    return true;
  }
  can::CanFrame f = frame;
  if (f.len > 0 && chance(p_.corrupt_p)) {
    const auto bit = static_cast<std::uint32_t>(rng_.next_u64() % (8u * f.len));
    f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
    ++c_.corrupted;
  }
  if (f.len > 1 && chance(p_.wrong_length_p)) {
    // The next shorter length a CAN FD frame can have (a socket refuses others).
    f.len = static_cast<std::uint8_t>(f.len <= 8 ? f.len - 1 : f.len <= 12 ? 8 : f.len <= 24 ? f.len - 4 : f.len <= 32 ? 24 : f.len <= 48 ? 32 : 48);
    ++c_.wrong_length;
  }
  const int delay =
      p_.delay_cycles + (p_.jitter_cycles > 0
                             ? static_cast<int>(rng_.next_u64() %
                                                static_cast<std::uint64_t>(p_.jitter_cycles + 1))
                             : 0);
  const int copies = chance(p_.duplicate_p) ? 2 : 1;
  if (copies == 2) ++c_.duplicated;
  if (delay > 0) {
    ++c_.delayed;
    for (int i = 0; i < copies; ++i) delayed_.push_back({cycle_ + delay, f});
    // Due cycles are non-decreasing only with a fixed delay: keep the queue in due order.
    std::stable_sort(delayed_.begin(), delayed_.end(),
                     [](const Delayed& a, const Delayed& b) { return a.due_cycle < b.due_cycle; });
    return true;
  }
  if (have_held_) {
    // The held frame goes after this one: the two swap places.
    bool ok = true;
    for (int i = 0; i < copies; ++i) ok = forward(f) && ok;
    ok = forward(held_) && ok;
    have_held_ = false;
    return ok;
  }
  if (chance(p_.reorder_p)) {
    ++c_.reordered;
    if (copies == 2) (void)forward(f);  // the duplicate first, the original after the next
    held_ = f;
    have_held_ = true;
    return true;
  }
  bool ok = true;
  for (int i = 0; i < copies; ++i) ok = forward(f) && ok;
  return ok;
}

}  // namespace spinhold::simulator
