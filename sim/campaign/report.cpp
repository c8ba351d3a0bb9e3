#include "sim/campaign/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace spinhold::campaign {

namespace {
nlohmann::json criteria_json(const std::vector<CaseCriteria>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : v)
    a.push_back({{"expect", expect_name(c.expect)},
                 {"recovers", c.recovers},
                 {"detect_within_cycles", c.detect_within_cycles}});
  return a;
}
}  // namespace

CampaignInfo info_of(const Campaign& c) {
  CampaignInfo i{c.file, c.name, c.seed, c.runs, c.stable_peak_rel, drawn_columns(c), {}, {},
                 c.goals};
  for (const auto& fc : c.cases) {
    i.cases.push_back(fc.name);
    i.criteria.push_back({fc.expect, fc.recovers, fc.detect_within_cycles});
  }
  return i;
}

nlohmann::json to_json(const CampaignInfo& i) {
  return {{"file", i.file},   {"name", i.name},
          {"seed", i.seed},   {"runs", i.runs},
          {"stable_peak_rel", i.stable_peak_rel}, {"drawn", i.drawn},
          {"cases", i.cases}, {"case_criteria", criteria_json(i.criteria)},
          {"goals", to_json(i.goals)}};
}

CampaignInfo info_from_json(const nlohmann::json& j) {
  CampaignInfo i;
  i.file = j.at("file").get<std::string>();
  i.name = j.at("name").get<std::string>();
  i.seed = j.at("seed").get<std::uint64_t>();
  i.runs = j.at("runs").get<int>();
  i.stable_peak_rel = j.at("stable_peak_rel").get<double>();
  i.drawn = j.at("drawn").get<std::vector<std::string>>();
  i.cases = j.at("cases").get<std::vector<std::string>>();
  if (j.contains("goals")) i.goals = goals_from_json(j.at("goals"));
  for (const auto& c : j.at("case_criteria")) {
    const std::string e = c.at("expect").get<std::string>();
    i.criteria.push_back({e == "detect"     ? Expect::kDetect
                          : e == "tolerate" ? Expect::kTolerate
                                            : Expect::kEither,
                          c.at("recovers").get<bool>(),
                          c.value("detect_within_cycles", kDetectWithinCycles)});
  }
  return i;
}

double percentile(std::vector<double> v, double p) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

namespace {

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&v](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double avg = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = avg;
    i = j + 1;
  }
  return r;
}

}  // namespace

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> a, b;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      a.push_back(x[i]);
      b.push_back(y[i]);
    }
  if (a.size() < 3) return 0.0;
  const auto ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(ra.size());
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / n;
  const double mb = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  if (saa == 0.0 || sbb == 0.0) return 0.0;
  return sab / std::sqrt(saa * sbb);
}

nlohmann::json summarise(const CampaignInfo& info, const std::vector<RunResult>& results) {
  nlohmann::json s;
  s["campaign"] = info.name;
  s["file"] = info.file;
  s["seed"] = info.seed;
  s["runs"] = results.size();
  std::size_t stable = 0, failed = 0;
  for (const auto& r : results) {
    stable += r.stable ? 1 : 0;
    failed += r.ok ? 0 : 1;
  }
  s["stable"] = stable;
  s["failed"] = failed;
  s["stable_peak_rel"] = info.stable_peak_rel;

  auto column = [&](std::size_t m) {
    std::vector<double> v;
    for (const auto& r : results) v.push_back(r.ok ? r.metrics[m] : std::nan(""));
    return v;
  };
  nlohmann::json figs;
  for (std::size_t m = 0; m < metric_names().size(); ++m) {
    const auto v = column(m);
    figs[metric_names()[m]] = {{"p50", percentile(v, 50)}, {"p90", percentile(v, 90)},
                               {"p99", percentile(v, 99)}, {"max", percentile(v, 100)}};
  }
  s["figures"] = figs;

  auto reproduce = [&](int run) {
    return "spinhold campaign " + info.file + " --run " + std::to_string(run) + " --out run-" +
           std::to_string(run);
  };
  // Ten worst by peak error (failed runs first: they are the worst of all).
  std::vector<std::size_t> order(results.size());
  std::iota(order.begin(), order.end(), 0);
  auto badness = [&](std::size_t i) {
    const auto& r = results[i];
    return r.ok && std::isfinite(r.metrics[kPeakErrorRel]) ? r.metrics[kPeakErrorRel]
                                                          : std::numeric_limits<double>::infinity();
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return badness(a) > badness(b); });
  nlohmann::json worst = nlohmann::json::array();
  for (std::size_t i = 0; i < order.size() && i < 10; ++i) {
    const auto& r = results[order[i]];
    nlohmann::json w = {{"run", r.index},
                        {"peak_error_rel", r.ok ? nlohmann::json(r.metrics[kPeakErrorRel])
                                                : nlohmann::json(nullptr)},
                        {"reproduce", reproduce(r.index)}};
    if (!r.ok) w["error"] = r.error;
    worst.push_back(w);
  }
  s["worst"] = worst;

  if (info.goals.any()) {
    nlohmann::json goals = nlohmann::json::array();
    bool met = true;
    for (const auto& g : check_goals(info.goals, results)) {
      goals.push_back({{"goal", g.goal}, {"limit", g.limit},
                       {"value", std::isfinite(g.value) ? nlohmann::json(g.value) : nlohmann::json()},
                       {"met", g.met}});
      met = met && g.met;
    }
    s["goals"] = goals;
    s["goals_met"] = met;
    nlohmann::json misses = nlohmann::json::array();
    for (const auto& m : goal_misses(info.goals, info.drawn, results))
      misses.push_back({{"run", m.run}, {"missed", m.missed}, {"cause", m.cause},
                        {"reproduce", reproduce(m.run)}});
    s["goal_misses"] = misses;
  }

  // Sensitivity: Spearman of each drawn column with peak error and impulse ratio, ranked by
  // |rho| against peak error.
  const auto peak = column(kPeakErrorRel), ratio = column(kImpulseRatio);
  struct Row {
    std::string name;
    double rho_peak, rho_ratio;
  };
  std::vector<Row> rows;
  for (std::size_t p = 0; p < info.drawn.size(); ++p) {
    std::vector<double> x;
    for (const auto& r : results) x.push_back(p < r.drawn.size() ? r.drawn[p] : std::nan(""));
    rows.push_back({info.drawn[p], spearman(x, peak), spearman(x, ratio)});
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return std::fabs(a.rho_peak) > std::fabs(b.rho_peak);
  });
  nlohmann::json sens = nlohmann::json::array();
  for (const auto& r : rows)
    sens.push_back({{"parameter", r.name},
                    {"spearman_peak_error", r.rho_peak},
                    {"spearman_impulse_ratio", r.rho_ratio}});
  s["sensitivity"] = sens;

  // Fault matrix: a row per case.
  if (!info.cases.empty()) {
    nlohmann::json cases = nlohmann::json::array();
    std::size_t failing = 0;
    for (const auto& r : results) {
      const auto k = static_cast<std::size_t>(r.index);
      const auto name = k < info.cases.size() ? info.cases[k] : std::string("?");
      const CaseCriteria criteria = k < info.criteria.size() ? info.criteria[k] : CaseCriteria{};
      const Verdict v = judge(criteria, r);
      if (!v.pass) ++failing;
      nlohmann::json row = {{"case", name}, {"run", r.index}, {"ok", r.ok},
                            {"expect", expect_name(criteria.expect)},
                            {"recovers", criteria.recovers},
                            {"detect_within_cycles", criteria.detect_within_cycles},
                            {"verdict", v.pass ? "pass" : "fail"}};
      if (!v.pass) row["why"] = v.why;
      if (!r.ok) row["error"] = r.error;
      for (const Metric m : {kDetectedBits, kCyclesToDetect, kCyclesToSafe, kCyclesToRecover,
                             kPeakErrorRel,
                             kSafeS, kNonFiniteCmds, kOutOfLimitCmds, kOutsideActiveCmds,
                             kFramesRejected})
        row[metric_names()[m]] = r.metrics[m];
      cases.push_back(row);
    }
    s["cases"] = cases;
    s["cases_failed"] = failing;
  }
  return s;
}

namespace {

std::string g17(double v) {
  if (std::isnan(v)) return "nan";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string csv_text(const CampaignInfo& info, const std::vector<RunResult>& results) {
  std::ostringstream o;
  o << "run,seed,ok,stable";
  for (const auto& d : info.drawn) o << ',' << d;
  for (const auto& m : metric_names()) o << ',' << m;
  o << '\n';
  for (const auto& r : results) {
    o << r.index << ',' << r.seed << ',' << (r.ok ? 1 : 0) << ',' << (r.stable ? 1 : 0);
    for (std::size_t i = 0; i < info.drawn.size(); ++i)
      o << ',' << g17(i < r.drawn.size() ? r.drawn[i] : std::nan(""));
    for (double m : r.metrics) o << ',' << (r.ok ? g17(m) : "nan");
    o << '\n';
  }
  return o.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

// Gnuplot strings in single quotes: a quote is doubled.
std::string quoted(const std::string& s) {
  std::string o = "'";
  for (char ch : s) o += ch == '\'' ? std::string("''") : std::string(1, ch);
  return o + "'";
}

void plot(const std::string& dir, const CampaignInfo& info, const std::vector<RunResult>& results,
          const nlohmann::json& summary) {
  // Data for the CDF: sorted finite peak errors with their cumulative fraction.
  std::vector<double> peak;
  for (const auto& r : results)
    if (r.ok && std::isfinite(r.metrics[kPeakErrorRel])) peak.push_back(r.metrics[kPeakErrorRel]);
  std::sort(peak.begin(), peak.end());
  std::ostringstream cdf;
  for (std::size_t i = 0; i < peak.size(); ++i)
    cdf << g17(peak[i]) << ' ' << g17(static_cast<double>(i + 1) / static_cast<double>(peak.size()))
        << '\n';
  write_file(dir + "/peak_error_cdf.dat", cdf.str());

  // Column numbers in runs.csv (1-based): run, seed, ok, stable, drawn..., metrics...
  const std::size_t first_metric = 5 + info.drawn.size();
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 900,600\nset datafile separator ','\n"
     << "set grid\nset key off\n";
  gp << "set output 'peak_error_cdf.png'\nset datafile separator whitespace\n"
     << "set title " << quoted("CDF of peak |w - w_ref| / |w0|, " + info.name) << "\n"
     << "set xlabel 'peak |w - w_ref| / |w0|'\nset ylabel 'fraction of runs'\n"
     << "plot 'peak_error_cdf.dat' using 1:2 with steps lw 2\n";
  gp << "set datafile separator ','\nset output 'impulse_ratio_hist.png'\n"
     << "set title " << quoted("impulse ratio (applied / ideal feed-forward), " + info.name) << "\n"
     << "set xlabel 'impulse ratio'\nset ylabel 'runs'\nset style fill solid 0.5\n"
     << "stats 'runs.csv' using " << first_metric + kImpulseRatio << " nooutput\n"
     << "bw = (STATS_max - STATS_min) > 0 ? (STATS_max - STATS_min) / 30.0 : 1.0\n"
     << "bin(x) = bw * floor(x / bw) + bw / 2\n"
     << "plot 'runs.csv' every ::1 using (bin($" << first_metric + kImpulseRatio
     << ")):(1.0) smooth frequency with boxes\n";
  // Scatter of peak error against the three most sensitive parameters.
  const auto& sens = summary.at("sensitivity");
  for (std::size_t i = 0; i < sens.size() && i < 3; ++i) {
    const std::string name = sens[i].at("parameter").get<std::string>();
    const auto it = std::find(info.drawn.begin(), info.drawn.end(), name);
    const std::size_t col = 5 + static_cast<std::size_t>(it - info.drawn.begin());
    gp << "set output 'scatter_" << i + 1 << ".png'\n"
       << "set title " << quoted("peak error against " + name) << "\n"
       << "set xlabel " << quoted(name) << "\nset ylabel 'peak |w - w_ref| / |w0|'\n"
       << "plot 'runs.csv' every ::1 using " << col << ":" << first_metric + kPeakErrorRel
       << " with points pt 7 ps 0.5\n";
  }
  write_file(dir + "/plots.gp", gp.str());
  const std::string cmd = "cd '" + dir + "' && gnuplot plots.gp 2> plots.log";
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    throw std::runtime_error("gnuplot failed (exit " + std::to_string(rc) + "), see " + dir +
                             "/plots.log; is gnuplot-nox installed?");
}

}  // namespace

std::string format_jsonl(const CampaignInfo& info, const std::vector<RunResult>& results) {
  std::string out;
  for (const auto& r : results) out += to_json(r, info.drawn).dump() + '\n';
  return out;
}

void read_folder(const std::string& dir, CampaignInfo& info, std::vector<RunResult>& results) {
  std::ifstream ci(dir + "/campaign.json");
  if (!ci) throw std::runtime_error("cannot read " + dir + "/campaign.json");
  info = info_from_json(nlohmann::json::parse(ci));
  std::ifstream in(dir + "/runs.jsonl");
  if (!in) throw std::runtime_error("cannot read " + dir + "/runs.jsonl");
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) results.push_back(result_from_json(nlohmann::json::parse(line), info.drawn));
}

namespace {
// The fault matrix's table: a row per case from the summary's rows (CMP-19).
std::string cases_csv(const nlohmann::json& summary) {
  static const char* const cols[] = {"detected_bits",     "cycles_to_detect",
                                     "cycles_to_safe",    "cycles_to_recover",
                                     "peak_error_rel",    "nonfinite_cmds",
                                     "out_of_limit_cmds", "outside_active_cmds"};
  std::ostringstream o;
  o << "case,expect,recovers";
  for (const char* c : cols) o << ',' << c;
  o << ",verdict,why\n";
  for (const auto& row : summary.at("cases")) {
    o << row.at("case").get<std::string>() << ',' << row.at("expect").get<std::string>() << ','
      << (row.at("recovers").get<bool>() ? 1 : 0);
    for (const char* c : cols)
      o << ',' << g17(row.at(c).is_null() ? std::nan("") : row.at(c).get<double>());
    std::string why = row.contains("why") ? row.at("why").get<std::string>() : "";
    // A CSV field: quoted, inner quotes doubled.
    std::string q;
    for (char ch : why) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    o << ',' << row.at("verdict").get<std::string>() << ",\"" << q << "\"\n";
  }
  return o.str();
}
}  // namespace

void write_outputs(const std::string& dir, const CampaignInfo& info,
                   const std::vector<RunResult>& results, bool plots) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output folder '" + dir + "': " + ec.message());
  write_file(dir + "/campaign.json", to_json(info).dump(2) + '\n');
  write_file(dir + "/runs.csv", csv_text(info, results));
  write_file(dir + "/runs.jsonl", format_jsonl(info, results));
  const nlohmann::json summary = summarise(info, results);
  write_file(dir + "/summary.json", summary.dump(2) + '\n');
  if (summary.contains("cases")) write_file(dir + "/cases.csv", cases_csv(summary));
  if (plots && !results.empty()) plot(dir, info, results, summary);
}

}  // namespace spinhold::campaign
