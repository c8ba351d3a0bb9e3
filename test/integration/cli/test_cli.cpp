// The real `spinhold` binary on bad files and bad arguments: exit status 2 and a message
// naming the file, the key and the reason (CLI-01..CLI-05), never a crash; and on good ones.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test/integration/cli/run_binary.hpp"

namespace spinhold::test {
namespace {

const std::string kBad = SPINHOLD_SOURCE_DIR "/test/integration/cli/bad/";
const std::string kReference = SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml";

struct BadFile {
  const char* file;
  std::vector<std::string> expect;  // substrings of stderr
};

void PrintTo(const BadFile& b, std::ostream* os) { *os << b.file; }

class BadScenarioFile : public ::testing::TestWithParam<BadFile> {};

// CLI-02: every class of bad scenario file exits 2 with file, key, position and reason.
TEST_P(BadScenarioFile, ExitsTwoWithMessage) {
  const BadFile& b = GetParam();
  const std::string path = kBad + b.file;
  const RunResult r = run_spinhold("massprops " + path + " --format json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << "no records for a bad file, got: " << r.out.substr(0, 200);
  EXPECT_EQ(r.err.rfind(path + ":", 0), 0U) << "message must start with the file name: " << r.err;
  for (const auto& e : b.expect) EXPECT_NE(r.err.find(e), std::string::npos) << r.err << "lacks: " << e;
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadScenarioFile,
    ::testing::Values(
        BadFile{"malformed.toml", {"malformed.toml:", ": malformed TOML: "}},
        BadFile{"unknown_key.toml",
                {"unknown_key.toml:", "lander.mas_kg: unknown key (did you mean 'mass_kg'?)",
                 "lander.mass_kg: missing required key"}},
        BadFile{"unknown_section.toml", {"unknown_section.toml:", "propulsion: unknown table"}},
        BadFile{"missing_field.toml", {"drill.radius_m: missing required key"}},
        BadFile{"wrong_type.toml", {"lander.mass_kg: expected a number, got a string"}},
        BadFile{"density_zero.toml", {"body.box[1].density_kgpm3: density must be > 0 (got 0)"}},
        BadFile{"radius_negative.toml", {"drill.radius_m: drill radius must be > 0 (got -1.5)"}},
        BadFile{"drill_leaves_body.toml",
                {"drill.radius_m: drill cylinder leaves the body laterally"}},
        BadFile{"bottom_above_surface.toml", {"drill.bottom_z_m: ", "(got 2)"}},
        BadFile{"profile_overshoot.toml",
                {"profile.core: drill-bottom profile rises above the surface"}},
        BadFile{"profile_backwards.toml",
                {"profile.core: drill-bottom profile runs backwards"}}),
    [](const ::testing::TestParamInfo<BadFile>& i) {
      std::string n = i.param.file;
      return n.substr(0, n.find('.'));
    });

// CLI-02: the position is line:column of the offending value.
TEST(Cli, MessageHasLineAndColumn) {
  const RunResult r = run_spinhold("massprops " + kBad + "density_zero.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("density_zero.toml:23:17: body.box[1].density_kgpm3"), std::string::npos)
      << r.err;
}

// CLI-03: a missing or unreadable scenario file.
TEST(Cli, MissingFile) {
  const RunResult r = run_spinhold("massprops /nonexistent/none.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "/nonexistent/none.toml: cannot read scenario file (No such file or directory)\n");
}

// CLI-04: bad arguments exit 2 with a message naming the argument.
struct BadArgs {
  const char* args;
  const char* expect;
};
void PrintTo(const BadArgs& b, std::ostream* os) { *os << b.args; }
class BadArguments : public ::testing::TestWithParam<BadArgs> {};

TEST_P(BadArguments, ExitsTwoWithMessage) {
  std::string args = GetParam().args;
  if (const auto at = args.find("REF"); at != std::string::npos) args.replace(at, 3, kReference);
  const RunResult r = run_spinhold(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().expect), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadArguments,
    ::testing::Values(
        BadArgs{"massprops REF --dt 0",
                "spinhold massprops: --dt: the output step must be a positive number of seconds (got 0)"},
        BadArgs{"massprops REF --dt -1", "--dt: the output step must be a positive number"},
        BadArgs{"massprops REF --dt nan", "--dt: the output step must be a positive number"},
        BadArgs{"massprops REF --dt inf", "--dt: the output step must be a positive number"},
        BadArgs{"massprops REF --dt abc", "--dt"},
        BadArgs{"massprops REF --dt 1e-9", "choose a larger step"},
        BadArgs{"massprops REF --format xml",
                "spinhold massprops: --format: unknown format 'xml' (expected table, json or csv)"},
        BadArgs{"massprops", "scenario is required"},
        BadArgs{"massprops REF --bogus", "--bogus"},
        BadArgs{"", "A subcommand is required"},
        BadArgs{"frobnicate", "spinhold: unknown subcommand 'frobnicate' (expected one of: massprops"}),
    [](const ::testing::TestParamInfo<BadArgs>& i) { return "case" + std::to_string(i.index); });

// CLI-05: --help is not an error.
TEST(Cli, HelpExitsZero) {
  const RunResult r = run_spinhold("massprops --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--format"), std::string::npos);
}

// CLI-10: the default output is a table with a summary, for people.
TEST(Cli, DefaultIsReadableTable) {
  const RunResult r = run_spinhold("massprops " + kReference);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("I_G,xx"), std::string::npos);
  EXPECT_NE(r.out.find("barycentre G moved"), std::string::npos);
  // 0, 60, ..., 1200 s: 21 rows, 3 header lines, a blank line and 6 summary lines.
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3 + 21 + 1 + 6) << r.out;
}

}  // namespace
}  // namespace spinhold::test
