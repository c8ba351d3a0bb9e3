#pragma once
// In-process closed loop for tests: the flight task's cycle (frames in, frames out) against the
// truth — the FULL plant (sim/plant) driven by the truth mass model and the reference drill
// profile — with gyro, encoder and load-cell samples sent as the dictionary's E2E-protected
// frames and the torque command decoded from the task's frame. No bus; a hook may tamper
// with the frames, bus-off and missed-cycle flags of any cycle (fault tests).
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "fsw/can/dictionary.hpp"
#include "sim/profiles/profiles.hpp"
#include "sim/profiles/reference_case.hpp"
#include "fsw/task/config_parser.hpp"
#include "fsw/task/task.hpp"
#include "sim/plant/plant.hpp"

namespace spinhold::testing {

inline task::FswConfig reference_fsw_config() {
  std::ifstream f(SPINHOLD_SOURCE_DIR "/sim/fsw-config/reference.cfg");
  std::stringstream s;
  s << f.rdbuf();
  const std::string text = s.str();
  task::FswConfig c;
  task::ConfigError e;
  if (!task::parse_config(text.data(), text.size(), c, e))
    throw std::runtime_error(std::string("reference.cfg: ") + e.key + ": " + e.reason);
  return c;
}

/// The reference scenario's spin: |thesis rate| about the maximum-inertia principal axis of
/// I_G0 (sign: largest component positive).
inline Vec3 principal_spin(const Mat3& inertia_G0, double rate_radps) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(inertia_G0);
  Vec3 e = es.eigenvectors().col(2);
  int i = 0;
  e.cwiseAbs().maxCoeff(&i);
  if (e(i) < 0.0) e = -e;
  return rate_radps * e;
}

struct LoopOptions {
  massprops::Config truth{massprops::reference_config()};
  double duration_s{1200.0};     // extraction length T
  double start_s{-15.0};         // standby before extraction (capture)
  double gyro_sigma_radps{2e-8};
  double load_cell_sigma_kg{1.0};
  std::uint64_t seed{12345};
  double nutation_rad{0.0};      // spin tilted this far from the principal axis (toward the intermediate one)
};

/// Per-cycle hook: may edit the frames about to be received and the bus-off / missed flags.
struct CycleTamper {
  std::vector<can::CanFrame>& frames;
  bool& bus_off;
  std::uint32_t& missed;
};
using Hook = std::function<void(int cycle, double t_s, CycleTamper& tamper)>;

class ClosedLoop {
 public:
  ClosedLoop(const LoopOptions& opt, const task::FswConfig& cfg, const hinf::Design& design)
      : opt_(opt), cfg_(cfg), design_(&design), state_(std::make_unique<task::State>()) {
    if (!model_.init(opt.truth).ok()) throw std::runtime_error("truth model");
    if (!profiles_.init(model_, massprops::reference_profile(opt.duration_s, true)).ok())
      throw std::runtime_error("truth profiles");
    const task::InitResult r = task::init(*state_, cfg, design);
    if (r.status != task::InitStatus::kOk) throw std::runtime_error("task init");
    dt_ = cfg.sample_time_s;
    const massprops::MassProperties mp0 = model_.initial();
    omega0_ = principal_spin(mp0.inertia_G_kgm2, massprops::thesis_spin_radps().norm());
    if (opt.nutation_rad != 0.0) {
      const Vec3 across = Eigen::SelfAdjointEigenSolver<Mat3>(mp0.inertia_G_kgm2).eigenvectors().col(1);
      omega0_ = omega0_.norm() * (std::cos(opt.nutation_rad) * omega0_.normalized() +
                                  std::sin(opt.nutation_rad) * across);
    }
    plant::PlantOptions po;
    po.variant = plant::Variant::kFull;
    po.max_step_s = dt_;
    po.breakpoints = plant::profile_breakpoints(profiles_);
    plant_ = std::make_unique<plant::Plant>(po, plant::profile_source(model_, profiles_),
                                            opt.start_s, omega0_);
    plant::PlantOptions pr;
    pr.max_step_s = dt_;
    ref_ = std::make_unique<plant::Plant>(pr, plant::constant_source(mp0), opt.start_s, omega0_);
    t_ = opt.start_s;
  }

  /// Runs one cycle at the current time, then advances the truth by one period.
  void cycle(const Hook& hook = nullptr) {
    const Vec3 w = plant_->omega_radps();
    const Vec3 wr = ref_->omega_radps();
    std::vector<can::CanFrame> frames;
    frames.push_back(rate_frame(w));
    frames.push_back(drill_frame());
    bool bus_off = false;
    std::uint32_t missed = 0;
    if (hook) {
      CycleTamper t{frames, bus_off, missed};
      hook(k_, t_, t);
    }
    if (record_) recorded_.push_back(Recorded{frames, bus_off, missed});
    std::array<can::CanFrame, task::kTxFrames> tx{};
    int ntx = 0;
    last_ = task::cycle(*state_, frames.data(), static_cast<int>(frames.size()),
                        static_cast<std::uint32_t>(k_), missed, bus_off, tx, ntx);
    // The thrusters act on the command as decoded from its frame (E2E-checked).
    Vec3 torque = Vec3::Zero();
    for (int i = 0; i < ntx; ++i) {
      const can::CanFrame& f = tx[static_cast<std::size_t>(i)];
      if (f.id != can::kIdTorqueCommand) continue;
      can::TorqueCommand cmd;
      const can::RxResult r = can::receive(&f, cmd_e2e_, cmd);
      if (r.codec.ok() && r.e2e != can::E2eStatus::kWrongCrc) torque = cmd.torque_Nm;
      ++commands_;
    }
    torque = thruster_gain_.cwiseProduct(torque);  // a degraded or failed thruster axis
    applied_ = torque;
    if (t_ >= 0.0) {
      peak_rel_error_ = std::max(peak_rel_error_, (w - wr).norm() / omega0_.norm());
      for (int i = 0; i < 3; ++i) peak_torque_ = std::max(peak_torque_, std::abs(torque(i)));
    }
    plant_->step(dt_, torque);
    ref_->step(dt_, Vec3::Zero());
    ++k_;
    t_ = opt_.start_s + k_ * dt_;
  }

  /// The flight software is down for `cycles` cycles (no command: zero torque), then starts
  /// again from init, as a restarted process does; the sensors and the truth go on.
  void restart(int cycles) {
    for (int i = 0; i < cycles; ++i) {
      (void)rate_frame(plant_->omega_radps());
      (void)drill_frame();
      applied_.setZero();
      plant_->step(dt_, applied_);
      ref_->step(dt_, Vec3::Zero());
      ++k_;
      t_ = opt_.start_s + k_ * dt_;
    }
    state_ = std::make_unique<task::State>();
    if (task::init(*state_, cfg_, *design_).status != task::InitStatus::kOk)
      throw std::runtime_error("task init");
  }

  /// From now on the thrusters give gain_i times the command on axis i.
  void set_thruster_gain(const Vec3& gain) { thruster_gain_ = gain; }

  void run_until(double t_end_s, const Hook& hook = nullptr) {
    while (t_ < t_end_s - 0.5 * dt_) cycle(hook);
  }

  /// The inputs of every cycle from now on are kept (for replays: benchmarks, heap test).
  struct Recorded {
    std::vector<can::CanFrame> frames;
    bool bus_off;
    std::uint32_t missed;
  };
  void record(bool on) { record_ = on; }
  const std::vector<Recorded>& recorded() const { return recorded_; }

  double t_s() const { return t_; }
  double dt_s() const { return dt_; }
  const task::Outputs& last() const { return last_; }
  const Vec3& applied_torque() const { return applied_; }
  double peak_rel_error() const { return peak_rel_error_; }
  double peak_torque_Nm() const { return peak_torque_; }
  double rel_error_now() const {
    return (plant_->omega_radps() - ref_->omega_radps()).norm() / omega0_.norm();
  }
  int commands() const { return commands_; }
  task::State& fsw() { return *state_; }
  const Vec3& omega0() const { return omega0_; }
  const massprops::Model& truth_model() const { return model_; }
  const massprops::Profiles& truth_profiles() const { return profiles_; }

 private:
  double normal() {
    // xorshift64 + Box-Muller: deterministic noise.
    auto uni = [this] {
      seed_ ^= seed_ << 13;
      seed_ ^= seed_ >> 7;
      seed_ ^= seed_ << 17;
      return (static_cast<double>(seed_ >> 11) + 0.5) / 9007199254740992.0;
    };
    const double u = uni(), v = uni();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
  can::CanFrame rate_frame(const Vec3& w) {
    can::RateTelemetry m;
    m.sample = static_cast<std::uint32_t>(k_);
    m.sensor_ok = true;
    m.rate_radps = w + opt_.gyro_sigma_radps * Vec3{normal(), normal(), normal()};
    can::CanFrame f;
    if (!can::encode_protected(m, rate_tx_, f).ok()) throw std::runtime_error("rate frame");
    return f;
  }
  can::CanFrame drill_frame() {
    massprops::ExtractionState st;
    const double t = std::max(t_, 0.0);
    profiles_.state(model_, t, massprops::Side::kBefore, st);
    const massprops::DrillState d = profiles_.drill(t, massprops::Side::kBefore);
    can::DrillTelemetry m;
    m.sample = static_cast<std::uint32_t>(k_);
    m.state = t_ < 0.0 ? can::DrillState::kIdle
              : t_ < opt_.duration_s ? can::DrillState::kExtracting
                                     : can::DrillState::kDone;
    m.core_bottom_pos_m = d.z_m;
    m.core_bottom_rate_mps = d.rate_mps;
    m.stored_mass_kg = std::max(0.0, st.store.arrived_kg + opt_.load_cell_sigma_kg * normal());
    m.discarded_mass_kg = std::max(0.0, st.discard.arrived_kg + opt_.load_cell_sigma_kg * normal());
    can::CanFrame f;
    if (!can::encode_protected(m, drill_tx_, f).ok()) throw std::runtime_error("drill frame");
    return f;
  }

  LoopOptions opt_;
  task::FswConfig cfg_;
  const hinf::Design* design_;
  massprops::Model model_;
  massprops::Profiles profiles_;
  std::unique_ptr<task::State> state_;
  std::unique_ptr<plant::Plant> plant_, ref_;
  double dt_{0.1};
  double t_{0.0};
  int k_{0};
  Vec3 omega0_{Vec3::Zero()};
  std::uint64_t seed_{0x2545F4914F6CDD1Dull};
  can::E2eP01ProtectState rate_tx_{}, drill_tx_{};
  can::E2eP01CheckState cmd_e2e_{};
  task::Outputs last_{};
  Vec3 applied_{Vec3::Zero()};
  Vec3 thruster_gain_{Vec3::Ones()};
  double peak_rel_error_{0.0};
  double peak_torque_{0.0};
  int commands_{0};
  bool record_{false};
  std::vector<Recorded> recorded_;
};

}  // namespace spinhold::testing
