#pragma once
// Spin capture in standby: the initial rate for the reference, estimated from the gyro while
// no torque acts. A torque-free model of the body (prior inertia) predicts the rate from one
// cycle to the next and each measurement corrects it with gain g:
//   w <- propagate(w);  w <- w + g (w_meas - w)
// so the estimate follows a nutating spin and averages the gyro noise (steady-state 1-sigma
// about sqrt(g / (2 - g)) of the gyro's). Requirements EST-1x in docs/sdd/estimator.md.
//
// Gyro bias: for a rigid body spinning torque-free about a principal axis the rate is
// constant, so a constant bias is indistinguishable from spin; for a nutating spin it is
// observable in principle only through the nutation (hours). The capture therefore does not
// estimate bias: a ground-calibrated bias (estimator.gyro_bias_radps) is subtracted from
// every measurement, and the residual bias enters the reference's initial rate (see
// docs/sdd/estimator.md for what that costs).
//
// Identification: beside the filter the capture keeps the running sums of the samples
// (reference::SpinSamples); at the end of the standby capture_identify() decides whether the
// spin is steady (a principal axis of the true body) or nutating (docs/sdd/reference.md).
#include <cstdint>

#include "fsw/common/linalg.hpp"
#include "fsw/reference/spin_ident.hpp"
#include "fsw/reference/torque_free.hpp"

namespace spinhold::estimator {

struct SpinCapture {
  reference::TorqueFree model{};
  std::uint32_t cycles{0};  ///< measurements used so far
  double since_first_s{0.0};          ///< time since the first measurement
  reference::SpinSamples samples{};   ///< the measurements, for the identification
  reference::SpinTest ident{};        ///< set by capture_identify(); undecided before
};

/// Restarts the capture (first measurement initialises it).
void capture_reset(SpinCapture& c);

/// One cycle: propagates by dt_s and, if rate_radps is non-null, corrects with gain
/// (0, 1]; a fresh measurement (a new sample, not a slower sensor's repeat) is also kept for
/// the identification. inertia_kgm2 is used when the capture starts. Returns false (capture
/// unchanged) if the model cannot be built or propagated.
bool capture_update(SpinCapture& c, const Mat3& inertia_kgm2, const Vec3* rate_radps,
                    bool fresh, double gain, double dt_s);

/// Ends the capture: tests the samples against the prior inertia (reference::test_spin with
/// threshold sigmas and the gyro's bias walk) and keeps the verdict in c.ident. sigmas == 0
/// switches the identification off (undecided: the prior is kept).
void capture_identify(SpinCapture& c, const Mat3& inertia_kgm2, double sigmas,
                      double bias_walk_radps_per_sqrts);

/// The captured rate [rad/s] (zero before the first measurement): the samples' mean once
/// the spin is identified steady (the best estimate of a constant rate), else the filter's.
Vec3 captured_rate_radps(const SpinCapture& c);

}  // namespace spinhold::estimator
