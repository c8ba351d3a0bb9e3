#include "sim/campaign/resolve.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fsw/task/config_parser.hpp"
#include "sim/scenario/reader.hpp"

namespace spinhold::campaign {

using scenario::Diagnostic;
using scenario::format_number;
using scenario::ScenarioError;

double draw(const Distribution& d, simulator::Rng& rng) {
  switch (d.kind) {
    case DistKind::kFixed: return d.a;
    case DistKind::kUniform: return d.a + (d.b - d.a) * rng.uniform01();
    case DistKind::kLogUniform:
      return std::exp(std::log(d.a) + (std::log(d.b) - std::log(d.a)) * rng.uniform01());
    case DistKind::kUniformInt: {
      const double n = d.b - d.a + 1.0;
      return d.a + std::min(n - 1.0, std::floor(n * rng.uniform01()));
    }
    case DistKind::kNormal:
      for (int i = 0; i < 1000000; ++i) {
        const double x = d.a + d.b * rng.normal();
        if (x >= d.lo && x <= d.hi) return x;
      }
      throw std::runtime_error("truncated normal: no draw inside the truncation in 1e6 tries");
  }
  return d.a;
}

std::uint64_t run_seed(std::uint64_t campaign_seed, std::uint64_t k) {
  // Two SplitMix64 finalisers: the campaign's stream, then run k within it.
  return simulator::stream_seed(simulator::stream_seed(campaign_seed, 0x63616d70ULL), k);
}

std::vector<std::string> drawn_columns(const Campaign& c) {
  std::vector<std::string> out;
  for (const auto& d : c.dispersions) {
    if (d.shape == Shape::kVector)
      for (int i = 0; i < 3; ++i) out.push_back(d.name + "[" + std::to_string(i) + "]");
    else
      out.push_back(d.name);
  }
  return out;
}

namespace {

double number_of(const toml::node& n) {
  if (auto i = n.value<std::int64_t>()) return static_cast<double>(*i);
  return n.value<double>().value_or(0.0);
}

double applied(Apply a, double base, double x) {
  switch (a) {
    case Apply::kSet: return x;
    case Apply::kScale: return base * x;
    case Apply::kOffset: return base + x;
  }
  return x;
}

// The node at a scenario path ("a.b[2].c"), created as needed (tables, and a number 0 at the
// end) when `create`; null if it is not there.
toml::node* walk(toml::table& root, const std::string& p, bool create) {
  toml::node* n = &root;
  std::size_t i = 0;
  while (i < p.size()) {
    std::size_t j = p.find_first_of(".[", i);
    if (j == std::string::npos) j = p.size();
    const std::string name = p.substr(i, j - i);
    auto* tbl = n->as_table();
    if (tbl == nullptr) return nullptr;
    toml::node* next = tbl->get(name);
    if (next == nullptr) {
      if (!create) return nullptr;
      if (j == p.size()) next = &tbl->insert_or_assign(name, 0.0).first->second;
      else next = &tbl->insert_or_assign(name, toml::table{}).first->second;
    }
    n = next;
    i = j;
    while (i < p.size() && p[i] == '[') {
      const std::size_t close = p.find(']', i);
      auto* arr = n->as_array();
      if (close == std::string::npos || arr == nullptr) return nullptr;
      const auto k = std::stoul(p.substr(i + 1, close - i - 1));
      n = arr->get(k);
      if (n == nullptr) return nullptr;
      i = close + 1;
    }
    if (i < p.size() && p[i] == '.') ++i;
  }
  return n;
}

void set_number(toml::node& n, double v) {
  if (auto* i = n.as_integer()) {
    // An integer key drawn to a whole number stays an integer (latency_cycles, seed).
    if (std::floor(v) == v && std::fabs(v) < 9e15) {
      *i = static_cast<std::int64_t>(v);
      return;
    }
  }
  if (auto* f = n.as_floating_point()) {
    *f = v;
    return;
  }
  throw std::logic_error("set_number on a non-number node");
}

void apply_scenario(toml::table& root, const Dispersion& d, const double* x) {
  toml::node* n = walk(root, d.path, d.apply == Apply::kSet);
  if (n == nullptr) throw std::logic_error("dispersion path vanished: " + d.path);
  // An element of an array; an integer drawn to a fraction becomes a float.
  auto element = [&](toml::array& parent, std::size_t idx, double xv) {
    toml::node& e = parent[idx];
    const double v = applied(d.apply, number_of(e), xv);
    if (e.is_floating_point() || (std::floor(v) == v && std::fabs(v) < 9e15))
      set_number(e, v);
    else
      parent.replace(parent.cbegin() + static_cast<std::ptrdiff_t>(idx), v);
  };
  if (d.shape == Shape::kScalar) {
    if (n->is_floating_point() || n->is_integer()) {
      const double v = applied(d.apply, number_of(*n), x[0]);
      if (n->is_floating_point() || (std::floor(v) == v && std::fabs(v) < 9e15)) {
        set_number(*n, v);
        return;
      }
    }
    // A new key, or an integer becoming a fraction: re-insert as a float in the parent table.
    const auto dot = d.path.rfind('.');
    const std::string parent_path = dot == std::string::npos ? "" : d.path.substr(0, dot);
    const std::string key = dot == std::string::npos ? d.path : d.path.substr(dot + 1);
    toml::node* parent = parent_path.empty() ? &root : walk(root, parent_path, false);
    auto* pt = parent != nullptr ? parent->as_table() : nullptr;
    if (pt == nullptr) throw std::logic_error("dispersion parent is not a table: " + d.path);
    const double base = n->is_number() ? number_of(*n) : 0.0;
    pt->insert_or_assign(key, applied(d.apply, base, x[0]));
    return;
  }
  if (!n->is_array()) {
    // A vector key the base scenario does not have: a new array (apply = set).
    const auto dot = d.path.rfind('.');
    toml::node* parent = dot == std::string::npos ? &root : walk(root, d.path.substr(0, dot), false);
    auto* pt = parent != nullptr ? parent->as_table() : nullptr;
    if (pt == nullptr) throw std::logic_error("dispersion parent is not a table: " + d.path);
    pt->insert_or_assign(dot == std::string::npos ? d.path : d.path.substr(dot + 1),
                         toml::array{x[0], x[1], x[2]});
    return;
  }
  auto& arr = *n->as_array();
  for (std::size_t i = 0; i < 3; ++i) {
    if (d.shape == Shape::kVector) {
      element(arr, i, x[i]);
    } else {
      auto& row = *arr[i].as_array();
      for (std::size_t j = 0; j < 3; ++j) element(row, j, x[0]);
    }
  }
}

void apply_fsw(std::vector<std::pair<std::string, std::string>>& lines, const Dispersion& d,
               const double* x) {
  for (auto& [k, v] : lines) {
    if (k != d.path) continue;
    std::istringstream in(v);
    std::string out;
    double b = 0.0;
    int i = 0;
    while (in >> b) {
      const double xv = d.shape == Shape::kVector ? x[i] : x[0];
      append_word(out, format_number(applied(d.apply, b, xv)));
      ++i;
    }
    v = out;
    return;
  }
  // apply = set on a key the configuration does not have (checked when the file was read).
  std::string out;
  const int n = d.shape == Shape::kVector ? 3 : 1;
  for (int i = 0; i < n; ++i) append_word(out, format_number(x[i]));
  lines.emplace_back(d.path, out);
}

}  // namespace

ResolvedRun resolve_run(const Campaign& c, int k) {
  ResolvedRun r;
  r.index = k;
  r.seed = run_seed(c.seed, static_cast<std::uint64_t>(k));
  simulator::Rng rng(simulator::stream_seed(r.seed, 0));
  toml::table tree = c.base_scenario;
  if (c.kind == Kind::kFaultMatrix) {
    if (k < 0 || static_cast<std::size_t>(k) >= c.cases.size())
      throw ScenarioError(c.file, {Diagnostic{"case", 0, 0,
                                              "no case " + std::to_string(k) + " (there are " +
                                                  std::to_string(c.cases.size()) + ")"}});
    merge_tables(tree, c.cases[static_cast<std::size_t>(k)].scenario_patch);
  }
  auto fsw = c.base_fsw;
  for (const auto& d : c.dispersions) {
    double x[3] = {0.0, 0.0, 0.0};
    const int n = d.shape == Shape::kVector ? 3 : 1;
    for (int i = 0; i < n; ++i) {
      x[i] = draw(d.axis[static_cast<std::size_t>(i)], rng);
      r.drawn.push_back(x[i]);
    }
    if (d.target == Target::kScenario) apply_scenario(tree, d, x);
    else apply_fsw(fsw, d, x);
  }
  // The run's own noise seed, its FSW configuration next to it, and the campaign's length.
  const auto sim_seed = simulator::stream_seed(r.seed, 1) & ((std::uint64_t{1} << 53) - 1);
  auto* sim = walk(tree, "sim", false);
  if (sim == nullptr || !sim->is_table()) {
    tree.insert_or_assign("sim", toml::table{});
    sim = tree.get("sim");
  }
  sim->as_table()->insert_or_assign("seed", static_cast<std::int64_t>(sim_seed));
  sim->as_table()->insert_or_assign("fsw_config", "fsw.cfg");
  if (c.duration_s > 0.0) {
    if (walk(tree, "run", false) == nullptr) tree.insert_or_assign("run", toml::table{});
    tree.get("run")->as_table()->insert_or_assign("duration_s", c.duration_s);
  }
  std::ostringstream os;
  os << "# Run " << k << " of campaign " << c.file << " (seed " << c.seed
     << "), fully resolved.\n"
     << tree << '\n';
  r.scenario_toml = os.str();
  r.fsw_cfg = "# FSW configuration of run " + std::to_string(k) + " of campaign " + c.file +
              ", fully resolved.\n" + format_fsw_lines(fsw);
  const std::string name = c.file + "#run" + std::to_string(k);
  r.scenario = scenario::parse_scenario(r.scenario_toml, name);
  task::ConfigError err;
  if (!task::parse_config(r.fsw_cfg.data(), r.fsw_cfg.size(), r.config, err))
    throw ScenarioError(name + ".fsw", {Diagnostic{err.key, err.line, 0, err.reason}});
  return r;
}

}  // namespace spinhold::campaign
