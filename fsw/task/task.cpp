#include "fsw/task/task.hpp"

#include <algorithm>
#include <cmath>

#include "fsw/feedforward/feedforward.hpp"

namespace spinhold::task {
namespace {

// Sensor messages carry their own sample number; the ground command does not.
template <class M>
modes::Freshness freshness(const M& msg, modes::SampleTrack* track) {
  if constexpr (requires { msg.sample; }) {
    if (track != nullptr) return modes::classify(*track, msg.sample);
  }
  return modes::Freshness::kNew;
}

// One frame of a consumed identifier: E2E check, decode, freshness (TSK-12, TSK-25, TSK-26).
template <class M>
void take(const can::CanFrame& f, can::E2eP01CheckState& e2e, modes::SampleTrack* track,
          Received<M>& r) {
  M msg{};
  const can::RxResult res = can::receive(&f, e2e, msg);
  if (res.codec.error == can::CodecError::kWrongLength) {
    r.e2e_error = true;  // a frame that cannot be this message leaves the E2E state alone
    return;
  }
  r.checked = true;
  r.rx = res;
  if (res.e2e == can::E2eStatus::kWrongCrc || res.e2e == can::E2eStatus::kWrongSequence ||
      res.codec.error == can::CodecError::kWrongFormat)
    r.e2e_error = true;
  if (res.codec.error == can::CodecError::kOutOfRange) r.range_error = true;
  if (!res.usable()) return;
  switch (freshness(msg, track)) {
    case modes::Freshness::kNew:
      r.fresh = true;
      break;
    case modes::Freshness::kRepeat:
      if (r.fresh) return;  // a new sample this cycle is newer than its repeat
      break;
    case modes::Freshness::kOutOfSequence:
      r.sequence_error = true;
      return;
  }
  r.usable = true;
  r.msg = msg;
}

template <class M>
void nothing_new(can::E2eP01CheckState& e2e, Received<M>& r) {
  M msg{};
  r.rx = can::receive<M>(nullptr, e2e, msg);
}

modes::Command to_command(const Received<can::GroundCommand>& g) {
  if (!g.usable) return modes::Command::kNone;
  switch (g.msg.command) {
    case can::GroundCommandCode::kArm: return modes::Command::kArm;
    case can::GroundCommandCode::kDisarm: return modes::Command::kDisarm;
    case can::GroundCommandCode::kResetFaults: return modes::Command::kResetFaults;
    case can::GroundCommandCode::kNone: break;
  }
  return modes::Command::kNone;
}

bool drill_in_range(const State& s, const can::DrillTelemetry& d) {
  const FswConfig& c = s.config;
  const double z_lo = c.prior.drill.bottom_z_m - c.limits.core_position_margin_m;
  const double z_hi = c.limits.core_position_margin_m;
  const double m_hi = (1.0 + c.limits.mass_margin_fraction) * s.estimator.prior_core_mass_kg();
  const double m_lo = -10.0 * c.estimator.load_cell_sigma_kg;
  const bool finite = std::isfinite(d.core_bottom_pos_m) && std::isfinite(d.core_bottom_rate_mps) &&
                      std::isfinite(d.stored_mass_kg) && std::isfinite(d.discarded_mass_kg);
  return finite && d.state != can::DrillState::kFault && d.core_bottom_pos_m >= z_lo &&
         d.core_bottom_pos_m <= z_hi && std::abs(d.core_bottom_rate_mps) <= c.limits.core_rate_max_mps &&
         d.stored_mass_kg >= m_lo && d.discarded_mass_kg >= m_lo &&
         d.stored_mass_kg + d.discarded_mass_kg <= m_hi;
}

// Per-axis clamp; returns the bits of the axes that were clipped.
std::uint8_t clamp_axes(Vec3& v, const Vec3& limit) {
  std::uint8_t bits = 0;
  for (int i = 0; i < 3; ++i) {
    if (v(i) > limit(i)) {
      v(i) = limit(i);
      bits = static_cast<std::uint8_t>(bits | (1u << i));
    } else if (v(i) < -limit(i)) {
      v(i) = -limit(i);
      bits = static_cast<std::uint8_t>(bits | (1u << i));
    }
  }
  return bits;
}

bool engaged(modes::Mode m) { return m == modes::Mode::kActive || m == modes::Mode::kSafe; }

// I_G0: identified by the calibration when it succeeded, else the estimator's (the prior
// with the density correction) (TSK-42).
Mat3 initial_inertia(const State& s) {
  return calibration::identified(s.calibration) ? s.calibration.result.inertia_kgm2
                                                : s.estimator.initial_inertia_kgm2();
}

void add_vec(checkpoint::Crc32& c, const Vec3& v) {
  for (int i = 0; i < 3; ++i) c.add_f64(v(i));
}

template <std::size_t N>
void add_array(checkpoint::Crc32& c, const std::array<double, N>& a) {
  for (const double v : a) c.add_f64(v);
}

// At the first new drill sample after start-up, right after the warm start: the offered
// checkpoint's learned state replaces the prior's, unless the extraction has not started or
// the record is ahead of what the sample says has been extracted (TSK-27, CKP-07).
void use_checkpoint(State& s, const estimator::DrillSample& d) {
  if (s.checkpoint_status != checkpoint::Status::kPending) return;
  const checkpoint::Record& r = s.checkpoint;
  const double mass_tolerance_kg = 10.0 * s.config.estimator.load_cell_sigma_kg;
  if (!s.warm_started) {
    s.checkpoint_status = checkpoint::Status::kUnused;
  } else if (r.core_bottom_z_m > d.core_bottom_z_m + s.config.limits.extraction_start_m ||
             r.stored_kg > d.stored_kg + mass_tolerance_kg ||
             r.discarded_kg > d.discarded_kg + mass_tolerance_kg) {
    s.checkpoint_status = checkpoint::Status::kAheadOfTelemetry;
  } else {
    estimator::Estimator::Learned l;
    int idx = 0;
    for (int i = 0; i < checkpoint::kMaxZones; ++i) {
      l.zone_scale(i) = i < r.zone_count ? r.zone_scale[static_cast<std::size_t>(i)] : 1.0;
      for (int j = i; j < checkpoint::kMaxZones; ++j, ++idx)
        l.zone_covariance(i, j) = l.zone_covariance(j, i) =
            r.zone_covariance[static_cast<std::size_t>(idx)];
    }
    l.load_cells_quarantined = r.load_cells_quarantined != 0;
    l.split_samples = static_cast<int>(std::min<std::uint32_t>(r.split_samples, 0x7FFFFFFFu));
    l.split_fraction = r.split_fraction;
    l.split_rate_ps = r.split_rate_ps;
    s.checkpoint_status = s.estimator.restore(l) ? checkpoint::Status::kRestored
                                                 : checkpoint::Status::kUnused;
  }
}

// I_G(t) = identified I_G0 + the modelled change since the start of the extraction: the
// density prior stays what the drill column is learned against (TSK-42).
Mat3 body_inertia(const State& s, const massprops::MassProperties& mp) {
  if (!calibration::identified(s.calibration)) return mp.inertia_G_kgm2;
  return mp.inertia_G_kgm2 +
         (s.calibration.result.inertia_kgm2 - s.estimator.initial_inertia_kgm2());
}

// The inertia every reference is built or re-based with: I_G0, projected so that a standby
// spin identified steady stays a principal axis of it (REF-13).
Mat3 reference_inertia(const State& s) {
  return reference::identified_inertia(s.capture.ident, initial_inertia(s));
}

// The calibration's gyro bias across the spin, once identified (TSK-43).
Vec3 bias_correction(const State& s) {
  return calibration::identified(s.calibration) ? s.calibration.result.bias_radps : Vec3::Zero();
}


bool calibrate_mode(modes::Mode m) { return m == modes::Mode::kCalibrate; }

// The planned reference offset through a jump of h (zero transit only, FF-10).
feedforward::Offset anticipation_offset(State& s, double dt_s) {
  const massprops::MassProperties& mp = s.estimator.properties();
  feedforward::MouthState m;
  m.core_bottom_z_m = s.estimator.core_bottom_z_m();
  m.core_bottom_rate_mps = s.estimator.core_bottom_rate_mps();
  m.core_bottom_accel_mps2 = s.estimator.core_bottom_accel_mps2();
  m.stored_fraction = s.estimator.stored_fraction();
  m.barycenter_m = mp.barycenter_m;
  m.inertia_kgm2 = body_inertia(s, mp);
  m.inertia_rate_kgm2ps = mp.inertia_G_rate_kgm2ps;
  return feedforward::plan(s.anticipation, s.estimator.model(), m, s.config.anticipation,
                           s.config.limits.torque_limit_Nm, dt_s);
}

}  // namespace

std::uint32_t fingerprint(const FswConfig& c, const hinf::Design& d) {
  checkpoint::Crc32 crc;
  crc.add_f64(c.sample_time_s);
  const massprops::Config& p = c.prior;
  crc.add_u32(static_cast<std::uint32_t>(p.body.box_count));
  for (int b = 0; b < p.body.box_count && b < massprops::kMaxBoxes; ++b) {
    const massprops::Box& box = p.body.boxes[static_cast<std::size_t>(b)];
    add_vec(crc, box.min_m);
    add_vec(crc, box.max_m);
    crc.add_f64(box.density_kgpm3);
  }
  crc.add_f64(p.lander.mass_kg);
  add_vec(crc, p.lander.center_m);
  for (int i = 0; i < 9; ++i) crc.add_f64(p.lander.inertia_about_center_kgm2(i));
  crc.add_f64(p.drill.radius_m);
  crc.add_f64(p.drill.bottom_z_m);
  add_vec(crc, p.transfer.store_m);
  add_vec(crc, p.transfer.discard_m);
  crc.add_f64(p.transfer.transit_time_s);
  crc.add_u32(static_cast<std::uint32_t>(d.order));
  crc.add_f64(d.sample_time_s);
  crc.add_u32(d.one_sample_delay ? 1u : 0u);
  add_array(crc, d.obs_a);
  add_array(crc, d.obs_b);
  add_array(crc, d.obs_c);
  add_array(crc, d.obs_h);
  add_array(crc, d.fb_f);
  add_array(crc, d.fb_l);
  add_array(crc, d.w2);
  add_array(crc, d.w1_c);
  add_array(crc, d.w1_d);
  add_array(crc, d.w1_d_inv);
  add_array(crc, d.hanus_a);
  add_array(crc, d.hanus_b);
  add_array(crc, d.init_w1_from_torque);
  add_array(crc, d.init_obs_from_w1);
  return crc.value();
}

checkpoint::Status offer_checkpoint(State& s, const std::uint8_t* data, std::size_t n) {
  if (!s.initialised || s.cycles != 0) return s.checkpoint_status;  // start-up only
  s.checkpoint_status = checkpoint::decode(data, n, s.fingerprint, s.estimator.zone_count(),
                                           s.checkpoint);
  return s.checkpoint_status;
}

bool save_checkpoint(const State& s, checkpoint::Bytes& out) {
  // Until the first drill sample has decided on the offered record, the stored one is kept.
  if (!s.initialised || !s.drill_seen) return false;
  checkpoint::Record r;
  r.fingerprint = s.fingerprint;
  r.cycle = s.cycles;
  r.time_s = s.rx.time_s;
  r.core_bottom_z_m = s.estimator.core_bottom_z_m();
  r.stored_kg = std::max(s.estimator.stored_kg(), 0.0);
  r.discarded_kg = std::max(s.estimator.discarded_kg(), 0.0);
  const estimator::Estimator::Learned l = s.estimator.learned();
  const int zones = std::min(s.estimator.zone_count(), checkpoint::kMaxZones);
  r.zone_count = static_cast<std::uint8_t>(zones);
  int idx = 0;
  for (int i = 0; i < checkpoint::kMaxZones; ++i) {
    r.zone_scale[static_cast<std::size_t>(i)] = i < zones ? l.zone_scale(i) : 1.0;
    for (int j = i; j < checkpoint::kMaxZones; ++j, ++idx)
      r.zone_covariance[static_cast<std::size_t>(idx)] = l.zone_covariance(i, j);
  }
  r.load_cells_quarantined = l.load_cells_quarantined ? 1 : 0;
  r.split_samples = static_cast<std::uint32_t>(std::max(l.split_samples, 0));
  r.split_fraction = l.split_fraction;
  r.split_rate_ps = l.split_rate_ps;
  r.spin_verdict = static_cast<std::uint8_t>(s.capture.ident.verdict);
  for (int i = 0; i < 3; ++i)
    r.spin_mean_rate_radps[static_cast<std::size_t>(i)] = s.capture.ident.mean_rate_radps(i);
  checkpoint::encode(r, out);
  return true;
}

InitResult init(State& s, const FswConfig& config, const hinf::Design& design) {
  InitResult r;
  // Reset member by member: the state is large (estimator history), so no temporary copy.
  s.initialised = false;
  s.design = nullptr;
  estimator::capture_reset(s.capture);
  s.capture_frozen = false;
  s.calibration = calibration::Calibration{};
  s.calibration_t0_s = 0.0;
  s.reference = reference::TorqueFree{};
  s.reference_revision = 0;
  s.anticipation = feedforward::Anticipation{};
  s.controller = hinf::reset();
  s.torque_fb_Nm.setZero();
  s.faults = modes::FaultState{};
  s.actuator = modes::ActuatorMonitor{};
  s.mode = modes::ModeState{};
  s.command_invalid_pending = false;
  s.drill_seen = false;
  s.warm_started = false;
  s.checkpoint_status = checkpoint::Status::kNone;
  s.cycles = 0;
  s.overruns = 0;
  s.rx = RxState{};
  s.tx = TxState{};
  if (hinf::check_design(design) != hinf::Status::kOk) {
    r.status = InitStatus::kBadDesign;
    return r;
  }
  if (!(std::abs(design.sample_time_s - config.sample_time_s) <= 1e-9 * config.sample_time_s)) {
    r.status = InitStatus::kPeriodMismatch;
    return r;
  }
  if (!estimator::valid(config.estimator) || !modes::valid(config.faults) ||
      !modes::valid(config.modes) || !modes::valid(config.actuator) ||
      !feedforward::valid(config.anticipation) ||
      !calibration::valid(config.calibration, config.sample_time_s, config.limits.torque_limit_Nm) ||
      !(config.sample_time_s > 0.0) ||
      !(config.prior.transfer.transit_time_s / config.sample_time_s <= estimator::kMaxHistory - 2)) {
    r.status = InitStatus::kBadTuning;
    return r;
  }
  r.prior = s.estimator.init(config.prior, config.estimator, config.sample_time_s);
  if (!r.prior.ok()) {
    r.status = InitStatus::kBadPrior;
    return r;
  }
  s.config = config;
  s.design = &design;
  s.fingerprint = fingerprint(config, design);
  s.controller = hinf::reset();
  s.initialised = true;
  return r;
}

Inputs receive(State& s, const can::CanFrame* frames, int count, std::uint32_t cycle,
               std::uint32_t missed_cycles, bool bus_off) {
  Inputs in;
  in.cycle = cycle;
  in.missed_cycles = missed_cycles;
  in.bus_off = bus_off;
  const int n = frames == nullptr ? 0 : std::min(std::max(count, 0), kMaxRxFrames);
  if (count > kMaxRxFrames) s.rx.dropped_frames += static_cast<std::uint32_t>(count - kMaxRxFrames);
  for (int i = 0; i < n; ++i) {
    const can::CanFrame& f = frames[i];
    switch (f.id) {
      case can::kIdRateTelemetry: take(f, s.rx.rate, &s.rx.rate_sample, in.rate); break;
      case can::kIdDrillTelemetry: take(f, s.rx.drill, &s.rx.drill_sample, in.drill); break;
      case can::kIdGroundCommand: take(f, s.rx.ground, nullptr, in.ground); break;
      case can::kIdLockstepTick: break;  // consumed by the scheduler (lockstep)
      default: ++s.rx.foreign_frames; break;
    }
  }
  // The E2E check runs once per cycle whether or not a frame arrived (CAN-09).
  if (!in.rate.checked) nothing_new(s.rx.rate, in.rate);
  if (!in.drill.checked) nothing_new(s.rx.drill, in.drill);
  if (!in.ground.checked) nothing_new(s.rx.ground, in.ground);
  // Date the new samples on the FSW's time axis from their numbers (TSK-28).
  const double dt_s = s.config.sample_time_s;
  s.rx.time_s += dt_s * (1.0 + static_cast<double>(missed_cycles));
  if (in.rate.fresh)
    in.rate.age_s = modes::clock_update(s.rx.rate_clock, in.rate.msg.sample, s.rx.time_s, dt_s);
  if (in.drill.fresh)
    in.drill.age_s =
        modes::clock_update(s.rx.drill_clock, in.drill.msg.sample, s.rx.time_s, dt_s);
  return in;
}

Outputs step(State& s, const Inputs& in) {
  Outputs out;
  out.cycle = in.cycle;
  if (!s.initialised) return out;  // zero torque, standby
  const FswConfig& c = s.config;
  const double elapsed_s = c.sample_time_s * (1.0 + static_cast<double>(in.missed_cycles));

  // ---- Observations ----------------------------------------------------------------------
  // A sample is used for control while it is the newest the sensor has sent (a slower sensor
  // repeats it); only a new sample number counts as fresh data for the stale checks and the
  // estimator (TSK-25). A gyro reading at its range is a saturated gyro, not a rate (TSK-24).
  modes::Observations obs;
  Vec3 rate = Vec3::Zero();
  bool rate_usable = false;
  if (in.rate.usable) {
    const can::RateTelemetry& m = in.rate.msg;
    if (m.sensor_ok && m.rate_radps.allFinite() &&
        m.rate_radps.cwiseAbs().maxCoeff() < c.limits.rate_max_radps) {
      rate_usable = true;
      obs.rate_valid = in.rate.fresh;
      rate = m.rate_radps - c.estimator.gyro_bias_radps - bias_correction(s);
    } else {
      obs.rate_range_error = true;
    }
  }
  obs.rate_e2e_error = in.rate.e2e_error;
  obs.rate_range_error = obs.rate_range_error || in.rate.range_error;
  obs.rate_sequence_error = in.rate.sequence_error;

  estimator::DrillSample sample;
  bool drill_usable = false;
  if (in.drill.usable) {
    const can::DrillTelemetry& d = in.drill.msg;
    if (drill_in_range(s, d)) {
      drill_usable = true;
      obs.drill_valid = in.drill.fresh;
      sample = {d.core_bottom_pos_m, d.core_bottom_rate_mps, d.stored_mass_kg, d.discarded_mass_kg,
                in.drill.age_s};
    } else {
      obs.drill_range_error = true;
    }
  }
  obs.drill_e2e_error = in.drill.e2e_error;
  obs.drill_range_error = obs.drill_range_error || in.drill.range_error;
  obs.drill_sequence_error = in.drill.sequence_error;

  // Warm restart: the first new drill sample after start-up shows whether the extraction is
  // already under way; if so the estimator rebuilds it from the sample (TSK-27).
  if (obs.drill_valid && !s.drill_seen) {
    s.drill_seen = true;
    s.warm_started = s.estimator.warm_start(sample, c.limits.extraction_start_m);
    use_checkpoint(s, sample);
  }
  const estimator::Status est = s.estimator.update(obs.drill_valid ? &sample : nullptr);
  obs.estimate_inconsistent = est != estimator::Status::kOk || s.estimator.inconsistent();
  obs.bus_off = in.bus_off;
  obs.elapsed_s = elapsed_s;
  obs.rate_gap_cycles = modes::expected_gap_cycles(s.rx.rate_clock, c.sample_time_s);
  obs.drill_gap_cycles = modes::expected_gap_cycles(s.rx.drill_clock, c.sample_time_s);
  obs.overrun = in.missed_cycles > 0;
  obs.command_invalid = s.command_invalid_pending;
  obs.ground_e2e_error = in.ground.e2e_error || in.ground.range_error;
  if (obs.overrun && s.overruns < 0xFFFFFFFFu) ++s.overruns;

  const modes::Command command = to_command(in.ground);
  if (command == modes::Command::kResetFaults) {
    modes::reset_latched(s.faults);
    s.actuator = modes::ActuatorMonitor{};  // the ground has dealt with the actuators
    s.estimator.release_load_cells();  // used again from the next cycle's update
  }
  obs.actuator_fault = s.actuator.isolated_axes != 0;
  const std::uint32_t faults = modes::update(s.faults, c.faults, obs);

  // ---- Spin capture (standby only: no torque acts) ---------------------------------------
  // From the calibration's start the capture only propagates the spin it saw: the manoeuvre
  // returns the body there, and the reference starts from it (TSK-41).
  const modes::Mode before = s.mode.mode;
  const bool measure = rate_usable && !s.capture_frozen;
  if ((before == modes::Mode::kStandby || calibrate_mode(before)) &&
      !estimator::capture_update(s.capture, initial_inertia(s), measure ? &rate : nullptr,
                                 measure && in.rate.fresh, c.estimator.capture_gain, elapsed_s)) {
    estimator::capture_reset(s.capture);
    s.capture_frozen = false;
  }

  // ---- Modes -----------------------------------------------------------------------------
  modes::ModeInputs mi;
  mi.untrustworthy =
      (faults & modes::kUntrustworthyMask) != 0 || modes::actuator_unusable(s.actuator);
  mi.extraction_started =
      drill_usable && (in.drill.msg.state == can::DrillState::kExtracting ||
                          s.estimator.lift_m() > c.limits.extraction_start_m);
  // After a warm start the body is already being drilled: waiting for a full capture would
  // leave it uncontrolled, so the present rate starts the reference. Likewise after the
  // calibration: its capture starts again then, and the drill need not wait for it.
  mi.capture_ready = s.capture.cycles >= static_cast<std::uint32_t>(c.estimator.capture_cycles) ||
                     ((s.warm_started || calibration::identified(s.calibration)) && s.capture.cycles >= 1);
  mi.command = command;
  // Once per start, before the extraction, and not after a warm start (TSK-45).
  mi.calibrate = c.calibration.enabled && s.calibration.outcome == calibration::Outcome::kOff &&
                 !s.warm_started && !mi.extraction_started;
  mi.calibration_done = s.calibration.outcome != calibration::Outcome::kOff &&
                        !calibration::running(s.calibration);
  const modes::ModeEvents ev = modes::update(s.mode, c.modes, mi);

  // ---- Calibration manoeuvre (TSK-45) -----------------------------------------------------
  if (ev.calibration_started) {
    s.capture_frozen = true;
    s.calibration_t0_s = s.rx.time_s;
    // false: outcome kUnphysical, no torque, back to standby next cycle.
    (void)calibration::start(s.calibration, c.calibration, s.estimator.initial_inertia_kgm2(),
                             estimator::captured_rate_radps(s.capture),
                             c.estimator.gyro_bias_walk_radps_per_sqrts, c.sample_time_s);
  }
  if (ev.calibration_stopped)
    calibration::abort(s.calibration, ev.engaged ? calibration::Outcome::kDrillMoved
                                                 : calibration::Outcome::kInterrupted);
  Vec3 pulse = Vec3::Zero();
  if (calibrate_mode(s.mode.mode) && calibration::running(s.calibration)) {
    const bool new_rate = rate_usable && in.rate.fresh;
    pulse = calibration::step(s.calibration, new_rate ? &rate : nullptr,
                              s.rx.time_s - in.rate.age_s - s.calibration_t0_s);
    // The body is identified and torque-free again: capture its spin afresh, with the
    // identified inertia and the bias-corrected rates, over the rest of the standby. The spin
    // the capture propagated through the manoeuvre used the prior inertia, which a nutating
    // spin does not forgive (TSK-41).
    if (calibration::identified(s.calibration)) {
      estimator::capture_reset(s.capture);
      s.capture_frozen = false;
    }
  }

  // With zero transit the plan spreads each jump of h over its ramps (FF-10); with transit
  // h is continuous and nothing is planned.
  const bool anticipate = c.prior.transfer.transit_time_s == 0.0;
  const feedforward::Offset plan = anticipate ? anticipation_offset(s, elapsed_s)
                                              : feedforward::Offset{};

  if (ev.disarmed) {
    estimator::capture_reset(s.capture);
    s.capture_frozen = false;
    s.reference = reference::TorqueFree{};
    s.controller = hinf::reset();
    s.torque_fb_Nm.setZero();
  }
  if (ev.engaged) {
    estimator::capture_identify(s.capture, initial_inertia(s),
                                c.estimator.spin_test_sigmas,
                                c.estimator.gyro_bias_walk_radps_per_sqrts);
    // A warm start's capture is one sample: the checkpoint's identification stands instead.
    if (s.warm_started && s.checkpoint_status == checkpoint::Status::kRestored) {
      s.capture.ident = reference::SpinTest{};
      s.capture.ident.verdict = static_cast<reference::SpinVerdict>(s.checkpoint.spin_verdict);
      for (int i = 0; i < 3; ++i)
        s.capture.ident.mean_rate_radps(i) =
            s.checkpoint.spin_mean_rate_radps[static_cast<std::size_t>(i)];
    }
    // After a warm start the body follows the plan already: the reference is without it.
    const Vec3 planned = s.warm_started ? plan.rate_radps : Vec3::Zero();
    s.warm_started = false;
    s.reference = reference::make_reference(reference_inertia(s),
                                            estimator::captured_rate_radps(s.capture) - planned);
    s.reference_revision = s.estimator.correction_revision();
    s.controller = hinf::reset();
    s.torque_fb_Nm.setZero();
  } else if (engaged(before) && engaged(s.mode.mode)) {
    if (!reference::propagate(s.reference, elapsed_s)) s.reference.valid = false;
  }
  // A reference lost to a stall too long to propagate over starts afresh from the body's
  // present rate, the best knowledge of where its torque-free motion is (TSK-23).
  if (engaged(s.mode.mode) && !s.reference.valid && rate_usable) {
    s.reference = reference::make_reference(reference_inertia(s), rate - plan.rate_radps);
    s.reference_revision = s.estimator.correction_revision();
  }
  // A better density estimate gives a better initial inertia: re-base the reference on it,
  // keeping the reference rate continuous.
  if (s.reference.valid && s.reference_revision != s.estimator.correction_revision()) {
    s.reference = reference::make_reference(reference_inertia(s),
                                            reference::rate_radps(s.reference));
    s.reference_revision = s.estimator.correction_revision();
  }

  // ---- Command ---------------------------------------------------------------------------
  Vec3 torque = Vec3::Zero();
  Vec3 ff = Vec3::Zero();
  std::uint8_t saturated = 0;
  bool invalid = false;
  Vec3 rate_ref = Vec3::Zero();
  if (engaged(s.mode.mode)) {
    if (!s.reference.valid) {
      invalid = true;
    } else {
      rate_ref = reference::rate_radps(s.reference);
      Vec3 accel_ref = reference::acceleration_radps2(s.reference);
      if (anticipate) {
        rate_ref += plan.rate_radps;
        accel_ref += plan.accel_radps2;
      }
      const massprops::MassProperties& mp = s.estimator.properties();
      ff = feedforward::torque_Nm(body_inertia(s, mp), mp.inertia_G_rate_kgm2ps, mp.h_rel_Nms,
                                  mp.h_rel_rate_Nm, rate_ref, accel_ref);
      const Vec3& limit = c.limits.torque_limit_Nm;
      // Room left for feedback so that ff + fb stays within the actuator limit.
      const Vec3 fb_limit = (limit - ff.cwiseAbs()).cwiseMax(0.0);
      const bool active = s.mode.mode == modes::Mode::kActive;
      if (rate_usable) {
        // In safe mode the controller keeps running with a zero limit: its observer and W1
        // are conditioned on the zero torque actually applied, so the return is bumpless.
        hinf::Output o;
        const Vec3 lim = active ? fb_limit : Vec3::Zero();
        if (hinf::step(*s.design, s.controller, rate - rate_ref, lim, s.controller, o) ==
            hinf::Status::kOk) {
          s.torque_fb_Nm = o.torque_Nm;
          saturated = o.saturated_axes;
        } else {
          invalid = true;  // and start the controller afresh: its state cannot be trusted
          s.controller = hinf::reset();
          s.torque_fb_Nm.setZero();
        }
      } else {
        s.torque_fb_Nm = s.torque_fb_Nm.cwiseMin(fb_limit).cwiseMax(-fb_limit);  // hold
      }
      if (active) {
        // An axis isolated as degraded gets its command scaled by its estimated gain (MOD-35).
        torque = modes::actuator_command(s.actuator, ff + s.torque_fb_Nm);
        saturated = static_cast<std::uint8_t>(saturated | clamp_axes(torque, limit));
      }
    }
  }
  if (!torque.allFinite() || invalid) {
    torque.setZero();
    saturated = 0;
    invalid = true;
  }
  if (calibrate_mode(s.mode.mode) && !invalid) {
    torque = pulse;  // within the limit (calibration::valid)
    saturated = clamp_axes(torque, c.limits.torque_limit_Nm);
  }
  if (s.mode.mode != modes::Mode::kActive && !calibrate_mode(s.mode.mode)) torque.setZero();
  // ---- Actuator FDI: active cycles, the command just sent; a cycle without a usable rate
  // is bridged by the next residual (MOD-33) ------------------------------------------------
  if (s.mode.mode == modes::Mode::kActive && !invalid) {
    const massprops::MassProperties& mp = s.estimator.properties();
    const modes::BodyState body{body_inertia(s, mp), mp.inertia_G_rate_kgm2ps, mp.h_rel_Nms,
                                mp.h_rel_rate_Nm};
    // The truth's jump of h may fall a cycle either side of the model's: no residual spans
    // the planned jump's window (FF-14).
    if (plan.near_jump) modes::actuator_restart_anchor(s.actuator);
    modes::actuator_update(s.actuator, c.actuator, body, rate_usable ? &rate : nullptr, torque,
                           elapsed_s);
  } else {
    modes::actuator_reset(s.actuator);
  }
  s.command_invalid_pending = invalid;
  if (s.cycles < 0xFFFFFFFFu) ++s.cycles;

  // ---- Outputs ---------------------------------------------------------------------------
  out.mode = s.mode.mode;
  out.torque_Nm = torque;
  out.saturated_axes = saturated;
  out.faults_active = faults;
  out.faults_latched = s.faults.latched;
  out.overruns = s.overruns;
  out.checkpoint = s.checkpoint_status;
  out.calibration = s.calibration.outcome;
  Telemetry& t = out.telemetry;
  const massprops::MassProperties& p = s.estimator.properties();
  t.rate_meas_radps = rate;
  t.rate_ref_radps = rate_ref;
  t.torque_ff_Nm = ff;
  t.torque_fb_Nm = s.torque_fb_Nm;
  t.mass_kg = p.mass_kg;
  t.barycenter_m = p.barycenter_m;
  t.inertia_G_kgm2 = body_inertia(s, p);
  t.density_scale = s.estimator.crossed_density_scale();
  t.innovation_kg = s.estimator.innovation_kg();
  t.stored_fraction = s.estimator.stored_fraction();
  return out;
}

namespace {

// Counts a frame encoded into tx[n], or the encode error (the slot is then reused).
void count_encoded(State& s, const can::CodecResult r, int& n) {
  if (r.ok()) {
    ++n;
  } else if (s.tx.encode_errors < 0xFFFFFFFFu) {
    ++s.tx.encode_errors;
  }
}

can::FswMode mode_of(const Outputs& out) {
  return static_cast<can::FswMode>(static_cast<std::uint8_t>(out.mode));
}

}  // namespace

int transmit_command(State& s, const Outputs& out, can::CanFrame* tx) {
  can::TorqueCommand cmd;
  cmd.cycle = out.cycle;
  cmd.mode = mode_of(out);
  cmd.torque_Nm = out.torque_Nm;
  cmd.saturated_axes = out.saturated_axes;
  int n = 0;
  count_encoded(s, can::encode_protected(cmd, s.tx.torque, tx[0]), n);
  return n;
}

int transmit_telemetry(State& s, const Outputs& out, can::CanFrame* tx) {
  int n = 0;
  can::FswStatus st;
  st.cycle = out.cycle;
  st.mode = mode_of(out);
  st.overruns = out.overruns;
  st.faults = (out.faults_active & 0xFFFFu) | ((out.faults_latched & 0xFFFFu) << 16);
  st.actuator_axes = s.actuator.isolated_axes;
  st.actuator_action = static_cast<std::uint8_t>(s.actuator.action);
  st.checkpoint = static_cast<std::uint8_t>(out.checkpoint);
  st.calibration = static_cast<std::uint8_t>(out.calibration);
  count_encoded(s, can::encode_protected(st, s.tx.status, tx[n]), n);
  can::MassPropsEstimate e;
  e.cycle = out.cycle;
  e.mass_kg = out.telemetry.mass_kg;
  e.cg_m = out.telemetry.barycenter_m;
  e.density_scale = out.telemetry.density_scale;
  e.inertia_kgm2 = out.telemetry.inertia_G_kgm2;
  can::MassPropsA a;
  can::MassPropsB b;
  can::split(e, a, b);
  count_encoded(s, can::encode_protected(a, s.tx.mass_a, tx[n]), n);
  count_encoded(s, can::encode_protected(b, s.tx.mass_b, tx[n]), n);
  return n;
}

int transmit(State& s, const Outputs& out, std::array<can::CanFrame, kTxFrames>& tx) {
  const int n = transmit_command(s, out, tx.data());
  return n + transmit_telemetry(s, out, tx.data() + n);
}

Outputs cycle(State& s, const can::CanFrame* frames, int count, std::uint32_t cycle_number,
              std::uint32_t missed_cycles, bool bus_off, std::array<can::CanFrame, kTxFrames>& tx,
              int& tx_count) {
  const Inputs in = receive(s, frames, count, cycle_number, missed_cycles, bus_off);
  const Outputs out = step(s, in);
  const int n = transmit_command(s, out, tx.data());
  tx_count = n + transmit_telemetry(s, out, tx.data() + n);
  return out;
}

}  // namespace spinhold::task
