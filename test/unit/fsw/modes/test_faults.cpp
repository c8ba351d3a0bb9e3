// Tests for fsw/modes fault manager (requirements FLT-xx in docs/sdd/modes.md).
#include <gtest/gtest.h>

#include <limits>

#include "fsw/modes/faults.hpp"

namespace spinhold::modes {
namespace {

Observations good() {
  Observations o;
  o.rate_valid = true;
  o.drill_valid = true;
  return o;
}

// FLT-01: missing rate samples raise the stale bit after rate_stale_cycles beyond the
// sensor's own gap, not before; it is a detection, not a reason for SAFE.
TEST(Faults, RateStaleAfterConfiguredCycles) {
  for (const int gap : {0, 1, 9}) {
    FaultState s;
    FaultConfig c;
    c.rate_stale_cycles = 2;
    Observations o = good();
    o.elapsed_s = 0.1;
    o.rate_valid = false;
    o.rate_gap_cycles = gap;
    for (int i = 1; i < gap + 2; ++i) EXPECT_EQ(update(s, c, o) & kFaultRateStale, 0u) << gap;
    EXPECT_NE(update(s, c, o) & kFaultRateStale, 0u) << gap;
    EXPECT_EQ(s.active & kUntrustworthyMask, 0u) << gap;
  }
  FaultState s;
  FaultConfig c;
  Observations o = good();
  o.rate_valid = false;
  update(s, c, o);
  EXPECT_NE(update(s, c, o) & kFaultRateStale, 0u);
  EXPECT_EQ(update(s, c, good()) & kFaultRateStale, 0u);  // one good sample clears it
  EXPECT_NE(s.latched & kFaultRateStale, 0u);             // but it stays latched
  reset_latched(s);
  EXPECT_EQ(s.latched, 0u);
}

// FLT-02: each observation maps to its bit; only the untrustworthy ones are in the mask.
TEST(Faults, EachObservationRaisesItsBit) {
  struct Case { void (*set)(Observations&); std::uint32_t bit; bool untrustworthy; };
  const Case cases[] = {
      {[](Observations& o) { o.rate_e2e_error = true; }, kFaultRateE2e, false},
      {[](Observations& o) { o.drill_e2e_error = true; }, kFaultDrillE2e, false},
      {[](Observations& o) { o.rate_range_error = true; }, kFaultRateRange, false},
      {[](Observations& o) { o.drill_range_error = true; }, kFaultDrillRange, false},
      {[](Observations& o) { o.estimate_inconsistent = true; }, kFaultEstimateInconsistent, true},
      {[](Observations& o) { o.bus_off = true; }, kFaultBusOff, true},
      {[](Observations& o) { o.overrun = true; }, kFaultOverrun, false},
      {[](Observations& o) { o.command_invalid = true; }, kFaultCommandInvalid, true},
      {[](Observations& o) { o.ground_e2e_error = true; }, kFaultGroundE2e, false},
      {[](Observations& o) { o.rate_sequence_error = true; }, kFaultRateSequence, false},
      {[](Observations& o) { o.drill_sequence_error = true; }, kFaultDrillSequence, false},
      {[](Observations& o) { o.actuator_fault = true; }, kFaultActuator, false},
  };
  for (const Case& k : cases) {
    FaultState s;
    Observations o = good();
    k.set(o);
    EXPECT_EQ(update(s, FaultConfig{}, o), k.bit);
    EXPECT_EQ((k.bit & kUntrustworthyMask) != 0u, k.untrustworthy);
  }
}

// FLT-03: overruns become untrustworthy only when they persist.
TEST(Faults, PersistentOverrun) {
  FaultState s;
  FaultConfig c;
  c.overrun_cycles_to_safe = 3;
  Observations o = good();
  o.overrun = true;
  EXPECT_EQ(update(s, c, o) & kFaultOverrunPersistent, 0u);
  EXPECT_EQ(update(s, c, o) & kFaultOverrunPersistent, 0u);
  EXPECT_NE(update(s, c, o) & kFaultOverrunPersistent, 0u);
  EXPECT_EQ(update(s, c, good()), 0u);
}

// FLT-04: counters saturate instead of wrapping.
TEST(Faults, CountersSaturate) {
  FaultState s;
  Observations o = good();
  o.rate_valid = false;
  for (int i = 0; i < 70000; ++i) update(s, FaultConfig{}, o);
  EXPECT_EQ(s.rate_missing, 0xFFFFu);
  EXPECT_NE(s.active & kFaultRateStale, 0u);
}

// FLT-06: the newest valid sample of a sensor older than its max age (seconds, missed
// releases included) raises kFaultSensorDataOld, untrustworthy; a valid sample clears it.
TEST(Faults, DataTooOldIsUntrustworthy) {
  for (const bool rate : {true, false}) {
    FaultState s;
    FaultConfig c;
    c.rate_max_age_s = 1.0;
    c.drill_max_age_s = 2.0;
    const double max_age = rate ? c.rate_max_age_s : c.drill_max_age_s;
    Observations o = good();
    (rate ? o.rate_valid : o.drill_valid) = false;
    o.elapsed_s = 0.25;
    for (int i = 1; 0.25 * i <= max_age; ++i) EXPECT_EQ(update(s, c, o) & kFaultSensorDataOld, 0u) << i;
    EXPECT_NE(update(s, c, o) & kFaultSensorDataOld, 0u);
    EXPECT_NE(s.active & kUntrustworthyMask, 0u);
    Observations g = good();
    g.elapsed_s = 0.25;
    EXPECT_EQ(update(s, c, g), 0u);
    o.elapsed_s = 0.1 + max_age;  // one stall longer than the max age
    EXPECT_NE(update(s, c, o) & kFaultSensorDataOld, 0u);
  }
}

TEST(Faults, ConfigValidation) {
  EXPECT_TRUE(valid(FaultConfig{}));
  FaultConfig c;
  c.rate_stale_cycles = 0;
  EXPECT_FALSE(valid(c));
  for (const double age : {0.0, -1.0, 60.5, std::numeric_limits<double>::quiet_NaN()}) {
    FaultConfig a;
    a.rate_max_age_s = age;
    EXPECT_FALSE(valid(a)) << age;
    FaultConfig b;
    b.drill_max_age_s = age;
    EXPECT_FALSE(valid(b)) << age;
  }
}

}  // namespace
}  // namespace spinhold::modes
