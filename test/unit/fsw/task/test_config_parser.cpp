// Tests for the FSW configuration parser (requirements TSK-xx in docs/sdd/task.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "fsw/task/config_parser.hpp"

namespace spinhold::task {
namespace {

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string reference_text() { return read(SPINHOLD_SOURCE_DIR "/sim/fsw-config/reference.cfg"); }

bool parse(const std::string& text, FswConfig& c, ConfigError& e) {
  return parse_config(text.data(), text.size(), c, e);
}

// TSK-01: the shipped reference configuration parses into the reference-note body.
TEST(ConfigParser, ParsesReferenceConfig) {
  FswConfig c;
  ConfigError e;
  ASSERT_TRUE(parse(reference_text(), c, e)) << e.line << " " << e.key << ": " << e.reason;
  EXPECT_EQ(c.prior.body.box_count, 4);
  EXPECT_EQ(c.prior.body.boxes[0].density_kgpm3, 7500.0);
  EXPECT_EQ(c.prior.body.boxes[3].min_m, Vec3(-8.0, -5.0, -24.0));
  EXPECT_EQ(c.prior.lander.inertia_about_center_kgm2(1, 1), 3333.0);
  EXPECT_EQ(c.prior.drill.radius_m, 1.5);
  EXPECT_EQ(c.prior.transfer.transit_time_s, 30.0);
  EXPECT_EQ(c.sample_time_s, 0.1);
  EXPECT_EQ(c.limits.torque_limit_Nm, Vec3(1000.0, 1000.0, 1000.0));
  EXPECT_EQ(c.estimator.stored_fraction0, 0.1);
  EXPECT_EQ(c.modes.recovery_cycles, 5);  // default
  EXPECT_FALSE(c.calibration.enabled);  // off in reference.cfg (robust.toml switches it on)
  EXPECT_EQ(c.calibration.torque_Nm, 100.0);
  EXPECT_EQ(c.calibration.quiet_s, 30.0);
  EXPECT_EQ(c.calibration.bias_prior_sigma_radps, 1e-7);  // default
}

struct BadCase {
  const char* name;
  std::string edit_from;  // text to replace in the reference ("" = append `edit_to`)
  std::string edit_to;
  int line;               // expected line (-1: don't check)
  const char* key;
  const char* reason_part;
};

// TSK-02: every kind of bad input is an error naming line, key and reason.
TEST(ConfigParser, RejectsBadInputWithLineAndKey) {
  const std::string ref = reference_text();
  const int last_line = static_cast<int>(std::count(ref.begin(), ref.end(), '\n'));
  const BadCase cases[] = {
      {"unknown", "", "estimator.capture_gian = 0.1\n", last_line + 1, "estimator.capture_gian", "unknown key"},
      {"duplicate", "", "drill.radius_m = 1.0\n", last_line + 1, "drill.radius_m", "duplicate"},
      {"not a number", "drill.radius_m = 1.5", "drill.radius_m = 1.5m", -1, "drill.radius_m", "finite decimal"},
      {"nan", "drill.radius_m = 1.5", "drill.radius_m = nan", -1, "drill.radius_m", "finite decimal"},
      {"count", "transfer.store_m = -2.0 -2.0 1.0", "transfer.store_m = -2.0 -2.0", -1, "transfer.store_m", "3 numbers"},
      {"int", "", "modes.recovery_cycles = 2.5\n", last_line + 1, "modes.recovery_cycles", "integer"},
      {"missing", "drill.bottom_z_m = -22.0\n", "", 0, "drill.bottom_z_m", "required key missing"},
      {"box field", "body.box.2.density_kgpm3 = 3000.0\n", "", 0, "body.box.2.density_kgpm3", "required"},
      {"box gap", "", "body.box.5.min_m = 0 0 0\n", 0, "body.box.4.min_m", "without gaps"},
      {"box index", "", "body.box.16.min_m = 0 0 0\n", last_line + 1, "body.box.16.min_m", "beyond 15"},
      {"no equals", "", "drill.radius_m 1.5\n", last_line + 1, "drill.radius_m 1.5", "key = value"},
      {"no value", "", "sample_time_s =\n", last_line + 1, "sample_time_s", "no value"},
      {"range", "", "modes.recovery_cycles = 11\n", last_line + 1, "modes.recovery_cycles", "[1, 10]"},
      {"torque", "limits.torque_limit_Nm = 1000 1000 1000", "limits.torque_limit_Nm = 1000 0 1000", -1,
       "limits.torque_limit_Nm", "(0, 1e4]"},
      {"period", "sample_time_s = 0.1", "sample_time_s = 0", -1, "sample_time_s", "(0, 10]"},
      {"actuator noise", "", "actuator.gyro_noise_radps = 0\n", last_line + 1, "actuator.gyro_noise_radps", "(0, 1e-3)"},
      {"actuator filter", "", "actuator.filter_cycles = 0\n", last_line + 1, "actuator.filter_cycles", "[1, 100]"},
      {"actuator sigmas", "", "actuator.threshold_sigmas = 2\n", last_line + 1, "actuator.threshold_sigmas", "[3, 100]"},
      {"actuator tolerance", "", "actuator.gain_tolerance = 1.0\n", last_line + 1, "actuator.gain_tolerance", "[0, 1)"},
      {"actuator floor", "", "actuator.floor_Nm = -1\n", last_line + 1, "actuator.floor_Nm", ">= 0"},
      {"actuator gain min", "", "actuator.usable_gain_min = 0\n", last_line + 1, "actuator.usable_gain_min", "(0, 1)"},
      {"calibration switch", "calibration.enabled = 0", "calibration.enabled = 2", -1, "calibration.enabled", "0 (off) or 1 (on)"},
      {"calibration torque", "calibration.torque_Nm = 100", "calibration.torque_Nm = 1500", -1, "calibration.torque_Nm", "torque_limit_Nm"},
      {"calibration window", "calibration.quiet_s = 30", "calibration.quiet_s = 0.5", -1, "calibration.quiet_s", "10 to 6000"},
      {"rate max age", "", "faults.rate_max_age_s = 0\n", last_line + 1, "faults.rate_max_age_s", "(0, 60]"},
      {"drill max age", "", "faults.drill_max_age_s = 61\n", last_line + 1, "faults.drill_max_age_s", "(0, 60]"},
      {"transit", "transfer.transit_time_s = 30.0", "transfer.transit_time_s = 200", -1,
       "transfer.transit_time_s", "1022"},
  };
  for (const BadCase& k : cases) {
    std::string text = ref;
    if (k.edit_from.empty()) {
      text += k.edit_to;
    } else {
      const auto at = text.find(k.edit_from);
      ASSERT_NE(at, std::string::npos) << k.name;
      text.replace(at, k.edit_from.size(), k.edit_to);
    }
    FswConfig c;
    ConfigError e;
    EXPECT_FALSE(parse(text, c, e)) << k.name;
    if (k.line >= 0) {
      EXPECT_EQ(e.line, k.line) << k.name;
    }
    EXPECT_STREQ(e.key, k.key) << k.name;
    EXPECT_NE(std::strstr(e.reason, k.reason_part), nullptr) << k.name << ": " << e.reason;
  }
}

// TSK-03: comments, blanks, CRLF and a missing final newline are accepted.
TEST(ConfigParser, AcceptsCommentsBlanksAndCrlf) {
  std::string text = reference_text();
  std::string crlf;
  for (char ch : text) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  crlf += "\n   # indented comment\n\t\nsample_time_s = +0.05";  // no final newline
  FswConfig c;
  ConfigError e;
  // sample_time_s appears once in the file already: expect a duplicate, proving the last line
  // (without newline) was read.
  EXPECT_FALSE(parse(crlf, c, e));
  EXPECT_STREQ(e.key, "sample_time_s");
  const auto at = crlf.find("sample_time_s = 0.1");
  crlf.erase(at, std::strlen("sample_time_s = 0.1"));
  ASSERT_TRUE(parse(crlf, c, e)) << e.line << " " << e.key << ": " << e.reason;
  EXPECT_EQ(c.sample_time_s, 0.05);
}

TEST(ConfigParser, RejectsOversizedInput) {
  FswConfig c;
  ConfigError e;
  std::string huge(kMaxConfigBytes + 1, '#');
  EXPECT_FALSE(parse(huge, c, e));
  std::string long_line = "# " + std::string(600, 'x') + "\n";
  EXPECT_FALSE(parse(long_line, c, e));
  EXPECT_EQ(e.line, 1);
  EXPECT_FALSE(parse_config(nullptr, 0, c, e));
}

}  // namespace
}  // namespace spinhold::task
