#include "sim/simulator/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "sim/can/candump.hpp"
#include "fsw/can/dictionary.hpp"
#include "sim/simulator/events.hpp"
#include "sim/simulator/faults.hpp"
#include "sim/simulator/record.hpp"
#include "sim/simulator/sensors.hpp"
#include "sim/simulator/stats.hpp"
#include "sim/simulator/thrusters.hpp"
#include "sim/simulator/truth.hpp"

namespace spinhold::simulator {
namespace {

using Clock = std::chrono::steady_clock;

// Spacing of the truth's exact mass-property evaluations (ResampledMassProps; docs/sdd/sim.md,
// SIM-02): cubic Hermite in between is within 2e-14 of I_G and 3e-13 of |h| along the
// reference scenario, at a fifth of the evaluations of a 0.1 s cycle.
constexpr double kTruthResample_s = 0.5;

std::int64_t period_ns(double rate_hz) {
  return static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
}

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

// A sample instant that never comes (a schedule not in use).
constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

/// The simulator's receiving end of the FSW's frames: E2E check, decode, and the latest
/// content of each message (SIM-09).
class FswReceiver {
 public:
  /// Returns the frame's message identifier when it was usable, 0 otherwise.
  std::uint32_t take(const can::CanFrame& f) {
    switch (f.id) {
      case can::kIdTorqueCommand: return accept(f, torque_state_, torque_, 0) ? f.id : 0;
      case can::kIdFswStatus: return accept(f, status_state_, status_, 1) ? f.id : 0;
      case can::kIdMassPropsA:
        if (!accept(f, a_state_, a_, 2)) return 0;
        fuse();
        return f.id;
      case can::kIdMassPropsB:
        if (!accept(f, b_state_, b_, 3)) return 0;
        fuse();
        return f.id;
      default: ++foreign_; return 0;
    }
  }

  /// Index of an FSW message among the four of a cycle, -1 for others.
  static int slot_of(std::uint32_t id) {
    switch (id) {
      case can::kIdTorqueCommand: return 0;
      case can::kIdFswStatus: return 1;
      case can::kIdMassPropsA: return 2;
      case can::kIdMassPropsB: return 3;
      default: return -1;
    }
  }
  /// Cycle number carried by the last usable frame of message id.
  std::uint32_t cycle_of(std::uint32_t id) const {
    switch (id) {
      case can::kIdTorqueCommand: return torque_.cycle;
      case can::kIdFswStatus: return status_.cycle;
      case can::kIdMassPropsA: return a_.cycle;
      case can::kIdMassPropsB: return b_.cycle;
      default: return 0;
    }
  }
  const can::TorqueCommand& torque() const { return torque_; }
  const can::FswStatus& status() const { return status_; }
  const can::MassPropsEstimate& estimate() const { return estimate_; }
  bool have_torque() const { return have_torque_; }
  std::uint64_t e2e_errors() const { return e2e_errors_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t foreign() const { return foreign_; }

 private:
  template <class M>
  bool accept(const can::CanFrame& f, can::E2eP01CheckState& st, M& out, int slot) {
    // Frames lost: gaps in the sender's alive counter (0..14), whatever the E2E state machine
    // tolerates.
    if (f.len >= 2) {
      const std::uint8_t c = can::e2e_p01_read_counter(can::def_of<M>().e2e, f.data.data());
      if (seen_[slot] && c <= can::kE2eP01MaxCounter) {
        // (c - last - 1) mod 15 for c, last in 0..14: the sum is in 0..28, one subtraction
        // instead of a division.
        const int gap = c + 15 - last_counter_[slot] - 1;
        lost_ += static_cast<std::uint64_t>(gap >= 15 ? gap - 15 : gap);
      }
      if (c <= can::kE2eP01MaxCounter) {
        last_counter_[slot] = c;
        seen_[slot] = true;
      }
    }
    M msg{};
    const can::RxResult r = can::receive(&f, st, msg);
    // The ground uses every frame whose CRC and content are right: the first one (INITIAL),
    // one after a re-synchronisation, or after a gap (lost frames are counted above).
    const bool crc_ok = r.e2e != can::E2eStatus::kWrongCrc && r.e2e != can::E2eStatus::kRepeated &&
                        r.e2e != can::E2eStatus::kNoNewData && r.e2e != can::E2eStatus::kBadArgument;
    if (!crc_ok || !r.codec.ok()) {
      ++e2e_errors_;
      return false;
    }
    out = msg;
    if constexpr (std::is_same_v<M, can::TorqueCommand>) have_torque_ = true;
    return true;
  }
  // can::fuse writes its output only when A and B are of one cycle: straight into the latest.
  void fuse() { (void)can::fuse(a_, b_, estimate_); }

  can::E2eP01CheckState torque_state_{}, status_state_{}, a_state_{}, b_state_{};
  can::TorqueCommand torque_{};
  can::FswStatus status_{};
  can::MassPropsA a_{};
  can::MassPropsB b_{};
  can::MassPropsEstimate estimate_{};
  bool have_torque_{false};
  bool seen_[4]{false, false, false, false};
  std::uint8_t last_counter_[4]{0, 0, 0, 0};
  std::uint64_t e2e_errors_{0}, lost_{0}, foreign_{0};
};

/// Sensor side: samples on their own schedules, frames with E2E (SIM-06, SIM-07, SIM-09).
class SensorSide {
 public:
  /// t0_s: scenario time of t_ns = 0 (for the events' windows).
  SensorSide(const SimParams& p, double t0_s)
      : events_(p.events),
        t0_s_(t0_s),
        gyro_(p.gyro, stream_seed(p.seed, 0)),
        drill_(p.drill, stream_seed(p.seed, 1)),
        cells_rng_(stream_seed(p.seed, 3)),
        gyro_period_ns_(period_ns(p.gyro.rate_hz)),
        drill_period_ns_(period_ns(p.drill.rate_hz)),
        own_cells_(p.drill.load_cell_rate_hz > 0.0),
        cells_period_ns_(own_cells_ ? period_ns(p.drill.load_cell_rate_hz) : drill_period_ns_),
        next_cells_ns_(own_cells_ ? 0 : kNever) {}

  // The caller visits every sample instant in increasing order (it stops at
  // next_sample_ns()), so the instants due are kept as the next multiple of each period, by
  // exact integer addition: no division per event.
  bool is_sample_time(std::int64_t t_ns) const {
    return t_ns == next_gyro_ns_ || t_ns == next_drill_ns_ || t_ns == next_cells_ns_;
  }
  /// The first sample instant not yet taken (after the last sample() call's t_ns).
  std::int64_t next_sample_ns() const {
    return std::min({next_gyro_ns_, next_drill_ns_, next_cells_ns_});
  }

  /// Takes the samples due at t_ns and appends their frames to `out`, under the sensor events
  /// of t_ns (SIM-18). A frozen or stuck sensor still measures (its noise streams stay aligned
  /// with the run without the event) but publishes nothing new: its frame repeats the last
  /// sample, as between samples (docs/icd.md).
  void sample(std::int64_t t_ns, const TruthSample& truth, std::vector<can::CanFrame>& out) {
    const SensorEffects fx =
        events_.empty() ? SensorEffects{} : events_.sensors_at(t0_s_ + seconds(t_ns));
    if (t_ns == next_gyro_ns_) {
      next_gyro_ns_ += gyro_period_ns_;
      const double dt = gyro_samples_ == 0 ? 0.0 : seconds(gyro_period_ns_);
      const Vec3 rate = gyro_.sample(truth.omega_radps, dt);
      if (!fx.gyro_frozen || gyro_samples_ == 0) {
        // Built where it is kept (copying a just-written message reads it back before its
        // stores have landed, a store-forwarding stall).
        can::RateTelemetry& m = last_rate_;
        m.sample = gyro_samples_++;
        m.sensor_ok = true;
        m.rate_radps = rate;
        // Saturated: driven to full scale, each axis at +-limit with its reading's sign.
        if (fx.gyro_saturated)
          for (int i = 0; i < 3; ++i)
            m.rate_radps[i] = std::copysign(fx.gyro_limit_radps, rate[i]);
      }
      push(last_rate_, rate_tx_, out);
      rate_in_cycle_ = true;
    }
    // Load cells with their own rate: their newest reading waits for the next encoder sample
    // (the frame's sample number counts encoder samples), taken before it at a shared instant.
    if (t_ns == next_cells_ns_) {
      next_cells_ns_ += cells_period_ns_;
      cells_ = drill_.sample_load_cells(truth.drill, cells_rng_);
    }
    if (t_ns == next_drill_ns_) {
      next_drill_ns_ += drill_period_ns_;
      DrillTruth d;
      if (own_cells_) {
        d = drill_.sample_encoder(truth.drill);
        d.stored_kg = cells_.stored_kg;
        d.discarded_kg = cells_.discarded_kg;
      } else {
        d = drill_.sample(truth.drill);
      }
      if (!fx.drill_stuck || drill_samples_ == 0) {
        can::DrillTelemetry& m = last_drill_;
        m.sample = drill_samples_++;
        m.state = truth.drill_state;
        m.core_bottom_pos_m = d.bottom_z_m;
        m.core_bottom_rate_mps = d.bottom_rate_mps;
        m.stored_mass_kg = d.stored_kg;
        if (fx.stored_step_kg != 0.0) m.stored_mass_kg += fx.stored_step_kg;
        m.discarded_mass_kg = d.discarded_kg;
      }
      push(last_drill_, drill_tx_, out);
      drill_in_cycle_ = true;
    }
  }

  /// At a cycle boundary: a sensor slower than the FSW repeats its last sample (same sample
  /// number, new E2E counter), so that every periodic frame is sent every cycle (docs/icd.md).
  void complete_cycle(std::vector<can::CanFrame>& out) {
    if (!rate_in_cycle_ && gyro_samples_ > 0) push(last_rate_, rate_tx_, out);
    if (!drill_in_cycle_ && drill_samples_ > 0) push(last_drill_, drill_tx_, out);
    rate_in_cycle_ = drill_in_cycle_ = false;
  }

  std::uint64_t encode_errors() const { return encode_errors_; }

 private:
  template <class M>
  void push(const M& m, can::E2eP01ProtectState& st, std::vector<can::CanFrame>& out) {
    // Encoded in place at the end of the outbox. A value the dictionary cannot carry (e.g. a
    // rate beyond the gyro frame's range) is not sent: the FSW sees the sample missing, as it
    // would a sensor that stopped.
    out.emplace_back();
    if (!can::encode_protected(m, st, out.back()).ok()) {
      out.pop_back();
      ++encode_errors_;
    }
  }

  EventSchedule events_;
  double t0_s_;
  Gyro gyro_;
  DrillSensors drill_;
  Rng cells_rng_;  // the load cells' own stream, used only when they have their own rate
  std::int64_t gyro_period_ns_, drill_period_ns_;
  bool own_cells_;
  std::int64_t cells_period_ns_;
  std::int64_t next_gyro_ns_{0}, next_drill_ns_{0};  // multiples of the periods, from 0
  std::int64_t next_cells_ns_;                       // kNever when the cells share the encoder's
  DrillTruth cells_{};                               // the load cells' newest reading
  std::uint32_t gyro_samples_{0}, drill_samples_{0};
  can::RateTelemetry last_rate_{};
  can::DrillTelemetry last_drill_{};
  bool rate_in_cycle_{false}, drill_in_cycle_{false};
  can::E2eP01ProtectState rate_tx_{}, drill_tx_{};
  std::uint64_t encode_errors_{0};
};

class BusLog {
 public:
  BusLog(std::ostream* out, const std::string& iface) : out_(out), iface_(iface) {}
  bool enabled() const { return out_ != nullptr; }
  void write(const can::CanFrame& f, std::int64_t t_ns) {  // inline: 6 calls a cycle
    if (out_ != nullptr) write_line(f, t_ns);
  }

 private:
  [[gnu::noinline]] void write_line(const can::CanFrame& f, std::int64_t t_ns) {
    char line[can::kMaxCandumpLine + 1];
    if (can::format_candump_line(f, t_ns, iface_.c_str(), line, sizeof line) == 0)
      throw std::runtime_error("candump log: frame 0x" + std::to_string(f.id) +
                               " cannot be written");
    *out_ << line << '\n';
  }

  std::ostream* out_;
  std::string iface_;
};

}  // namespace

std::int64_t run_cycles(double duration_s, double standby_s, double cycle_s) {
  if (!(duration_s > 0.0 && std::isfinite(duration_s)))
    throw std::invalid_argument("the run's duration must be a finite number of seconds > 0 (got " +
                                std::to_string(duration_s) + ")");
  // In double first: the count may not fit any integer.
  const double n = std::ceil((duration_s + standby_s) / cycle_s - 1e-9);
  if (!(n <= static_cast<double>(kMaxRunCycles))) {
    char why[256];
    std::snprintf(why, sizeof why,
                  "%.6g s of run after %.6g s of standby is %.6g cycles of %.6g s: a run has at "
                  "most %lld cycles (32-bit tick and cycle numbers, docs/icd.md)",
                  duration_s, standby_s, n, cycle_s, static_cast<long long>(kMaxRunCycles));
    throw std::invalid_argument(why);
  }
  return static_cast<std::int64_t>(n);
}

namespace {

void validate(const SimParams& p, const RunOptions& o) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(o.cycle_s > 0.0 && std::isfinite(o.cycle_s), "FSW cycle period must be positive");
  need(p.gyro.rate_hz > 0.0 && p.drill.rate_hz > 0.0, "sensor rates must be positive");
  need(o.speed > 0.0 && std::isfinite(o.speed), "--speed must be positive");
  need(p.standby_s >= 0.0 && std::isfinite(p.standby_s), "[sim].standby_s must not be negative");
  need(!p.bus.any() || o.time == TimeMode::kLockstep,
       "the [bus] fault model counts cycles by the tick frames: it needs lockstep");
}

/// One run of the closed loop: the state its steps share, and the steps of a cycle in order
/// (send_sensor_frames, exchange_lockstep, record_row, advance_truth; summary at the end).
class ClosedLoop {
 public:
  ClosedLoop(const scenario::Scenario& scenario, const SimParams& params, FswLink& link,
             const RunOptions& opt, const RunSinks& sinks)
      : params_(params),
        link_(link),
        opt_(opt),
        sinks_(sinks),
        duration_s_(opt.duration_s > 0.0 ? opt.duration_s : scenario.run.duration_s),
        cycle_ns_(period_ns(1.0 / opt.cycle_s)),
        // Simulated time runs from -standby_s (the FSW captures the spin) to the run's end;
        // event times below are counted from the start, truth times are scenario times.
        t0_s_(-params.standby_s),
        cycles_(run_cycles(duration_s_, params.standby_s, opt.cycle_s)),
        lockstep_(opt.time == TimeMode::kLockstep),
        // In process the answer is there when send() returns: no waiting, so no clock for the
        // time left, and no round trip to report (it would be the flight cycle's CPU time).
        round_trip_(lockstep_ && !link.answers_within_send()),
        truth_(scenario, params.plant, opt.cycle_s, t0_s_, plant::Midpoint::kHermite,
               kTruthResample_s),
        events_(params.events),
        fsw_restart_(events_.has(EventKind::kFswRestart)),
        sensors_(params, t0_s_),
        thrusters_(params.thrusters),
        log_(sinks.candump, opt.iface),
        summary_(opt.cycle_s, truth_.omega0_norm()),
        wall0_(Clock::now()) {
    outbox_.reserve(16);
    rtt_us_.reserve(round_trip_ ? static_cast<std::size_t>(cycles_) : 0);
  }

  nlohmann::json run() {
    if (sinks_.csv != nullptr) write_csv_header(*sinks_.csv);
    now_ = truth_.sample();
    sensors_.sample(0, now_, outbox_);
    for (std::int64_t k = 0; k < cycles_; ++k) {
      if (fsw_restart_) fsw_down_ = hold_fsw(k);
      send_sensor_frames();
      if (lockstep_) exchange_lockstep(k);
      const Vec3 applied = record_row(k);
      advance_truth(k, applied);
    }
    return summary_json(seconds(wall_ns()));
  }

 private:
  std::int64_t wall_ns() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - wall0_).count();
  }
  // Log time: simulated in lockstep (reproducible), wall clock since start in real time;
  // both from the chosen epoch.
  std::int64_t log_time(std::int64_t sim_ns) const {
    return opt_.log_epoch_ns + (lockstep_ ? sim_ns : wall_ns());
  }

  /// Takes one frame from the FSW: logs and decodes it; real time: its arrival statistics.
  /// Returns its identifier when it was usable, else 0. Inlined at its three call sites (four
  /// calls a cycle, each saving and restoring six registers around a few dozen instructions).
  [[gnu::always_inline]] std::uint32_t on_frame(const can::CanFrame& f, std::int64_t sim_ns) {
    if (log_.enabled()) log_.write(f, log_time(sim_ns));
    const std::uint32_t id = rx_.take(f);
    if (id == can::kIdFswStatus && !have_first_status_) {
      have_first_status_ = true;
      first_overruns_ = rx_.status().overruns;
    }
    if (!lockstep_ && id == can::kIdTorqueCommand) note_arrival(f);
    return id;
  }

  /// Real time: when a torque command reached our socket (the port's arrival stamp, on the same
  /// monotonic clock as Clock), not when this loop got round to reading it.
  void note_arrival(const can::CanFrame& f) {
    ++commands_received_;
    const std::int64_t now =
        f.time_ns > 0 ? f.time_ns - std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        wall0_.time_since_epoch()).count()
                      : wall_ns();
    const std::uint32_t c = rx_.torque().cycle;
    if (first_arrival_ns_ < 0) {
      first_arrival_ns_ = now;
      first_arrival_cycle_ = c;
    } else {
      // Offset from the FSW's ideal cycle grid as seen at the bus (jitter of cycle start plus
      // the variation of the bus latency).
      const double ideal = static_cast<double>(first_arrival_ns_) +
                           static_cast<double>(c - first_arrival_cycle_) * opt_.cycle_s * 1e9;
      arrival_jitter_us_.push_back((static_cast<double>(now) - ideal) * 1e-3);
    }
    last_arrival_cycle_ = c;
  }

  void send_outbox(std::int64_t sim_ns) {
    for (const auto& f : outbox_) {
      if (!link_.send(f)) ++tx_refused_;
      if (log_.enabled()) log_.write(f, log_time(sim_ns));
    }
    outbox_.clear();
  }

  // Real time: receive until the wall clock reaches the deadline of simulated time sim_ns.
  void wait_until(std::int64_t sim_ns) {
    const auto deadline = static_cast<std::int64_t>(static_cast<double>(sim_ns) / opt_.speed);
    can::CanFrame f;
    for (;;) {
      const std::int64_t now = wall_ns();
      if (now >= deadline) {
        const double late = seconds(now - deadline);
        if (late > 0.5 * opt_.cycle_s / opt_.speed) ++late_events_;
        max_lateness_s_ = std::max(max_lateness_s_, late);
        while (link_.receive(f, 0)) on_frame(f, sim_ns);
        return;
      }
      if (link_.receive(f, deadline - now)) on_frame(f, sim_ns);
    }
  }

  /// Step 1: the sensor frames of the samples of (t_{k-1}, t_k], with the repeats of sensors
  /// slower than the FSW (real time: once the wall clock reaches t_k).
  void send_sensor_frames() {
    sensors_.complete_cycle(outbox_);
    if (!lockstep_) wait_until(t_ns_);
    send_outbox(t_ns_);
  }

  /// Steps 2-3 in lockstep: the tick of cycle k, then the FSW's four frames of that cycle.
  void exchange_lockstep(std::int64_t k) {
    can::LockstepTick tick;
    tick.step = static_cast<std::uint32_t>(k);
    can::CanFrame f;
    if (!can::encode_protected(tick, tick_tx_, f).ok())
      throw std::logic_error("tick frame cannot be encoded");
    // The round trip runs from the tick's write to the command's read: logging and decoding
    // on this side stay outside it.
    if (log_.enabled()) log_.write(f, log_time(t_ns_));
    const auto sent = round_trip_ ? Clock::now() : Clock::time_point{};
    if (!link_.send(f)) ++tx_refused_;
    // The four frames of this cycle: torque command, status, mass properties A and B.
    const std::int64_t timeout_ns = opt_.timeout_ns;  // not reloaded through opt_ every frame
    bool done[4] = {false, false, false, false};
    int got = 0;
    can::CanFrame in;
    while (got < 4) {
      const std::int64_t left =
          !round_trip_ ? timeout_ns
                       : timeout_ns - std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          Clock::now() - sent)
                                          .count();
      if (left <= 0 || !link_.receive(in, left)) {
        // In process the cycle's frames are all there when send() returns: a frame the task
        // did not send (it could not encode a value) is missing, not late.
        if (link_.answers_within_send()) {
          frames_missing_ += static_cast<std::uint64_t>(4 - got);
          return;
        }
        throw std::runtime_error("lockstep: the FSW did not answer tick " + std::to_string(k) +
                                 " within " + std::to_string(opt_.timeout_ns / 1000000) +
                                 " ms (" + std::to_string(got) + " of its 4 frames arrived)");
      }
      const auto arrived_at = round_trip_ && in.id == can::kIdTorqueCommand ? Clock::now() : sent;
      const std::uint32_t id = on_frame(in, t_ns_);
      const int slot = FswReceiver::slot_of(id);
      if (slot < 0 || done[slot] || rx_.cycle_of(id) != tick.step) continue;
      if (round_trip_ && id == can::kIdTorqueCommand)
        rtt_us_.push_back(std::chrono::duration<double, std::micro>(arrived_at - sent).count());
      done[slot] = true;
      ++got;
    }
  }

  /// Step 4a: the row of t_k. Passes the command to the thrusters (zero in open loop) and
  /// returns the torque they apply during the cycle.
  Vec3 record_row(std::int64_t k) {
    const TruthSample& ts = now_;
    // A flight computer that is down commands nothing: its thrusters give zero.
    const Vec3 command =
        rx_.have_torque() && !fsw_down_ ? rx_.torque().torque_Nm : Vec3::Zero();
    const Vec3 due = opt_.open_loop ? Vec3::Zero() : command;
    const Vec3 applied = events_.empty() ? thrusters_.step(due)
                                         : thrusters_.step(due, events_.thrusters_at(ts.t_s));
    CycleRecord& r = row_;
    // The fields the summary reads, each cycle; the others only for a row that is written.
    r.cycle = k;
    r.t_s = ts.t_s;
    r.omega_radps = ts.omega_radps;
    r.omega_ref_radps = ts.omega_ref_radps;
    // The attitude error costs an atan2. It is computed for a row that is written, for the
    // last one (the summary's final value) and wherever its bound reaches the summary's peak
    // so far; elsewhere it is below that peak and cannot change the summary, which gets NaN.
    const bool angle = sinks_.csv != nullptr || k + 1 == cycles_ ||
                       !(angle_bound_rad(ts.attitude_offset) < summary_.peak_attitude_error_rad());
    r.attitude_error_rad = angle ? angle_rad(ts.attitude_offset)
                                 : std::numeric_limits<double>::quiet_NaN();
    r.applied_Nm = applied;
    r.feedforward_ideal_Nm = ts.feedforward_ideal_Nm;
    r.saturated = thrusters_.saturated();
    r.mode = static_cast<int>(rx_.torque().mode);
    summary_.add(r);
    if (sinks_.observer != nullptr) observe(k, command, applied);
    if (sinks_.csv != nullptr) {
      r.command_Nm = command;
      r.inertia_true_kgm2 = ts.inertia_kgm2;
      r.cg_true_m = ts.cg_m;
      r.mass_true_kg = ts.mass_kg;
      r.inertia_est_kgm2 = rx_.estimate().inertia_kgm2;
      r.cg_est_m = rx_.estimate().cg_m;
      r.mass_est_kg = rx_.estimate().mass_kg;
      r.density_scale_est = rx_.estimate().density_scale;
      r.fault_bits = rx_.status().faults;
      write_csv_row(*sinks_.csv, r);
    }
    return applied;
  }

  [[gnu::noinline]] void observe(std::int64_t k, const Vec3& command, const Vec3& applied) {
    CycleView v;
    v.cycle = k;
    v.t_s = row_.t_s;
    v.command_Nm = &command;
    v.applied_Nm = &applied;
    v.feedforward_ideal_Nm = &row_.feedforward_ideal_Nm;
    v.rate_error_radps = (row_.omega_radps - row_.omega_ref_radps).norm();
    v.fsw_saturated_axes = rx_.torque().saturated_axes;
    v.thruster_saturated = row_.saturated;
    v.mode = row_.mode;
    v.fault_bits = rx_.status().faults;
    sinks_.observer->on_cycle(v);
  }

  /// fsw_restart events: the flight task is down at cycle k (re-initialised when it goes down).
  bool hold_fsw(std::int64_t k) {
    RestartCheckpoint checkpoint = RestartCheckpoint::kKept;
    const bool down = events_.fsw_down_at(t0_s_ + seconds(k * cycle_ns_), &checkpoint);
    if (down != fsw_down_ && !link_.set_fsw_down(down, checkpoint))
      throw std::invalid_argument("[[event]] fsw_restart needs the flight task in process");
    return down;
  }

  /// Step 4b: the truth to t_{k+1}, stopping at each sensor sample instant. Samples at t_{k+1}
  /// go out with the next tick; in real time those between ticks go out when their time comes.
  void advance_truth(std::int64_t k, const Vec3& applied) {
    const std::int64_t t_next = (k + 1) * cycle_ns_;
    while (t_ns_ < t_next) {
      const std::int64_t t_event = std::min(sensors_.next_sample_ns(), t_next);
      truth_.advance_to(t0_s_ + seconds(t_event), applied);
      t_ns_ = t_event;
      const bool sampling = sensors_.is_sample_time(t_ns_);
      if (sampling || t_ns_ == t_next) truth_.sample(now_);
      if (!sampling) continue;
      sensors_.sample(t_ns_, now_, outbox_);
      if (!lockstep_ && t_ns_ < t_next) {
        wait_until(t_ns_);
        send_outbox(t_ns_);
      }
    }
  }

  nlohmann::json summary_json(double wall_s) const {
    nlohmann::json extra;
    extra["mode"] = lockstep_ ? "lockstep" : "realtime";
    extra["plant"] = params_.plant == PlantVariant::kFull          ? "full"
                     : params_.plant == PlantVariant::kQuasiStatic ? "quasi-static"
                                                                   : "thesis";
    extra["cycle_s"] = opt_.cycle_s;
    if (opt_.open_loop) extra["open_loop"] = true;
    extra["overruns"] = static_cast<long long>(rx_.status().overruns);
    extra["frames_lost"] = static_cast<long long>(rx_.lost() + link_.rx_dropped());
    extra["e2e_errors"] = static_cast<long long>(rx_.e2e_errors());
    extra["encode_errors"] = static_cast<long long>(sensors_.encode_errors());
    extra["tx_refused"] = static_cast<long long>(tx_refused_);
    if (frames_missing_ > 0) extra["fsw_frames_missing"] = static_cast<long long>(frames_missing_);
    extra["final_fault_bits"] = rx_.status().faults;
    extra["wall_time_s"] = wall_s;
    extra["realtime_factor"] = wall_s > 0.0 ? duration_s_ / wall_s : 0.0;
    if (lockstep_) {
      if (round_trip_) extra["round_trip_us"] = to_json(percentiles(rtt_us_));
      return summary_.to_json(extra);
    }
    extra["speed"] = opt_.speed;
    extra["late_events"] = static_cast<long long>(late_events_);
    extra["max_lateness_s"] = max_lateness_s_;
    // Offsets from the FSW's cycle grid, counted from the earliest arrival (the best case:
    // release on time, quickest bus transfer).
    double earliest = 0.0;
    for (double j : arrival_jitter_us_) earliest = std::min(earliest, j);
    std::vector<double> jitter;
    for (double j : arrival_jitter_us_) jitter.push_back(j - earliest);
    extra["command_arrival_jitter_us"] = to_json(percentiles(jitter));
    extra["fsw_commands_received"] = static_cast<long long>(commands_received_);
    extra["fsw_cycle_span"] =
        commands_received_ == 0
            ? 0LL
            : static_cast<long long>(last_arrival_cycle_ - first_arrival_cycle_) + 1;
    extra["fsw_overruns_during_run"] =
        static_cast<long long>(rx_.status().overruns - first_overruns_);
    return summary_.to_json(extra);
  }

  const SimParams& params_;
  FswLink& link_;
  const RunOptions& opt_;
  const RunSinks& sinks_;
  const double duration_s_;
  const std::int64_t cycle_ns_;
  const double t0_s_;
  const std::int64_t cycles_;
  const bool lockstep_;
  const bool round_trip_;

  Truth truth_;
  EventSchedule events_;
  const bool fsw_restart_;
  bool fsw_down_{false};
  SensorSide sensors_;
  Thrusters thrusters_;
  FswReceiver rx_;
  BusLog log_;
  SummaryBuilder summary_;
  const Clock::time_point wall0_;

  std::int64_t t_ns_{0};
  TruthSample now_{};   // the truth at t_ns_, computed once per instant
  CycleRecord row_{};   // the row of the cycle, rewritten each cycle
  can::E2eP01ProtectState tick_tx_{};
  std::vector<can::CanFrame> outbox_;

  std::vector<double> rtt_us_, arrival_jitter_us_;
  std::uint64_t late_events_{0}, tx_refused_{0};
  std::uint64_t frames_missing_{0};  // in process: frames of a cycle the task did not send
  double max_lateness_s_{0.0};
  std::int64_t first_arrival_ns_{-1};  // real time: arrival of the first torque command
  std::uint32_t first_arrival_cycle_{0}, last_arrival_cycle_{0};
  std::uint64_t commands_received_{0};
  bool have_first_status_{false};
  std::uint32_t first_overruns_{0};
};

}  // namespace

nlohmann::json run_closed_loop(const scenario::Scenario& scenario, const SimParams& params,
                               FswLink& link, const RunOptions& opt, const RunSinks& sinks) {
  validate(params, opt);
  if (!params.bus.any()) {
    ClosedLoop loop(scenario, params, link, opt, sinks);
    return loop.run();
  }
  // The bus fault model between the loop and the link, its own random stream (SIM-17).
  FaultyLink faulty(link, params.bus, stream_seed(params.seed, 2), opt.cycle_s,
                    -params.standby_s);
  ClosedLoop loop(scenario, params, faulty, opt, sinks);
  nlohmann::json j = loop.run();
  const BusFaultCounters& c = faulty.counters();
  j["bus_faults"] = {{"frames", c.frames},
                     {"lost", c.lost},
                     {"burst_lost", c.burst_lost},
                     {"bursts", c.bursts},
                     {"delayed", c.delayed},
                     {"duplicated", c.duplicated},
                     {"reordered", c.reordered},
                     {"corrupted", c.corrupted},
                     {"wrong_length", c.wrong_length},
                     {"flood_frames", c.flood_frames},
                     {"bus_off_dropped", c.bus_off_dropped}};
  return j;
}

}  // namespace spinhold::simulator
