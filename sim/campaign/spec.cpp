#include "sim/campaign/spec.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "sim/scenario/parse_toml.hpp"
#include "sim/scenario/reader.hpp"

namespace spinhold::campaign {

using scenario::Diagnostic;
using scenario::Diagnostics;
using scenario::format_number;
using scenario::ScenarioError;
using scenario::TableReader;

namespace {

std::string read_text(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, {Diagnostic{"", 0, 0, "cannot read " + what}});
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string relative_to(const std::string& file, const std::string& p) {
  const std::filesystem::path f(p);
  if (f.is_absolute()) return p;
  return (std::filesystem::path(file).parent_path() / f).lexically_normal().string();
}

std::string fsw_value_text(const toml::node& v) {
  auto num = [](const toml::node& n) -> std::optional<double> {
    if (auto i = n.value<std::int64_t>()) return static_cast<double>(*i);
    if (auto d = n.value<double>()) return *d;
    return std::nullopt;
  };
  if (auto s = v.value<std::string>()) return *s;
  if (auto d = num(v)) return format_number(*d);
  std::string out;
  if (const auto* a = v.as_array()) {
    for (const auto& e : *a) {
      const auto d = num(e);
      if (!d) return {};
      append_word(out, format_number(*d));
    }
  }
  return out;
}

// Shape of a scenario value: a number, 3 numbers, or 3 arrays of 3.
std::optional<Shape> shape_of(const toml::node& n) {
  if (n.is_number()) return Shape::kScalar;
  const auto* a = n.as_array();
  if (a == nullptr || a->size() != 3) return std::nullopt;
  if (a->is_homogeneous(toml::node_type::none) && (*a)[0].is_number()) {
    for (const auto& e : *a)
      if (!e.is_number()) return std::nullopt;
    return Shape::kVector;
  }
  for (const auto& e : *a) {
    const auto* row = e.as_array();
    if (row == nullptr || row->size() != 3) return std::nullopt;
    for (const auto& x : *row)
      if (!x.is_number()) return std::nullopt;
  }
  return Shape::kMatrix;
}

// One [[dispersion]] table.
class DispersionReader {
 public:
  DispersionReader(TableReader& t, const toml::table& raw, Campaign& c)
      : t_(t), raw_(raw), c_(c) {}

  std::optional<Dispersion> read() {
    Dispersion d;
    d.line = static_cast<int>(raw_.source().begin.line);
    const bool has_s = t_.has("scenario"), has_f = t_.has("fsw");
    if (!t_.check(has_s != has_f, has_s ? "fsw" : "scenario",
                  "give exactly one of scenario = \"KEY\" or fsw = \"KEY\""))
      return std::nullopt;  // (its other keys are not checked: they would all look unknown)
    d.target = has_s ? Target::kScenario : Target::kFsw;
    const char* key = has_s ? "scenario" : "fsw";
    d.path = t_.string(key).value_or("");
    d.name = t_.string("name", d.path).value_or(d.path);
    const std::string apply = t_.string("apply", std::string("set")).value_or("set");
    if (apply == "set") d.apply = Apply::kSet;
    else if (apply == "scale") d.apply = Apply::kScale;
    else if (apply == "offset") d.apply = Apply::kOffset;
    else t_.fail("apply", "must be \"set\", \"scale\" or \"offset\" (got \"" + apply + "\")");

    const std::optional<Shape> base = d.target == Target::kScenario ? scenario_shape(d, key)
                                                                    : fsw_shape(d, key);
    const bool any_array = is_array("min") || is_array("max") || is_array("mean") ||
                           is_array("sigma") || is_array("value");
    d.shape = base ? *base
                   : (any_array || optional_vector(d)) ? Shape::kVector
                                                       : Shape::kScalar;
    if (d.shape == Shape::kMatrix && d.apply == Apply::kSet)
      t_.fail("apply", "a matrix takes one draw for all its elements: apply = \"scale\" or "
                       "\"offset\"");
    if (d.shape != Shape::kVector && any_array)
      t_.fail(key, "is not a vector: its distribution takes numbers, not arrays");
    read_distribution(d);
    t_.finish();
    return d;
  }

 private:
  // The scenario's optional vector keys (docs/scenario.md): a dispersion may set one the base
  // scenario leaves at its default.
  static bool optional_vector(const Dispersion& d) {
    static const char* const kKeys[] = {"sensors.gyro.bias_radps", "sensors.gyro.scale_error",
                                        "sensors.gyro.misalignment_rad", "thrusters.limit_Nm",
                                        "thrusters.misalignment_rad", "thrusters.scale_error",
                                        "spin.omega0_radps"};
    if (d.target != Target::kScenario) return false;
    for (const char* k : kKeys)
      if (d.path == k) return true;
    return false;
  }

  bool is_array(const char* k) const {
    const toml::node* n = raw_.get(k);
    return n != nullptr && n->is_array();
  }

  std::optional<Shape> scenario_shape(const Dispersion& d, const char* key) {
    // Walk "a.b[2].c" in the base scenario.
    const toml::node* n = &c_.base_scenario;
    std::string seg;
    std::size_t i = 0;
    const std::string& p = d.path;
    while (n != nullptr && i < p.size()) {
      std::size_t j = p.find_first_of(".[", i);
      if (j == std::string::npos) j = p.size();
      const std::string name = p.substr(i, j - i);
      const auto* tbl = n->as_table();
      n = tbl != nullptr ? tbl->get(name) : nullptr;
      i = j;
      while (n != nullptr && i < p.size() && p[i] == '[') {
        const std::size_t close = p.find(']', i);
        if (close == std::string::npos) {
          n = nullptr;
          break;
        }
        const auto* arr = n->as_array();
        const std::string idx = p.substr(i + 1, close - i - 1);
        char* end = nullptr;
        const long k = std::strtol(idx.c_str(), &end, 10);
        n = arr != nullptr && !idx.empty() && *end == '\0' && k >= 0 &&
                    static_cast<std::size_t>(k) < arr->size()
                ? arr->get(static_cast<std::size_t>(k))
                : nullptr;
        i = close + 1;
      }
      if (i < p.size() && p[i] == '.') ++i;
    }
    if (n == nullptr) {
      if (d.apply != Apply::kSet)
        t_.fail(key, "no such key in the base scenario " + c_.scenario_file +
                         " (scale and offset need a base value)");
      return std::nullopt;
    }
    const auto s = shape_of(*n);
    if (!s) t_.fail(key, "is not a number, a 3-vector or a 3x3 matrix in the base scenario");
    return s;
  }

  std::optional<Shape> fsw_shape(const Dispersion& d, const char* key) {
    for (const auto& [k, v] : c_.base_fsw) {
      if (k != d.path) continue;
      std::istringstream in(v);
      std::string tok;
      int n = 0;
      while (in >> tok) ++n;
      if (n == 1) return Shape::kScalar;
      if (n == 3) return Shape::kVector;
      if (n == 9) return Shape::kMatrix;
      t_.fail(key, "is not a number, a 3-vector or a 3x3 matrix in the FSW configuration");
      return std::nullopt;
    }
    if (d.apply != Apply::kSet)
      t_.fail(key, "no such key in the FSW configuration " + c_.fsw_config_file +
                       " (scale and offset need a base value)");
    return std::nullopt;
  }

  // A number or (for a vector) 3 numbers; missing: `fallback` if given, else reported.
  std::optional<std::array<double, 3>> axes(const char* k, bool vector,
                                            std::optional<double> fallback = std::nullopt) {
    if (!t_.has(k)) {
      if (fallback) return std::array<double, 3>{*fallback, *fallback, *fallback};
      t_.fail(k, "missing required key for this distribution");
      return std::nullopt;
    }
    if (vector && is_array(k)) {
      const auto v = t_.vec3(k);
      if (!v) return std::nullopt;
      return std::array<double, 3>{(*v)[0], (*v)[1], (*v)[2]};
    }
    const auto v = t_.number(k);
    if (!v) return std::nullopt;
    return std::array<double, 3>{*v, *v, *v};
  }

  void read_distribution(Dispersion& d) {
    const std::string dist = t_.string("dist").value_or("");
    const bool vec = d.shape == Shape::kVector;
    const double inf = std::numeric_limits<double>::infinity();
    std::optional<std::array<double, 3>> a, b, lo, hi;
    DistKind kind = DistKind::kFixed;
    if (dist == "fixed") {
      a = axes("value", vec);
      b = a;
    } else if (dist == "uniform" || dist == "log-uniform" || dist == "uniform-int") {
      kind = dist == "uniform"       ? DistKind::kUniform
             : dist == "log-uniform" ? DistKind::kLogUniform
                                     : DistKind::kUniformInt;
      a = axes("min", vec);
      b = axes("max", vec);
    } else if (dist == "normal") {
      kind = DistKind::kNormal;
      a = axes("mean", vec);
      b = axes("sigma", vec);
      lo = axes("min", vec, -inf);
      hi = axes("max", vec, inf);
    } else {
      if (!dist.empty())
        t_.fail("dist", "must be \"fixed\", \"uniform\", \"normal\", \"log-uniform\" or "
                        "\"uniform-int\" (got \"" + dist + "\")");
      return;
    }
    if (!a || !b || (kind == DistKind::kNormal && (!lo || !hi))) return;
    const int n = vec ? 3 : 1;
    for (int i = 0; i < n; ++i) {
      Distribution& x = d.axis[static_cast<std::size_t>(i)];
      x.kind = kind;
      x.a = (*a)[static_cast<std::size_t>(i)];
      x.b = (*b)[static_cast<std::size_t>(i)];
      if (kind == DistKind::kNormal) {
        x.lo = (*lo)[static_cast<std::size_t>(i)];
        x.hi = (*hi)[static_cast<std::size_t>(i)];
      }
      const std::string ax = vec ? " (axis " + std::to_string(i) + ")" : "";
      switch (kind) {
        case DistKind::kFixed: break;
        case DistKind::kUniform:
          t_.check(x.a <= x.b, "max", "inverted range: min " + format_number(x.a) + " > max " +
                                          format_number(x.b) + ax);
          break;
        case DistKind::kLogUniform:
          if (t_.check(x.a > 0.0, "min", "a log-uniform range must be positive" + ax))
            t_.check(x.a <= x.b, "max", "inverted range: min " + format_number(x.a) +
                                            " > max " + format_number(x.b) + ax);
          break;
        case DistKind::kUniformInt:
          if (t_.check(std::floor(x.a) == x.a && std::floor(x.b) == x.b &&
                           std::fabs(x.a) < 1e9 && std::fabs(x.b) < 1e9,
                       "min", "uniform-int takes whole numbers" + ax))
            t_.check(x.a <= x.b, "max", "inverted range: min " + format_number(x.a) +
                                            " > max " + format_number(x.b) + ax);
          break;
        case DistKind::kNormal: {
          if (!t_.check(x.b >= 0.0, "sigma", "must not be negative" + ax)) break;
          if (!t_.check(x.lo < x.hi || (x.lo == x.hi && x.b == 0.0), "max",
                        "inverted truncation: min " + format_number(x.lo) + " >= max " +
                            format_number(x.hi) + ax))
            break;
          // Truncation by rejection: keep the kept mass reasonable (>= 1e-3).
          const double s = x.b > 0.0 ? x.b : 1.0;
          const double mass = 0.5 * (std::erfc((x.lo - x.a) / (s * std::sqrt(2.0))) -
                                     std::erfc((x.hi - x.a) / (s * std::sqrt(2.0))));
          t_.check(x.b == 0.0 ? (x.a >= x.lo && x.a <= x.hi) : mass >= 1e-3, "min",
                   "the truncation keeps almost none of the normal (mass " +
                       format_number(mass) + ")" + ax);
          break;
        }
      }
    }
  }

  TableReader& t_;
  const toml::table& raw_;
  Campaign& c_;
};

}  // namespace

void merge_tables(toml::table& into, const toml::table& patch) {
  // Recursion over the patch's nesting depth (a few tables): ground code.
  for (const auto& [k, v] : patch) {
    toml::node* have = into.get(k);
    if (have != nullptr && have->is_table() && v.is_table())
      merge_tables(*have->as_table(), *v.as_table());
    else
      into.insert_or_assign(k, v);
  }
}

std::vector<std::pair<std::string, std::string>> read_fsw_lines(std::string_view text,
                                                                const std::string& file) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in{std::string(text)};
  std::string line;
  int n = 0;
  auto trim = [](std::string s) {
    const auto b = s.find_first_not_of(" \t\r");
    const auto e = s.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    const std::string body = trim(hash == std::string::npos ? line : line.substr(0, hash));
    if (body.empty()) continue;
    const auto eq = body.find('=');
    if (eq == std::string::npos)
      throw ScenarioError(file, {Diagnostic{"", n, 0, "expected key = value"}});
    out.emplace_back(trim(body.substr(0, eq)), trim(body.substr(eq + 1)));
  }
  return out;
}

std::string format_fsw_lines(const std::vector<std::pair<std::string, std::string>>& lines) {
  std::string out;
  for (const auto& [k, v] : lines) out += k + " = " + v + "\n";
  return out;
}

Campaign parse_campaign(std::string_view toml_text, const std::string& source_name) {
  toml::table doc = scenario::parse_toml(toml_text, source_name);
  Campaign c;
  c.file = source_name;
  Diagnostics diag("docs/campaign.md");
  // The one boolean: read here and taken out (TableReader reads numbers and strings).
  if (auto* ct = doc["campaign"].as_table()) {
    if (const toml::node* n = ct->get("open_loop")) {
      if (auto b = n->value<bool>()) c.open_loop = *b;
      else diag.add("campaign.open_loop", n->source(), "must be true or false");
      ct->erase("open_loop");
    }
  }
  // Idem for each case's `recovers`.
  std::vector<bool> case_recovers;
  if (auto* cases = doc["case"].as_array()) {
    for (auto& node : *cases) {
      case_recovers.push_back(true);
      auto* ct = node.as_table();
      if (ct == nullptr) continue;
      if (const toml::node* n = ct->get("recovers")) {
        if (const auto* b = n->as_boolean()) case_recovers.back() = b->get();
        else
          diag.add("case[" + std::to_string(case_recovers.size() - 1) + "].recovers", n->source(),
                   "must be true or false");
        ct->erase("recovers");
      }
    }
  }
  TableReader root(doc, "", diag);
  if (auto t = root.table("campaign")) {
    c.name = t->string("name", std::filesystem::path(source_name).stem().string()).value_or("");
    if (auto v = t->number_or("seed", 1.0)) {
      if (t->check(*v >= 0.0 && *v <= 9007199254740992.0 && std::floor(*v) == *v, "seed",
                   "must be a whole number in [0, 2^53] (got " + format_number(*v) + ")"))
        c.seed = static_cast<std::uint64_t>(*v);
    }
    if (auto v = t->number_or("runs", 1.0)) {
      if (t->check(*v >= 1.0 && *v <= 1e8 && std::floor(*v) == *v, "runs",
                   "must be a whole number in [1, 1e8] (got " + format_number(*v) + ")"))
        c.runs = static_cast<int>(*v);
    }
    if (auto v = t->string("kind", std::string("monte-carlo"))) {
      if (*v == "fault-matrix") c.kind = Kind::kFaultMatrix;
      else if (*v != "monte-carlo")
        t->fail("kind", "must be \"monte-carlo\" or \"fault-matrix\" (got \"" + *v + "\")");
    }
    if (auto v = t->string("scenario")) c.scenario_file = relative_to(source_name, *v);
    if (auto v = t->string("fsw_config", std::string()); v && !v->empty())
      c.fsw_config_file = relative_to(source_name, *v);
    if (auto v = t->number_or("duration_s", 0.0))
      if (t->check(*v >= 0.0, "duration_s", "must not be negative")) c.duration_s = *v;
    if (auto v = t->number_or("stable_peak_rel", c.stable_peak_rel))
      if (t->check(*v > 0.0, "stable_peak_rel", "must be positive")) c.stable_peak_rel = *v;
    t->finish();
  }
  if (!diag.empty()) throw ScenarioError(source_name, diag.list());

  // The base scenario as a tree, with [patch.scenario] merged in.
  c.base_scenario =
      scenario::parse_toml(read_text(c.scenario_file, "base scenario"), c.scenario_file);
  if (c.fsw_config_file.empty()) {
    const auto* f = c.base_scenario["sim"]["fsw_config"].as_string();
    if (f == nullptr)
      throw ScenarioError(source_name, {Diagnostic{"campaign.fsw_config", 0, 0,
                                                   "missing, and the base scenario names none"}});
    c.fsw_config_file = relative_to(c.scenario_file, f->get());
  }
  c.base_fsw = read_fsw_lines(read_text(c.fsw_config_file, "FSW configuration"),
                              c.fsw_config_file);
  if (auto patch = root.table("patch", false)) {
    if (const auto* s = doc["patch"]["scenario"].as_table()) {
      (void)patch->table("scenario");
      merge_tables(c.base_scenario, *s);
    }
    if (const auto* f = doc["patch"]["fsw"].as_table()) {
      auto ft = patch->table("fsw");
      for (const auto& [k, v] : *f) {
        const std::string key(k.str());
        const std::string text = fsw_value_text(v);
        if (!ft->check(!text.empty(), key, "must be a number, an array of numbers or a string"))
          continue;
        bool found = false;
        for (auto& [bk, bv] : c.base_fsw)
          if (bk == key) {
            bv = text;
            found = true;
          }
        if (!found) c.base_fsw.emplace_back(key, text);
      }
    }
    // The sub-tables were taken above (their keys are the scenario's and the FSW's, checked
    // when a run is resolved); anything else under [patch] is unknown.
    patch->finish();
  }

  const toml::array* arr = doc["dispersion"].as_array();
  auto tables = root.tables("dispersion", false);
  for (std::size_t i = 0; i < tables.size() && arr != nullptr; ++i) {
    const auto* raw = (*arr)[i].as_table();
    if (raw == nullptr) continue;
    DispersionReader r(tables[i], *raw, c);
    if (auto d = r.read()) c.dispersions.push_back(std::move(*d));
  }
  const toml::array* case_arr = doc["case"].as_array();
  auto case_tables = root.tables("case", false);
  for (std::size_t i = 0; i < case_tables.size() && case_arr != nullptr; ++i) {
    auto& t = case_tables[i];
    FaultCase fc;
    fc.name = t.string("name").value_or("");
    if (auto e = t.string("expect", std::string("either"))) {
      if (*e == "detect") fc.expect = Expect::kDetect;
      else if (*e == "tolerate") fc.expect = Expect::kTolerate;
      else if (*e != "either")
        t.fail("expect", "must be \"detect\", \"tolerate\" or \"either\" (got \"" + *e + "\")");
    }
    if (i < case_recovers.size()) fc.recovers = case_recovers[i];
    if (auto v = t.number_or("detect_within_cycles", 3.0))
      if (t.check(*v >= 0.0 && *v <= 1e6 && std::floor(*v) == *v, "detect_within_cycles",
                  "must be a whole number of cycles in [0, 1e6] (got " + format_number(*v) + ")"))
        fc.detect_within_cycles = static_cast<int>(*v);
    if (const auto* raw = (*case_arr)[i].as_table()) {
      if (const auto* p = raw->get_as<toml::table>("scenario")) {
        (void)t.table("scenario");
        fc.scenario_patch = *p;
      }
    }
    t.finish();
    c.cases.push_back(std::move(fc));
  }
  if (auto g = root.table("goals", false)) {
    // Upper limits (a peak error, an impulse ratio, seconds in SAFE) and a lower one (the
    // stable fraction); each optional.
    auto limit = [&](const char* key, std::optional<double>& into, double lo, double hi) {
      if (!g->has(key)) return;
      if (auto v = g->number(key))
        if (g->check(*v >= lo && *v <= hi, key,
                     "must be in [" + format_number(lo) + ", " + format_number(hi) + "] (got " +
                         format_number(*v) + ")"))
          into = *v;
    };
    const double inf = std::numeric_limits<double>::max();
    limit("peak_error_rel_p99", c.goals.peak_error_rel_p99, 0.0, inf);
    limit("peak_error_rel_max", c.goals.peak_error_rel_max, 0.0, inf);
    limit("impulse_ratio_p99", c.goals.impulse_ratio_p99, 0.0, inf);
    limit("safe_s_max", c.goals.safe_s_max, 0.0, inf);
    limit("stable_fraction", c.goals.stable_fraction, 0.0, 1.0);
    g->finish();
  }
  if (c.kind == Kind::kFaultMatrix) {
    if (c.goals.any())
      diag.add("goals", "a fault matrix is judged per case ([[case]] expect): no [goals]");
    if (c.cases.empty())
      diag.add("case", "a fault matrix needs at least one [[case]]");
    if (!c.dispersions.empty())
      diag.add("dispersion", "a fault matrix runs its cases over the base scenario: no "
                             "[[dispersion]]");
    c.runs = static_cast<int>(c.cases.size());
  } else if (!c.cases.empty()) {
    diag.add("case", "[[case]] needs [campaign].kind = \"fault-matrix\"");
  }
  root.finish();
  if (!diag.empty()) throw ScenarioError(source_name, diag.list());
  return c;
}

Campaign load_campaign(const std::string& path) {
  return parse_campaign(read_text(path, "campaign file"), path);
}

}  // namespace spinhold::campaign
