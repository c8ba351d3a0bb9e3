#pragma once
// The consistent example of the reference note (section 9; docs/model.md): a 10 x 8 x 24 m
// box body of three density zones, the thesis's lander, store and discard points, and the
// thesis's profile family. Used by tests, benchmarks and as the flight prior in examples.
#include "fsw/massprops/config.hpp"
#include "sim/profiles/profiles.hpp"

namespace spinhold::massprops {

/// Reference body and lander with drill radius r, drill bottom z_b0 and transit time tau.
inline Config reference_config(const double radius_m = 1.5, const double bottom_z_m = -22.0,
                               const double transit_time_s = 30.0) {
  Config c;
  Body& b = c.body;
  // R1 {x < 0, z >= -20}: Fe-Ni rich; R2 {x >= 0, y >= 0, z >= -20}: stony-iron;
  // R3 {x >= 0, y < 0, z >= -20} and the bottom slab {z < -20}: stony.
  b.boxes[0] = Box{Vec3(-8.0, -5.0, -20.0), Vec3(0.0, 3.0, 0.0), 7500.0};
  b.boxes[1] = Box{Vec3(0.0, 0.0, -20.0), Vec3(2.0, 3.0, 0.0), 5000.0};
  b.boxes[2] = Box{Vec3(0.0, -5.0, -20.0), Vec3(2.0, 0.0, 0.0), 3000.0};
  b.boxes[3] = Box{Vec3(-8.0, -5.0, -24.0), Vec3(2.0, 3.0, -20.0), 3000.0};
  b.box_count = 4;
  c.lander.mass_kg = 5000.0;
  c.lander.center_m = Vec3(0.5, 0.25, 0.75);
  c.lander.inertia_about_center_kgm2 = 3333.0 * Mat3::Identity();
  c.drill.radius_m = radius_m;
  c.drill.bottom_z_m = bottom_z_m;
  c.transfer.store_m = Vec3(-2.0, -2.0, 1.0);
  c.transfer.discard_m = Vec3(1.0, 1.0, 2.0);
  c.transfer.transit_time_s = transit_time_s;
  return c;
}

/// The thesis's profile family scaled to duration T: v0 = 1e-2 (120/T) m/s,
/// a0 = 1.5e-4 (120/T)^2 m/s^2, alpha from 0.1 to 1. `from_rest` sets v0 = a0 = 0.
inline ProfileParams reference_profile(const double duration_s, const bool from_rest) {
  ProfileParams p;
  p.duration_s = duration_s;
  const double k = 120.0 / duration_s;
  p.start_rate_mps = from_rest ? 0.0 : 1e-2 * k;
  p.start_accel_mps2 = from_rest ? 0.0 : 1.5e-4 * k * k;
  p.alpha_start = 0.1;
  p.alpha_end = 1.0;
  return p;
}

/// The thesis's initial spin (non-principal), rad/s.
inline Vec3 thesis_spin_radps() { return Vec3(6.114e-4, 4.442e-4, 4.363e-4); }

}  // namespace spinhold::massprops
