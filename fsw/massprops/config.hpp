#pragma once
// Description of the body, lander, drill and transfer points: the fixed inputs of the
// mass-property model. Shared by the flight estimator (on-board prior), the ground tools
// (scenario files) and the truth plant. All values SI, body frame B (origin D at the drill
// mouth on the top face, z out of the surface, drill on the z axis).
#include <array>
#include <cstdint>

#include "fsw/common/linalg.hpp"

namespace spinhold::massprops {

inline constexpr int kMaxBoxes = 16;

/// An axis-aligned box of constant density. Boxes of one body do not overlap.
struct Box {
  Vec3 min_m{Vec3::Zero()};
  Vec3 max_m{Vec3::Zero()};
  double density_kgpm3{0.0};
};

/// The rock before any drilling: a union of non-overlapping boxes whose top face is z = 0
/// at the drill mouth.
struct Body {
  std::array<Box, kMaxBoxes> boxes{};
  int box_count{0};
};

/// The lander, rigidly attached to the rock.
struct Lander {
  double mass_kg{0.0};
  Vec3 center_m{Vec3::Zero()};
  Mat3 inertia_about_center_kgm2{Mat3::Zero()};
};

/// The core drill: a cylinder of radius r on the body z axis from bottom_z_m (z_b0 < 0) to 0.
struct Drill {
  double radius_m{0.0};
  double bottom_z_m{0.0};
};

/// Where extracted material goes. It travels from the hole mouth A = (0,0,0) along a straight
/// path at constant speed and arrives after transit_time_s (0: instantaneous, the thesis).
struct Transfer {
  Vec3 store_m{Vec3::Zero()};
  Vec3 discard_m{Vec3::Zero()};
  double transit_time_s{0.0};
};

/// Everything the mass-property model needs that does not change during extraction.
struct Config {
  Body body{};
  Lander lander{};
  Drill drill{};
  Transfer transfer{};
};

}  // namespace spinhold::massprops
