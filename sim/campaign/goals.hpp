#pragma once
// Monte Carlo goals (CMP-25..CMP-27, docs/campaign.md "Goals"): the campaign file's [goals]
// table, checked against the population (percentiles, stable fraction) and against each run
// (the limits a single run can miss), with a one-line cause for every run that misses one.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/campaign/runner.hpp"

namespace spinhold::campaign {

nlohmann::json to_json(const Goals& g);
Goals goals_from_json(const nlohmann::json& j);

/// One population goal: its name (the [goals] key), limit, the campaign's value, and whether
/// it is met. A goal over no finite value (every run failed) is not met.
struct GoalCheck {
  std::string goal;
  double limit{0.0};
  double value{0.0};
  bool met{false};
};
std::vector<GoalCheck> check_goals(const Goals& g, const std::vector<RunResult>& results);

/// A run that misses a goal: which ones, and one line on why. The cause comes from the run's
/// own figures first: did not run, bad commands, SAFE (with the fault bits it raised), time at
/// the torque limit; else the drawn parameters most extreme in the direction that raises the
/// campaign's peak error (Spearman over all the runs), with their percentile among the runs.
/// A statistical pointer, not a proof: the reproduce command re-runs the run alone for the
/// time series.
struct GoalMiss {
  int run{0};
  std::vector<std::string> missed;  ///< [goals] keys; a p99 goal is missed by a run above it
  std::string cause;
};

/// The runs that miss a goal, in run order. `drawn` names the drawn columns of the results.
std::vector<GoalMiss> goal_misses(const Goals& g, const std::vector<std::string>& drawn,
                                  const std::vector<RunResult>& results);

/// The names of the FSW's active fault bits set in `bits` (docs/fsw.md "Faults"), e.g.
/// "sensor data old (15), actuator (14)".
std::string fault_bit_names(unsigned bits);

}  // namespace spinhold::campaign
