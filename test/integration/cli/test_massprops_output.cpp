// `spinhold massprops` output: CSV and JSON lines carry the same numbers under the same
// (flattened) names (CLI-11), and the reference history satisfies mass bookkeeping against
// closed-form masses of the reference body (CLI-12).
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sim/cli/massprops_output.hpp"
#include "test/integration/cli/run_binary.hpp"

namespace spinhold::test {
namespace {

const std::string kReference = SPINHOLD_SOURCE_DIR "/sim/scenarios/reference.toml";
constexpr double kPi = 3.14159265358979323846;

std::vector<nlohmann::ordered_json> json_lines(const std::string& text) {
  std::vector<nlohmann::ordered_json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::ordered_json::parse(line));
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

// Flattens one JSON record the way the CSV is documented to: name, name_x.., name_xy...
void flatten(const nlohmann::ordered_json& rec, std::vector<std::string>& names, std::vector<double>& values) {
  static const char* axis[] = {"x", "y", "z"};
  for (const auto& [key, v] : rec.items()) {
    if (v.is_number()) {
      names.push_back(key);
      values.push_back(v.get<double>());
    } else if (v.size() == 3 && v[0].is_number()) {
      for (int i = 0; i < 3; ++i) {
        names.push_back(key + "_" + axis[i]);
        values.push_back(v[static_cast<std::size_t>(i)].get<double>());
      }
    } else {
      ASSERT_EQ(v.size(), 3U) << key;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          names.push_back(key + "_" + axis[i] + axis[j]);
          values.push_back(v[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].get<double>());
        }
      }
    }
  }
}

TEST(MasspropsOutput, CsvAndJsonHaveTheSameNumbers) {
  const RunResult j = run_spinhold("massprops " + kReference + " --dt 7 --format json");
  const RunResult c = run_spinhold("massprops " + kReference + " --dt 7 --format csv");
  ASSERT_EQ(j.status, 0) << j.err;
  ASSERT_EQ(c.status, 0) << c.err;
  const auto records = json_lines(j.out);
  std::istringstream csv(c.out);
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const auto header = split(line);
  EXPECT_EQ(header, cli::csv_columns());
  // 0, 7, ..., 1197, 1200 s.
  ASSERT_EQ(records.size(), 173U);
  EXPECT_EQ(records.back()["t_s"].get<double>(), 1200.0);
  EXPECT_EQ(records[3]["t_s"].get<double>(), 21.0);
  std::size_t n = 0;
  for (const auto& rec : records) {
    std::vector<std::string> names;
    std::vector<double> values;
    flatten(rec, names, values);
    ASSERT_EQ(names, header);
    ASSERT_TRUE(std::getline(csv, line));
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), values.size());
    for (std::size_t k = 0; k < cells.size(); ++k) {
      // Both are printed as the shortest text that reads back exactly: equal doubles.
      EXPECT_EQ(std::strtod(cells[k].c_str(), nullptr), values[k]) << header[k] << " row " << n;
    }
    ++n;
  }
  EXPECT_FALSE(std::getline(csv, line)) << "extra CSV rows";
}

TEST(MasspropsOutput, JsonFieldsInDocumentedOrder) {
  const RunResult j = run_spinhold("massprops " + kReference + " --dt 600 --format json");
  ASSERT_EQ(j.status, 0) << j.err;
  const auto records = json_lines(j.out);
  ASSERT_EQ(records.size(), 3U);
  std::vector<std::string> keys;
  // nlohmann::json sorts keys; read the order from the text instead.
  std::istringstream in(j.out);
  std::string first;
  std::getline(in, first);
  for (const auto& name : cli::field_names()) {
    const auto at = first.find("\"" + name + "\":");
    ASSERT_NE(at, std::string::npos) << name;
    keys.push_back(name);
    first = first.substr(at + 1);  // the next key must come later
  }
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "t_s", "mass_kg", "core_mass_kg", "transit_mass_kg", "stored_mass_kg",
                      "discarded_mass_kg", "barycenter_m", "barycenter_velocity_mps",
                      "barycenter_acceleration_mps2", "inertia_D_kgm2", "inertia_G_kgm2",
                      "inertia_G_rate_kgm2ps", "h_rel_Nms"}));
}

// Mass bookkeeping on the reference scenario, against masses computed here in closed form:
// the core is a 1.5 m disc split by x = 0 and y = 0 into 7500 (x < 0), 5000 (x, y >= 0) and
// 3000 (x >= 0, y < 0) kg/m^3 down to -20 m, and 3000 kg/m^3 from -20 to -22 m.
TEST(MasspropsOutput, ReferenceMassBookkeeping) {
  const RunResult j = run_spinhold("massprops " + kReference + " --dt 1 --format json");
  ASSERT_EQ(j.status, 0) << j.err;
  const auto records = json_lines(j.out);
  ASSERT_EQ(records.size(), 1201U);
  const double disc = kPi * 1.5 * 1.5;
  const double core0 = disc * (20.0 * (0.5 * 7500 + 0.25 * 5000 + 0.25 * 3000) + 2.0 * 3000);
  const double total = 7500.0 * 8 * 8 * 20 + 5000.0 * 2 * 3 * 20 + 3000.0 * 2 * 5 * 20 +
                       3000.0 * 10 * 8 * 4 + 5000.0;
  double stored_prev = 0.0;
  double discarded_prev = 0.0;
  for (const auto& r : records) {
    const double core = r["core_mass_kg"].get<double>();
    const double transit = r["transit_mass_kg"].get<double>();
    const double stored = r["stored_mass_kg"].get<double>();
    const double discarded = r["discarded_mass_kg"].get<double>();
    const double t = r["t_s"].get<double>();
    EXPECT_NEAR(core + transit + stored + discarded, core0, 1e-9 * core0) << "t = " << t;
    EXPECT_NEAR(r["mass_kg"].get<double>(), total, 1e-12 * total) << "t = " << t;
    EXPECT_GE(core, 0.0);
    EXPECT_GE(transit, 0.0);
    EXPECT_GE(stored, stored_prev) << "t = " << t;
    EXPECT_GE(discarded, discarded_prev) << "t = " << t;
    stored_prev = stored;
    discarded_prev = discarded;
  }
  EXPECT_NEAR(records.front()["core_mass_kg"].get<double>(), core0, 1e-9 * core0);
  EXPECT_EQ(records.front()["stored_mass_kg"].get<double>(), 0.0);
  EXPECT_NEAR(records.back()["core_mass_kg"].get<double>(), 0.0, 1e-9 * core0);
  // Nothing arrives before the 30 s transit has passed.
  EXPECT_EQ(records[29]["stored_mass_kg"].get<double>() + records[29]["discarded_mass_kg"].get<double>(), 0.0);
}

}  // namespace
}  // namespace spinhold::test
