// Scenario parser: every class of bad input gets a message naming file, key, position and
// reason (SC-05..SC-12); valid files give exactly the values written (SC-01..SC-04).
#include <algorithm>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/scenario/error.hpp"
#include "sim/scenario/scenario.hpp"

namespace spinhold::scenario {
namespace {

std::string reference_text() {
  std::ifstream in(SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The reference file with the first occurrence of `from` replaced by `to` (which must exist).
std::string edited(const std::string& from, const std::string& to) {
  std::string t = reference_text();
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in reference.toml";
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

// Parsing must fail and the message must contain every one of `parts`.
void expect_error(const std::string& text, std::initializer_list<std::string> parts) {
  try {
    (void)parse_scenario(text, "bad.toml");
    ADD_FAILURE() << "accepted a bad scenario; expected: " << *parts.begin();
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.file(), "bad.toml");
    EXPECT_FALSE(e.diagnostics().empty());
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg << "\n  lacks: " << p;
  }
}

// SC-01: the reference file parses into the values written in it.
TEST(ScenarioParse, ReferenceValues) {
  const Scenario s = parse_scenario(reference_text(), "reference.toml");
  EXPECT_EQ(s.name, "reference");
  ASSERT_EQ(s.config.body.box_count, 4);
  EXPECT_EQ(s.config.body.boxes[0].min_m, Vec3(-8, -5, -20));
  EXPECT_EQ(s.config.body.boxes[0].max_m, Vec3(0, 3, 0));
  EXPECT_EQ(s.config.body.boxes[0].density_kgpm3, 7500.0);
  EXPECT_EQ(s.config.body.boxes[3].min_m, Vec3(-8, -5, -24));
  EXPECT_EQ(s.config.body.boxes[3].density_kgpm3, 3000.0);
  EXPECT_EQ(s.config.lander.mass_kg, 5000.0);
  EXPECT_EQ(s.config.lander.center_m, Vec3(0.5, 0.25, 0.75));
  EXPECT_EQ(s.config.lander.inertia_about_center_kgm2, 3333.0 * Mat3::Identity());
  EXPECT_EQ(s.config.drill.radius_m, 1.5);
  EXPECT_EQ(s.config.drill.bottom_z_m, -22.0);
  EXPECT_EQ(s.config.transfer.store_m, Vec3(-2, -2, 1));
  EXPECT_EQ(s.config.transfer.discard_m, Vec3(1, 1, 2));
  EXPECT_EQ(s.config.transfer.transit_time_s, 30.0);
  EXPECT_EQ(s.profile_start_s, 0.0);
  EXPECT_EQ(s.profile.duration_s, 1200.0);
  EXPECT_EQ(s.profile.start_rate_mps, 0.0);
  EXPECT_EQ(s.profile.start_accel_mps2, 0.0);
  EXPECT_EQ(s.profile.alpha_start, 0.1);
  EXPECT_EQ(s.profile.alpha_end, 1.0);  // default
  EXPECT_EQ(s.run.duration_s, 1200.0);
  ASSERT_TRUE(s.spin.principal_axis.has_value());
  EXPECT_EQ(*s.spin.principal_axis, PrincipalAxis::kMax);
}

// Inertia about G at t = 0 of boxes plus lander, by an independent route: box moments in
// closed form (centroid + (m/12) diag(b^2 + c^2, ...)), parallel-axis theorem.
Mat3 inertia_G0(const massprops::Config& c) {
  double m = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 I_D = Mat3::Zero();
  auto add_point_like = [&](double mass, const Vec3& at, const Mat3& own) {
    m += mass;
    first += mass * at;
    I_D += own + mass * (at.squaredNorm() * Mat3::Identity() - at * at.transpose());
  };
  for (int i = 0; i < c.body.box_count; ++i) {
    const auto& b = c.body.boxes[static_cast<std::size_t>(i)];
    const Vec3 e = b.max_m - b.min_m;
    const double mb = b.density_kgpm3 * e.prod();
    const Vec3 own = mb / 12.0 * Vec3(e.y() * e.y() + e.z() * e.z(), e.x() * e.x() + e.z() * e.z(),
                                      e.x() * e.x() + e.y() * e.y());
    add_point_like(mb, 0.5 * (b.min_m + b.max_m), own.asDiagonal());
  }
  add_point_like(c.lander.mass_kg, c.lander.center_m, c.lander.inertia_about_center_kgm2);
  const Vec3 g = first / m;
  return I_D - m * (g.squaredNorm() * Mat3::Identity() - g * g.transpose());
}

// SC-02: a principal-axis spin is rate * the unit eigenvector of I_G0 for the asked moment,
// with the documented sign.
TEST(ScenarioParse, PrincipalAxisSpin) {
  const double rate = 8.726289532212416e-4;
  Vec3 w[3];
  const char* names[] = {"min", "intermediate", "max"};
  for (int k = 0; k < 3; ++k) {
    const Scenario s = parse_scenario(
        edited("principal_axis = \"max\"", std::string("principal_axis = \"") + names[k] + "\""),
        "x.toml");
    w[k] = s.spin.omega0_radps;
    const Mat3 I = inertia_G0(s.config);
    EXPECT_NEAR(w[k].norm(), rate, 1e-15) << names[k];
    // An eigenvector: I w parallel to w.
    EXPECT_LT((I * w[k]).cross(w[k]).norm(), 1e-9 * (I * w[k]).norm() * w[k].norm()) << names[k];
    Eigen::Index big = 0;
    w[k].cwiseAbs().maxCoeff(&big);
    EXPECT_GT(w[k](big), 0.0) << names[k];
  }
  const Mat3 I = inertia_G0(parse_scenario(reference_text(), "r.toml").config);
  const auto rayleigh = [&](const Vec3& v) { return v.dot(I * v) / v.squaredNorm(); };
  EXPECT_LT(rayleigh(w[0]), rayleigh(w[1]));
  EXPECT_LT(rayleigh(w[1]), rayleigh(w[2]));
  // Reference note, section 9: principal moments of I_G0 are 1.496e8, 5.518e8, 5.757e8.
  EXPECT_NEAR(rayleigh(w[0]), 1.496e8, 0.001e8);
  EXPECT_NEAR(rayleigh(w[1]), 5.518e8, 0.001e8);
  EXPECT_NEAR(rayleigh(w[2]), 5.757e8, 0.001e8);
  // `toward` chooses the other sign.
  const Scenario flipped = parse_scenario(
      edited("rate_radps", "toward = [" + std::to_string(-w[2].x()) + ", " +
                               std::to_string(-w[2].y()) + ", " + std::to_string(-w[2].z()) +
                               "]\nrate_radps"),
      "x.toml");
  EXPECT_LT((flipped.spin.omega0_radps + w[2]).norm(), 1e-18);
}

// SC-02: a nutating spin: omega0 keeps the rate and leaves the principal axis by
// nutation_rad, toward cos(phase) e_a + sin(phase) e_b (the other two principal axes in
// ascending order of moment); out of [0, 1.5] rad it is refused at its key.
TEST(ScenarioParse, NutatingSpinTiltsOffThePrincipalAxis) {
  const double rate = 8.726289532212416e-4;
  const Scenario steady = parse_scenario(reference_text(), "r.toml");
  const Mat3 I = inertia_G0(steady.config);
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
  const Vec3 axis = steady.spin.omega0_radps.normalized();
  for (const double phase : {0.0, 1.5707963267948966}) {
    const Scenario s = parse_scenario(
        edited("rate_radps", "nutation_rad = 0.05\nnutation_phase_rad = " +
                                 std::to_string(phase) + "\nrate_radps"),
        "n.toml");
    const Vec3 w = s.spin.omega0_radps;
    EXPECT_NEAR(w.norm(), rate, 1e-18);
    EXPECT_NEAR(std::acos(w.normalized().dot(axis)), 0.05, 1e-12);
    // The tilt lies along e_a (phase 0) or e_b (phase pi/2): nothing along the other one.
    const Vec3 other = eig.eigenvectors().col(phase == 0.0 ? 1 : 0);
    EXPECT_LT(std::abs(w.normalized().dot(other)), 1e-6) << phase;
    // Not principal: I w is not parallel to w.
    EXPECT_GT((I * w).cross(w).norm(), 1e-3 * (I * w).norm() * w.norm());
  }
  expect_error(edited("rate_radps", "nutation_rad = 2.0\nrate_radps"),
               {"spin.nutation_rad: the tilt off the principal axis must be in [0, 1.5] rad"});
}

// SC-02: a repeated principal moment makes the axis ambiguous: reported, not guessed.
TEST(ScenarioErrors, AmbiguousPrincipalAxis) {
  // One cube of uniform density centred under the mouth, no lander: I_G = k 1.
  const std::string cube = R"(
[[body.box]]
min_m = [-2.0, -2.0, -4.0]
max_m = [2.0, 2.0, 0.0]
density_kgpm3 = 3000.0
[lander]
mass_kg = 0.0
center_m = [0.0, 0.0, 0.0]
inertia_kgm2 = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
[drill]
radius_m = 0.5
bottom_z_m = -3.0
[transfer]
store_m = [1.0, 1.0, 0.0]
discard_m = [-1.0, 1.0, 0.0]
[profile.core]
duration_s = 100.0
[profile.alpha]
alpha0 = 0.5
[spin]
principal_axis = "max"
rate_radps = 1e-3
[run]
duration_s = 100.0
)";
  expect_error(cube, {"bad.toml:21:18: spin.principal_axis: the initial inertia about G has a "
                      "repeated principal moment"});
  std::string ok = cube;
  const std::string principal = "principal_axis = \"max\"\nrate_radps = 1e-3";
  ok.replace(ok.find(principal), principal.size(), "omega0_radps = [0.0, 0.0, 1e-3]");
  EXPECT_EQ(parse_scenario(ok, "ok.toml").spin.omega0_radps, Vec3(0, 0, 1e-3));
}

// SC-03: defaults are the documented ones (transit 30 s, v0 = a0 = 0, t_start 0, name = file).
TEST(ScenarioParse, Defaults) {
  std::string t = edited("transit_time_s = 30.0\n", "");
  t = t.replace(t.find("name = \"reference\"\n"), 19, "");
  t = t.replace(t.find("t_start_s = 0.0\n"), 16, "");
  t = t.replace(t.find("v0_mps = 0.0\n"), 13, "");
  const Scenario s = parse_scenario(t, "some/dir/other.toml");
  EXPECT_EQ(s.name, "other");
  EXPECT_EQ(s.config.transfer.transit_time_s, kDefaultTransitTime_s);
  EXPECT_GT(kDefaultTransitTime_s, 0.0);
  EXPECT_EQ(s.profile_start_s, 0.0);
  EXPECT_EQ(s.profile.start_rate_mps, 0.0);
}

// SC-04: an explicit omega0 is taken as written; integers are accepted as numbers.
TEST(ScenarioParse, ExplicitSpinAndIntegers) {
  std::string t = edited("principal_axis = \"max\"\n", "omega0_radps = [1, -2, 3e-4]\n");
  t = t.replace(t.find("rate_radps"), 10, "# rate_radps");
  t = t.replace(t.find("mass_kg = 5000.0"), 16, "mass_kg = 5000");
  const Scenario s = parse_scenario(t, "x.toml");
  EXPECT_FALSE(s.spin.principal_axis.has_value());
  EXPECT_EQ(s.spin.omega0_radps, Vec3(1, -2, 3e-4));
  EXPECT_EQ(s.config.lander.mass_kg, 5000.0);
}

// SC-05: malformed TOML names the position.
TEST(ScenarioErrors, MalformedToml) {
  expect_error(edited("[lander]", "[lander"), {"bad.toml:", "malformed TOML"});
  expect_error(edited("mass_kg = 5000.0", "mass_kg = 5000.0.0"), {"bad.toml:", "malformed TOML"});
}

// SC-06: unknown keys and unknown sections are errors, with a hint when a key is close.
TEST(ScenarioErrors, UnknownKeys) {
  expect_error(edited("mass_kg = 5000.0", "mas_kg = 5000.0"),
               {"lander.mas_kg: unknown key (did you mean 'mass_kg'?)",
                "lander.mass_kg: missing required key"});
  expect_error(edited("[run]", "[propulsion]\ncount = 8\n\n[run]"), {"propulsion: unknown table"});
  expect_error(edited("density_kgpm3 = 5000.0", "density_kgpm3 = 5000.0\ncolour = \"red\""),
               {"body.box[1].colour: unknown key"});
  expect_error(edited("alpha0 = 0.1", "alpha0 = 0.1\nalpha2 = 1.0"),
               {"profile.alpha.alpha2: unknown key (did you mean 'alpha0'?)"});
}

// SC-07: missing required keys and tables are named.
TEST(ScenarioErrors, MissingFields) {
  expect_error(edited("radius_m = 1.5\n", ""), {"bad.toml:", "drill.radius_m: missing required key"});
  expect_error(edited("[drill]", "[drillx]"),
               {"bad.toml: drill: missing required table [drill]", ": drillx: unknown table"});
  expect_error(edited("duration_s = 1200.0\nv0_mps", "v0_mps"),
               {"profile.core.duration_s: missing required key"});
  expect_error(edited("[spin]\nprincipal_axis = \"max\"\nrate_radps", "[spin]\nx"),
               {"spin: needs omega0_radps"});
}

// SC-08: wrong types are named with what was expected and what was found, at the value.
TEST(ScenarioErrors, WrongTypes) {
  expect_error(edited("mass_kg = 5000.0", "mass_kg = \"heavy\""),
               {"lander.mass_kg: expected a number, got a string"});
  expect_error(edited("mass_kg = 5000.0", "mass_kg = true"),
               {"lander.mass_kg: expected a number, got a boolean"});
  expect_error(edited("center_m = [0.5, 0.25, 0.75]", "center_m = [0.5, 0.25]"),
               {"lander.center_m: expected an array of 3 numbers, got an array of 2 elements"});
  expect_error(edited("center_m = [0.5, 0.25, 0.75]", "center_m = [0.5, \"a\", 0.75]"),
               {"lander.center_m[1]: expected a number, got a string"});
  expect_error(edited("[0.0, 3333.0, 0.0],", "[0.0, 3333.0],"),
               {"lander.inertia_kgm2: expected 3 rows of 3 numbers"});
  expect_error(edited("mass_kg = 5000.0", "mass_kg = nan"),
               {"lander.mass_kg: must be a finite number (got nan)"});
  expect_error(edited("radius_m = 1.5", "radius_m = inf"), {"drill.radius_m: must be a finite"});
  expect_error(edited("principal_axis = \"max\"", "principal_axis = \"largest\""),
               {"spin.principal_axis: must be \"max\", \"intermediate\" or \"min\""});
  expect_error(edited("mass_kg = 5000.0", "mass_kg = 5000.0\nmass_kg = 1.0"),
               {"bad.toml:", "malformed TOML"});  // a key defined twice
}

// SC-09: position. A value's problem is reported at line:column of that value.
TEST(ScenarioErrors, LineAndColumn) {
  const std::string t = edited("density_kgpm3 = 5000.0", "density_kgpm3 = -5000.0");
  // Line of the edited value in the reference file.
  const auto at = t.find("density_kgpm3 = -5000.0");
  const int line = 1 + static_cast<int>(std::count(t.begin(), t.begin() + static_cast<long>(at), '\n'));
  expect_error(t, {"bad.toml:" + std::to_string(line) + ":17: body.box[1].density_kgpm3: "
                   "density must be > 0 (got -5000)"});
}

// SC-10: what the mass-property model rejects is reported under the key responsible, with
// the model's reason and the value: non-positive density and radius, z_b0 at or above the
// surface, a drill leaving the body, overlapping boxes, a bad lander, bad profiles.
TEST(ScenarioErrors, PhysicsChecks) {
  expect_error(edited("density_kgpm3 = 7500.0", "density_kgpm3 = 0"),
               {"body.box[0].density_kgpm3: density must be > 0 (got 0)"});
  expect_error(edited("density_kgpm3 = 7500.0", "density_kgpm3 = -7500"),
               {"body.box[0].density_kgpm3: density must be > 0 (got -7500)"});
  expect_error(edited("radius_m = 1.5", "radius_m = 0.0"),
               {"drill.radius_m: drill radius must be > 0 (got 0)"});
  expect_error(edited("radius_m = 1.5", "radius_m = -1.5"),
               {"drill.radius_m: drill radius must be > 0 (got -1.5)"});
  expect_error(edited("bottom_z_m = -22.0", "bottom_z_m = 1.0"),
               {"drill.bottom_z_m: drill bottom must be below the surface (z_b0 < 0) (got 1)"});
  expect_error(edited("bottom_z_m = -22.0", "bottom_z_m = 0"), {"drill.bottom_z_m: drill bottom"});
  // The nearest box edge is 2 m from the axis (x = 2).
  expect_error(edited("radius_m = 1.5", "radius_m = 2.01"),
               {"drill.radius_m: drill cylinder leaves the body laterally"});
  expect_error(edited("max_m = [0.0, 3.0, 0.0]", "max_m = [0.5, 3.0, 0.0]"),
               {"body.box[1]: boxes overlap: body.box[0] and body.box[1] share volume"});
  expect_error(edited("max_m = [0.0, 3.0, 0.0]", "max_m = [-9.0, 3.0, 0.0]"),
               {"body.box[0].max_m: box has min >= max"});
  expect_error(edited("mass_kg = 5000.0", "mass_kg = -1"),
               {"lander.mass_kg: lander mass must be >= 0 (got -1)"});
  expect_error(edited("[0.0, 3333.0, 0.0],", "[0.0, -3333.0, 0.0],"),
               {"lander.inertia_kgm2: lander inertia must be symmetric"});
  expect_error(edited("transit_time_s = 30.0", "transit_time_s = -1"),
               {"transfer.transit_time_s: transit time must be >= 0 (got -1)"});
  expect_error(edited("duration_s = 1200.0\nv0", "duration_s = 0\nv0"),
               {"profile.core.duration_s: profile duration must be > 0 (got 0)"});
  expect_error(edited("alpha0 = 0.1", "alpha0 = 1.5"),
               {"profile.alpha.alpha0: stored fraction must be in [0, 1] (got 1.5)"});
  expect_error(edited("alpha0 = 0.1", "alpha0 = 0.1\nalpha1 = -0.5"),
               {"profile.alpha.alpha1: stored fraction must be in [0, 1] (got -0.5)"});
}

// SC-10: profiles that overshoot the surface or run backwards. The thesis's unscaled v0, a0
// over 20 min from -6 m rise to +2.25 m (reference note, section 2).
TEST(ScenarioErrors, BadProfiles) {
  std::string t = edited("bottom_z_m = -22.0", "bottom_z_m = -6.0");
  t = t.replace(t.find("v0_mps = 0.0"), 12, "v0_mps = 1e-2");
  t = t.replace(t.find("a0_mps2 = 0.0"), 13, "a0_mps2 = 1.5e-4");
  expect_error(t, {"profile.core: drill-bottom profile rises above the surface"});
  expect_error(edited("v0_mps = 0.0", "v0_mps = -1e-3"),
               {"profile.core: drill-bottom profile runs backwards"});
  expect_error(edited("t_start_s = 0.0", "t_start_s = -1"),
               {"profile.core.t_start_s: must not be negative (got -1)"});
}

// SC-10: the run and the spin are checked here (the model knows nothing of them).
TEST(ScenarioErrors, RunAndSpinValues) {
  expect_error(edited("rate_radps = 8.7", "rate_radps = -8.7"), {"spin.rate_radps: must be positive"});
  expect_error(edited("[run]\nduration_s = 1200.0", "[run]\nduration_s = -5"),
               {"run.duration_s: must be positive (got -5)"});
}

// SC-11: several problems in one file are all reported, one per line.
TEST(ScenarioErrors, AllProblemsReported) {
  std::string t = edited("radius_m = 1.5", "radius_m = \"wide\"");
  t = t.replace(t.find("mass_kg = 5000.0"), 16, "mass_kg = [1]");
  try {
    (void)parse_scenario(t, "bad.toml");
    FAIL();
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.diagnostics().size(), 2U) << e.what();
    EXPECT_EQ(e.diagnostics()[0].key, "lander.mass_kg");
    EXPECT_EQ(e.diagnostics()[1].key, "drill.radius_m");
    EXPECT_NE(std::string(e.what()).find('\n'), std::string::npos);
  }
}

// SC-12: the spin is given in exactly one form.
TEST(ScenarioErrors, SpinForms) {
  expect_error(edited("[spin]", "[spin]\nomega0_radps = [1.0, 0.0, 0.0]"),
               {"spin.omega0_radps: give either omega0_radps or principal_axis"});
  expect_error(edited("rate_radps = 8.726289532212416e-4", "toward = [0, 0, 0]\nrate_radps = 1e-3"),
               {"spin.toward: must not be the zero vector"});
}

// SC-13: a missing file, or a directory, is an error naming the path.
TEST(ScenarioErrors, UnreadableFile) {
  try {
    (void)load_scenario("/nonexistent/dir/x.toml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/dir/x.toml: cannot read scenario file (No such file or directory)");
  }
  try {
    (void)load_scenario(SPINHOLD_SOURCE_DIR "/sim/scenarios");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos);
  }
}

// SC-14: too many boxes for the flight-side body description.
TEST(ScenarioErrors, TooManyBoxes) {
  std::string extra;
  for (int i = 0; i < 14; ++i) {
    extra += "[[body.box]]\nmin_m = [-8.0, -5.0, " + std::to_string(-30 - i - 1) +
             ".0]\nmax_m = [2.0, 3.0, " + std::to_string(-30 - i) + ".0]\ndensity_kgpm3 = 1.0\n\n";
  }
  expect_error(edited("[lander]", extra + "[lander]"), {"body.box: at most 16 boxes, got 18"});
}

// SC-17: magnitudes outside the supported ranges are refused (not clamped), so the model
// never computes with values that overflow.
TEST(ScenarioErrors, SupportedRanges) {
  expect_error(edited("store_m = [-2.0, -2.0, 1.0]", "store_m = [-2.0, 1e308, 1.0]"),
               {"transfer.store_m[1]: magnitude outside the supported range (up to 1e+05) m "
                "(got 1e+308)"});
  expect_error(edited("density_kgpm3 = 7500.0", "density_kgpm3 = 7.5e300"),
               {"body.box[0].density_kgpm3: magnitude outside the supported range"});
  expect_error(edited("duration_s = 1200.0\nv0", "duration_s = 1e-9\nv0"),
               {"profile.core.duration_s: magnitude outside the supported range [0.001, 1e+09] s "
                "(got 1e-09)"});
  expect_error(edited("v0_mps = 0.0", "v0_mps = -1e308"),
               {"profile.core.v0_mps: magnitude outside the supported range (up to 1000) m/s"});
  expect_error(edited("rate_radps = 8.726289532212416e-4", "rate_radps = 100.0"),
               {"spin.rate_radps: magnitude outside the supported range (up to 10) rad/s"});
}

// SC-07: an empty file lists every required table.
TEST(ScenarioErrors, EmptyFile) {
  expect_error("", {"bad.toml: body: missing required table [body]",
                    "bad.toml: lander: missing required table", "bad.toml: drill: missing",
                    "bad.toml: transfer: missing", "bad.toml: profile: missing",
                    "bad.toml: spin: missing", "bad.toml: run: missing"});
}

}  // namespace
}  // namespace spinhold::scenario
