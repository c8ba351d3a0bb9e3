// `spinhold synth` end to end (docs/sdd/synth.md SYN-01, SYN-10, SYN-14): the binary on the
// reference design, and on bad designs (exit status 2, a message naming the problem, no header).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

struct RunResult {
  int status{-1};
  std::string output;
};

RunResult run(const std::string& args) {
  const std::string cmd = std::string(SPINHOLD_BIN) + " " + args + " 2>&1";
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) {
    r.output += buf.data();
  }
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path tmpdir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("spinhold_synth_it_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A valid design with one line replaced (key = value), or extra lines appended.
std::string design(const std::string& plant_inertia, const std::string& weights_extra = "",
                   const std::string& tail = "") {
  return "name = \"t\"\n[plant]\ninertia_kgm2 = " + plant_inertia +
         "\nomega0_radps = [6.114e-4, 4.442e-4, 4.363e-4]\n[weights]\ndiagonalizer = \"inertia\"\n" +
         (weights_extra.find("crossover_radps") == std::string::npos ? "crossover_radps = 0.02\n" : "") +
         "integral_corner_ratio = 0.1\n" + weights_extra + "\n" + tail;
}

const std::string kGoodInertia = "[[5.5e8, 0, 0], [0, 5.75e8, 0], [0, 0, 1.5e8]]";

void expect_bad(const std::string& name, const std::string& toml, const std::string& needle) {
  SCOPED_TRACE(name);
  const fs::path d = tmpdir(name);
  std::ofstream(d / "design.toml") << toml;
  const RunResult r = run("synth " + (d / "design.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "t_controller.hpp"));
  fs::remove_all(d);
}

// SYN-10: the binary regenerates the committed header byte for byte, and writes the report.
TEST(SynthCli, ReferenceDesignReproducesCommittedHeader) {
  const fs::path d = tmpdir("ref");
  const RunResult r = run("synth " + std::string(SPINHOLD_SOURCE_DIR) + "/sim/design/reference.toml --out " + d.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(slurp(d / "reference_controller.hpp"),
            slurp(fs::path(SPINHOLD_SOURCE_DIR) / "fsw/hinf/generated/reference_controller.hpp"));
  for (const char* f : {"report.json", "report.md", "sv_plant.svg", "sv_shaped.svg", "sv_loop.svg",
                        "sv_sensitivity.svg", "sv_complementary.svg"}) {
    EXPECT_GT(fs::file_size(d / f), 100u) << f;
  }
  const std::string svg = slurp(d / "sv_loop.svg");  // a whole SVG document: gnuplot finished it
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(slurp(d / "report.json").find("\"epsilon_max\""), std::string::npos);
  fs::remove_all(d);
}

// SYN-20: --plot-format png draws the same five plots as PNG files (and names them in report.md);
// any other format is bad input.
TEST(SynthCli, PlotFormatPng) {
  const fs::path d = tmpdir("png");
  const std::string design = std::string(SPINHOLD_SOURCE_DIR) + "/sim/design/reference.toml";
  const RunResult r = run("synth " + design + " --plot-format png --out " + d.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* stem : {"sv_plant", "sv_shaped", "sv_loop", "sv_sensitivity", "sv_complementary"}) {
    const std::string png = slurp(d / (std::string(stem) + ".png"));
    ASSERT_GT(png.size(), 100u) << stem;
    EXPECT_EQ(png.substr(1, 3), "PNG") << stem;
    EXPECT_FALSE(fs::exists(d / (std::string(stem) + ".svg"))) << stem;
    EXPECT_NE(slurp(d / "report.md").find(std::string(stem) + ".png"), std::string::npos) << stem;
  }
  const RunResult bad = run("synth " + design + " --plot-format jpeg --out " + (d / "bad").string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--plot-format"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(d / "bad"));
  fs::remove_all(d);
}

// Every number of a and b agrees to |a − b| ≤ 1e-6 |b| + 1e-12, every string and key exactly.
void expect_same_report(const nlohmann::json& a, const nlohmann::json& b, const std::string& where) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>();
    const double y = b.get<double>();
    EXPECT_LE(std::abs(x - y), 1e-6 * std::abs(y) + 1e-12) << where << ": " << x << " vs committed " << y;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << where;
  if (a.is_object()) {
    for (const auto& [k, v] : b.items()) {
      ASSERT_TRUE(a.contains(k)) << where << "." << k << " missing";
      expect_same_report(a[k], v, where + "." + k);
    }
    EXPECT_EQ(a.size(), b.size()) << where << ": keys differ";
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (std::size_t i = 0; i < a.size(); ++i) expect_same_report(a[i], b[i], where + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

// SYN-18: the committed report of the reference design (docs/design/reference/) is what synth
// writes today, so that it cannot go stale. To regenerate:
//   spinhold synth sim/design/reference.toml --out docs/design/reference
TEST(SynthCli, CommittedReferenceReportIsCurrent) {
#if defined(__clang__)
  // The committed report is the GCC build's; clang's rounding moves the dispersions' worst |z|
  // (0.998195, 1.8e-3 from instability) by ~1e-6, beyond this comparison's 1e-6.
  GTEST_SKIP() << "the committed report is written by the GCC build";
#endif
  const fs::path d = tmpdir("ref_report");
  const RunResult r = run("synth " + std::string(SPINHOLD_SOURCE_DIR) + "/sim/design/reference.toml --out " + d.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path committed = fs::path(SPINHOLD_SOURCE_DIR) / "docs/design/reference";
  expect_same_report(nlohmann::json::parse(slurp(d / "report.json")),
                     nlohmann::json::parse(slurp(committed / "report.json")), "report.json");
  // report.md holds the same numbers to fewer digits; its text must match as well.
  EXPECT_EQ(slurp(d / "report.md"), slurp(committed / "report.md"))
      << "regenerate: spinhold synth sim/design/reference.toml --out docs/design/reference";
  fs::remove_all(d);
}

// SYN-14: bad input, exit status 2 and a message that says which and why.
TEST(SynthCli, BadInertia) {
  expect_bad("nonsym", design("[[5.5e8, 1e7, 0], [0, 5.75e8, 0], [0, 0, 1.5e8]]"), "not symmetric");
  expect_bad("nonpd", design("[[5.5e8, 0, 0], [0, -5.75e8, 0], [0, 0, 1.5e8]]"), "not positive definite");
  expect_bad("triangle", design("[[1e8, 0, 0], [0, 1e8, 0], [0, 0, 5e8]]"), "triangle inequality");
  expect_bad("shape", design("[[1, 0], [0, 1]]"), "plant.inertia_kgm2");
}

TEST(SynthCli, BadWeightsAndSampling) {
  expect_bad("wc0", design(kGoodInertia, "crossover_radps = 0.0"), "weights.crossover_radps: must be > 0");
  expect_bad("wcneg", design(kGoodInertia, "crossover_radps = -1.0"), "must be > 0");
  expect_bad("slow", design(kGoodInertia, "crossover_radps = 5.0"), "too slow for the crossover");
  expect_bad("gamma", design(kGoodInertia, "", "[synthesis]\ngamma_factor = 1.0\n"), "gamma_factor: must be > 1");
  expect_bad("undetectable", design(kGoodInertia, "w2 = [[1, 0, 0], [0, 1, 0], [0, 0, 0]]"), "not detectable");
  expect_bad("typo", design(kGoodInertia, "crosover_radps = 0.02"), "unknown key");
  expect_bad("syntax", "name = \n", "TOML syntax error");
}

TEST(SynthCli, IllConditionedRiccati) {
  // A crossover 10^5 times below the gyroscopic dynamics: the Riccati solves lose accuracy
  // (residual ~1e-9) and the design is refused rather than written.
  expect_bad("illcond", design(kGoodInertia, "crossover_radps = 1e-9"), "ill-conditioned");
}

TEST(SynthCli, MissingFile) {
  const RunResult r = run("synth /nonexistent/design.toml --out /tmp/x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cannot open design file"), std::string::npos) << r.output;
}

}  // namespace
