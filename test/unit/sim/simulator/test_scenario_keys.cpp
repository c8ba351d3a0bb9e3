// SIM-01, SIM-02, SIM-06..08: the simulator's scenario sections, their defaults and checks.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sim/scenario/error.hpp"
#include "sim/scenario/scenario.hpp"

using namespace spinhold;
using scenario::parse_scenario;

namespace {

std::string reference_text() {
  std::ifstream f(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The reference text with everything from "# Simulator" on replaced by `tail`.
std::string with_sim_sections(const std::string& tail) {
  std::string t = reference_text();
  const auto at = t.find("# Simulator (spinhold sim");
  EXPECT_NE(at, std::string::npos);
  return t.substr(0, at) + tail;
}

std::string error_of(const std::string& text) {
  try {
    (void)parse_scenario(text, "dir/x.toml");
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SimScenarioKeys, ReferenceScenarioSections) {
  const auto s = parse_scenario(reference_text(), "sim/scenarios/reference.toml");
  const auto& p = s.sim.params;
  EXPECT_EQ(p.plant, simulator::PlantVariant::kFull);
  EXPECT_EQ(p.seed, 1u);
  EXPECT_EQ(p.standby_s, 250.0);  // the capture and the calibration manoeuvre
  EXPECT_EQ(s.sim.fsw_config, "sim/fsw-config/reference.cfg");
  EXPECT_EQ(p.gyro.noise_sigma_radps, 2e-8);
  EXPECT_EQ(p.gyro.quantum_radps, 1e-9);
  EXPECT_EQ(p.drill.mass_sigma_kg, 1.0);
  EXPECT_EQ(p.thrusters.limit_Nm, Vec3(1000, 1000, 1000));
  EXPECT_EQ(p.thrusters.latency_cycles, 1);
}

TEST(SimScenarioKeys, AllOptionalWithDocumentedDefaults) {
  const auto s = parse_scenario(with_sim_sections(""), "x.toml");
  const simulator::SimParams d;
  EXPECT_EQ(s.sim.params.plant, simulator::PlantVariant::kFull);
  EXPECT_EQ(s.sim.params.seed, 1u);
  EXPECT_EQ(s.sim.params.gyro.rate_hz, 10.0);
  EXPECT_EQ(s.sim.params.thrusters.limit_Nm, d.thrusters.limit_Nm);
  EXPECT_EQ(s.sim.params.thrusters.latency_cycles, 1);
  EXPECT_TRUE(s.sim.fsw_config.empty());
}

TEST(SimScenarioKeys, VariantsMisalignmentAndScale) {
  const auto s = parse_scenario(
      with_sim_sections("[sim]\nplant = \"thesis\"\nfsw_config = \"/abs/f.cfg\"\n"
                        "[thrusters]\nmisalignment_rad = [0.0, 0.0, 0.01]\n"
                        "scale_error = [0.02, 0.0, -0.02]\nlatency_cycles = 0\n"),
      "x.toml");
  EXPECT_EQ(s.sim.params.plant, simulator::PlantVariant::kThesis);
  EXPECT_EQ(s.sim.fsw_config, "/abs/f.cfg");
  EXPECT_EQ(s.sim.params.thrusters.misalignment_rad, Vec3(0, 0, 0.01));
  EXPECT_EQ(s.sim.params.thrusters.scale_error, Vec3(0.02, 0, -0.02));
  EXPECT_EQ(s.sim.params.thrusters.latency_cycles, 0);
  EXPECT_EQ(parse_scenario(with_sim_sections("[sim]\nplant = \"quasi-static\"\n"), "x.toml")
                .sim.params.plant,
            simulator::PlantVariant::kQuasiStatic);
}

TEST(SimScenarioKeys, BadValuesNameKeyAndReason) {
  EXPECT_NE(error_of(with_sim_sections("[sim]\nplant = \"rigid\"\n")).find("sim.plant"),
            std::string::npos);
  EXPECT_NE(error_of(with_sim_sections("[sim]\nseed = 1.5\n")).find("sim.seed"),
            std::string::npos);
  EXPECT_NE(error_of(with_sim_sections("[sensors.gyro]\nrate_hz = 0\n"))
                .find("sensors.gyro.rate_hz: must be in [1, 20] Hz"),
            std::string::npos);
  EXPECT_NE(error_of(with_sim_sections("[sensors.drill]\nmass_sigma_kg = -1\n"))
                .find("sensors.drill.mass_sigma_kg"),
            std::string::npos);
  EXPECT_NE(error_of(with_sim_sections("[thrusters]\nlimit_Nm = [1000, 0, 1000]\n"))
                .find("thrusters.limit_Nm"),
            std::string::npos);
  EXPECT_NE(error_of(with_sim_sections("[thrusters]\nlatency_cycles = 2.5\n"))
                .find("thrusters.latency_cycles"),
            std::string::npos);
  EXPECT_NE(error_of(with_sim_sections("[thrusters]\nscale_error = [-1, 0, 0]\n"))
                .find("thrusters.scale_error"),
            std::string::npos);
  EXPECT_NE(error_of(with_sim_sections("[sensors.gyro]\nnoise = 1\n")).find("sensors.gyro.noise"),
            std::string::npos);  // unknown key
}

// B9 (issue 16): sensor rates outside the ICD's 1-20 Hz and a standby without bound were
// accepted; 1e10 and 1e-300 Hz then failed as "time must increase" (exit 1), 2e9 Hz never ended,
// standby_s = 1e300 looped for ever. Each is a file:line: key: reason error now (exit 2).
TEST(SimScenarioKeys, SensorRatesOutsideTheIcdRangeAreRejected) {
  for (const char* sensor : {"gyro", "drill"}) {
    for (const char* rate : {"1e10", "1e-300", "2e9", "0.5", "20.5", "-1"}) {
      const std::string e = error_of(with_sim_sections(std::string("[sensors.") + sensor +
                                                       "]\nrate_hz = " + rate + "\n"));
      const std::string key = std::string("sensors.") + sensor + ".rate_hz: must be in [1, 20] Hz";
      EXPECT_NE(e.find("dir/x.toml:"), std::string::npos) << e;
      EXPECT_NE(e.find(key), std::string::npos) << sensor << " " << rate << ": " << e;
    }
    for (const char* rate : {"1.0", "20.0", "13"})
      EXPECT_EQ(error_of(with_sim_sections(std::string("[sensors.") + sensor + "]\nrate_hz = " +
                                           rate + "\n")),
                "")
          << sensor << " " << rate;
  }
}

TEST(SimScenarioKeys, StandbyIsBoundedByTheRun) {
  // The reference run lasts 1200 s.
  for (const char* standby : {"1e300", "1200.5", "inf", "nan", "-1"}) {
    const std::string e = error_of(with_sim_sections(std::string("[sim]\nstandby_s = ") + standby + "\n"));
    EXPECT_NE(e.find("sim.standby_s: "), std::string::npos) << standby << ": " << e;
    EXPECT_NE(e.find("dir/x.toml:"), std::string::npos) << e;
  }
  EXPECT_NE(error_of(with_sim_sections("[sim]\nstandby_s = 1e300\n")).find("[run].duration_s"),
            std::string::npos);
  EXPECT_EQ(error_of(with_sim_sections("[sim]\nstandby_s = 1200\n")), "");
}

// SIM-06, SIM-07, SIM-19: the gyro's axis errors, the drill sensors' biases and the load
// cells' own rate reach the parameters; out-of-range values are refused at their key.
TEST(SimScenarioKeys, SensorAxisErrorsBiasesAndLoadCellRate) {
  const auto s = parse_scenario(
      with_sim_sections("[sensors.gyro]\nscale_error = [0.01, 0.0, -0.01]\n"
                        "misalignment_rad = [0.0, 0.002, 0.0]\n"
                        "[sensors.drill]\nrate_hz = 10.0\nload_cell_rate_hz = 2.0\n"
                        "position_bias_m = -1e-3\nvelocity_bias_mps = 2e-6\n"
                        "mass_bias_kg = 0.5\n"),
      "x.toml");
  const auto& p = s.sim.params;
  EXPECT_EQ(p.gyro.scale_error, Vec3(0.01, 0.0, -0.01));
  EXPECT_EQ(p.gyro.misalignment_rad, Vec3(0.0, 0.002, 0.0));
  EXPECT_EQ(p.drill.load_cell_rate_hz, 2.0);
  EXPECT_EQ(p.drill.position_bias_m, -1e-3);
  EXPECT_EQ(p.drill.velocity_bias_mps, 2e-6);
  EXPECT_EQ(p.drill.mass_bias_kg, 0.5);
  EXPECT_EQ(parse_scenario(with_sim_sections(""), "x.toml").sim.params.drill.load_cell_rate_hz,
            0.0);  // default: with the encoder
  EXPECT_NE(error_of(with_sim_sections("[sensors.gyro]\nscale_error = [-1.0, 0.0, 0.0]\n"))
                .find("sensors.gyro.scale_error: each axis must keep a positive scale factor"),
            std::string::npos);
  EXPECT_NE(error_of(with_sim_sections("[sensors.gyro]\nmisalignment_rad = [0.2, 0.0, 0.0]\n"))
                .find("sensors.gyro.misalignment_rad: a misalignment is a small rotation"),
            std::string::npos);
  EXPECT_NE(error_of(with_sim_sections("[sensors.drill]\nload_cell_rate_hz = 0.5\n"))
                .find("sensors.drill.load_cell_rate_hz: must be 0 (with the encoder) or in "
                      "[1, 20] Hz (got 0.5)"),
            std::string::npos);
}
