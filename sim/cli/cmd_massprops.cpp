// spinhold massprops SCENARIO [--dt S] [--format table|json|csv]
// The mass-property history of a scenario, one record per output step (docs/scenario.md).
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "sim/cli/commands.hpp"
#include "sim/cli/massprops_output.hpp"
#include "sim/scenario/history.hpp"
#include "sim/scenario/reader.hpp"
#include "sim/scenario/scenario.hpp"

namespace spinhold::cli {

namespace {

// Beyond this the output is no longer something to look at or load (and a tiny --dt would
// otherwise run for hours); the user is told to choose a larger step.
constexpr std::size_t kMaxRecords = 10'000'000;

struct MasspropsOptions {
  std::string scenario_file;
  double dt_s{0.0};
  bool dt_given{false};
  std::string format{"table"};
};

void run_massprops(const MasspropsOptions& o) {
  const auto format = parse_format(o.format);
  if (!format) {
    throw InputError("--format: unknown format '" + o.format + "' (expected table, json or csv)");
  }
  double dt_s = o.dt_s;
  if (!o.dt_given) {
    dt_s = *format == Format::kTable ? 60.0 : 1.0;
  } else if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw InputError("--dt: the output step must be a positive number of seconds (got " +
                     scenario::format_number(dt_s) + ")");
  }
  const scenario::Scenario s = scenario::load_scenario(o.scenario_file);
  if (!(s.run.duration_s / dt_s < static_cast<double>(kMaxRecords))) {
    throw InputError("--dt " + scenario::format_number(dt_s) + " s over the " +
                     scenario::format_number(s.run.duration_s) + " s run of " + s.file +
                     " gives more than " + std::to_string(kMaxRecords) +
                     " records; choose a larger step");
  }
  const auto writer = make_writer(*format, std::cout, s, dt_s);
  scenario::for_each_massprops_record(
      s, dt_s, [&writer](const scenario::HistoryRecord& r) { writer->record(r); });
  writer->finish();
  std::cout.flush();
}

}  // namespace

void register_massprops(CLI::App& app) {
  auto opt = std::make_shared<MasspropsOptions>();
  CLI::App* sub = app.add_subcommand(
      "massprops",
      "Mass-property history of a scenario: masses, barycentre, inertia about D and G, "
      "relative angular momentum, one record per output step");
  sub->add_option("scenario", opt->scenario_file, "scenario file (TOML, see docs/scenario.md)")
      ->required();
  CLI::Option* dt = sub->add_option(
      "--dt", opt->dt_s, "output step in seconds (default: 60 for the table, 1 for json and csv)");
  sub->add_option("--format", opt->format,
                  "table (default: for people), json (one JSON object per line) or csv");
  sub->callback([opt, dt] {
    opt->dt_given = dt->count() > 0;
    run_massprops(*opt);
  });
}

}  // namespace spinhold::cli
