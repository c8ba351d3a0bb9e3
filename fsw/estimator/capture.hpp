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
#include <cstdint>

#include "fsw/common/linalg.hpp"
#include "fsw/reference/torque_free.hpp"

namespace spinhold::estimator {

struct SpinCapture {
  reference::TorqueFree model{};
  std::uint32_t cycles{0};  ///< measurements used so far
};

/// Restarts the capture (first measurement initialises it).
void capture_reset(SpinCapture& c);

/// One cycle: propagates by dt_s and, if rate_radps is non-null, corrects with gain
/// (0, 1]. inertia_kgm2 is used when the capture starts. Returns false (capture unchanged)
/// if the model cannot be built or propagated.
bool capture_update(SpinCapture& c, const Mat3& inertia_kgm2, const Vec3* rate_radps,
                    double gain, double dt_s);

/// The captured rate [rad/s] (zero before the first measurement).
Vec3 captured_rate_radps(const SpinCapture& c);

}  // namespace spinhold::estimator
