#pragma once
// Thruster model (SIM-08): the torque the thrusters actually put on the body for a commanded
// torque. Per-axis saturation at the actuator limit, a latency of whole FSW cycles, and
// optional misalignment (a small fixed rotation) and per-axis scale error:
//   applied(k) = R(misalignment) * diag(1 + scale_error) * sat(command(k - latency)).
#include <algorithm>
#include <utility>
#include <vector>

#include "fsw/common/linalg.hpp"
#include "sim/simulator/events.hpp"
#include "sim/simulator/params.hpp"

namespace spinhold::simulator {

class Thrusters {
 public:
  explicit Thrusters(const ThrusterParams& p);

  /// Takes the command of this cycle, returns the torque applied during this cycle.
  Vec3 step(const Vec3& command_Nm);
  /// As step(), with the thruster events of this cycle (SIM-18): each thrust axis's output
  /// (after the limit) times fx.gain; a stuck axis repeats the output it had in the cycle
  /// before it stuck; a misaligned axis i gives its output along cos(t) e_i + sin(t) e_i+1
  /// (t = fx.tilt_rad[i], indices mod 3). The limit flag is the command's, as in step().
  Vec3 step(const Vec3& command_Nm, const ThrusterEffects& fx);
  /// True when the command applied this cycle was limited on some axis.
  bool saturated() const { return saturated_; }

 private:
  ThrusterParams p_;
  Mat3 gain_;
  std::vector<Vec3> pipeline_;  // ring of the latency_cycles commands in flight
  std::size_t next_{0};         // the oldest of them, due now
  bool saturated_{false};
  Vec3 last_axis_Nm_{Vec3::Zero()};  // last output per thrust axis, before gain_ (stuck axes)
};

// Inline: once a cycle, and about as long as a call into another unit.
inline Vec3 Thrusters::step(const Vec3& command_Nm) {
  Vec3 due = command_Nm;
  if (!pipeline_.empty()) {
    std::swap(due, pipeline_[next_]);  // the oldest goes out, this command takes its place
    next_ = next_ + 1 == pipeline_.size() ? 0 : next_ + 1;
  }
  Vec3 limited;
  saturated_ = false;
  for (int i = 0; i < 3; ++i) {
    limited[i] = std::clamp(due[i], -p_.limit_Nm[i], p_.limit_Nm[i]);
    if (limited[i] != due[i]) saturated_ = true;
  }
  last_axis_Nm_ = limited;
  return gain_ * limited;
}

}  // namespace spinhold::simulator
