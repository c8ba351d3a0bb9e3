#include "sim/scenario/scenario.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/scenario/parse_toml.hpp"
#include "sim/scenario/reader.hpp"
#include "sim/scenario/events.hpp"
#include "sim/scenario/sim_sections.hpp"
#include "sim/scenario/validate.hpp"

namespace spinhold::scenario {

namespace {

std::string positive_reason(double v) { return "must be positive (got " + format_number(v) + ")"; }

// Supported magnitudes (docs/scenario.md, "Ranges"): far beyond any asteroid job, far inside
// what the model's sums of products can hold without overflow.
constexpr Range kLength{1e5, 0.0, "m"};
constexpr Range kDensity{1e5, 0.0, "kg/m^3"};
constexpr Range kMass{1e15, 0.0, "kg"};
constexpr Range kInertia{1e25, 0.0, "kg m^2"};
constexpr Range kTime{1e9, 0.0, "s"};
constexpr Range kDuration{1e9, 1e-3, "s"};
constexpr Range kSpeed{1e3, 0.0, "m/s"};
constexpr Range kAccel{1e3, 0.0, "m/s^2"};
constexpr Range kRate{10.0, 0.0, "rad/s"};

void read_meta(TableReader& root, Scenario& s) {
  if (auto t = root.table("scenario", false)) {
    if (auto v = t->string("name", s.name)) s.name = *v;
    if (auto v = t->string("description", std::string())) s.description = *v;
    t->finish();
  }
}

void read_body(TableReader& root, massprops::Body& body) {
  auto t = root.table("body");
  if (!t) return;
  auto boxes = t->tables("box");
  if (boxes.size() > static_cast<std::size_t>(massprops::kMaxBoxes)) {
    t->fail("box", "at most " + std::to_string(massprops::kMaxBoxes) + " boxes, got " +
                       std::to_string(boxes.size()));
  }
  int n = 0;
  for (auto& b : boxes) {
    const auto lo = b.vec3("min_m", kLength);
    const auto hi = b.vec3("max_m", kLength);
    const auto rho = b.number("density_kgpm3", kDensity);
    b.finish();
    if (n < massprops::kMaxBoxes) {
      auto& box = body.boxes[static_cast<std::size_t>(n)];
      box.min_m = lo.value_or(Vec3::Zero());
      box.max_m = hi.value_or(Vec3::Zero());
      box.density_kgpm3 = rho.value_or(0.0);
      ++n;
    }
  }
  body.box_count = n;
  t->finish();
}

void read_lander(TableReader& root, massprops::Lander& lander) {
  auto t = root.table("lander");
  if (!t) return;
  if (auto m = t->number("mass_kg", kMass)) lander.mass_kg = *m;
  if (auto c = t->vec3("center_m", kLength)) lander.center_m = *c;
  if (auto j = t->mat3("inertia_kgm2", kInertia)) lander.inertia_about_center_kgm2 = *j;
  t->finish();
}

void read_drill(TableReader& root, massprops::Drill& drill) {
  auto t = root.table("drill");
  if (!t) return;
  if (auto r = t->number("radius_m", kLength)) drill.radius_m = *r;
  if (auto z = t->number("bottom_z_m", kLength)) drill.bottom_z_m = *z;
  t->finish();
}

void read_transfer(TableReader& root, massprops::Transfer& tr) {
  auto t = root.table("transfer");
  if (!t) return;
  if (auto p = t->vec3("store_m", kLength)) tr.store_m = *p;
  if (auto p = t->vec3("discard_m", kLength)) tr.discard_m = *p;
  if (auto tau = t->number_or("transit_time_s", kDefaultTransitTime_s, kTime)) tr.transit_time_s = *tau;
  t->finish();
}

void read_profiles(TableReader& root, massprops::ProfileParams& p, double& start_s) {
  auto t = root.table("profile");
  if (!t) return;
  if (auto c = t->table("core")) {
    if (auto v = c->number_or("t_start_s", 0.0, kTime)) {
      c->check(*v >= 0.0, "t_start_s", "must not be negative (got " + format_number(*v) + ")");
      start_s = *v;
    }
    if (auto v = c->number("duration_s", kDuration)) p.duration_s = *v;
    if (auto v = c->number_or("v0_mps", 0.0, kSpeed)) p.start_rate_mps = *v;
    if (auto v = c->number_or("a0_mps2", 0.0, kAccel)) p.start_accel_mps2 = *v;
    c->finish();
  }
  if (auto a = t->table("alpha")) {
    if (auto v = a->number("alpha0")) p.alpha_start = *v;
    if (auto v = a->number_or("alpha1", 1.0)) p.alpha_end = *v;
    a->finish();
  }
  t->finish();
}

void read_spin(TableReader& root, Spin& spin, SpinRequest& request) {
  auto t = root.table("spin");
  if (!t) return;
  const bool explicit_form = t->has("omega0_radps");
  const bool principal_form = t->has("principal_axis") || t->has("rate_radps");
  if (explicit_form && principal_form) {
    t->fail("omega0_radps",
            "give either omega0_radps or principal_axis with rate_radps, not both");
  } else if (!explicit_form && !principal_form) {
    root.fail("spin",
              "needs omega0_radps = [x, y, z], or principal_axis = \"max\"|\"intermediate\"|"
              "\"min\" with rate_radps");
  }
  if (explicit_form) {
    if (auto w = t->vec3("omega0_radps", kRate)) spin.omega0_radps = *w;
  } else if (principal_form) {
    if (auto name = t->string("principal_axis")) {
      if (*name == "max") {
        spin.principal_axis = PrincipalAxis::kMax;
      } else if (*name == "intermediate") {
        spin.principal_axis = PrincipalAxis::kIntermediate;
      } else if (*name == "min") {
        spin.principal_axis = PrincipalAxis::kMin;
      } else {
        t->fail("principal_axis",
                "must be \"max\", \"intermediate\" or \"min\" (got \"" + *name + "\")");
      }
    }
    if (auto w = t->number("rate_radps", kRate)) {
      t->check(*w > 0.0, "rate_radps", positive_reason(*w));
      request.rate_radps = *w;
    }
    if (auto v = t->number_or("nutation_rad", 0.0)) {
      if (t->check(*v >= 0.0 && *v <= 1.5, "nutation_rad",
                   "the tilt off the principal axis must be in [0, 1.5] rad (got " +
                       format_number(*v) + ")"))
        request.nutation_rad = *v;
    }
    if (auto v = t->number_or("nutation_phase_rad", 0.0)) request.nutation_phase_rad = *v;
    if (t->has("toward")) {
      if (auto d = t->vec3("toward", kLength)) {
        if (t->check(d->norm() > 0.0, "toward", "must not be the zero vector")) {
          request.toward = *d;
        }
      }
    }
  }
  t->finish();
}

void read_run(TableReader& root, Run& run) {
  auto t = root.table("run");
  if (!t) return;
  if (auto v = t->number("duration_s", kDuration)) {
    t->check(*v > 0.0, "duration_s", positive_reason(*v));
    run.duration_s = *v;
  }
  t->finish();
}

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = name.rfind(".toml");
  if (dot != std::string::npos && dot + 5 == name.size()) name.resize(dot);
  return name;
}

// Problems in file order (a missing key is reported at its table, an unknown one at itself).
[[noreturn]] void fail(const std::string& file, const Diagnostics& diag) {
  std::vector<Diagnostic> list = diag.list();
  std::stable_sort(list.begin(), list.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  throw ScenarioError(file, std::move(list));
}

}  // namespace

Scenario parse_scenario(std::string_view toml_text, const std::string& source_name) {
  toml::table doc = parse_toml(toml_text, source_name);

  Scenario s;
  s.file = source_name;
  s.name = base_name(source_name);
  SpinRequest spin_request;
  Diagnostics diag;
  TableReader root(doc, "", diag);
  read_meta(root, s);
  read_body(root, s.config.body);
  read_lander(root, s.config.lander);
  read_drill(root, s.config.drill);
  read_transfer(root, s.config.transfer);
  read_profiles(root, s.profile, s.profile_start_s);
  read_spin(root, s.spin, spin_request);
  read_run(root, s.run);
  read_sim_sections(root, s.sim, source_name, s.run.duration_s);
  read_events(root, s.sim.params.gyro, s.sim.params.events);
  root.finish();
  if (!diag.empty()) fail(source_name, diag);

  // The file is well formed; now the physics: does this describe a drill, body and profiles
  // the mass-property model accepts?
  check_physics(s, spin_request, diag);
  if (!diag.empty()) fail(source_name, diag);
  return s;
}

Scenario load_scenario(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path, {Diagnostic{"", 0, 0, "is a directory, not a scenario file"}});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ScenarioError(path, {Diagnostic{"", 0, 0,
                                          std::string("cannot read scenario file (") +
                                              std::strerror(errno) + ")"}});
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw ScenarioError(path, {Diagnostic{"", 0, 0, "cannot read scenario file (read error)"}});
  }
  return parse_scenario(text.str(), path);
}

}  // namespace spinhold::scenario
