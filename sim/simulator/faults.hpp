#pragma once
// The bus fault model (SIM-17): a decorator over the FswLink that the closed loop sends its
// frames through, so the same faults reach the flight software in process and over CAN (the
// decisions depend only on the sequence of frames and the seed, never on the link or the
// clock). It faults the frames the simulator sends to the FSW (the sensor frames); the tick
// frames are the lockstep clock, not a flight message, and pass untouched, and the FSW's own
// frames to the ground are not faulted.
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include "bsp/can_frame.hpp"
#include "sim/simulator/link.hpp"
#include "sim/simulator/params.hpp"
#include "sim/simulator/rng.hpp"

namespace spinhold::simulator {

struct BusFaultCounters {
  std::uint64_t frames{0};        ///< sensor frames offered to the bus
  std::uint64_t lost{0};          ///< independent loss
  std::uint64_t burst_lost{0};    ///< lost in a Gilbert–Elliott bad state
  std::uint64_t bursts{0};        ///< bad states entered
  std::uint64_t delayed{0};
  std::uint64_t duplicated{0};
  std::uint64_t reordered{0};
  std::uint64_t corrupted{0};
  std::uint64_t wrong_length{0};
  std::uint64_t flood_frames{0};
  std::uint64_t bus_off_dropped{0};
};

class FaultyLink final : public FswLink {
 public:
  /// cycle_s, t0_s: the loop's cycle and start time (scenario time of cycle 0), for the
  /// faults' active window and the bus-off window.
  FaultyLink(FswLink& inner, const BusFaultParams& p, std::uint64_t seed, double cycle_s,
             double t0_s);
  bool send(const can::CanFrame& frame) override;
  bool receive(can::CanFrame& out, std::int64_t timeout_ns) override {
    return inner_.receive(out, timeout_ns);
  }
  std::uint64_t rx_dropped() const override { return inner_.rx_dropped(); }
  bool answers_within_send() const override { return inner_.answers_within_send(); }
  bool set_fsw_down(bool down, RestartCheckpoint checkpoint) override {
    return inner_.set_fsw_down(down, checkpoint);
  }
  const BusFaultCounters& counters() const { return c_; }

 private:
  bool forward(const can::CanFrame& f);
  bool chance(double p) { return p > 0.0 && rng_.uniform01() < p; }
  void on_tick();

  FswLink& inner_;
  BusFaultParams p_;
  Rng rng_;
  double cycle_s_, t0_s_;
  std::int64_t cycle_{0};     // the cycle whose frames are being sent (ticks seen so far)
  bool bad_{false};           // Gilbert–Elliott state
  bool have_held_{false};     // a frame held back to go after the next one (reordering)
  can::CanFrame held_{};
  struct Delayed {
    std::int64_t due_cycle;
    can::CanFrame frame;
  };
  std::deque<Delayed> delayed_;  // in due order (ties: sending order)
  BusFaultCounters c_{};
};

}  // namespace spinhold::simulator
