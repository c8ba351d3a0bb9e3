// Simulator events (docs/sdd/sim.md SIM-18, docs/scenario.md "Events") and the fault matrix's
// acceptance (docs/sdd/campaign.md CMP-18..CMP-20): the [[event]] parser and its errors, what
// each event does to the frames and torques, and the verdict of a case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "fsw/can/dictionary.hpp"
#include "sim/campaign/acceptance.hpp"
#include "sim/campaign/spec.hpp"
#include "sim/scenario/error.hpp"
#include "sim/scenario/scenario.hpp"
#include "sim/simulator/simulator.hpp"
#include "sim/simulator/thrusters.hpp"

using namespace spinhold;
namespace sim = spinhold::simulator;

namespace {

const std::string kReference = SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml";

std::string reference_text() {
  std::ifstream f(kReference);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

scenario::Scenario with_events(const std::string& events) {
  return scenario::parse_scenario(reference_text() + "\n" + events, kReference);
}

std::string error_of(const std::string& events) {
  try {
    (void)with_events(events);
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

// The reference file's line count: the events start after it.
int reference_lines() {
  const std::string t = reference_text();
  return static_cast<int>(std::count(t.begin(), t.end(), '\n')) + 1;
}

TEST(Events, ParsedWithTheirDefaults) {  // SIM-18
  const auto s = with_events(R"(
[[event]]
kind = "gyro_saturated"
start_s = 10.0
[[event]]
kind = "thruster_degraded"
axis = 2
value = 0.1
start_s = 1.0
end_s = 2.0
[[event]]
kind = "thruster_stuck"
start_s = 3.0
)");
  const auto& e = s.sim.params.events;
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].kind, sim::EventKind::kGyroSaturated);
  EXPECT_EQ(e[0].value, 0.01);  // the gyro's range in reference.toml
  EXPECT_EQ(e[0].end_s, 1e300);  // to the end
  EXPECT_EQ(e[1].axis, 2);
  EXPECT_EQ(e[1].value, 0.1);
  EXPECT_EQ(e[1].end_s, 2.0);
  EXPECT_EQ(e[2].axis, -1);  // every axis
  EXPECT_TRUE(sim::EventSchedule({}).empty());
}

TEST(Events, BadEventsReportFileLineAndKey) {  // SIM-18
  const int first = reference_lines() + 1;  // the "\n" before the events
  const std::string line = ":" + std::to_string(first + 2) + ":";
  std::string m = error_of("\n[[event]]\nkind = \"gyro_melted\"\nstart_s = 1.0\n");
  EXPECT_NE(m.find(line), std::string::npos) << m;
  EXPECT_NE(m.find("event[0].kind"), std::string::npos) << m;
  EXPECT_NE(m.find("gyro_frozen"), std::string::npos) << m;  // lists the kinds
  m = error_of("\n[[event]]\nkind = \"gyro_frozen\"\nstart_s = 5.0\nend_s = 5.0\n");
  EXPECT_NE(m.find("event[0].end_s"), std::string::npos) << m;
  EXPECT_NE(m.find("must end after it starts"), std::string::npos) << m;
  m = error_of("\n[[event]]\nkind = \"gyro_frozen\"\n");
  EXPECT_NE(m.find("start_s"), std::string::npos) << m;
  m = error_of("\n[[event]]\nkind = \"thruster_stuck\"\naxis = 3\nstart_s = 1.0\n");
  EXPECT_NE(m.find("event[0].axis"), std::string::npos) << m;
  m = error_of("\n[[event]]\nkind = \"thruster_degraded\"\nvalue = 1.5\nstart_s = 1.0\n");
  EXPECT_NE(m.find("event[0].value"), std::string::npos) << m;
  m = error_of("\n[[event]]\nkind = \"load_cell_step\"\nstart_s = 1.0\n");
  EXPECT_NE(m.find("event[0]"), std::string::npos) << m;
  EXPECT_NE(m.find("value"), std::string::npos) << m;
  // A key of another kind is unknown here.
  m = error_of("\n[[event]]\nkind = \"gyro_frozen\"\naxis = 1\nstart_s = 1.0\n");
  EXPECT_NE(m.find("event[0].axis"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
}

// Records the sensor frames; answers nothing (as an in-process task that sends no frame).
class Recorder final : public sim::FswLink {
 public:
  bool send(const can::CanFrame& f) override {
    if (f.id == can::kIdRateTelemetry) {
      can::RateTelemetry m;
      EXPECT_TRUE(can::receive(&f, rate_st, m).codec.ok());
      rates.push_back(m);
    } else if (f.id == can::kIdDrillTelemetry) {
      can::DrillTelemetry m;
      EXPECT_TRUE(can::receive(&f, drill_st, m).codec.ok());
      drills.push_back(m);
    }
    return true;
  }
  bool receive(can::CanFrame&, std::int64_t) override { return false; }
  std::uint64_t rx_dropped() const override { return 0; }
  bool answers_within_send() const override { return true; }
  can::E2eP01CheckState rate_st{}, drill_st{};
  std::vector<can::RateTelemetry> rates;
  std::vector<can::DrillTelemetry> drills;
};

// 20 s of the reference (after its 15 s of standby), 10 Hz sensors and FSW: frame j of a
// sensor is the one of cycle j, scenario time j * 0.1 - 15.
Recorder record(const std::string& events) {
  const auto s = with_events(events);
  Recorder rec;
  sim::RunOptions opt;
  opt.duration_s = 5.0;
  (void)sim::run_closed_loop(s, s.sim.params, rec, opt, {});
  return rec;
}
double t_of(std::size_t j) { return static_cast<double>(j) * 0.1 - 15.0; }

TEST(Events, FrozenGyroAndStuckDrillRepeatTheirSampleNumber) {  // SIM-18
  const Recorder base = record("");
  const Recorder ev = record(R"(
[[event]]
kind = "gyro_frozen"
start_s = 1.0
end_s = 2.0
[[event]]
kind = "drill_stuck"
start_s = 1.0
end_s = 2.0
)");
  ASSERT_EQ(base.rates.size(), ev.rates.size());
  ASSERT_EQ(base.drills.size(), ev.drills.size());
  int frozen = 0;
  for (std::size_t j = 1; j < ev.rates.size(); ++j) {
    const bool in = t_of(j) >= 1.0 - 1e-9 && t_of(j) < 2.0 - 1e-9;
    if (in) {
      ++frozen;
      EXPECT_EQ(ev.rates[j].sample, ev.rates[j - 1].sample) << j;
      EXPECT_EQ(ev.rates[j].rate_radps, ev.rates[j - 1].rate_radps) << j;
      EXPECT_EQ(ev.drills[j].sample, ev.drills[j - 1].sample) << j;
    } else {
      EXPECT_EQ(ev.rates[j].sample, ev.rates[j - 1].sample + 1) << j;
      EXPECT_EQ(ev.drills[j].sample, ev.drills[j - 1].sample + 1) << j;
    }
  }
  EXPECT_EQ(frozen, 10);
  // The gyro kept measuring: after the window its readings are the run's without the event.
  EXPECT_EQ(ev.rates.back().rate_radps, base.rates.back().rate_radps);
}

TEST(Events, SaturatedGyroReadsFullScaleAndLoadCellStepAddsItsMass) {  // SIM-18
  const Recorder base = record("");
  const Recorder ev = record(R"(
[[event]]
kind = "gyro_saturated"
start_s = 1.0
end_s = 2.0
[[event]]
kind = "load_cell_step"
value = 1e5
start_s = 1.0
end_s = 2.0
)");
  for (std::size_t j = 0; j < ev.rates.size(); ++j) {
    const bool in = t_of(j) >= 1.0 - 1e-9 && t_of(j) < 2.0 - 1e-9;
    for (int i = 0; i < 3; ++i) {
      const double want = in ? std::copysign(0.01, base.rates[j].rate_radps[i])
                             : base.rates[j].rate_radps[i];
      EXPECT_EQ(ev.rates[j].rate_radps[i], want) << j;
    }
    // The frame carries the reading at its resolution (0.01 kg).
    EXPECT_NEAR(ev.drills[j].stored_mass_kg - base.drills[j].stored_mass_kg, in ? 1e5 : 0.0, 0.011)
        << j;
  }
}

TEST(Events, ThrusterDegradedScalesAndStuckHoldsTheAxisOutput) {  // SIM-18
  sim::ThrusterParams p;
  p.latency_cycles = 0;
  p.limit_Nm = Vec3::Constant(10.0);
  sim::Thrusters t(p);
  (void)t.step(Vec3(1.0, 2.0, 3.0));
  sim::ThrusterEffects fx;
  fx.gain = Vec3(0.1, 1.0, 0.0);
  EXPECT_EQ(t.step(Vec3(4.0, 5.0, 6.0), fx), Vec3(0.4, 5.0, 0.0));
  fx = {};
  fx.stuck_axes = 0b001;  // x holds what it gave last cycle, 0.4
  EXPECT_EQ(t.step(Vec3(7.0, 20.0, 9.0), fx), Vec3(0.4, 10.0, 9.0));
  EXPECT_TRUE(t.saturated());  // the command's y was limited
  EXPECT_EQ(t.step(Vec3(-1.0, 0.0, 0.0), fx), Vec3(0.4, 0.0, 0.0));
  EXPECT_EQ(t.step(Vec3(-1.0, 0.0, 0.0)), Vec3(-1.0, 0.0, 0.0));  // released
  // Misaligned: x's torque turns by 0.1 rad towards y, z's towards x.
  const auto s = with_events(
      "\n[[event]]\nkind = \"thruster_misaligned\"\naxis = 0\nvalue = 0.1\nstart_s = 1.0\n");
  ASSERT_EQ(s.sim.params.events.size(), 1u);
  const sim::ThrusterEffects m = sim::EventSchedule(s.sim.params.events).thrusters_at(1.0);
  EXPECT_EQ(m.tilt_rad, Vec3(0.1, 0.0, 0.0));
  fx = {};
  fx.tilt_rad = Vec3(0.1, 0.0, -0.2);
  const Vec3 out = t.step(Vec3(2.0, 3.0, 4.0), fx);
  EXPECT_NEAR(out.x(), 2.0 * std::cos(0.1) + 4.0 * std::sin(-0.2), 1e-12);
  EXPECT_NEAR(out.y(), 2.0 * std::sin(0.1) + 3.0, 1e-12);
  EXPECT_NEAR(out.z(), 4.0 * std::cos(-0.2), 1e-12);
  EXPECT_NE(error_of("\n[[event]]\nkind = \"thruster_misaligned\"\nvalue = 0.7\nstart_s = 1.0\n")
                .find("event[0].value"),
            std::string::npos);
}

TEST(Events, FswRestartNeedsTheTaskInProcess) {  // SIM-18
  const auto s = with_events("[[event]]\nkind = \"fsw_restart\"\nstart_s = 1.0\nend_s = 2.0\n");
  Recorder rec;  // a link that cannot restart the FSW (over CAN)
  sim::RunOptions opt;
  opt.duration_s = 5.0;
  EXPECT_THROW((void)sim::run_closed_loop(s, s.sim.params, rec, opt, {}), std::invalid_argument);
}

TEST(Events, FswRestartCheckpointOption) {  // CKP-30
  const auto ev = [](const std::string& extra) {
    return with_events("[[event]]\nkind = \"fsw_restart\"\nstart_s = 1.0\nend_s = 2.0\n" + extra)
        .sim.params.events.at(0)
        .checkpoint;
  };
  EXPECT_EQ(ev(""), sim::RestartCheckpoint::kKept);
  EXPECT_EQ(ev("checkpoint = \"none\"\n"), sim::RestartCheckpoint::kNone);
  EXPECT_EQ(ev("checkpoint = \"corrupted\"\n"), sim::RestartCheckpoint::kCorrupted);
  EXPECT_NE(error_of("[[event]]\nkind = \"fsw_restart\"\nstart_s = 1.0\ncheckpoint = \"lost\"\n")
                .find("checkpoint: must be one of \"kept\", \"none\", \"corrupted\""),
            std::string::npos);
  // Only a restart has a checkpoint.
  EXPECT_NE(error_of("[[event]]\nkind = \"gyro_frozen\"\nstart_s = 1.0\ncheckpoint = \"none\"\n"), "");
}

campaign::RunResult result(double detect, double peak, double recover) {
  campaign::RunResult r;
  r.ok = true;
  r.metrics[campaign::kCyclesToDetect] = detect;
  r.metrics[campaign::kPeakErrorRel] = peak;
  r.metrics[campaign::kCyclesToRecover] = recover;
  return r;
}

TEST(Acceptance, DetectOrTolerateThenRecoverWithTheInvariants) {  // CMP-18, CMP-20
  using campaign::Expect;
  const campaign::CaseCriteria either{}, detect{Expect::kDetect, true},
      tolerate{Expect::kTolerate, true}, latched{Expect::kEither, false};
  EXPECT_TRUE(campaign::judge(either, result(3, 1.0, 10)).pass);   // at both bounds
  EXPECT_TRUE(campaign::judge(either, result(-1, 5e-3, 0)).pass);
  EXPECT_FALSE(campaign::judge(either, result(4, 5.1e-3, 0)).pass);
  EXPECT_FALSE(campaign::judge(either, result(-1, std::nan(""), 0)).pass);
  EXPECT_FALSE(campaign::judge(detect, result(-1, 1e-4, 0)).pass);
  EXPECT_FALSE(campaign::judge(tolerate, result(0, 6e-3, 0)).pass);
  EXPECT_FALSE(campaign::judge(either, result(0, 1.0, 11)).pass);
  EXPECT_FALSE(campaign::judge(either, result(0, 1.0, -1)).pass);  // never back in ACTIVE
  EXPECT_TRUE(campaign::judge(either, result(0, 1.0, std::nan(""))).pass);  // no end in the run
  EXPECT_TRUE(campaign::judge(latched, result(0, 1.0, -1)).pass);  // recovery not judged
  auto bad = result(0, 1e-4, 0);
  bad.metrics[campaign::kOutsideActiveCmds] = 2;
  const auto v = campaign::judge(either, bad);
  EXPECT_FALSE(v.pass);
  EXPECT_NE(v.why.find("2 commands outside ACTIVE"), std::string::npos) << v.why;
  bad = result(0, 1e-4, 0);
  bad.ok = false;
  bad.error = "boom";
  EXPECT_NE(campaign::judge(either, bad).why.find("boom"), std::string::npos);
}

TEST(Acceptance, CasesStateExpectAndRecovers) {  // CMP-18
  const std::string head = "[campaign]\nkind = \"fault-matrix\"\nscenario = \"" + kReference +
                           "\"\nfsw_config = \"" SPINHOLD_SOURCE_DIR
                           "/sim/fsw-config/reference.cfg\"\n";
  const auto c = campaign::parse_campaign(
      head + "[[case]]\nname = \"a\"\n[[case]]\nname = \"b\"\nexpect = \"detect\"\n"
             "recovers = false\n",
      "x.toml");
  ASSERT_EQ(c.cases.size(), 2u);
  EXPECT_EQ(c.cases[0].expect, campaign::Expect::kEither);
  EXPECT_TRUE(c.cases[0].recovers);
  EXPECT_EQ(c.cases[1].expect, campaign::Expect::kDetect);
  EXPECT_FALSE(c.cases[1].recovers);
  auto error = [&head](const std::string& cases) {
    try {
      (void)campaign::parse_campaign(head + cases, "x.toml");
    } catch (const scenario::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string m = error("[[case]]\nname = \"a\"\nexpect = \"hope\"\n");
  EXPECT_NE(m.find("x.toml:7:"), std::string::npos) << m;
  EXPECT_NE(m.find("case[0].expect"), std::string::npos) << m;
  m = error("[[case]]\nname = \"a\"\n[[case]]\nname = \"b\"\nrecovers = 1\n");
  EXPECT_NE(m.find("x.toml:9:"), std::string::npos) << m;
  EXPECT_NE(m.find("case[1].recovers"), std::string::npos) << m;
  // A stated detection time replaces the 3 cycles for that case alone.
  const auto d = campaign::parse_campaign(
      head + "[[case]]\nname = \"a\"\ndetect_within_cycles = 76\n[[case]]\nname = \"b\"\n", "x.toml");
  EXPECT_EQ(d.cases[0].detect_within_cycles, 76);
  EXPECT_EQ(d.cases[1].detect_within_cycles, 3);
  const campaign::CaseCriteria stated{campaign::Expect::kDetect, false, 76};
  EXPECT_TRUE(campaign::judge(stated, result(76, 1.0, 0)).pass);
  const auto late = campaign::judge(stated, result(77, 1.0, 0));
  EXPECT_FALSE(late.pass);
  EXPECT_NE(late.why.find("need <= 76"), std::string::npos) << late.why;
  m = error("[[case]]\nname = \"a\"\ndetect_within_cycles = 2.5\n");
  EXPECT_NE(m.find("case[0].detect_within_cycles"), std::string::npos) << m;
}

}  // namespace

// SIM-19: load cells with their own rate (2 Hz beside a 10 Hz encoder): every frame carries a
// new encoder sample, the masses change only at the load cells' instants (t = 0, 0.5, ... s of
// the run's clock, every fifth frame), and the gyro's stream is untouched by the split.
TEST(SensorRates, LoadCellsOwnRateHoldTheirReadingBetweenSamples) {
  std::string text = reference_text();
  const std::string section = "[sensors.drill]\n";
  const auto at = text.find(section);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + section.size(), "load_cell_rate_hz = 2.0\n");
  auto s = scenario::parse_scenario(text, kReference);
  s.sim.params.standby_s = 15.0;  // the time base of record()
  ASSERT_EQ(s.sim.params.drill.load_cell_rate_hz, 2.0);
  Recorder rec;
  sim::RunOptions opt;
  opt.duration_s = 5.0;
  (void)sim::run_closed_loop(s, s.sim.params, rec, opt, {});
  const Recorder base = record("");
  ASSERT_EQ(rec.drills.size(), base.drills.size());
  int changes = 0;
  for (std::size_t j = 1; j < rec.drills.size(); ++j) {
    EXPECT_EQ(rec.drills[j].sample, rec.drills[j - 1].sample + 1) << j;
    const bool cells_sampled = j % 5 == 0;
    const bool changed = rec.drills[j].stored_mass_kg != rec.drills[j - 1].stored_mass_kg ||
                         rec.drills[j].discarded_mass_kg != rec.drills[j - 1].discarded_mass_kg;
    if (!cells_sampled) {
      EXPECT_FALSE(changed) << j;
    }
    changes += changed ? 1 : 0;
  }
  EXPECT_GE(changes, 20);  // ~40 cell samples; an empty bin's clipped noise repeats 0 at times
  ASSERT_EQ(rec.rates.size(), base.rates.size());
  for (std::size_t j = 0; j < 100; ++j) EXPECT_EQ(rec.rates[j].rate_radps, base.rates[j].rate_radps);
}
