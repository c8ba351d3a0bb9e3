// Campaign files, draws and resolved runs (docs/sdd/campaign.md).
#include <limits>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/campaign/resolve.hpp"
#include "sim/campaign/spec.hpp"
#include "sim/scenario/error.hpp"

namespace cp = spinhold::campaign;

namespace {

// Campaign text as if it were in sim/campaigns/ (its relative paths resolve from there).
const std::string kName = std::string(SPINHOLD_SOURCE_DIR) + "/sim/campaigns/test.toml";
const std::string kHead =
    "[campaign]\nname = \"t\"\nseed = 7\nruns = 10\nscenario = \"../scenarios/reference.toml\"\n";

cp::Campaign parse(const std::string& body) { return cp::parse_campaign(kHead + body, kName); }

// The message of the ScenarioError a text gives ("" if none).
std::string error_of(const std::string& body) {
  try {
    (void)parse(body);
  } catch (const spinhold::scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

struct Moments {
  double mean{0.0}, var{0.0}, min{std::numeric_limits<double>::infinity()}, max{-std::numeric_limits<double>::infinity()};
};
Moments moments(const cp::Distribution& d, int n, std::uint64_t seed) {
  spinhold::simulator::Rng rng(seed);
  Moments m;
  double s = 0.0, s2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = cp::draw(d, rng);
    s += x;
    s2 += x * x;
    m.min = std::min(m.min, x);
    m.max = std::max(m.max, x);
  }
  m.mean = s / n;
  m.var = s2 / n - m.mean * m.mean;
  return m;
}

}  // namespace

// CMP-05: uniform on [a, b]: within bounds, mean (a+b)/2 and variance (b-a)^2/12 within five
// standard errors.
TEST(CampaignDraw, UniformMomentsAndBounds) {
  cp::Distribution d{cp::DistKind::kUniform, 0.7, 1.3};
  const int n = 200000;
  const Moments m = moments(d, n, 1);
  EXPECT_GE(m.min, 0.7);
  EXPECT_LT(m.max, 1.3);
  const double var = 0.36 / 12.0;
  EXPECT_NEAR(m.mean, 1.0, 5.0 * std::sqrt(var / n));
  // Var of the sample variance of a uniform: (mu4 - sigma^4)/n, mu4 = (b-a)^4/80.
  EXPECT_NEAR(m.var, var, 5.0 * std::sqrt((std::pow(0.6, 4) / 80.0 - var * var) / n));
}

// CMP-05: a normal truncated to [mean - sigma, mean + 2 sigma] stays inside it, and its mean
// is that of the truncated normal (closed form: mu + sigma (phi(a) - phi(b)) / (Phi(b) - Phi(a))).
TEST(CampaignDraw, TruncatedNormalMeanAndBounds) {
  cp::Distribution d{cp::DistKind::kNormal, 2.0, 0.5, 1.5, 3.0};
  const int n = 200000;
  const Moments m = moments(d, n, 2);
  EXPECT_GE(m.min, 1.5);
  EXPECT_LE(m.max, 3.0);
  auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI); };
  auto Phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double a = -1.0, b = 2.0;
  const double mean = 2.0 + 0.5 * (phi(a) - phi(b)) / (Phi(b) - Phi(a));
  EXPECT_NEAR(m.mean, mean, 5.0 * 0.5 / std::sqrt(n));
}

// CMP-05: log-uniform on [a, b]: log x is uniform on [log a, log b].
TEST(CampaignDraw, LogUniformIsUniformInTheLog) {
  cp::Distribution d{cp::DistKind::kLogUniform, 1e-8, 1e-6};
  spinhold::simulator::Rng rng(3);
  const int n = 100000;
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = cp::draw(d, rng);
    ASSERT_GE(x, 1e-8 * (1 - 1e-12));
    ASSERT_LE(x, 1e-6 * (1 + 1e-12));
    s += std::log10(x);
  }
  EXPECT_NEAR(s / n, -7.0, 5.0 * (2.0 / std::sqrt(12.0)) / std::sqrt(n));
}

// CMP-05: uniform-int on {1, 2, 3}: each value, each about a third (binomial bounds).
TEST(CampaignDraw, UniformIntCoversEachValueEqually) {
  cp::Distribution d{cp::DistKind::kUniformInt, 1.0, 3.0};
  spinhold::simulator::Rng rng(4);
  const int n = 30000;
  int count[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const double x = cp::draw(d, rng);
    ASSERT_TRUE(x == 1.0 || x == 2.0 || x == 3.0) << x;
    ++count[static_cast<int>(x) - 1];
  }
  const double sd = std::sqrt(n * (1.0 / 3.0) * (2.0 / 3.0));
  for (int c : count) EXPECT_NEAR(c, n / 3.0, 5.0 * sd);
}

// CMP-02: bad files name file:line, the key and why.
TEST(CampaignFile, UnknownKeyInvertedRangeNegativeSigmaAreReported) {
  const std::string unknown = error_of(
      "[[dispersion]]\nscenario = \"spin.rate_radps\"\ndist = \"uniform\"\nmin = 1\nmax = 2\n"
      "maxi = 3\n");
  EXPECT_NE(unknown.find("test.toml:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("dispersion[0].maxi"), std::string::npos) << unknown;
  // The campaign's own keys are listed in its own document, not the scenario's.
  EXPECT_NE(unknown.find("docs/campaign.md lists the keys"), std::string::npos) << unknown;
  const std::string inverted = error_of(
      "[[dispersion]]\nscenario = \"spin.rate_radps\"\ndist = \"uniform\"\nmin = 2\nmax = 1\n");
  EXPECT_NE(inverted.find("test.toml:10:"), std::string::npos) << inverted;
  EXPECT_NE(inverted.find("dispersion[0].max: inverted range"), std::string::npos) << inverted;
  const std::string sigma = error_of(
      "[[dispersion]]\nscenario = \"spin.rate_radps\"\ndist = \"normal\"\nmean = 1\n"
      "sigma = -1\n");
  EXPECT_NE(sigma.find("dispersion[0].sigma: must not be negative"), std::string::npos) << sigma;
  const std::string path = error_of(
      "[[dispersion]]\nscenario = \"lander.mass_kgg\"\napply = \"scale\"\ndist = \"fixed\"\n"
      "value = 1\n");
  EXPECT_NE(path.find("dispersion[0].scenario: no such key"), std::string::npos) << path;
  const std::string top = error_of("[campaign2]\n");
  EXPECT_NE(top.find("campaign2"), std::string::npos) << top;
}

// CMP-04, CMP-06: run k's draws depend only on (seed, k); the resolved scenario carries them
// (scale, offset per axis, matrix scale, FSW key) and re-reads to the same values.
TEST(CampaignResolve, DrawsDependOnSeedAndIndexOnlyAndReachTheScenario) {
  const std::string body =
      "[[dispersion]]\nscenario = \"body.box[1].density_kgpm3\"\napply = \"scale\"\n"
      "dist = \"uniform\"\nmin = 0.7\nmax = 1.3\n"
      "[[dispersion]]\nscenario = \"lander.center_m\"\napply = \"offset\"\n"
      "dist = \"uniform\"\nmin = [-0.1, -0.2, -0.3]\nmax = [0.1, 0.2, 0.3]\n"
      "[[dispersion]]\nscenario = \"lander.inertia_kgm2\"\napply = \"scale\"\n"
      "dist = \"uniform\"\nmin = 0.8\nmax = 1.2\n"
      "[[dispersion]]\nfsw = \"body.box.1.density_kgpm3\"\napply = \"scale\"\n"
      "dist = \"normal\"\nmean = 1\nsigma = 0.05\nmin = 0.9\nmax = 1.1\n"
      "[[dispersion]]\nscenario = \"thrusters.latency_cycles\"\ndist = \"uniform-int\"\n"
      "min = 1\nmax = 3\n";
  const cp::Campaign c = parse(body);
  ASSERT_EQ(cp::drawn_columns(c).size(), 7u);
  const cp::ResolvedRun a = cp::resolve_run(c, 3);
  const cp::ResolvedRun b = cp::resolve_run(parse(body), 3);  // another campaign object
  const cp::ResolvedRun other = cp::resolve_run(c, 4);
  ASSERT_EQ(a.drawn, b.drawn);
  EXPECT_NE(a.drawn, other.drawn);
  EXPECT_EQ(a.scenario_toml, b.scenario_toml);
  const auto& box = a.scenario.config.body.boxes[1];
  EXPECT_EQ(box.density_kgpm3, 5000.0 * a.drawn[0]);
  EXPECT_EQ(a.scenario.config.lander.center_m.x(), 0.5 + a.drawn[1]);
  EXPECT_EQ(a.scenario.config.lander.center_m.z(), 0.75 + a.drawn[3]);
  EXPECT_LE(std::fabs(a.drawn[3]), 0.3);
  EXPECT_GT(std::fabs(a.drawn[3]), 0.0);
  EXPECT_EQ(a.scenario.config.lander.inertia_about_center_kgm2(1, 1), 3333.0 * a.drawn[4]);
  EXPECT_EQ(a.config.prior.body.boxes[1].density_kgpm3, 5000.0 * a.drawn[5]);
  EXPECT_EQ(a.scenario.sim.params.thrusters.latency_cycles, static_cast<int>(a.drawn[6]));
  // The text re-reads to the same scenario (the numbers round-trip exactly).
  const auto again = spinhold::scenario::parse_scenario(a.scenario_toml, "again.toml");
  EXPECT_EQ(again.config.body.boxes[1].density_kgpm3, box.density_kgpm3);
  EXPECT_EQ(again.sim.params.seed, a.scenario.sim.params.seed);
  EXPECT_NE(a.scenario.sim.params.seed, other.scenario.sim.params.seed);
}
