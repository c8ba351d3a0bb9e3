// spinhold campaign FILE [--runs N] [--jobs J] [--out DIR] [--run K] [--shard I/N] [--no-plots]
// spinhold campaign merge DIR... --out DIR
// Robustness campaigns: Monte Carlo over the campaign's dispersions (docs/campaign.md, CMP-01).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "sim/campaign/report.hpp"
#include "sim/campaign/runner.hpp"
#include "sim/campaign/spec.hpp"
#include "sim/campaign/world.hpp"
#include "sim/cli/commands.hpp"
#include "sim/simulator/record.hpp"

namespace spinhold::cli {

namespace {

struct CampaignCliOptions {
  std::string file;
  int runs{0};
  int jobs{0};
  std::string out;
  int run{-1};
  std::string shard;
  bool no_plots{false};
  std::vector<std::string> merge_dirs;
  std::string merge_out;
};

/// Progress on stderr: a bar with rate and ETA on a terminal, else a line per 10 %.
class Progress {
 public:
  Progress() : tty_(isatty(2) != 0) {}
  void operator()(std::size_t done, std::size_t total) {
    const double s = std::chrono::duration<double>(Clock::now() - t0_).count();
    const double rate = s > 0.0 ? static_cast<double>(done) / s : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
    const int pct = static_cast<int>(100 * done / total);
    if (tty_) {
      if (done != total && s - last_s_ < 0.1) return;
      last_s_ = s;
      char bar[31];
      const int filled = static_cast<int>(30 * done / total);
      for (int i = 0; i < 30; ++i) bar[i] = i < filled ? '#' : '.';
      bar[30] = '\0';
      std::fprintf(stderr, "\r[%s] %3d%% %zu/%zu runs, %.1f runs/s, ETA %.0f s ", bar, pct, done,
                   total, rate, eta);
      if (done == total) std::fputc('\n', stderr);
    } else if (pct / 10 > last_decile_ || done == total) {
      last_decile_ = pct / 10;
      std::fprintf(stderr, "campaign: %3d%% (%zu/%zu runs, %.1f runs/s, ETA %.0f s)\n", pct, done,
                   total, rate, eta);
    }
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool tty_;
  Clock::time_point t0_{Clock::now()};
  double last_s_{-1.0};
  int last_decile_{0};
};

void parse_shard(const std::string& s, int& i, int& n) {
  const auto slash = s.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t a = 0, b = 0;
    i = std::stoi(s.substr(0, slash), &a);
    n = std::stoi(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw InputError("--shard must be I/N, e.g. 0/4 (got '" + s + "')");
  }
  if (n < 1 || i < 0 || i >= n) throw InputError("--shard I/N needs 0 <= I < N (got " + s + ")");
}

// The goals, each met or not, and every run that misses one with its cause and reproduce
// command (CMP-26); exits 1 when a goal is not met (CMP-27).
void print_goals(const nlohmann::json& s, const std::string& dir) {
  for (const auto& g : s.at("goals")) {
    const auto& v = g.at("value");
    const bool lower = g.at("goal").get<std::string>() == "stable_fraction";
    std::printf("  goal %-20s %s %-9.4g got %-11.4g %s\n", g.at("goal").get<std::string>().c_str(),
                lower ? ">=" : "<=", g.at("limit").get<double>(),
                v.is_null() ? std::nan("") : v.get<double>(), g.at("met").get<bool>() ? "met" : "NOT MET");
  }
  const auto& misses = s.at("goal_misses");
  std::printf("  %zu runs miss a goal%s\n", misses.size(), misses.empty() ? "" : ":");
  for (const auto& m : misses) {
    std::string which;
    for (const auto& w : m.at("missed")) {
      if (!which.empty()) which += ',';
      which += w.get<std::string>();
    }
    std::printf("    run %d [%s]: %s\n      %s\n", m.at("run").get<int>(), which.c_str(),
                m.at("cause").get<std::string>().c_str(),
                m.at("reproduce").get<std::string>().c_str());
  }
  std::fflush(stdout);
  if (!s.at("goals_met").get<bool>()) {
    std::fprintf(stderr, "spinhold campaign: a goal is not met (summary in %s/summary.json)\n",
                 dir.c_str());
    throw CLI::RuntimeError(1);
  }
}

// Prints the summary; a fault matrix whose cases missed their criteria then exits 1 (CMP-19).
void print_summary(const nlohmann::json& s, const std::string& dir) {
  const auto& f = s.at("figures");
  auto fig = [&](const char* m) {
    auto v = [&](const char* q) {
      const auto& x = f.at(m).at(q);
      return x.is_null() ? std::nan("") : x.get<double>();
    };
    char b[160];
    std::snprintf(b, sizeof b, "  %-22s p50 %-11.4g p90 %-11.4g p99 %-11.4g max %.4g\n", m,
                  v("p50"), v("p90"), v("p99"), v("max"));
    return std::string(b);
  };
  std::cout << "spinhold campaign: " << s.at("campaign").get<std::string>() << ", "
            << s.at("runs").get<std::size_t>() << " runs, " << s.at("stable").get<std::size_t>()
            << " stable, " << s.at("failed").get<std::size_t>() << " failed\n"
            << fig("peak_error_rel") << fig("rms_error_rel") << fig("impulse_ratio")
            << fig("peak_torque_Nm") << fig("limited_s") << fig("safe_s")
            << "  outputs in " << dir << "/: runs.csv runs.jsonl summary.json campaign.json\n";
  if (s.contains("goals")) print_goals(s, dir);
  if (!s.contains("cases")) return;
  std::printf("  %-30s %-8s %-8s %-7s %-7s %-7s %-10s %-7s %-9s %s\n", "case", "expect", "bits",
              "detect", "to_safe", "recover", "peak_err", "safe_s", "bad cmds", "verdict");
  for (const auto& c : s.at("cases")) {
    auto n = [&c](const char* k) { return c.at(k).is_null() ? std::nan("") : c.at(k).get<double>(); };
    std::printf("  %-30s %-8s 0x%-6x %-7.0f %-7.0f %-7.0f %-10.3g %-7.1f %.0f/%.0f/%-5.0f %s\n",
                c.at("case").get<std::string>().c_str(), c.at("expect").get<std::string>().c_str(),
                static_cast<unsigned>(n("detected_bits")), n("cycles_to_detect"),
                n("cycles_to_safe"), n("cycles_to_recover"), n("peak_error_rel"), n("safe_s"),
                n("nonfinite_cmds"), n("out_of_limit_cmds"), n("outside_active_cmds"),
                c.at("verdict").get<std::string>().c_str());
    if (c.contains("why")) std::printf("      %s\n", c.at("why").get<std::string>().c_str());
  }
  const auto failing = s.at("cases_failed").get<std::size_t>();
  std::printf("  %zu of %zu cases failed their criteria (detect <= 3 cycles or peak <= 5e-3, "
              "recover <= 10 cycles, command invariants); table in %s/cases.csv\n",
              failing, s.at("cases").size(), dir.c_str());
  std::fflush(stdout);
  if (failing > 0) throw CLI::RuntimeError(1);
}

void run_alone(const campaign::Campaign& c, int k, const std::string& dir, bool plots) {
  if (k < 0) throw InputError("--run K needs K >= 0");
  campaign::ResolvedRun run = campaign::resolve_run(c, k);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("cannot create output folder '" + dir + "': " + ec.message());
  std::ofstream(dir + "/scenario.toml") << run.scenario_toml;
  std::ofstream(dir + "/fsw.cfg") << run.fsw_cfg;
  std::ofstream csv(dir + "/timeseries.csv");
  std::ofstream log(dir + "/bus.log");
  if (!csv || !log) throw InputError("cannot write into output folder '" + dir + "'");
  simulator::RunSinks sinks;
  sinks.csv = &csv;
  sinks.candump = &log;
  const campaign::RunResult r = campaign::run_one(c, run, sinks);
  csv.close();
  log.close();
  const auto info = campaign::info_of(c);
  std::ofstream(dir + "/result.json") << campaign::to_json(r, info.drawn).dump(2) << '\n';
  if (!r.ok) throw std::runtime_error("run " + std::to_string(k) + " failed: " + r.error);
  if (plots) simulator::write_plots(dir);
  std::cout << "spinhold campaign: run " << k << " of " << c.name << " (seed " << r.seed << ")\n";
  for (std::size_t i = 0; i < info.drawn.size(); ++i)
    std::printf("  %-40s %.17g\n", info.drawn[i].c_str(), r.drawn[i]);
  for (std::size_t i = 0; i < campaign::metric_names().size(); ++i)
    std::printf("  %-40s %.17g\n", campaign::metric_names()[i].c_str(), r.metrics[i]);
  std::cout << "  outputs in " << dir << "/: scenario.toml fsw.cfg timeseries.csv bus.log "
               "result.json\n";
}

void run_campaign(CampaignCliOptions& o) {
  if (o.file.empty()) throw InputError("give a campaign FILE (or: campaign merge DIR...)");
  campaign::Campaign c = campaign::load_campaign(o.file);
  if (o.runs < 0) throw InputError("--runs must be positive");
  if (o.runs > 0) c.runs = o.runs;
  if (o.jobs < 0) throw InputError("--jobs must be positive");
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::string dir = o.out.empty() ? "out/campaign-" + c.name : o.out;
  if (o.run >= 0) {
    run_alone(c, o.run, o.run >= 0 && o.out.empty() ? dir + "/run-" + std::to_string(o.run) : dir,
              !o.no_plots);
    return;
  }
  int shard = 0, shards = 1;
  if (!o.shard.empty()) parse_shard(o.shard, shard, shards);
  // Under mpirun each rank takes the indices k = rank (mod ranks) and rank 0 writes (CMP-16).
  const campaign::World world = campaign::start_world();
  struct Finish {
    campaign::World w;
    ~Finish() { campaign::finish_world(w); }
  } finish{world};
  if (world.size > 1) {
    if (!o.shard.empty()) throw InputError("--shard and mpirun exclude each other");
    shard = world.rank;
    shards = world.size;
  }
  std::vector<int> indices;
  for (int k = shard; k < c.runs; k += shards) indices.push_back(k);
  Progress progress;
  const auto mine = campaign::run_many(c, indices, jobs, [&](std::size_t d, std::size_t t) {
    if (world.rank == 0) progress(d, t);
  });
  const auto info = campaign::info_of(c);
  const auto results = campaign::gather(world, info, mine);
  if (world.rank != 0) return;
  try {
    campaign::write_outputs(dir, info, results, !o.no_plots);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  print_summary(campaign::summarise(info, results), dir);
}

void run_merge(CampaignCliOptions& o) {
  if (o.merge_out.empty()) throw InputError("merge: give --out DIR");
  campaign::CampaignInfo info;
  std::vector<campaign::RunResult> all;
  for (std::size_t i = 0; i < o.merge_dirs.size(); ++i) {
    campaign::CampaignInfo shard;
    std::vector<campaign::RunResult> results;
    try {
      campaign::read_folder(o.merge_dirs[i], shard, results);
    } catch (const std::exception& e) {
      throw InputError(o.merge_dirs[i] + ": " + e.what());
    }
    if (i == 0) info = shard;
    else if (campaign::to_json(shard) != campaign::to_json(info))
      throw InputError(o.merge_dirs[i] + ": not a shard of the same campaign as " +
                       o.merge_dirs[0] + " (campaign.json differs)");
    all.insert(all.end(), results.begin(), results.end());
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return a.index < b.index;
  });
  for (std::size_t i = 1; i < all.size(); ++i)
    if (all[i].index == all[i - 1].index)
      throw InputError("merge: run " + std::to_string(all[i].index) + " is in two shards");
  campaign::write_outputs(o.merge_out, info, all, !o.no_plots);
  print_summary(campaign::summarise(info, all), o.merge_out);
}

}  // namespace

void register_campaign(CLI::App& app) {
  auto o = std::make_shared<CampaignCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "campaign", "Robustness campaign: Monte Carlo runs of the closed loop in process over the "
                  "campaign file's dispersions, on a thread pool (docs/campaign.md)");
  sub->add_option("file", o->file, "campaign file (docs/campaign.md)");
  sub->add_option("--runs", o->runs, "run count (default: the file's [campaign].runs)");
  sub->add_option("--jobs", o->jobs, "threads (default: the core count)");
  sub->add_option("--out", o->out, "output folder (default out/campaign-<name>)");
  sub->add_option("--run", o->run,
                  "re-run run K alone: its resolved scenario and FSW configuration, time "
                  "series and bus log (default folder out/campaign-<name>/run-K)");
  sub->add_option("--shard", o->shard, "run only the indices k with k mod N = I (I/N)");
  sub->add_flag("--no-plots", o->no_plots, "skip the PNG plots");
  CLI::App* merge = sub->add_subcommand("merge", "merge the output folders of shards");
  merge->add_option("dirs", o->merge_dirs, "shard output folders")->required();
  merge->add_option("--out", o->merge_out, "merged output folder")->required();
  merge->add_flag("--no-plots", o->no_plots, "skip the PNG plots");
  sub->callback([o, merge] {
    if (merge->parsed()) run_merge(*o);
    else run_campaign(*o);
  });
}

}  // namespace spinhold::cli
