#pragma once
// The mass-property history of a scenario: the flight model (fsw/massprops) and the
// profiles of the scenario, evaluated on a time grid. Used by `spinhold massprops` and by
// ground tools that need I_G(t), h(t) of a scenario (docs/sdd/scenario.md, SC-2x).
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "fsw/massprops/model.hpp"
#include "sim/profiles/profiles.hpp"
#include "sim/scenario/scenario.hpp"

namespace spinhold::scenario {

/// The model and profiles of one scenario, evaluated at scenario time t (the profiles run
/// from t = profile_start_s). Cheap to query: each evaluation is O(1) in t.
class Timeline {
 public:
  /// Initialises the model and profiles. A scenario from load_scenario is always accepted;
  /// otherwise throws ScenarioError with the model's reason.
  explicit Timeline(const Scenario& s);

  /// Mass properties at scenario time t; at a discontinuity, the limit from `side`.
  /// Throws std::runtime_error if the model reports a status other than kOk (a bug).
  massprops::MassProperties at(double t_s,
                               massprops::Side side = massprops::Side::kAfter) const;
  /// The same, also giving the extraction state the mass properties were computed from.
  void evaluate(double t_s, massprops::Side side, massprops::ExtractionState& state,
                massprops::MassProperties& out) const;

  const massprops::Model& model() const { return *model_; }
  const massprops::Profiles& profiles() const { return *profiles_; }
  double profile_start_s() const { return start_s_; }

 private:
  std::unique_ptr<massprops::Model> model_;
  std::unique_ptr<massprops::Profiles> profiles_;
  double start_s_{0.0};
};

struct HistoryRecord {
  double t_s{0.0};
  massprops::MassProperties mp{};
};

/// Number of output times of a run of `duration_s` at step `dt_s` (both > 0). The times are
/// 0, dt, 2 dt, ... (as k * dt, no accumulated rounding) while below the duration, then the
/// duration itself.
std::size_t output_count(double duration_s, double dt_s);

/// Calls `visit` for each output time of s.run.duration_s at step dt_s, in order, with the
/// mass properties at that time (right limit at a discontinuity).
void for_each_massprops_record(const Scenario& s, double dt_s,
                               const std::function<void(const HistoryRecord&)>& visit);

/// The whole history at once.
std::vector<HistoryRecord> massprops_history(const Scenario& s, double dt_s);

}  // namespace spinhold::scenario
