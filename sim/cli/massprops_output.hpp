#pragma once
// Output of `spinhold massprops`: one record per step as JSON lines, CSV, or a table for
// people (docs/scenario.md "massprops output"; requirements CLI-1x in docs/sdd/cli.md).
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/scenario/history.hpp"

namespace spinhold::cli {

enum class Format { kTable, kJson, kCsv };

/// "table", "json" or "csv"; anything else gives std::nullopt.
std::optional<Format> parse_format(std::string_view name);

/// Writes records as they come; finish() after the last one.
class HistoryWriter {
 public:
  virtual ~HistoryWriter() = default;
  virtual void record(const scenario::HistoryRecord& r) = 0;
  virtual void finish() {}
};

std::unique_ptr<HistoryWriter> make_writer(Format f, std::ostream& out,
                                           const scenario::Scenario& s, double dt_s);

/// The record fields in output order: JSON keys, and the stems of the CSV columns.
std::vector<std::string> field_names();
/// CSV header columns: scalars by name, vectors as name_x/_y/_z, matrices row by row as
/// name_xx, name_xy, name_xz, name_yx, ... name_zz.
std::vector<std::string> csv_columns();

}  // namespace spinhold::cli
