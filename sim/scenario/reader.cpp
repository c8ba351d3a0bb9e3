#include "sim/scenario/reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <utility>

#include "sim/scenario/parse_toml.hpp"

namespace spinhold::scenario {

namespace {

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

// Levenshtein distance, for "did you mean" hints on unknown keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string format_number(double value) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return std::string(buf.data(), res.ptr);
}

std::string format_diagnostic(const std::string& file, const Diagnostic& d) {
  std::ostringstream s;
  s << file;
  if (d.line > 0) {
    s << ':' << d.line;
    if (d.column > 0) s << ':' << d.column;
  }
  s << ": ";
  if (!d.key.empty()) s << d.key << ": ";
  s << d.reason;
  return s.str();
}

namespace {
std::string join(const std::string& file, const std::vector<Diagnostic>& ds) {
  std::string out;
  for (const auto& d : ds) {
    if (!out.empty()) out += '\n';
    out += format_diagnostic(file, d);
  }
  return out;
}
}  // namespace

ScenarioError::ScenarioError(std::string file, std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join(file, diagnostics)),
      file_(std::move(file)),
      diagnostics_(std::move(diagnostics)) {}

void Diagnostics::add(std::string key, const toml::source_region& where, std::string reason) {
  list_.push_back(Diagnostic{std::move(key), static_cast<int>(where.begin.line),
                             static_cast<int>(where.begin.column), std::move(reason)});
}

void Diagnostics::add(std::string key, std::string reason) {
  list_.push_back(Diagnostic{std::move(key), 0, 0, std::move(reason)});
}

void Diagnostics::note(const std::string& key, const toml::source_region& where) {
  seen_.emplace(key, where);
}

void Diagnostics::add_at_key(std::string key, std::string reason) {
  // Walk up the dotted path ("a.b[2].c" -> "a.b[2]" -> "a.b" -> "a") to a position we know.
  std::string k = key;
  while (!k.empty()) {
    if (const auto it = seen_.find(k); it != seen_.end()) {
      add(std::move(key), it->second, std::move(reason));
      return;
    }
    const auto cut = k.find_last_of(".[");
    k.resize(cut == std::string::npos ? 0 : cut);
  }
  add(std::move(key), std::move(reason));
}

TableReader::TableReader(const toml::table& table, std::string path, Diagnostics& diagnostics)
    : table_(&table), path_(std::move(path)), diagnostics_(&diagnostics) {
  if (!path_.empty()) diagnostics_->note(path_, table.source());
}

std::string TableReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool TableReader::has(std::string_view key) const { return table_->get(key) != nullptr; }

const toml::node* TableReader::get(std::string_view key) {
  known_.emplace(key);
  const toml::node* n = table_->get(key);
  if (n != nullptr) diagnostics_->note(key_path(key), n->source());
  return n;
}

const toml::source_region& TableReader::where_of(std::string_view key) const {
  const toml::node* n = table_->get(key);
  return n != nullptr ? n->source() : table_->source();
}

void TableReader::missing(std::string_view key, std::string reason) {
  // The document root has no useful position: name the key alone.
  if (path_.empty()) {
    diagnostics_->add(key_path(key), std::move(reason));
  } else {
    diagnostics_->add(key_path(key), table_->source(), std::move(reason));
  }
}

void TableReader::fail(std::string_view key, std::string reason) {
  diagnostics_->add(key_path(key), where_of(key), std::move(reason));
}

bool TableReader::check(bool ok, std::string_view key, std::string reason) {
  if (!ok) fail(key, std::move(reason));
  return ok;
}

std::optional<double> TableReader::to_number(const toml::node& n, const std::string& path,
                                             const std::optional<Range>& range) {
  double v = 0.0;
  if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else {
    diagnostics_->add(path, n.source(), "expected a number, got " + type_name(n));
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    diagnostics_->add(path, n.source(), "must be a finite number (got " + format_number(v) + ")");
    return std::nullopt;
  }
  const double mag = std::abs(v);
  if (range && mag != 0.0 && (mag > range->max_abs || mag < range->min_abs)) {
    // (Built with append: GCC 12 warns falsely on chains of string + at -O3.)
    std::string reason = "magnitude outside the supported range ";
    if (range->min_abs > 0.0) {
      reason.append("[").append(format_number(range->min_abs)).append(", ");
      reason.append(format_number(range->max_abs)).append("]");
    } else {
      reason.append("(up to ").append(format_number(range->max_abs)).append(")");
    }
    if (*range->unit != '\0') reason.append(" ").append(range->unit);
    reason.append(" (got ").append(format_number(v)).append(")");
    diagnostics_->add(path, n.source(), reason);
    return std::nullopt;
  }
  return v;
}

std::optional<double> TableReader::number(std::string_view key, std::optional<Range> range) {
  const toml::node* n = get(key);
  if (n == nullptr) {
    missing(key, "missing required key (a number)");
    return std::nullopt;
  }
  return to_number(*n, key_path(key), range);
}

std::optional<double> TableReader::number_or(std::string_view key, double fallback,
                                             std::optional<Range> range) {
  if (get(key) == nullptr) return fallback;
  return number(key, range);
}

std::optional<Vec3> TableReader::vec3(std::string_view key, std::optional<Range> range) {
  const toml::node* n = get(key);
  if (n == nullptr) {
    missing(key,
                      "missing required key (an array of 3 numbers)");
    return std::nullopt;
  }
  const toml::array* a = n->as_array();
  if (a == nullptr || a->size() != 3) {
    fail(key, "expected an array of 3 numbers, got " +
                  (a == nullptr ? type_name(*n)
                                : "an array of " + std::to_string(a->size()) + " elements"));
    return std::nullopt;
  }
  Vec3 v;
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto x = to_number((*a)[i], key_path(key) + "[" + std::to_string(i) + "]", range);
    ok = ok && x.has_value();
    if (x) v(static_cast<Eigen::Index>(i)) = *x;
  }
  return ok ? std::optional<Vec3>(v) : std::nullopt;
}

std::optional<Mat3> TableReader::mat3(std::string_view key, std::optional<Range> range) {
  const toml::node* n = get(key);
  if (n == nullptr) {
    missing(key,
                      "missing required key (3 rows of 3 numbers)");
    return std::nullopt;
  }
  const toml::array* rows = n->as_array();
  bool shape_ok = rows != nullptr && rows->size() == 3;
  for (std::size_t i = 0; shape_ok && i < 3; ++i) {
    const toml::array* row = (*rows)[i].as_array();
    shape_ok = row != nullptr && row->size() == 3;
  }
  if (!shape_ok) {
    fail(key, "expected 3 rows of 3 numbers, e.g. [[1, 0, 0], [0, 1, 0], [0, 0, 1]]");
    return std::nullopt;
  }
  Mat3 m;
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::array& row = *(*rows)[i].as_array();
    for (std::size_t j = 0; j < 3; ++j) {
      const auto x = to_number(
          row[j], key_path(key) + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", range);
      ok = ok && x.has_value();
      if (x) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = *x;
    }
  }
  return ok ? std::optional<Mat3>(m) : std::nullopt;
}

std::optional<std::string> TableReader::string(std::string_view key,
                                               std::optional<std::string> fallback) {
  const toml::node* n = get(key);
  if (n == nullptr) {
    if (!fallback) {
      missing(key, "missing required key (a string)");
    }
    return fallback;
  }
  if (const auto* s = n->as_string()) return s->get();
  fail(key, "expected a string, got " + type_name(*n));
  return std::nullopt;
}

std::optional<TableReader> TableReader::table(std::string_view key, bool required) {
  const toml::node* n = get(key);
  if (n == nullptr) {
    if (required) {
      missing(key, "missing required table [" +
                                                             key_path(key) + "]");
    }
    return std::nullopt;
  }
  if (const auto* t = n->as_table()) return TableReader(*t, key_path(key), *diagnostics_);
  fail(key, "expected a table, got " + type_name(*n));
  return std::nullopt;
}

std::vector<TableReader> TableReader::tables(std::string_view key, bool required) {
  std::vector<TableReader> out;
  const toml::node* n = get(key);
  if (n == nullptr) {
    if (required) {
      missing(key,
                        "missing required array of tables [[" + key_path(key) + "]]");
    }
    return out;
  }
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables() || a->empty()) {
    fail(key, "expected an array of tables [[" + key_path(key) + "]], got " + type_name(*n));
    return out;
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.emplace_back(*(*a)[i].as_table(), key_path(key) + "[" + std::to_string(i) + "]",
                     *diagnostics_);
  }
  return out;
}

void TableReader::finish() {
  for (auto&& [k, v] : *table_) {
    if (known_.count(k.str()) != 0) continue;
    std::string reason = v.is_table() ? "unknown table" : "unknown key";
    std::string best;
    std::size_t best_d = 3;  // suggest only close matches
    for (const auto& name : known_) {
      const std::size_t d = edit_distance(k.str(), name);
      if (d < best_d) {
        best_d = d;
        best = name;
      }
    }
    if (!best.empty()) reason += " (did you mean '" + best + "'?)";
    reason += "; " + diagnostics_->keys_doc() + " lists the keys";
    diagnostics_->add(key_path(k.str()), k.source(), reason);
  }
}

toml::table parse_toml(std::string_view text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& pos = e.source().begin;
    throw ScenarioError(source_name,
                        {Diagnostic{"", static_cast<int>(pos.line), static_cast<int>(pos.column),
                                    "malformed TOML: " + std::string(e.description())}});
  }
}

}  // namespace spinhold::scenario
