// Flight task against the in-process truth loop: one test per fault class, ground commands,
// determinism (requirements TSK-xx in docs/sdd/task.md, faults in docs/fsw.md).
#include <gtest/gtest.h>

#include <cstring>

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

// TSK-10: rate data stale -> safe by the 2nd cycle (<= 3), zero torque; back to active
// within 10 good cycles.
TEST(TaskFaults, RateStale) {
  ClosedLoop loop = active_loop();
  const Outcome r = inject(loop, 10, [](int, double, CycleTamper& t) {
    drop(t.frames, can::kIdRateTelemetry);
  });
  EXPECT_NE(r.bits & modes::kFaultRateStale, 0u);
  EXPECT_GE(r.safe_at, 1);
  EXPECT_LE(r.safe_at, 3);
  EXPECT_GE(r.recovered_after, 1);
  EXPECT_LE(r.recovered_after, 10);
}

// TSK-11: drill data stale -> safe within 3 cycles, recovery within 10.
TEST(TaskFaults, DrillStale) {
  ClosedLoop loop = active_loop();
  const Outcome r = inject(loop, 10, [](int, double, CycleTamper& t) {
    drop(t.frames, can::kIdDrillTelemetry);
  });
  EXPECT_NE(r.bits & modes::kFaultDrillStale, 0u);
  EXPECT_GE(r.safe_at, 1);
  EXPECT_LE(r.safe_at, 3);
  EXPECT_LE(r.recovered_after, 10);
  EXPECT_GE(r.recovered_after, 1);
}

// TSK-12: E2E failure (corrupted payload, CRC no longer matches): one bad frame raises the
// bit and keeps the loop active with a held, limited command; persistent ones give safe mode
// within 3 cycles.
TEST(TaskFaults, E2eFailure) {
  ClosedLoop loop = active_loop();
  auto corrupt = [](int, double, CycleTamper& t) {
    for (can::CanFrame& f : t.frames)
      if (f.id == can::kIdRateTelemetry) f.data[10] ^= 0x40;
  };
  const Outcome once = inject(loop, 1, corrupt);
  EXPECT_NE(once.bits & modes::kFaultRateE2e, 0u);
  EXPECT_EQ(once.safe_at, 0);
  const Outcome many = inject(loop, 10, corrupt);
  EXPECT_GE(many.safe_at, 1);
  EXPECT_LE(many.safe_at, 3);
  EXPECT_GE(many.recovered_after, 1);
  EXPECT_LE(many.recovered_after, 10);
}

// TSK-13: values out of range (a 0.5 rad/s rate: inside the frame's range, beyond the
// configured limit; a core bottom 5 m above the mouth) -> range bit, then safe within 3.
TEST(TaskFaults, OutOfRange) {
  for (const std::uint32_t id : {can::kIdRateTelemetry, can::kIdDrillTelemetry}) {
    ClosedLoop loop = active_loop();
    can::E2eP01ProtectState rate_tx{}, drill_tx{};
    const Outcome r = inject(loop, 10, [&](int, double, CycleTamper& t) {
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
    });
    EXPECT_NE(r.bits & (id == can::kIdRateTelemetry ? modes::kFaultRateRange : modes::kFaultDrillRange), 0u);
    EXPECT_GE(r.safe_at, 1);
    EXPECT_LE(r.safe_at, 3);
    EXPECT_GE(r.recovered_after, 1);
    EXPECT_LE(r.recovered_after, 10);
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
