// SC-17: every number of the reference file replaced by extreme or wrong values gives either a
// scenario whose history is finite, or a ScenarioError; never anything else (no overflow
// reaching the outputs, no internal error, no crash).
#include <cmath>
#include <fstream>
#include <cctype>
#include <utility>
#include <vector>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/scenario/error.hpp"
#include "sim/scenario/history.hpp"
#include "sim/scenario/scenario.hpp"

namespace spinhold::scenario {
namespace {

bool word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }
bool digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// (position, length) of every numeric literal (-?d+(.d+)?(e-?d+)?) standing alone. A scanner,
// not std::regex: GCC 12 warns falsely inside <regex> under the sanitizer preset.
std::vector<std::pair<std::size_t, std::size_t>> numbers(const std::string& t) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t i = 0;
  while (i < t.size()) {
    const bool starts = (i == 0 || !word_char(t[i - 1])) &&
                        (digit(t[i]) || (t[i] == '-' && i + 1 < t.size() && digit(t[i + 1])));
    if (!starts) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < t.size() && digit(t[j])) ++j;
    if (j + 1 < t.size() && t[j] == '.' && digit(t[j + 1])) {
      j += 2;
      while (j < t.size() && digit(t[j])) ++j;
    }
    if (j < t.size() && t[j] == 'e') {
      std::size_t k = j + 1;
      if (k < t.size() && t[k] == '-') ++k;
      if (k < t.size() && digit(t[k])) {
        j = k;
        while (j < t.size() && digit(t[j])) ++j;
      }
    }
    if (j >= t.size() || !word_char(t[j])) out.emplace_back(i, j - i);
    i = j;
  }
  return out;
}

TEST(ScenarioMutations, RefusedOrFinite) {
  std::ifstream in(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string ref = buf.str();
  const char* values[] = {"0", "-1", "1e308", "-1e308", "1e-308", "1e300", "3.5", "-0.0",
                          "\"x\"", "[1]", "true"};
  int accepted = 0;
  int refused = 0;
  for (const auto& [pos, len] : numbers(ref)) {
    const std::size_t line_start = ref.rfind('\n', pos) + 1;
    if (ref.substr(line_start, pos - line_start).find('#') != std::string::npos) continue;
    for (const char* v : values) {
      const std::string text = ref.substr(0, pos) + v + ref.substr(pos + len);
      const std::string what = ref.substr(line_start, ref.find('\n', pos) - line_start) + " -> " + v;
      try {
        Scenario s = parse_scenario(text, "m.toml");
        s.run.duration_s = std::min(s.run.duration_s, 2000.0);  // the checks, not the length
        for (const auto& r : massprops_history(s, 50.0)) {
          ASSERT_TRUE(r.mp.inertia_G_kgm2.allFinite() && r.mp.h_rel_Nms.allFinite() &&
                      std::isfinite(r.mp.core_mass_kg))
              << what;
        }
        ++accepted;
      } catch (const ScenarioError&) {
        ++refused;
      } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": " << e.what();
      }
    }
  }
  // The mutation covered the file (about 60 numbers x 11 values) and both outcomes occur.
  EXPECT_GT(accepted + refused, 600);
  EXPECT_GT(accepted, 100);
  EXPECT_GT(refused, 300);
}

}  // namespace
}  // namespace spinhold::scenario
