#pragma once
// A campaign's output folder (CMP-11..CMP-13): runs.csv and runs.jsonl (one row per run),
// summary.json (order statistics, stable count, worst runs, Spearman sensitivity), the
// plots, and campaign.json (what the runs were, so shards can be merged).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/campaign/acceptance.hpp"
#include "sim/campaign/goals.hpp"
#include "sim/campaign/runner.hpp"

namespace spinhold::campaign {

/// What the outputs need to know about the campaign: written as campaign.json.
struct CampaignInfo {
  std::string file;
  std::string name;
  std::uint64_t seed{0};
  int runs{0};
  double stable_peak_rel{0.1};
  std::vector<std::string> drawn;  ///< drawn_columns()
  std::vector<std::string> cases;  ///< fault matrix: the case names (run k is case k)
  std::vector<CaseCriteria> criteria;  ///< fault matrix: what each case must show
  Goals goals;                     ///< Monte Carlo: the [goals] (CMP-25)
};
CampaignInfo info_of(const Campaign& c);
nlohmann::json to_json(const CampaignInfo& i);
CampaignInfo info_from_json(const nlohmann::json& j);

/// Nearest-rank percentile (the smallest value with at least p % of the values at or below it)
/// of the finite values; NaN when there are none.
double percentile(std::vector<double> v, double p);
/// Spearman's rank correlation (average ranks for ties) of the pairs where both are finite;
/// 0 when fewer than 3 or either side is constant.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

/// The summary of the results (in run order). A fault matrix's summary has a row per case
/// with its verdict (judge()), and cases_failed: how many missed their criteria (CMP-19). A
/// campaign with [goals] has each goal's value and verdict, goals_met, and every run that
/// misses a goal with its cause and reproduce command (CMP-26).
nlohmann::json summarise(const CampaignInfo& info, const std::vector<RunResult>& results);

/// Writes campaign.json, runs.csv, runs.jsonl, summary.json into dir (created), results in
/// run order; with `plots`, the PNGs through one gnuplot process. The files depend only on
/// (info, results): the same bytes however the runs were made. Throws std::runtime_error when
/// the folder cannot be written or gnuplot fails.
void write_outputs(const std::string& dir, const CampaignInfo& info,
                   const std::vector<RunResult>& results, bool plots);

/// One row of runs.jsonl per result; the inverse reads a folder's campaign.json and runs.jsonl.
std::string format_jsonl(const CampaignInfo& info, const std::vector<RunResult>& results);
void read_folder(const std::string& dir, CampaignInfo& info, std::vector<RunResult>& results);

}  // namespace spinhold::campaign
