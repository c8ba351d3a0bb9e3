// Bad input found by fault injection and fuzzing (issue 16; docs/reliability.md REL-04..REL-06):
// each exits 2 with what, where and why, where before it exited 1 ("internal error"), 0 or
// never. B7: a configuration the flight task's init refuses; B8: a --duration whose cycle count
// does not fit; B9: sensor rates outside the ICD and an unbounded standby; T1: the two-byte
// files that trip toml++ 3.3.0, in every TOML reader.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test/integration/cli/run_binary.hpp"

namespace spinhold::test {
namespace {

const std::string kReference = SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml";
const std::string kConfig = SPINHOLD_SOURCE_DIR "/sim/fsw-config/reference.cfg";

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/hardening_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The reference configuration with the line setting `key` replaced by `key = value`.
std::string config_with(const std::string& key, const std::string& value) {
  std::string t = slurp(kConfig);
  const auto at = t.find("\n" + key + " ");
  EXPECT_NE(at, std::string::npos) << key;
  const auto end = t.find('\n', at + 1);
  t.replace(at + 1, end - at - 1, key + " = " + value);
  return t;
}

std::string sim_args(const std::string& extra, const std::string& scenario = kReference) {
  return "sim " + scenario + " --inproc --no-plots --out " + ::testing::TempDir() +
         "/hardening_out " + extra;
}

void expect_exit2(const RunResult& r, const std::vector<std::string>& parts) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << r.err << "lacks: " << p;
}

// B7: before, "internal error: flight task refused its configuration (init status 3)", exit 1.
TEST(CliHardening, ConfigurationTheTaskRefusesNamesFileLineAndKey) {
  const std::string cfg = temp_file("period.cfg", config_with("sample_time_s", "0.2"));
  const RunResult sim = run_spinhold(sim_args("--fsw-config " + cfg));
  expect_exit2(sim, {cfg + ":8: sample_time_s: must equal the controller design's sample time, 0.1 s (got 0.2)"});
  const RunResult replay = run_spinhold("replay /nonexistent.log --fsw-config " + cfg);
  expect_exit2(replay, {cfg + ":8: sample_time_s: "});

  // Box 1 moved into box 0: the prior's geometry is init's to check, not the parser's.
  const std::string prior = temp_file("prior.cfg", config_with("body.box.1.min_m", "-1.0 0.0 -20.0"));
  expect_exit2(run_spinhold(sim_args("--fsw-config " + prior)),
               {prior + ":", ": body.box.", ".*: the flight task rejects the on-board prior: "});
}

// B8: before, --duration 1e19 ran 0 cycles and exited 0.
TEST(CliHardening, DurationWhoseCycleCountDoesNotFitIsRejected) {
  expect_exit2(run_spinhold(sim_args("--duration 1e19")),
               {"spinhold sim: --duration: ", "at most 4294967295 cycles"});
  expect_exit2(run_spinhold(sim_args("--duration 4.3e8")), {"at most 4294967295 cycles"});
  for (const char* d : {"0", "-5", "nan", "inf"})
    expect_exit2(run_spinhold(sim_args(std::string("--duration ") + d)),
                 {"--duration must be a finite number of seconds > 0"});
}

// B9: before, 1e10 Hz exited 1 ("time must increase"); standby_s = 1e300 never ended.
TEST(CliHardening, SensorRateAndStandbyOutOfRangeNameTheKey) {
  std::string t = slurp(kReference);
  const std::string rate = temp_file("rate.toml", t.replace(t.find("rate_hz = 10.0"), 14, "rate_hz = 1e10"));
  expect_exit2(run_spinhold(sim_args("", rate)),
               {rate + ":", "sensors.gyro.rate_hz: must be in [1, 20] Hz"});
  t = slurp(kReference);
  const std::string standby = temp_file("standby.toml", t.replace(t.find("standby_s = 250.0"), 17, "standby_s = 1e300"));
  expect_exit2(run_spinhold("massprops " + standby), {standby + ":", "sim.standby_s: "});
}

// T1: every TOML reader, on the inputs that trip toml++ 3.3.0's checks.
TEST(CliHardening, TomlParserTripsAreBadInputInEveryReader) {
  int k = 0;
  for (const char* text : {"[.", "\xd0\x9d"}) {
    const std::string f = temp_file("t1_" + std::to_string(k++) + ".toml", text);
    const std::string out = " --out " + ::testing::TempDir() + "/hardening_t1";
    for (const std::string& cmd : {"massprops " + f, "sim " + f + " --inproc" + out,
                                  "synth " + f + out, "campaign " + f + out})
      expect_exit2(run_spinhold(cmd), {f});
  }
}

}  // namespace
}  // namespace spinhold::test
