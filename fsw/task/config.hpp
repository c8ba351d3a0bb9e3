#pragma once
// Configuration of the flight task: the on-board prior (what the FSW believes about the body
// before extraction), rates, limits and thresholds. Read once at start-up from a
// `key = value` file by parse_config (fsw/task/config_parser.hpp); keys in docs/fsw.md.
#include "fsw/calibration/calibration.hpp"
#include "fsw/common/linalg.hpp"
#include "fsw/estimator/config.hpp"
#include "fsw/feedforward/anticipation.hpp"
#include "fsw/massprops/config.hpp"
#include "fsw/modes/actuator.hpp"
#include "fsw/modes/faults.hpp"
#include "fsw/modes/modes.hpp"

namespace spinhold::task {

/// Range limits of the telemetry; a sample beyond them is rejected (range fault).
struct Limits {
  Vec3 torque_limit_Nm{1000.0, 1000.0, 1000.0};  ///< actuator limit per axis (>0)
  double rate_max_radps{0.01};           ///< |each body-rate component| must not exceed this
  double core_rate_max_mps{0.1};         ///< core-bottom rate within [-this, this]
  double core_position_margin_m{0.5};    ///< core bottom within [z_b0 - margin, margin]
  double mass_margin_fraction{0.5};      ///< stored, discarded in [-10 sigma, (1+m) M_core0]
  double extraction_start_m{0.01};       ///< lift that counts as extraction start
};

struct FswConfig {
  massprops::Config prior{};        ///< on-board prior: believed body, lander, drill, transfer
  double sample_time_s{0.1};        ///< cycle period
  Limits limits{};
  modes::FaultConfig faults{};
  modes::ActuatorConfig actuator{};
  modes::ModeConfig modes{};
  estimator::Config estimator{};
  calibration::Config calibration{};  ///< the calibration manoeuvre (off by default)
  feedforward::AnticipationConfig anticipation{};  ///< zero-transit jump plan (anticipation.*)
};

}  // namespace spinhold::task
