#include "sim/cli/massprops_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "sim/scenario/reader.hpp"

namespace spinhold::cli {

namespace {

using scenario::HistoryRecord;

// One output field: a scalar (1x1), a vector (3x1) or a matrix (3x3) of a record.
struct Field {
  const char* name;
  int rows;
  int cols;
  double (*get)(const HistoryRecord& r, int i, int j);
};

const Field kFields[] = {
    {"t_s", 1, 1, [](const HistoryRecord& r, int, int) { return r.t_s; }},
    {"mass_kg", 1, 1, [](const HistoryRecord& r, int, int) { return r.mp.mass_kg; }},
    {"core_mass_kg", 1, 1, [](const HistoryRecord& r, int, int) { return r.mp.core_mass_kg; }},
    {"transit_mass_kg", 1, 1,
     [](const HistoryRecord& r, int, int) { return r.mp.transit_mass_kg; }},
    {"stored_mass_kg", 1, 1, [](const HistoryRecord& r, int, int) { return r.mp.stored_mass_kg; }},
    {"discarded_mass_kg", 1, 1,
     [](const HistoryRecord& r, int, int) { return r.mp.discarded_mass_kg; }},
    {"barycenter_m", 3, 1, [](const HistoryRecord& r, int i, int) { return r.mp.barycenter_m(i); }},
    {"barycenter_velocity_mps", 3, 1,
     [](const HistoryRecord& r, int i, int) { return r.mp.barycenter_velocity_mps(i); }},
    {"barycenter_acceleration_mps2", 3, 1,
     [](const HistoryRecord& r, int i, int) { return r.mp.barycenter_acceleration_mps2(i); }},
    {"inertia_D_kgm2", 3, 3,
     [](const HistoryRecord& r, int i, int j) { return r.mp.inertia_D_kgm2(i, j); }},
    {"inertia_G_kgm2", 3, 3,
     [](const HistoryRecord& r, int i, int j) { return r.mp.inertia_G_kgm2(i, j); }},
    {"inertia_G_rate_kgm2ps", 3, 3,
     [](const HistoryRecord& r, int i, int j) { return r.mp.inertia_G_rate_kgm2ps(i, j); }},
    {"h_rel_Nms", 3, 1, [](const HistoryRecord& r, int i, int) { return r.mp.h_rel_Nms(i); }},
};

constexpr const char* kAxis[] = {"x", "y", "z"};

class JsonWriter final : public HistoryWriter {
 public:
  explicit JsonWriter(std::ostream& out) : out_(out) {}
  void record(const HistoryRecord& r) override {
    nlohmann::ordered_json j;
    for (const Field& f : kFields) {
      if (f.rows == 1) {
        j[f.name] = f.get(r, 0, 0);
      } else if (f.cols == 1) {
        j[f.name] = {f.get(r, 0, 0), f.get(r, 1, 0), f.get(r, 2, 0)};
      } else {
        nlohmann::ordered_json m = nlohmann::ordered_json::array();
        for (int i = 0; i < 3; ++i) m.push_back({f.get(r, i, 0), f.get(r, i, 1), f.get(r, i, 2)});
        j[f.name] = m;
      }
    }
    out_ << j.dump() << '\n';
  }

 private:
  std::ostream& out_;
};

class CsvWriter final : public HistoryWriter {
 public:
  explicit CsvWriter(std::ostream& out) : out_(out) {
    const auto cols = csv_columns();
    for (std::size_t i = 0; i < cols.size(); ++i) out_ << (i ? "," : "") << cols[i];
    out_ << '\n';
  }
  void record(const HistoryRecord& r) override {
    bool first = true;
    for (const Field& f : kFields) {
      for (int i = 0; i < f.rows; ++i) {
        for (int j = 0; j < f.cols; ++j) {
          out_ << (first ? "" : ",") << scenario::format_number(f.get(r, i, j));
          first = false;
        }
      }
    }
    out_ << '\n';
  }

 private:
  std::ostream& out_;
};

// For people: the main quantities in engineering units, and a summary of the changes.
class TableWriter final : public HistoryWriter {
 public:
  TableWriter(std::ostream& out, const scenario::Scenario& s, double dt_s) : out_(out) {
    line("spinhold massprops: %s (%s), every %s s", s.name.c_str(), s.file.c_str(),
         scenario::format_number(dt_s).c_str());
    line("%8s %9s %8s %8s %8s  %7s %7s %7s  %8s %8s %8s  %8s", "t", "core", "transit",
         "stored", "discard", "G_x", "G_y", "G_z", "I_G,xx", "I_G,yy", "I_G,zz", "|h|");
    line("%8s %9s %8s %8s %8s  %7s %7s %7s  %8s %8s %8s  %8s", "s", "t", "t", "t", "t", "m",
         "m", "m", "1e6kgm2", "1e6kgm2", "1e6kgm2", "kNms");
  }

  void record(const HistoryRecord& r) override {
    const auto& m = r.mp;
    line("%8.1f %9.3f %8.3f %8.3f %8.3f  %7.3f %7.3f %7.3f  %8.3f %8.3f %8.3f  %8.3f", r.t_s,
         m.core_mass_kg / 1e3, m.transit_mass_kg / 1e3, m.stored_mass_kg / 1e3,
         m.discarded_mass_kg / 1e3, m.barycenter_m.x(), m.barycenter_m.y(), m.barycenter_m.z(),
         m.inertia_G_kgm2(0, 0) / 1e6, m.inertia_G_kgm2(1, 1) / 1e6, m.inertia_G_kgm2(2, 2) / 1e6,
         m.h_rel_Nms.norm() / 1e3);
    if (count_++ == 0) first_ = r;
    last_ = r;
    if (m.h_rel_Nms.norm() > peak_h_) {
      peak_h_ = m.h_rel_Nms.norm();
      peak_h_t_ = r.t_s;
    }
    worst_residual_ = std::max(worst_residual_, std::abs(m.bookkeeping_residual_kg));
  }

  void finish() override {
    if (count_ == 0) return;
    const auto& a = first_.mp;
    const auto& b = last_.mp;
    const auto pct = [](double x0, double x1) { return 100.0 * (x1 - x0) / x0; };
    line("");
    line("from t = %.1f s to %.1f s:", first_.t_s, last_.t_s);
    line("  total mass %.6g kg; core %.1f t -> %.1f t (stored %.1f t, discarded %.1f t, "
         "in transit %.1f t)",
         b.mass_kg, a.core_mass_kg / 1e3, b.core_mass_kg / 1e3, b.stored_mass_kg / 1e3,
         b.discarded_mass_kg / 1e3, b.transit_mass_kg / 1e3);
    line("  barycentre G moved %.3f m", (b.barycenter_m - a.barycenter_m).norm());
    line("  I_G xx %+.1f %%, yy %+.1f %%, zz %+.1f %%;  I_D xx %+.1f %%, yy %+.1f %%, zz %+.1f %%",
         pct(a.inertia_G_kgm2(0, 0), b.inertia_G_kgm2(0, 0)),
         pct(a.inertia_G_kgm2(1, 1), b.inertia_G_kgm2(1, 1)),
         pct(a.inertia_G_kgm2(2, 2), b.inertia_G_kgm2(2, 2)),
         pct(a.inertia_D_kgm2(0, 0), b.inertia_D_kgm2(0, 0)),
         pct(a.inertia_D_kgm2(1, 1), b.inertia_D_kgm2(1, 1)),
         pct(a.inertia_D_kgm2(2, 2), b.inertia_D_kgm2(2, 2)));
    line("  peak |h| of moving mass %.3g N m s (at t = %.1f s, on this grid)", peak_h_, peak_h_t_);
    line("  mass bookkeeping: largest |M_core0 - (core + transit + stored + discarded)| = %.2g kg",
         worst_residual_);
  }

 private:
  template <typename... A>
  void line(const char* fmt, A... args) {
    char buf[256];
    if constexpr (sizeof...(A) == 0) {
      std::snprintf(buf, sizeof buf, "%s", fmt);
    } else {
      std::snprintf(buf, sizeof buf, fmt, args...);
    }
    out_ << buf << '\n';
  }

  std::ostream& out_;
  std::size_t count_{0};
  HistoryRecord first_{};
  HistoryRecord last_{};
  double peak_h_{0.0};
  double peak_h_t_{0.0};
  double worst_residual_{0.0};
};

}  // namespace

std::optional<Format> parse_format(std::string_view name) {
  if (name == "table") return Format::kTable;
  if (name == "json") return Format::kJson;
  if (name == "csv") return Format::kCsv;
  return std::nullopt;
}

std::vector<std::string> field_names() {
  std::vector<std::string> out;
  for (const Field& f : kFields) out.emplace_back(f.name);
  return out;
}

std::vector<std::string> csv_columns() {
  std::vector<std::string> out;
  for (const Field& f : kFields) {
    if (f.rows == 1) {
      out.emplace_back(f.name);
    } else if (f.cols == 1) {
      for (const char* a : kAxis) out.push_back(std::string(f.name) + "_" + a);
    } else {
      for (const char* a : kAxis) {
        for (const char* b : kAxis) out.push_back(std::string(f.name) + "_" + a + b);
      }
    }
  }
  return out;
}

std::unique_ptr<HistoryWriter> make_writer(Format f, std::ostream& out,
                                           const scenario::Scenario& s, double dt_s) {
  switch (f) {
    case Format::kJson: return std::make_unique<JsonWriter>(out);
    case Format::kCsv: return std::make_unique<CsvWriter>(out);
    case Format::kTable: break;
  }
  return std::make_unique<TableWriter>(out, s, dt_s);
}

}  // namespace spinhold::cli
