#include "fsw/modes/faults.hpp"

#include <algorithm>
#include <cmath>

namespace spinhold::modes {
namespace {

constexpr double kMaxAge_s = 60.0;

std::uint16_t bump(std::uint16_t n) { return n < 0xFFFFu ? static_cast<std::uint16_t>(n + 1u) : n; }

bool in_range(int n) { return n >= 1 && n <= 1000; }

bool age_in_range(double age_s) { return age_s > 0.0 && age_s <= kMaxAge_s; }

// Time since the last valid sample; saturates (a day) so that it stays finite.
double age(double age_s, bool valid, double elapsed_s) {
  if (valid) return 0.0;
  const double step_s = std::isfinite(elapsed_s) && elapsed_s > 0.0 ? elapsed_s : 0.0;
  return std::min(age_s + step_s, 86400.0);
}

bool stale(std::uint16_t missing, int gap_cycles, int stale_cycles) {
  return missing >= std::max(gap_cycles, 0) + stale_cycles;
}

}  // namespace

bool valid(const FaultConfig& cfg) {
  return in_range(cfg.rate_stale_cycles) && in_range(cfg.drill_stale_cycles) &&
         in_range(cfg.overrun_cycles_to_safe) && age_in_range(cfg.rate_max_age_s) &&
         age_in_range(cfg.drill_max_age_s);
}

std::uint32_t update(FaultState& state, const FaultConfig& cfg, const Observations& obs) {
  state.rate_missing = obs.rate_valid ? std::uint16_t{0} : bump(state.rate_missing);
  state.drill_missing = obs.drill_valid ? std::uint16_t{0} : bump(state.drill_missing);
  state.overrun_run = obs.overrun ? bump(state.overrun_run) : std::uint16_t{0};
  state.rate_age_s = age(state.rate_age_s, obs.rate_valid, obs.elapsed_s);
  state.drill_age_s = age(state.drill_age_s, obs.drill_valid, obs.elapsed_s);

  std::uint32_t bits = 0;
  if (stale(state.rate_missing, obs.rate_gap_cycles, cfg.rate_stale_cycles))
    bits |= kFaultRateStale;
  if (stale(state.drill_missing, obs.drill_gap_cycles, cfg.drill_stale_cycles))
    bits |= kFaultDrillStale;
  if (state.rate_age_s > cfg.rate_max_age_s || state.drill_age_s > cfg.drill_max_age_s)
    bits |= kFaultSensorDataOld;
  if (obs.rate_e2e_error) bits |= kFaultRateE2e;
  if (obs.drill_e2e_error) bits |= kFaultDrillE2e;
  if (obs.rate_range_error) bits |= kFaultRateRange;
  if (obs.drill_range_error) bits |= kFaultDrillRange;
  if (obs.estimate_inconsistent) bits |= kFaultEstimateInconsistent;
  if (obs.bus_off) bits |= kFaultBusOff;
  if (obs.overrun) bits |= kFaultOverrun;
  if (state.overrun_run >= cfg.overrun_cycles_to_safe) bits |= kFaultOverrunPersistent;
  if (obs.command_invalid) bits |= kFaultCommandInvalid;
  if (obs.ground_e2e_error) bits |= kFaultGroundE2e;
  if (obs.rate_sequence_error) bits |= kFaultRateSequence;
  if (obs.drill_sequence_error) bits |= kFaultDrillSequence;
  if (obs.actuator_fault) bits |= kFaultActuator;
  state.active = bits;
  state.latched |= bits;
  return bits;
}

void reset_latched(FaultState& state) { state.latched = 0; }

}  // namespace spinhold::modes
