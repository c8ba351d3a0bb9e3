// Flight task against the in-process truth loop: one test per fault class, ground commands,
// determinism (requirements TSK-xx in docs/sdd/task.md, faults in docs/fsw.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>

#include "fsw/hinf/generated/reference_controller.hpp"
#include "test/integration/closedloop/harness.hpp"

namespace spinhold::testing {
namespace {

using modes::Mode;

constexpr double kFaultTime = 60.0;  // well into the extraction, loop active

ClosedLoop active_loop() {
  ClosedLoop loop(LoopOptions{}, reference_fsw_config(), hinf::generated::kReference);
  loop.run_until(kFaultTime);
  EXPECT_EQ(loop.last().mode, Mode::kActive);
  return loop;
}

bool command_ok(const task::Outputs& o, const Vec3& limit) {
  return o.torque_Nm.allFinite() && (o.torque_Nm.cwiseAbs() - limit).maxCoeff() <= 0.0;
}

/// Runs `faulty` cycles with the hook, then good cycles until active again. Returns the cycle
/// (1-based) of the fault window at which safe mode was entered (0: never) and checks the
/// command in every cycle and the recovery.
struct Outcome {
  int detected_at{0};  ///< first cycle with an active fault bit (0: none)
  int safe_at{0};
  int recovered_after{-1};
  std::uint32_t bits{0};
};

Outcome inject(ClosedLoop& loop, int faulty, const Hook& hook) {
  Outcome r;
  const Vec3 limit = loop.fsw().config.limits.torque_limit_Nm;
  for (int i = 1; i <= faulty; ++i) {
    loop.cycle(hook);
    EXPECT_TRUE(command_ok(loop.last(), limit));
    r.bits |= loop.last().faults_active;
    if (r.detected_at == 0 && loop.last().faults_active != 0) r.detected_at = i;
    if (r.safe_at == 0 && loop.last().mode == Mode::kSafe) r.safe_at = i;
    if (loop.last().mode == Mode::kSafe) {
      EXPECT_EQ(loop.last().torque_Nm, Vec3::Zero());
    }
  }
  for (int i = 1; i <= 30; ++i) {
    loop.cycle();
    EXPECT_TRUE(command_ok(loop.last(), limit));
    if (loop.last().mode == Mode::kActive) {
      r.recovered_after = i;
      break;
    }
  }
  return r;
}

// The ground station: each call gives a hook that adds one E2E-protected ground command.
struct GroundSender {
  can::E2eP01ProtectState e2e{};
  std::uint32_t sequence{0};
  Hook operator()(can::GroundCommandCode code) {
    return [this, code](int, double, CycleTamper& t) {
      can::GroundCommand g;
      g.command = code;
      g.sequence = ++sequence;
      can::CanFrame f;
      ASSERT_TRUE(can::encode_protected(g, e2e, f).ok());
      t.frames.push_back(f);
    };
  }
};

void drop(std::vector<can::CanFrame>& frames, std::uint32_t id) {
  std::erase_if(frames, [id](const can::CanFrame& f) { return f.id == id; });
}

// Cycles after which a sensor's newest valid sample is too old to control on (FLT-06).
int max_age_cycles(ClosedLoop& loop, std::uint32_t id) {
  const modes::FaultConfig& f = loop.fsw().config.faults;
  const double age_s = id == can::kIdRateTelemetry ? f.rate_max_age_s : f.drill_max_age_s;
  return static_cast<int>(std::lround(age_s / loop.dt_s()));
}

// A sensor fault the loop rides through while it is short, and acts on once the data is too
// old (TSK-10, TSK-11): `bit` raised within 3 cycles; a fault of 10 cycles leaves the loop
// ACTIVE throughout; one longer than the sensor's max age gives SAFE (zero torque) exactly
// when the newest valid sample passes that age, and ACTIVE within 10 cycles of good data.
// make_hook gives each of the two loops its own (possibly stateful) fault.
void expect_detected_then_safe_when_old(const std::function<Hook()>& make_hook, std::uint32_t bit,
                                        std::uint32_t id) {
  {
    ClosedLoop loop = active_loop();
    const Outcome r = inject(loop, 10, make_hook());
    EXPECT_NE(r.bits & bit, 0u) << id;
    EXPECT_GE(r.detected_at, 1) << id;
    EXPECT_LE(r.detected_at, 3) << id;
    EXPECT_EQ(r.safe_at, 0) << id;
    EXPECT_EQ(r.recovered_after, 1) << id;
  }
  ClosedLoop loop = active_loop();
  const int old = max_age_cycles(loop, id);
  const Outcome r = inject(loop, old + 10, make_hook());
  EXPECT_NE(r.bits & bit, 0u) << id;
  EXPECT_NE(r.bits & modes::kFaultSensorDataOld, 0u) << id;
  EXPECT_GE(r.safe_at, old) << id;
  EXPECT_LE(r.safe_at, old + 1) << id;
  EXPECT_GE(r.recovered_after, 1) << id;
  EXPECT_LE(r.recovered_after, 10) << id;
}

void expect_detected_then_safe_when_old(const Hook& hook, std::uint32_t bit, std::uint32_t id) {
  expect_detected_then_safe_when_old([&hook] { return hook; }, bit, id);
}

// TSK-10: rate frames lost.
TEST(TaskFaults, RateStale) {
  expect_detected_then_safe_when_old(
      [](int, double, CycleTamper& t) { drop(t.frames, can::kIdRateTelemetry); },
      modes::kFaultRateStale, can::kIdRateTelemetry);
}

// TSK-11: drill frames lost.
TEST(TaskFaults, DrillStale) {
  expect_detected_then_safe_when_old(
      [](int, double, CycleTamper& t) { drop(t.frames, can::kIdDrillTelemetry); },
      modes::kFaultDrillStale, can::kIdDrillTelemetry);
}

// TSK-12: E2E failure (corrupted payload, CRC no longer matches): one bad frame raises the
// bit and keeps the loop active with a held, limited command; persistent ones as lost data.
TEST(TaskFaults, E2eFailure) {
  ClosedLoop loop = active_loop();
  auto corrupt = [](int, double, CycleTamper& t) {
    for (can::CanFrame& f : t.frames)
      if (f.id == can::kIdRateTelemetry) f.data[10] ^= 0x40;
  };
  const Outcome once = inject(loop, 1, corrupt);
  EXPECT_NE(once.bits & modes::kFaultRateE2e, 0u);
  EXPECT_EQ(once.safe_at, 0);
  expect_detected_then_safe_when_old(corrupt, modes::kFaultRateE2e, can::kIdRateTelemetry);
}

// TSK-13: values out of range (a 0.5 rad/s rate: inside the frame's range, beyond the
// configured limit; a core bottom 5 m above the mouth) -> range bit at once, SAFE once the last valid sample is too old.
TEST(TaskFaults, OutOfRange) {
  for (const std::uint32_t id : {can::kIdRateTelemetry, can::kIdDrillTelemetry}) {
    can::E2eP01ProtectState rate_tx{}, drill_tx{};
    const Hook hook = [&](int, double, CycleTamper& t) {
      for (can::CanFrame& f : t.frames) {
        if (f.id != id) continue;
        if (id == can::kIdRateTelemetry) {
          can::RateTelemetry m;
          ASSERT_TRUE(can::decode(f, m).ok());
          m.rate_radps.x() = 0.5;
          rate_tx.counter = can::e2e_p01_read_counter(can::def_of<can::RateTelemetry>().e2e, f.data.data());
          ASSERT_TRUE(can::encode_protected(m, rate_tx, f).ok());
        } else {
          can::DrillTelemetry m;
          ASSERT_TRUE(can::decode(f, m).ok());
          m.core_bottom_pos_m = 5.0;
          drill_tx.counter = can::e2e_p01_read_counter(can::def_of<can::DrillTelemetry>().e2e, f.data.data());
          ASSERT_TRUE(can::encode_protected(m, drill_tx, f).ok());
        }
      }
    };
    expect_detected_then_safe_when_old(
        hook, id == can::kIdRateTelemetry ? modes::kFaultRateRange : modes::kFaultDrillRange, id);
  }
}

// TSK-14: load cells inconsistent with the estimated out-flow (a 100 t jump) -> safe in the
// same cycle; consistent again -> active within 10 cycles.
TEST(TaskFaults, EstimateInconsistentWithMassFlow) {
  ClosedLoop loop = active_loop();
  can::E2eP01ProtectState drill_tx{};
  const Outcome r = inject(loop, 5, [&](int, double, CycleTamper& t) {
    for (can::CanFrame& f : t.frames) {
      if (f.id != can::kIdDrillTelemetry) continue;
      can::DrillTelemetry m;
      ASSERT_TRUE(can::decode(f, m).ok());
      m.stored_mass_kg += 1.0e5;
      drill_tx.counter = can::e2e_p01_read_counter(can::def_of<can::DrillTelemetry>().e2e, f.data.data());
      ASSERT_TRUE(can::encode_protected(m, drill_tx, f).ok());
    }
  });
  EXPECT_NE(r.bits & modes::kFaultEstimateInconsistent, 0u);
  EXPECT_EQ(r.safe_at, 1);
  EXPECT_GE(r.recovered_after, 1);
  EXPECT_LE(r.recovered_after, 10);
}

// TSK-15: bus-off -> safe in the same cycle; recovery within 10 cycles of a healthy bus.
TEST(TaskFaults, BusOff) {
  ClosedLoop loop = active_loop();
  const Outcome r = inject(loop, 4, [](int, double, CycleTamper& t) { t.bus_off = true; });
  EXPECT_NE(r.bits & modes::kFaultBusOff, 0u);
  EXPECT_EQ(r.safe_at, 1);
  EXPECT_GE(r.recovered_after, 1);
  EXPECT_LE(r.recovered_after, 10);
}

// TSK-16: deadline overruns: a single one is reported only; persistent ones (3 cycles in a
// row) give safe mode by the 3rd.
TEST(TaskFaults, DeadlineOverruns) {
  ClosedLoop loop = active_loop();
  const Outcome once = inject(loop, 1, [](int, double, CycleTamper& t) { t.missed = 1; });
  EXPECT_NE(once.bits & modes::kFaultOverrun, 0u);
  EXPECT_EQ(once.safe_at, 0);
  EXPECT_EQ(loop.last().overruns, 1u);
  const Outcome many = inject(loop, 5, [](int, double, CycleTamper& t) { t.missed = 1; });
  EXPECT_NE(many.bits & modes::kFaultOverrunPersistent, 0u);
  EXPECT_EQ(many.safe_at, 3);
  EXPECT_LE(many.recovered_after, 10);
}

// TSK-17: an internal numerical failure (controller state corrupted to NaN) never reaches
// the thrusters: zero command that cycle, safe the next, recovery with a fresh controller.
TEST(TaskFaults, CommandInvalid) {
  ClosedLoop loop = active_loop();
  loop.fsw().controller.w1.x() = std::numeric_limits<double>::quiet_NaN();
  const Outcome r = inject(loop, 2, nullptr);
  EXPECT_NE(r.bits & modes::kFaultCommandInvalid, 0u);
  EXPECT_EQ(r.safe_at, 2);
  EXPECT_LE(r.recovered_after, 10);
}

// TSK-18: ground commands: disarm -> standby with zero torque, arm -> active again (after a
// new capture), reset-faults clears the latched bits.
TEST(TaskFaults, GroundCommands) {
  ClosedLoop loop = active_loop();
  GroundSender send;
  // The receiver's first ground frame only initialises its E2E check: send a heartbeat first.
  loop.cycle(send(can::GroundCommandCode::kNone));
  loop.cycle(send(can::GroundCommandCode::kDisarm));
  EXPECT_EQ(loop.last().mode, Mode::kStandby);
  EXPECT_EQ(loop.last().torque_Nm, Vec3::Zero());
  loop.run_until(loop.t_s() + 12.0);  // capture again (still extracting: no re-engage alone)
  EXPECT_EQ(loop.last().mode, Mode::kActive);  // extraction in progress re-engages
  inject(loop, 3, [](int, double, CycleTamper& t) { t.bus_off = true; });
  EXPECT_NE(loop.last().faults_latched & modes::kFaultBusOff, 0u);
  loop.cycle(send(can::GroundCommandCode::kResetFaults));
  EXPECT_EQ(loop.last().faults_latched, 0u);
}

// Re-encodes frame f (message M) with `edit` applied to its content, keeping its E2E
// counter: what a faulty sensor, a replaying node or a corrupting gateway puts on the bus.
template <class M, class Edit>
void rewrite(can::CanFrame& f, Edit edit) {
  M m;
  ASSERT_TRUE(can::decode(f, m).ok());
  edit(m);
  can::E2eP01ProtectState tx{};
  tx.counter = can::e2e_p01_read_counter(can::def_of<M>().e2e, f.data.data());
  ASSERT_TRUE(can::encode_protected(m, tx, f).ok());
}

template <class M, class Edit>
void rewrite_all(std::vector<can::CanFrame>& frames, Edit edit) {
  for (can::CanFrame& f : frames)
    if (f.id == can::def_of<M>().id) rewrite<M>(f, edit);
}

// Puts the content of `old` (message M) into frame f with f's E2E counter: a frozen or
// replayed sample in an otherwise well-formed frame.
template <class M>
void replace_content(can::CanFrame& f, const can::CanFrame& old) {
  M m;
  ASSERT_TRUE(can::decode(old, m).ok());
  can::E2eP01ProtectState tx{};
  tx.counter = can::e2e_p01_read_counter(can::def_of<M>().e2e, f.data.data());
  ASSERT_TRUE(can::encode_protected(m, tx, f).ok());
}

// TSK-22 (B1): a load-cell step of +100 t for 4.9 s is rejected by the consistency test while
// it lasts (safe mode), and afterwards the estimate is where a loop that never saw it has
// it: the stored fraction and the feed-forward, the loop active again within 10 cycles.
TEST(TaskFaults, RejectedLoadCellsLeaveTheEstimateAlone) {
  ClosedLoop clean = active_loop();
  ClosedLoop loop = active_loop();
  const Outcome r = inject(loop, 49, [](int, double, CycleTamper& t) {
    rewrite_all<can::DrillTelemetry>(t.frames, [](can::DrillTelemetry& m) { m.stored_mass_kg += 1.0e5; });
  });
  EXPECT_NE(r.bits & modes::kFaultEstimateInconsistent, 0u);
  EXPECT_EQ(r.safe_at, 1);
  EXPECT_GE(r.recovered_after, 1);
  EXPECT_LE(r.recovered_after, 10);
  clean.run_until(loop.t_s());
  const task::Telemetry& a = clean.last().telemetry;
  const task::Telemetry& b = loop.last().telemetry;
  EXPECT_NEAR(b.stored_fraction, a.stored_fraction, 0.01);
  EXPECT_LT((b.torque_ff_Nm - a.torque_ff_Nm).norm(), 0.05 * a.torque_ff_Nm.norm());
  loop.run_until(loop.t_s() + 60.0);
  EXPECT_EQ(loop.last().mode, Mode::kActive);
  EXPECT_LT(loop.rel_error_now(), 1e-3);
}

// TSK-23 (B3): one stall of 1145 missed releases (too long to propagate the reference over)
// does not leave the reference invalid: the loop is active within 10 cycles and tracks.
TEST(TaskFaults, LongStallRestartsTheReference) {
  ClosedLoop loop = active_loop();
  const Outcome r = inject(loop, 1, [](int, double, CycleTamper& t) { t.missed = 1145; });
  EXPECT_NE(r.bits & modes::kFaultOverrun, 0u);
  EXPECT_GE(r.recovered_after, 1);
  EXPECT_LE(r.recovered_after, 10);
  EXPECT_TRUE(loop.fsw().reference.valid);
  loop.run_until(loop.t_s() + 60.0);
  EXPECT_EQ(loop.last().mode, Mode::kActive);
  EXPECT_LT(loop.rel_error_now(), 1e-3);
}

// TSK-24 (B4): a gyro pegged at its range (limits.rate_max_radps) is a saturated gyro, not a
// rate: range bit at once, SAFE once the last valid sample is too old, recovery within 10.
TEST(TaskFaults, GyroAtItsRangeIsInvalid) {
  const double range = reference_fsw_config().limits.rate_max_radps;
  expect_detected_then_safe_when_old(
      [range](int, double, CycleTamper& t) {
        rewrite_all<can::RateTelemetry>(t.frames, [range](can::RateTelemetry& m) { m.rate_radps.y() = range; });
      },
      modes::kFaultRateRange, can::kIdRateTelemetry);
}

// TSK-25 (B5): freshness from the sample numbers. A gyro whose sample number stops (frozen:
// its frames keep coming with fresh E2E counters) is stale, and so is a frozen drill sensor.
TEST(TaskFaults, FrozenSensorIsStale) {
  for (const std::uint32_t id : {can::kIdRateTelemetry, can::kIdDrillTelemetry}) {
    auto make_hook = [id]() -> Hook {
      auto frozen = std::make_shared<std::optional<can::CanFrame>>();
      return [id, frozen](int, double, CycleTamper& t) {
        for (can::CanFrame& f : t.frames) {
          if (f.id != id) continue;
          if (!frozen->has_value()) *frozen = f;
          if (id == can::kIdRateTelemetry) {
            replace_content<can::RateTelemetry>(f, **frozen);
          } else {
            replace_content<can::DrillTelemetry>(f, **frozen);
          }
        }
      };
    };
    expect_detected_then_safe_when_old(
        make_hook,
        id == can::kIdRateTelemetry ? modes::kFaultRateStale : modes::kFaultDrillStale, id);
  }
}

// TSK-25 (B5): a replayed old frame (content of 50 s ago, E2E counter aligned) is not used:
// sequence bit, and the cycle's rate is not the replayed one.
TEST(TaskFaults, ReplayedSampleIsNotUsed) {
  ClosedLoop loop(LoopOptions{}, reference_fsw_config(), hinf::generated::kReference);
  can::CanFrame old_rate{};
  loop.run_until(10.0, [&](int, double, CycleTamper& t) {
    for (const can::CanFrame& f : t.frames)
      if (f.id == can::kIdRateTelemetry) old_rate = f;
  });
  loop.run_until(kFaultTime);
  ASSERT_EQ(loop.last().mode, Mode::kActive);
  const Outcome r = inject(loop, 1, [&](int, double, CycleTamper& t) {
    for (can::CanFrame& f : t.frames)
      if (f.id == can::kIdRateTelemetry) replace_content<can::RateTelemetry>(f, old_rate);
  });
  EXPECT_NE(r.bits & modes::kFaultRateSequence, 0u);
  EXPECT_EQ(r.safe_at, 0);
  EXPECT_LE(r.recovered_after, 1);
}

// TSK-26 (B6): wrong-length frames on a consumed identifier raise the E2E bit like a bad CRC
// but leave the E2E state alone: three per cycle for 10 cycles, beside the good frames, keep
// the loop active.
TEST(TaskFaults, WrongLengthFramesDoNotDesynchronise) {
  ClosedLoop loop = active_loop();
  const Outcome r = inject(loop, 10, [](int, double, CycleTamper& t) {
    can::CanFrame bad = t.frames.front();
    bad.id = can::kIdRateTelemetry;
    bad.len = 12;
    for (int i = 0; i < 3; ++i) t.frames.push_back(bad);
  });
  EXPECT_NE(r.bits & modes::kFaultRateE2e, 0u);
  EXPECT_EQ(r.safe_at, 0);
  EXPECT_EQ(loop.last().mode, Mode::kActive);
}

// TSK-25, MOD-24: a drill sensor at 1 Hz (the ICD's slowest; it repeats its sample number in
// the frames between), with the default configuration: repeated samples are not new data, so
// the command is smooth — rms cycle-to-cycle change <= 10 N m —, the loop stays active, and
// the stale bit, judged beyond the sensor's own 9-cycle gap, stays clear.
TEST(TaskFaults, SlowDrillSensorRepeatsAreNotNewData) {
  ClosedLoop loop(LoopOptions{}, reference_fsw_config(), hinf::generated::kReference);
  // The harness's drill sensor runs at the cycle rate: every 10th of its samples, numbered
  // on (a 1 Hz sensor counts its own samples), is repeated in the frames between.
  can::DrillTelemetry held{};
  std::uint32_t number = 0;
  auto one_hz = [&](int k, double, CycleTamper& t) {
    for (can::CanFrame& f : t.frames) {
      if (f.id != can::kIdDrillTelemetry) continue;
      rewrite<can::DrillTelemetry>(f, [&](can::DrillTelemetry& m) {
        if (k % 10 == 0) {
          held = m;
          held.sample = ++number;
        }
        m = held;
      });
    }
  };
  loop.run_until(60.0, one_hz);
  ASSERT_EQ(loop.last().mode, Mode::kActive);
  double sum2 = 0.0;
  int n = 0;
  Vec3 prev = loop.last().torque_Nm;
  while (loop.t_s() < 300.0) {
    loop.cycle(one_hz);
    ASSERT_EQ(loop.last().mode, Mode::kActive) << loop.t_s();
    EXPECT_EQ(loop.last().faults_active & modes::kFaultDrillStale, 0u) << loop.t_s();
    sum2 += (loop.last().torque_Nm - prev).squaredNorm();
    prev = loop.last().torque_Nm;
    ++n;
  }
  std::printf("1 Hz drill sensor: rms cycle-to-cycle command change %.3f N m\n", std::sqrt(sum2 / n));
  EXPECT_LE(std::sqrt(sum2 / n), 10.0);
}

// TSK-27 (B2): the flight software restarted mid-extraction (down 2 s) rebuilds the
// extraction from the drill telemetry's absolute values and is active again within 10 cycles
// of good data, without an inconsistency; the loop then tracks.
TEST(TaskFaults, WarmRestartKeepsTheExtraction) {
  ClosedLoop loop = active_loop();
  loop.run_until(600.0);
  ASSERT_EQ(loop.last().mode, Mode::kActive);
  const double mass_before = loop.last().telemetry.mass_kg;
  loop.restart(20);
  int active_after = 0;
  std::uint32_t bits = 0;
  for (int i = 1; i <= 30 && active_after == 0; ++i) {
    loop.cycle();
    bits |= loop.last().faults_active;
    if (loop.last().mode == Mode::kActive) active_after = i;
  }
  EXPECT_GE(active_after, 1);
  EXPECT_LE(active_after, 10);
  EXPECT_EQ(bits & modes::kFaultEstimateInconsistent, 0u);
  EXPECT_NEAR(loop.last().telemetry.mass_kg, mass_before, 1e-3 * mass_before);
  loop.run_until(900.0);
  EXPECT_EQ(loop.last().mode, Mode::kActive);
  EXPECT_LT(loop.rel_error_now(), 2e-3);
}

// TSK-28, MOD-31: actuator faults in the closed loop. A thruster axis at 10 % of its gain is
// isolated and reconfigured (the loop stays ACTIVE, the axis's gain estimated within the
// allowance), all at 0.1 % take the task to SAFE; both stand (bit 14, STAT_ActuatorAxes) until
// the ground resets the faults; the nominal extraction never raises bit 14.
TEST(TaskFaults, DegradedThrusterIsDetected) {
  {
    ClosedLoop loop(LoopOptions{}, reference_fsw_config(), hinf::generated::kReference);
    loop.run_until(1210.0);
    EXPECT_EQ(loop.last().faults_latched & modes::kFaultActuator, 0u);
    std::printf("nominal: %u actuator residuals judged, none alarmed\n", loop.fsw().actuator.residuals);
    EXPECT_GT(loop.fsw().actuator.residuals, 10000u);
  }
  int axis = 0;
  const Vec3 one_axis_weak = [&axis] {
    ClosedLoop probe = active_loop();
    probe.last().telemetry.torque_ff_Nm.cwiseAbs().maxCoeff(&axis);
    Vec3 g = Vec3::Ones();
    g(axis) = 0.1;
    return g;
  }();
  for (const Vec3& gain : {one_axis_weak, Vec3(Vec3::Constant(0.001))}) {
    ClosedLoop loop = active_loop();
    loop.set_thruster_gain(gain);
    int detected_after = 0;
    for (int i = 1; i <= 1000 && detected_after == 0; ++i) {
      loop.cycle();
      if ((loop.last().faults_active & modes::kFaultActuator) != 0u) detected_after = i;
    }
    std::printf("thruster gain %.3f %.3f %.3f: actuator fault after %d cycles, gains %.3f %.3f %.3f\n",
                gain.x(), gain.y(), gain.z(), detected_after, loop.fsw().actuator.gain.x(),
                loop.fsw().actuator.gain.y(), loop.fsw().actuator.gain.z());
    ASSERT_GE(detected_after, 1) << gain.transpose();
    loop.run_until(loop.t_s() + 30.0);
    EXPECT_NE(loop.last().faults_active & modes::kFaultActuator, 0u);  // stands until reset
    if (gain.minCoeff() > 0.05) {
      EXPECT_EQ(loop.fsw().actuator.action, modes::ActuatorAction::kReconfigured);
      EXPECT_EQ(loop.fsw().actuator.isolated_axes, 1u << axis);
      EXPECT_NEAR(loop.fsw().actuator.gain(axis), 0.1, 0.4 * 0.1);
      EXPECT_EQ(loop.last().mode, Mode::kActive);
    } else {
      EXPECT_EQ(loop.fsw().actuator.action, modes::ActuatorAction::kSafe);
      EXPECT_EQ(loop.last().mode, Mode::kSafe);
    }
    GroundSender send;
    loop.cycle(send(can::GroundCommandCode::kNone));
    loop.cycle(send(can::GroundCommandCode::kResetFaults));
    EXPECT_EQ(loop.last().faults_latched & modes::kFaultActuator, 0u);
    EXPECT_EQ(loop.fsw().actuator.isolated_axes, 0u);
  }
}

// TSK-19: the step is deterministic: two loops fed the same inputs produce bit-identical
// commands and telemetry for every cycle, and re-running a cycle from a copy of the state
// reproduces it.
TEST(TaskDeterminism, BitIdenticalForIdenticalInputs) {
  ClosedLoop a(LoopOptions{}, reference_fsw_config(), hinf::generated::kReference);
  ClosedLoop b(LoopOptions{}, reference_fsw_config(), hinf::generated::kReference);
  for (int k = 0; k < 1500; ++k) {
    a.cycle();
    b.cycle();
    ASSERT_EQ(std::memcmp(a.last().torque_Nm.data(), b.last().torque_Nm.data(), sizeof(Vec3)), 0) << k;
    ASSERT_EQ(std::memcmp(a.last().telemetry.inertia_G_kgm2.data(),
                          b.last().telemetry.inertia_G_kgm2.data(), sizeof(Mat3)), 0) << k;
  }
  EXPECT_EQ(a.last().mode, Mode::kActive);
  auto copy = std::make_unique<task::State>(a.fsw());
  task::Inputs in;
  in.cycle = 99999;
  const task::Outputs o1 = task::step(a.fsw(), in);
  const task::Outputs o2 = task::step(*copy, in);
  EXPECT_EQ(std::memcmp(o1.torque_Nm.data(), o2.torque_Nm.data(), sizeof(Vec3)), 0);
  EXPECT_EQ(o1.faults_active, o2.faults_active);
}

// TSK-21: task::cycle is its parts in order. Inputs recorded over engagement, missed
// cycles, a disarm / re-engagement and a safe-mode spell are replayed into two fresh states:
// one through task::cycle, one through receive + step + transmit_command +
// transmit_telemetry (spinhold-fsw's order, each frame sent as it is made). Commands,
// telemetry and frames agree bit for bit in every cycle.
TEST(TaskDeterminism, CycleEqualsItsPartsInOrder) {
  ClosedLoop loop(LoopOptions{}, reference_fsw_config(), hinf::generated::kReference);
  loop.record(true);
  GroundSender ground;
  loop.run_until(40.0, [](int k, double, CycleTamper& t) {
    if (k % 97 == 0) t.missed = 1 + static_cast<std::uint32_t>(k % 2);  // now and then late
  });
  ASSERT_EQ(loop.last().mode, Mode::kActive);
  loop.cycle(ground(can::GroundCommandCode::kNone));
  loop.cycle(ground(can::GroundCommandCode::kDisarm));
  ASSERT_EQ(loop.last().mode, Mode::kStandby);
  loop.run_until(loop.t_s() + 12.0);
  ASSERT_EQ(loop.last().mode, Mode::kActive);
  for (int i = 0; i < 4; ++i) loop.cycle([](int, double, CycleTamper& t) { drop(t.frames, can::kIdRateTelemetry); });
  loop.run_until(loop.t_s() + 5.0);
  ASSERT_EQ(loop.last().mode, Mode::kActive);

  const task::FswConfig cfg = reference_fsw_config();
  auto whole = std::make_unique<task::State>();
  auto parts = std::make_unique<task::State>();
  ASSERT_EQ(task::init(*whole, cfg, hinf::generated::kReference).status, task::InitStatus::kOk);
  ASSERT_EQ(task::init(*parts, cfg, hinf::generated::kReference).status, task::InitStatus::kOk);
  int engaged_cycles = 0;
  const auto& rec = loop.recorded();
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const auto& r = rec[k];
    const int n = static_cast<int>(r.frames.size());
    const auto cyc = static_cast<std::uint32_t>(k);
    std::array<can::CanFrame, task::kTxFrames> tx_a{}, tx_b{};
    int na = 0;
    const task::Outputs a = task::cycle(*whole, r.frames.data(), n, cyc, r.missed, r.bus_off, tx_a, na);
    const task::Inputs in = task::receive(*parts, r.frames.data(), n, cyc, r.missed, r.bus_off);
    const task::Outputs b = task::step(*parts, in);
    int nb = task::transmit_command(*parts, b, tx_b.data());
    nb += task::transmit_telemetry(*parts, b, tx_b.data() + nb);
    ASSERT_EQ(std::memcmp(a.torque_Nm.data(), b.torque_Nm.data(), sizeof(Vec3)), 0) << k;
    ASSERT_EQ(std::memcmp(a.telemetry.rate_ref_radps.data(), b.telemetry.rate_ref_radps.data(), sizeof(Vec3)), 0) << k;
    ASSERT_EQ(std::memcmp(a.telemetry.torque_ff_Nm.data(), b.telemetry.torque_ff_Nm.data(), sizeof(Vec3)), 0) << k;
    ASSERT_EQ(a.mode, b.mode) << k;
    ASSERT_EQ(a.faults_active, b.faults_active) << k;
    ASSERT_EQ(na, nb) << k;
    for (int i = 0; i < na; ++i) {
      const auto& fa = tx_a[static_cast<std::size_t>(i)];
      const auto& fb = tx_b[static_cast<std::size_t>(i)];
      ASSERT_EQ(fa.id, fb.id) << k;
      ASSERT_EQ(fa.len, fb.len) << k;
      ASSERT_EQ(std::memcmp(fa.data.data(), fb.data.data(), fa.len), 0) << k << " frame " << i;
    }
    if (a.mode != Mode::kStandby) ++engaged_cycles;
  }
  EXPECT_GT(engaged_cycles, 300);
}

}  // namespace
}  // namespace spinhold::testing
