#pragma once
// One run of a campaign made concrete: the draws of run k, and the scenario and FSW
// configuration they give (CMP-03..CMP-07).
#include <cstdint>
#include <string>
#include <vector>

#include "fsw/task/config.hpp"
#include "sim/campaign/spec.hpp"
#include "sim/scenario/scenario.hpp"
#include "sim/simulator/rng.hpp"

namespace spinhold::campaign {

/// One draw of a distribution (CMP-05). Normal truncation by rejection (the campaign file's
/// check keeps at least 1e-3 of the mass, so it ends; throws std::runtime_error after 1e6).
double draw(const Distribution& d, simulator::Rng& rng);

/// The seed of run k: SplitMix64 of (campaign seed, k), so run k's draws depend on nothing
/// else (not on the run count, the job count or the order the runs are done in).
std::uint64_t run_seed(std::uint64_t campaign_seed, std::uint64_t k);

/// Names of the drawn columns, in order: one per scalar or matrix dispersion, three
/// (name[0..2]) per vector.
std::vector<std::string> drawn_columns(const Campaign& c);

struct ResolvedRun {
  int index{0};
  std::uint64_t seed{0};          ///< run_seed(campaign seed, index)
  std::vector<double> drawn;      ///< the draws, as drawn_columns() names them
  std::string scenario_toml;      ///< the fully resolved scenario ([sim].fsw_config = fsw.cfg)
  std::string fsw_cfg;            ///< the fully resolved FSW configuration
  scenario::Scenario scenario;    ///< scenario_toml, parsed and validated
  task::FswConfig config{};       ///< fsw_cfg, parsed and checked
};

/// Draws run k and builds its scenario and configuration. The scenario's [sim].seed becomes
/// one derived from the run's seed (sensor noise differs from run to run). Throws
/// scenario::ScenarioError when a draw makes an invalid scenario or configuration (e.g. a
/// density drawn negative), naming the run.
ResolvedRun resolve_run(const Campaign& c, int k);

}  // namespace spinhold::campaign
