#pragma once
// Result codes of the mass-property model and its profiles. Flight code never asserts on
// inputs: every check that can fail returns one of these, and `status_text` gives a short,
// static English reason for logs and ground-tool messages.
#include <cstdint>

namespace spinhold::massprops {

enum class Status : std::uint8_t {
  kOk = 0,
  kNotInitialised,        // evaluate/state called before a successful init
  kBadBoxCount,           // body.box_count outside [1, kMaxBoxes]
  kNonFinite,             // a NaN or infinite number in the configuration or state
  kEmptyBox,              // box min >= max on some axis
  kBadDensity,            // box density <= 0
  kBoxesOverlap,          // two boxes share volume
  kBadRadius,             // drill radius <= 0
  kBottomNotBelowSurface, // drill bottom z_b0 >= 0
  kBoxAboveMouth,         // material above z = 0 over the drill disc: D is not on the top face
  kNoMaterialAtMouth,     // no material just below the mouth
  kDrillLeavesBody,       // at some depth the drill disc is only partly inside the body
  kVoidInCore,            // at some depth above the lowest core material the disc is empty
  kBadLanderMass,         // lander mass < 0
  kBadLanderInertia,      // lander inertia not symmetric, not positive semi-definite or violating the triangle inequality
  kBadTransitTime,        // transit time < 0
  kBadDensityScale,       // density scale factor <= 0
  kStateOutOfRange,       // extraction state outside its domain (core above the mouth, alpha outside [0, 1], ...)
  kBadDuration,           // profile duration <= 0
  kBadStoredFraction,     // alpha start or end outside [0, 1]
  kProfileOvershoot,      // the drill-bottom profile rises above the surface z = 0
  kProfileBackwards,      // the drill-bottom profile moves down (negative rate) at some time
};

/// Short static reason for a status, e.g. "drill cylinder leaves the body laterally".
const char* status_text(Status s);

/// Outcome of an initialisation: the status and, where it applies, where the problem is.
struct InitResult {
  Status status{Status::kOk};
  int box{-1};          // offending box index, or -1
  int other_box{-1};    // second box (overlaps), or -1
  double depth_m{0.0};  // depth z of the offending slab (drill checks), else 0
  bool ok() const { return status == Status::kOk; }
};

}  // namespace spinhold::massprops
