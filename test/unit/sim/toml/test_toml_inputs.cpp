// Every ground TOML reader (scenario, campaign, design) turns input that trips toml++ 3.3.0's
// internal checks into a clear error, in every build type (REL-05, docs/reliability.md): `[.`
// (an assertion in parse_key) and `\xd0\x9d` (U+041D reaches TOML_UNREACHABLE in
// is_non_ascii_horizontal_whitespace, upstream issues 190/295). Before sim/toml/toml.hpp these
// aborted debug, sanitizer and fuzz builds, and the release build's answer was undefined
// behaviour that happened to be an error.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/campaign/spec.hpp"
#include "sim/scenario/error.hpp"
#include "sim/scenario/scenario.hpp"
#include "sim/synth/design.hpp"
#include "sim/toml/toml.hpp"

namespace {

const std::vector<std::string> kTrippingInputs = {"[.", "\xd0\x9d", "a = 1\n[.", "a = 1 \xd0\x9d"};

TEST(TomlHooks, ScenarioReaderReportsFileAndReason) {
  for (const std::string& text : kTrippingInputs) {
    try {
      (void)spinhold::scenario::parse_scenario(text, "bad.toml");
      ADD_FAILURE() << "accepted " << text;
    } catch (const spinhold::scenario::ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("bad.toml"), std::string::npos) << msg;
      EXPECT_NE(msg.find("malformed TOML"), std::string::npos) << msg;
    }
  }
}

TEST(TomlHooks, CampaignAndDesignReadersReportFileAndReason) {
  for (const std::string& text : kTrippingInputs) {
    try {
      (void)spinhold::campaign::parse_campaign(text, "bad-campaign.toml");
      ADD_FAILURE() << "campaign accepted " << text;
    } catch (const spinhold::scenario::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("bad-campaign.toml"), std::string::npos) << e.what();
    }
    try {
      (void)spinhold::synth::parse_design_text(text, "bad-design.toml");
      ADD_FAILURE() << "design accepted " << text;
    } catch (const spinhold::synth::SynthError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("bad-design.toml"), std::string::npos) << msg;
      EXPECT_NE(msg.find("TOML syntax error"), std::string::npos) << msg;
    }
  }
}

// The upstream fix (PR 305) as the hooks apply it: a code point that is no whitespace is not
// whitespace; the real ones still are. Run time (volatile) so UBSan sees the path before the fix.
TEST(TomlHooks, NonAsciiWhitespaceClassificationIsDefined) {
  using toml::impl::is_non_ascii_horizontal_whitespace;
  volatile char32_t cyrillic_en = U'\u041D', section = U'\u00A7', cjk = U'\u3001';
  EXPECT_FALSE(is_non_ascii_horizontal_whitespace(cyrillic_en));
  EXPECT_FALSE(is_non_ascii_horizontal_whitespace(section));
  EXPECT_FALSE(is_non_ascii_horizontal_whitespace(cjk));
  for (const char32_t ws : {U'\u00A0', U'\u1680', U'\u2000', U'\u200B', U'\u202F', U'\u3000'})
    EXPECT_TRUE(is_non_ascii_horizontal_whitespace(ws)) << static_cast<unsigned>(ws);
  // Issue 190's document: a line-ending backslash, then a non-whitespace code point.
  const auto t = toml::parse(std::string_view("s = \"\"\"\\\n\xc2\xa7\"\"\"\n"), std::string_view("x"));
  EXPECT_EQ(t["s"].value_or(std::string()), "\xc2\xa7");
}

// The hooks hold only if every translation unit sees them: no file includes toml++ directly.
TEST(TomlHooks, EveryReaderIncludesTheWrapper) {
  namespace fs = std::filesystem;
  const fs::path root = SPINHOLD_SOURCE_DIR;
  int scanned = 0;
  for (const char* dir : {"sim", "test", "fsw", "bsp"}) {
    for (const auto& f : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = f.path().extension().string();
      if (!f.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".h")) continue;
      if (f.path() == root / "sim/toml/toml.hpp") continue;
      std::ifstream in(f.path());
      std::stringstream s;
      s << in.rdbuf();
      ++scanned;
      EXPECT_EQ(s.str().find(std::string("#include <") + "toml++"), std::string::npos)
          << f.path() << " includes toml++ directly: include \"sim/toml/toml.hpp\"";
    }
  }
  EXPECT_GT(scanned, 100);
}

}  // namespace
