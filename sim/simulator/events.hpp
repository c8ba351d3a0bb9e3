#pragma once
// Simulator events (SIM-18): what the scenario's [[event]] list does at a given scenario time.
// The sensor side asks at each sample instant, the thrusters and the flight task at each cycle
// instant t_k, so an event acts on the samples and cycles whose time is in [start_s, end_s).
// Nothing here draws random numbers: events are as deterministic as the rest of the run, and
// identical in process and over CAN (they act on this side of the link).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "fsw/common/linalg.hpp"
#include "sim/simulator/params.hpp"

namespace spinhold::simulator {

struct SensorEffects {
  bool gyro_frozen{false};
  bool gyro_saturated{false};
  double gyro_limit_radps{0.0};  ///< saturated: every axis reads +-this (the smallest active)
  bool drill_stuck{false};
  double stored_step_kg{0.0};  ///< added to the stored-mass reading
};

struct ThrusterEffects {
  Vec3 gain{Vec3::Ones()};      ///< per thrust axis
  std::uint8_t stuck_axes{0};   ///< bit i: axis i holds its torque
  Vec3 tilt_rad{Vec3::Zero()};  ///< axis i's torque turned by this towards axis i+1 (mod 3)
};

class EventSchedule {
 public:
  explicit EventSchedule(const std::vector<Event>& events) : events_(events) {}
  bool empty() const { return events_.empty(); }
  bool has(EventKind kind) const {
    return std::any_of(events_.begin(), events_.end(),
                       [kind](const Event& e) { return e.kind == kind; });
  }

  SensorEffects sensors_at(double t_s) const {
    SensorEffects s;
    for (const Event& e : events_) {
      if (!e.active(t_s)) continue;
      switch (e.kind) {
        case EventKind::kGyroFrozen: s.gyro_frozen = true; break;
        case EventKind::kGyroSaturated:
          s.gyro_limit_radps = s.gyro_saturated ? std::min(s.gyro_limit_radps, e.value) : e.value;
          s.gyro_saturated = true;
          break;
        case EventKind::kDrillStuck: s.drill_stuck = true; break;
        case EventKind::kLoadCellStep: s.stored_step_kg += e.value; break;
        default: break;
      }
    }
    return s;
  }

  ThrusterEffects thrusters_at(double t_s) const {
    ThrusterEffects th;
    for (const Event& e : events_) {
      if (!e.active(t_s)) continue;
      for (int i = 0; i < 3; ++i) {
        if (e.axis >= 0 && e.axis != i) continue;
        if (e.kind == EventKind::kThrusterDegraded) th.gain[i] *= e.value;
        if (e.kind == EventKind::kThrusterStuck)
          th.stuck_axes = static_cast<std::uint8_t>(th.stuck_axes | (1u << i));
        if (e.kind == EventKind::kThrusterMisaligned) th.tilt_rad[i] += e.value;
      }
    }
    return th;
  }

  /// True while an fsw_restart event holds the flight task down; checkpoint: what that
  /// event offers the restarted task (the first active one's).
  bool fsw_down_at(double t_s, RestartCheckpoint* checkpoint = nullptr) const {
    for (const Event& e : events_) {
      if (e.kind != EventKind::kFswRestart || !e.active(t_s)) continue;
      if (checkpoint != nullptr) *checkpoint = e.checkpoint;
      return true;
    }
    return false;
  }

 private:
  std::vector<Event> events_;
};

}  // namespace spinhold::simulator
