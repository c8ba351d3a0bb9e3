#include "fsw/modes/faults.hpp"

namespace spinhold::modes {
namespace {

std::uint16_t bump(std::uint16_t n) { return n < 0xFFFFu ? static_cast<std::uint16_t>(n + 1u) : n; }

bool in_range(int n) { return n >= 1 && n <= 1000; }

}  // namespace

bool valid(const FaultConfig& cfg) {
  return in_range(cfg.rate_stale_cycles) && in_range(cfg.drill_stale_cycles) &&
         in_range(cfg.overrun_cycles_to_safe);
}

std::uint32_t update(FaultState& state, const FaultConfig& cfg, const Observations& obs) {
  state.rate_missing = obs.rate_valid ? std::uint16_t{0} : bump(state.rate_missing);
  state.drill_missing = obs.drill_valid ? std::uint16_t{0} : bump(state.drill_missing);
  state.overrun_run = obs.overrun ? bump(state.overrun_run) : std::uint16_t{0};

  std::uint32_t bits = 0;
  if (state.rate_missing >= cfg.rate_stale_cycles) bits |= kFaultRateStale;
  if (state.drill_missing >= cfg.drill_stale_cycles) bits |= kFaultDrillStale;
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
