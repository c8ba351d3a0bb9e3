#pragma once
// Shared set-up of the simulator's integration tests and benchmark: the reference scenario,
// the reference FSW configuration, and a flight task serving lockstep ticks on a CAN port the
// way spinhold-fsw --lockstep does (fsw/app/main.cpp), for host runs over the in-memory bus.
#include <array>
#include <atomic>
#include <string>
#include <thread>

#include "bsp/memory_bus.hpp"
#include "fsw/can/dictionary.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"
#include "fsw/task/task.hpp"
#include "sim/scenario/scenario.hpp"
#include "sim/simulator/session.hpp"

namespace spinhold::simulator::testing {

inline scenario::Scenario reference_scenario() {
  return scenario::load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
}

inline task::FswConfig reference_fsw_config() {
  return load_fsw_config(SPINHOLD_SOURCE_DIR "/sim/fsw-config/reference.cfg");
}

inline const hinf::Design& reference_design() { return hinf::generated::kReference; }

/// The flight task on a port of the in-memory bus, answering lockstep ticks from its own
/// thread: frames until a tick are the cycle's inputs (at most task::kMaxRxFrames), the tick
/// runs task::cycle numbered by it, the outputs are sent back.
class LockstepFswThread {
 public:
  LockstepFswThread(bsp::CanPort& port, const task::FswConfig& cfg)
      : port_(port), state_(std::make_unique<task::State>()) {
    if (task::init(*state_, cfg, reference_design()).status != task::InitStatus::kOk)
      throw std::runtime_error("task init");
    thread_ = std::thread([this] { serve(); });
  }
  ~LockstepFswThread() {
    stop_ = true;
    thread_.join();
  }

 private:
  void serve() {
    std::array<can::CanFrame, task::kMaxRxFrames> rx{};
    std::array<can::CanFrame, task::kTxFrames> tx{};
    can::E2eP01CheckState tick_e2e{};
    int n = 0;
    while (!stop_) {
      if (port_.wait_readable(20'000'000) != bsp::WaitStatus::kReadable) continue;
      can::CanFrame f;
      while (port_.receive(f) == bsp::RxStatus::kFrame) {
        if (f.id != can::kIdLockstepTick) {
          if (n < task::kMaxRxFrames) rx[static_cast<std::size_t>(n++)] = f;
          continue;
        }
        can::LockstepTick tick;
        const can::RxResult r = can::receive(&f, tick_e2e, tick);
        if (r.e2e == can::E2eStatus::kWrongCrc || !r.codec.ok()) continue;
        int ntx = 0;
        (void)task::cycle(*state_, rx.data(), n, tick.step, 0, false, tx, ntx);
        for (int i = 0; i < ntx; ++i) (void)port_.send(tx[static_cast<std::size_t>(i)]);
        n = 0;
      }
    }
  }

  bsp::CanPort& port_;
  std::unique_ptr<task::State> state_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace spinhold::simulator::testing
