// Reading and checking a design file (docs/sdd/synth.md, "Design file"; SYN-02, SYN-14).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/toml/toml.hpp"

#include "fsw/massprops/model.hpp"
#include "sim/scenario/scenario.hpp"
#include "sim/synth/design.hpp"

namespace spinhold::synth {
namespace {

using Eigen::Index;
using Eigen::Matrix3d;
using Eigen::Vector3d;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// ---- TOML reading -------------------------------------------------------------------------

[[noreturn]] void bad(const std::string& source, const std::string& key, const std::string& why) {
  throw SynthError(source + ": " + key + ": " + why);
}

void check_keys(const toml::table& t, const std::string& where, const std::set<std::string>& ok,
                const std::string& source) {
  for (const auto& [k, v] : t) {
    (void)v;
    const std::string key(k.str());
    if (ok.count(key) == 0) {
      bad(source, where.empty() ? key : where + "." + key, "unknown key (misspelt?)");
    }
  }
}

double get_number(const toml::node_view<const toml::node>& n, const std::string& key,
                  const std::string& source) {
  const auto v = n.value<double>();
  if (!v || !(n.is_floating_point() || n.is_integer())) {
    bad(source, key, "must be a number");
  }
  if (!std::isfinite(*v)) {
    bad(source, key, "must be finite");
  }
  return *v;
}

Vector3d get_vec3(const toml::node_view<const toml::node>& n, const std::string& key,
                  const std::string& source) {
  const toml::array* arr = n.as_array();
  if (arr == nullptr || arr->size() != 3) {
    bad(source, key, "must be an array of 3 numbers");
  }
  Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    v(static_cast<Index>(i)) =
        get_number(toml::node_view<const toml::node>(arr->get(i)), key + "[" + std::to_string(i) + "]", source);
  }
  return v;
}

Matrix3d get_mat3(const toml::node_view<const toml::node>& n, const std::string& key,
                  const std::string& source) {
  const toml::array* arr = n.as_array();
  if (arr == nullptr || arr->size() != 3) {
    bad(source, key, "must be a 3x3 array of arrays [[..],[..],[..]]");
  }
  Matrix3d m;
  for (std::size_t i = 0; i < 3; ++i) {
    m.row(static_cast<Index>(i)) =
        get_vec3(toml::node_view<const toml::node>(arr->get(i)), key + "[" + std::to_string(i) + "]", source)
            .transpose();
  }
  return m;
}

const toml::table& get_table(const toml::table& root, const std::string& key, const std::string& source) {
  const toml::table* t = root[key].as_table();
  if (t == nullptr) {
    bad(source, "[" + key + "]", "missing table");
  }
  return *t;
}

// Inertia about G and body rate at t = 0 of a scenario (before any extraction).
void plant_from_scenario(const std::string& path, DesignSpec& s) {
  scenario::Scenario sc;
  try {
    sc = scenario::load_scenario(path);
  } catch (const std::exception& e) {
    throw SynthError(s.source + ": plant.scenario: " + e.what());
  }
  massprops::Model model;
  const massprops::InitResult init = model.init(sc.config);
  if (!init.ok()) {
    throw SynthError(s.source + ": plant.scenario: " + path + ": mass-property model rejects the "
                     "configuration (box " + std::to_string(init.box) + ")");
  }
  s.inertia_kgm2 = model.initial().inertia_G_kgm2;
  s.omega0_radps = sc.spin.omega0_radps;
  s.scenario = path;
}

}  // namespace

// ---- input ----------------------------------------------------------------------------------

DesignSpec parse_design_text(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source;
    if (e.source().begin.line > 0) os << ":" << e.source().begin.line << ":" << e.source().begin.column;
    os << ": TOML syntax error: " << e.description();
    throw SynthError(os.str());
  }
  DesignSpec s;
  s.source = source;
  check_keys(root, "", {"name", "plant", "weights", "discrete", "synthesis"}, source);
  if (auto n = root["name"]; n) {
    const auto v = n.value<std::string>();
    if (!v || !n.is_string()) {
      bad(source, "name", "must be a string");
    }
    s.name = *v;
  }

  const toml::table& plant = get_table(root, "plant", source);
  check_keys(plant, "plant", {"inertia_kgm2", "omega0_radps", "scenario"}, source);
  if (auto sc = plant["scenario"]; sc) {
    if (!sc.is_string()) {
      bad(source, "plant.scenario", "must be a string (path of a scenario file)");
    }
    if (plant["inertia_kgm2"] || plant["omega0_radps"]) {
      bad(source, "plant.scenario", "give either a scenario or inertia_kgm2 + omega0_radps, not both");
    }
    const std::filesystem::path rel(*sc.value<std::string>());
    const std::filesystem::path path = rel.is_absolute() ? rel : std::filesystem::path(source).parent_path() / rel;
    plant_from_scenario(path.string(), s);
  } else {
    if (!plant["inertia_kgm2"]) {
      bad(source, "plant.inertia_kgm2", "missing (3x3 inertia about G, kg m^2)");
    }
    if (!plant["omega0_radps"]) {
      bad(source, "plant.omega0_radps", "missing (body rate at t = 0, rad/s)");
    }
    s.inertia_kgm2 = get_mat3(plant["inertia_kgm2"], "plant.inertia_kgm2", source);
    s.omega0_radps = get_vec3(plant["omega0_radps"], "plant.omega0_radps", source);
  }

  const toml::table& w = get_table(root, "weights", source);
  check_keys(w, "weights",
             {"diagonalizer", "crossover_radps", "integral_corner_radps", "integral_corner_ratio", "w2"},
             source);
  if (auto d = w["diagonalizer"]; d) {
    const auto v = d.value<std::string>();
    if (!v || !d.is_string() || (*v != "inertia" && *v != "svd")) {
      bad(source, "weights.diagonalizer", "must be \"inertia\" or \"svd\"");
    }
    s.diagonalizer = *v == "svd" ? Diagonalizer::kSvd : Diagonalizer::kInertia;
  }
  if (!w["crossover_radps"]) {
    bad(source, "weights.crossover_radps", "missing (crossover ωc, rad/s)");
  }
  s.crossover_radps = get_number(w["crossover_radps"], "weights.crossover_radps", source);
  const bool has_a = static_cast<bool>(w["integral_corner_radps"]);
  const bool has_ratio = static_cast<bool>(w["integral_corner_ratio"]);
  if (has_a == has_ratio) {
    bad(source, "weights.integral_corner_radps",
        "give exactly one of integral_corner_radps (a) or integral_corner_ratio (a/ωc)");
  }
  s.integral_corner_radps =
      has_a ? get_number(w["integral_corner_radps"], "weights.integral_corner_radps", source)
            : get_number(w["integral_corner_ratio"], "weights.integral_corner_ratio", source) *
                  s.crossover_radps;
  if (w["w2"]) {
    s.w2 = get_mat3(w["w2"], "weights.w2", source);
  }

  if (const toml::table* d = root["discrete"].as_table(); d != nullptr) {
    check_keys(*d, "discrete", {"sample_time_s", "computation_delay", "weight_discretisation"}, source);
    if ((*d)["sample_time_s"]) {
      s.sample_time_s = get_number((*d)["sample_time_s"], "discrete.sample_time_s", source);
    }
    if (auto cdl = (*d)["computation_delay"]; cdl) {
      if (!cdl.is_boolean()) {
        bad(source, "discrete.computation_delay", "must be true or false");
      }
      s.computation_delay = *cdl.value<bool>();
    }
    if (auto wd = (*d)["weight_discretisation"]; wd) {
      const auto v = wd.value<std::string>();
      if (!v || !wd.is_string() || (*v != "zoh_shaped_plant" && *v != "tustin")) {
        bad(source, "discrete.weight_discretisation", "must be \"zoh_shaped_plant\" or \"tustin\"");
      }
      s.weight_discretisation =
          *v == "tustin" ? WeightDiscretisation::kTustin : WeightDiscretisation::kZohShapedPlant;
    }
  }
  if (const toml::table* y = root["synthesis"].as_table(); y != nullptr) {
    check_keys(*y, "synthesis", {"gamma_factor"}, source);
    if ((*y)["gamma_factor"]) {
      s.gamma_factor = get_number((*y)["gamma_factor"], "synthesis.gamma_factor", source);
    }
  }
  validate(s);
  return s;
}

DesignSpec parse_design_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw SynthError(path + ": cannot open design file");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_design_text(ss.str(), path);
}

void validate(const DesignSpec& s) {
  const std::string& src = s.source;
  const bool ident = !s.name.empty() && (std::isalpha(static_cast<unsigned char>(s.name[0])) != 0 || s.name[0] == '_') &&
                     s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") == std::string::npos;
  if (!ident) {
    bad(src, "name", "\"" + s.name + "\" is not a C++ identifier (letters, digits, _)");
  }
  const Matrix3d& in = s.inertia_kgm2;
  if (!in.allFinite()) {
    bad(src, "plant.inertia_kgm2", "must be finite");
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      if (std::abs(in(i, j) - in(j, i)) > 1e-9 * in.norm()) {
        bad(src, "plant.inertia_kgm2",
            "is not symmetric: I(" + std::to_string(i) + "," + std::to_string(j) + ") = " + fmt(in(i, j)) +
                " but I(" + std::to_string(j) + "," + std::to_string(i) + ") = " + fmt(in(j, i)));
      }
    }
  }
  const Vector3d ev = Eigen::SelfAdjointEigenSolver<Matrix3d>(0.5 * (in + in.transpose())).eigenvalues();
  if (!(ev(0) > 0.0)) {
    bad(src, "plant.inertia_kgm2",
        "is not positive definite (principal moments " + fmt(ev(0)) + ", " + fmt(ev(1)) + ", " +
            fmt(ev(2)) + " kg m^2)");
  }
  if (ev(0) + ev(1) < ev(2) * (1.0 - 1e-12)) {
    bad(src, "plant.inertia_kgm2",
        "violates the triangle inequality I1 + I2 >= I3 (principal moments " + fmt(ev(0)) + ", " +
            fmt(ev(1)) + ", " + fmt(ev(2)) + "): no rigid body has this inertia");
  }
  if (!s.omega0_radps.allFinite()) {
    bad(src, "plant.omega0_radps", "must be finite");
  }
  if (!(s.crossover_radps > 0.0)) {
    bad(src, "weights.crossover_radps", "must be > 0 (got " + fmt(s.crossover_radps) + ")");
  }
  if (!(s.integral_corner_radps > 0.0 && s.integral_corner_radps < s.crossover_radps)) {
    bad(src, "weights.integral_corner_radps",
        "the integral corner a must satisfy 0 < a < ωc (got a = " + fmt(s.integral_corner_radps) +
            " rad/s, ωc = " + fmt(s.crossover_radps) + " rad/s)");
  }
  if (!s.w2.allFinite()) {
    bad(src, "weights.w2", "must be finite");
  }
  if (!(s.sample_time_s > 0.0)) {
    bad(src, "discrete.sample_time_s", "must be > 0 (got " + fmt(s.sample_time_s) + ")");
  }
  if (s.crossover_radps * s.sample_time_s > kMaxCrossoverTimesT) {
    bad(src, "discrete.sample_time_s",
        "too slow for the crossover: ωc·T = " + fmt(s.crossover_radps * s.sample_time_s) + " > " +
            fmt(kMaxCrossoverTimesT) + " (sampling must be at least 20 times the crossover; lower "
            "ωc or sample faster)");
  }
  if (!(s.gamma_factor > 1.0)) {
    bad(src, "synthesis.gamma_factor",
        "must be > 1 (got " + fmt(s.gamma_factor) + "): the optimal controller (factor 1) is "
        "singular in discrete time and needs descriptor reduction");
  }
}

}  // namespace spinhold::synth
