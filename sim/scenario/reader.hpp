#pragma once
// Checked reading of one TOML table of a scenario file. Every read marks its key as known;
// finish() reports the keys nobody read as unknown. Problems are collected, not thrown, so a
// file with several mistakes gets all of them reported at once; a read that fails returns
// std::nullopt (or the fallback) and the caller carries on.
//
// To add a section (e.g. [sensors.gyro]) write a function taking a TableReader for it, read
// its keys with the methods below, call finish(), and call that function from
// parse_scenario() in scenario.cpp.
#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/toml/toml.hpp"

#include "fsw/common/linalg.hpp"
#include "sim/scenario/error.hpp"

namespace spinhold::scenario {

/// The problems found so far in one file.
class Diagnostics {
 public:
  /// keys_doc: the document an unknown key's message points to.
  explicit Diagnostics(std::string keys_doc = "docs/scenario.md") : keys_doc_(std::move(keys_doc)) {}
  const std::string& keys_doc() const { return keys_doc_; }
  void add(std::string key, const toml::source_region& where, std::string reason);
  void add(std::string key, std::string reason);  // position unknown
  /// Reports a problem at the position where `key` was read, or else where its nearest
  /// enclosing table was (for problems found after parsing, e.g. by the physics checks).
  void add_at_key(std::string key, std::string reason);
  /// Remembers where a key or table was read (TableReader does this for every read).
  void note(const std::string& key, const toml::source_region& where);
  bool empty() const { return list_.empty(); }
  const std::vector<Diagnostic>& list() const { return list_; }

 private:
  std::string keys_doc_;
  std::vector<Diagnostic> list_;
  std::map<std::string, toml::source_region, std::less<>> seen_;
};

/// Supported magnitudes of a number: 0 or min_abs <= |x| <= max_abs. The sign and zero are
/// left to the physics checks; the range keeps the model's arithmetic far from overflow and
/// underflow, so that absurd values are refused instead of producing inf or nan.
struct Range {
  double max_abs;
  double min_abs{0.0};
  const char* unit{""};
};

/// Reads keys of one TOML table whose dotted path is `path` ("" for the document root).
class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, Diagnostics& diagnostics);

  /// Dotted path of a key of this table, e.g. "lander.mass_kg".
  std::string key_path(std::string_view key) const;
  /// Where the table starts (for problems about the table as a whole).
  const toml::source_region& where() const { return table_->source(); }
  bool has(std::string_view key) const;

  /// A finite number (TOML integer or float). Missing: reports "missing required key".
  /// With `range`, a magnitude outside it is reported (every element, for arrays).
  std::optional<double> number(std::string_view key, std::optional<Range> range = {});
  /// As number(), but a missing key gives `fallback` without complaint.
  std::optional<double> number_or(std::string_view key, double fallback,
                                  std::optional<Range> range = {});
  /// An array of exactly 3 finite numbers.
  std::optional<Vec3> vec3(std::string_view key, std::optional<Range> range = {});
  /// An array of 3 arrays of 3 finite numbers, row by row.
  std::optional<Mat3> mat3(std::string_view key, std::optional<Range> range = {});
  /// A string; a missing key gives `fallback` when given, else is reported.
  std::optional<std::string> string(std::string_view key,
                                    std::optional<std::string> fallback = std::nullopt);
  /// A sub-table. Missing: reported when `required`, std::nullopt either way.
  std::optional<TableReader> table(std::string_view key, bool required = true);
  /// An array of tables ([[key]]); missing gives an empty list (reported when `required`).
  std::vector<TableReader> tables(std::string_view key, bool required = true);

  /// Reports a problem with the value of `key` (at the value's position).
  void fail(std::string_view key, std::string reason);
  /// Reports `reason` for `key` unless `ok`; returns ok.
  bool check(bool ok, std::string_view key, std::string reason);

  /// Reports every key of the table that no read asked for. Call once, after all reads.
  void finish();

 private:
  const toml::node* get(std::string_view key);  // marks the key as known
  void missing(std::string_view key, std::string reason);  // reported at this table
  const toml::source_region& where_of(std::string_view key) const;
  std::optional<double> to_number(const toml::node& n, const std::string& path,
                                  const std::optional<Range>& range);

  const toml::table* table_;
  std::string path_;
  Diagnostics* diagnostics_;
  std::set<std::string, std::less<>> known_;
};

/// Shortest decimal text that reads back as exactly `value` (for messages and output).
std::string format_number(double value);

}  // namespace spinhold::scenario
