// The `spinhold` binary's surface (docs/sdd/cli.md CLI-06..CLI-09, CLI-13, CLI-14): --version, `sim` over CAN
// on a host without the interface, the CSV columns, the progress line, the plots, and
// `replay` from another directory with a readable difference report.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/integration/cli/run_binary.hpp"

namespace spinhold::test {
namespace {

namespace fs = std::filesystem;

const std::string kReference = SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("spinhold_surface_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

// A short in-process run (standby and 5 s of extraction) into dir.
RunResult short_run(const fs::path& dir, const std::string& extra) {
  return run_spinhold("sim " + kReference + " --inproc --duration 5 --out " + dir.string() + " " + extra);
}

// CLI-06: --version prints the CMake project version.
TEST(CliSurface, Version) {
  const RunResult r = run_spinhold("--version");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "spinhold " SPINHOLD_VERSION "\n");
}

// CLI-07: over CAN without the interface (a host without CAN, or a wrong name): exit 2, the
// advice to use --inproc or the VM, and no output folder.
TEST(CliSurface, SimWithoutCanAdvisesInprocBeforeAnyOutput) {
  const fs::path d = fresh_dir("nocan");
  const RunResult r = run_spinhold("sim " + kReference + " --can nosuchcan9 --no-plots --out " +
                                   (d / "out").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot open CAN interface nosuchcan9"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--inproc"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("VM"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
}

// CLI-08: one column naming scheme with units for `sim` and `massprops`:
// <quantity>[_<qualifier>]_<unit>[_<component>], unit-free only for counts, flags and enums;
// `sim` has a cycle column counting the rows.
const std::regex kColumn(
    "[a-z][a-zA-Z_]*_(s|radps|deg|Nm|kgm2|kgm2ps|m|mps|mps2|kg|Nms)(_(x|y|z|xx|yy|zz|xy|xz|yz|yx|zx|zy))?");
const std::vector<std::string> kUnitFree = {"cycle", "saturated", "density_scale_est", "mode",
                                            "fault_bits"};

void expect_scheme(const std::vector<std::string>& columns) {
  for (const std::string& c : columns) {
    const bool unit_free = std::find(kUnitFree.begin(), kUnitFree.end(), c) != kUnitFree.end();
    EXPECT_TRUE(unit_free || std::regex_match(c, kColumn)) << "column '" << c << "'";
  }
}

TEST(CliSurface, CsvColumnsOneSchemeWithUnitsAndCycle) {
  const fs::path d = fresh_dir("csv");
  const RunResult r = short_run(d, "--no-plots");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(d / "timeseries.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const std::vector<std::string> cols = split(line, ',');
  ASSERT_GE(cols.size(), 2u);
  EXPECT_EQ(cols[0], "cycle");
  EXPECT_EQ(cols[1], "t_s");
  expect_scheme(cols);
  long expect = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line, ',');
    ASSERT_EQ(f.size(), cols.size()) << line;
    EXPECT_EQ(std::stol(f[0]), expect++);
  }
  EXPECT_GT(expect, 100);  // standby (150 cycles) and the run

  const RunResult m = run_spinhold("massprops " + kReference + " --format csv --dt 600");
  ASSERT_EQ(m.status, 0) << m.err;
  expect_scheme(split(m.out.substr(0, m.out.find('\n')), ','));
}

// CLI-09: --progress (always on in real time) writes a progress line on stderr, up to 100 %.
TEST(CliSurface, ProgressLine) {
  const fs::path d = fresh_dir("progress");
  const RunResult r = short_run(d, "--no-plots --progress");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("spinhold sim: cycle 1 of "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", 100 %)"), std::string::npos) << r.err;
  const RunResult quiet = short_run(fresh_dir("quiet"), "--no-plots");
  EXPECT_EQ(quiet.err.find("spinhold sim: cycle"), std::string::npos) << quiet.err;
}

// CLI-13: the plots are drawn by one gnuplot run without a warning, one PNG each.
TEST(CliSurface, PlotsWithoutWarnings) {
  const fs::path d = fresh_dir("plots");
  const RunResult r = short_run(d, "");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"rate_error.png", "torque.png", "inertia.png"})
    EXPECT_GT(fs::file_size(d / f), 1000u) << f;
  EXPECT_EQ(slurp((d / "plots.log").string()), "");
}

// CLI-14: summary.json holds absolute paths, and replay finds the configuration from any
// directory; a changed frame is reported with its logged time and the signals that differ.
TEST(CliSurface, ReplayFromAnyDirectoryAndReadableDifference) {
  const fs::path d = fresh_dir("replay");
  ASSERT_EQ(short_run(d, "--no-plots").status, 0);
  const nlohmann::json s = nlohmann::json::parse(slurp((d / "summary.json").string()));
  EXPECT_TRUE(fs::path(s["scenario"].get<std::string>()).is_absolute()) << s["scenario"];
  EXPECT_TRUE(fs::path(s["fsw_config"].get<std::string>()).is_absolute()) << s["fsw_config"];

  const fs::path elsewhere = fresh_dir("elsewhere");
  const RunResult ok = run_spinhold("replay " + (d / "bus.log").string(), elsewhere.string());
  EXPECT_EQ(ok.status, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("all reproduced bit for bit"), std::string::npos) << ok.out;

  // The 20th torque command with TRQ_X's lowest byte changed (payload byte 6).
  std::ifstream in(d / "bus.log");
  std::ostringstream changed;
  std::string line;
  int commands = 0;
  while (std::getline(in, line)) {
    const std::size_t hash = line.find(" 130##");
    if (hash != std::string::npos && ++commands == 20) {
      const std::size_t byte6 = hash + 7 + 12;  // "##" and the flags digit, then 6 bytes of hex
      line[byte6] = line[byte6] == '0' ? '1' : '0';
    }
    changed << line << '\n';
  }
  ASSERT_GT(commands, 20);
  std::ofstream(d / "changed.log") << changed.str();
  const RunResult bad = run_spinhold("replay " + (d / "changed.log").string() + " --fsw-config " +
                                     s["fsw_config"].get<std::string>());
  EXPECT_EQ(bad.status, 1) << bad.out << bad.err;
  EXPECT_NE(bad.out.find("logged at t = "), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("TorqueCommand: "), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("TRQ_X logged "), std::string::npos) << bad.out;
  EXPECT_EQ(bad.out.find("TRQ_Y logged "), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace spinhold::test
