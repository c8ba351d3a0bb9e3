#pragma once
// Truth drill telemetry for estimator tests: the massprops model with the true densities,
// driven by the reference profile, sampled at the task rate.
#include <cmath>
#include <cstdint>

#include "fsw/estimator/estimator.hpp"
#include "sim/profiles/profiles.hpp"
#include "sim/profiles/reference_case.hpp"

namespace spinhold::estimator::testing {

struct Truth {
  massprops::Model model;
  massprops::Profiles profiles;
  bool init(const massprops::Config& cfg, double duration_s) {
    return model.init(cfg).ok() &&
           profiles.init(model, massprops::reference_profile(duration_s, true)).ok();
  }
  DrillSample sample(double t) const {
    massprops::ExtractionState st;
    profiles.state(model, t, massprops::Side::kBefore, st);
    const massprops::DrillState d = profiles.drill(t, massprops::Side::kBefore);
    return {d.z_m, d.rate_mps, st.store.arrived_kg, st.discard.arrived_kg};
  }
  massprops::MassProperties props(double t) const {
    massprops::MassProperties p;
    profiles.evaluate(model, t, massprops::Side::kBefore, p);
    return p;
  }
};

/// Deterministic standard-normal noise (xorshift + Box-Muller).
struct Noise {
  std::uint64_t s{0x9E3779B97F4A7C15ull};
  double uniform() {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return (static_cast<double>(s >> 11) + 0.5) / 9007199254740992.0;
  }
  double normal() {
    const double u = uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
};

/// The reference body with every box density (or only box `only_box`) times factor.
inline massprops::Config scaled_prior(double factor, int only_box = -1) {
  massprops::Config c = massprops::reference_config();
  for (int b = 0; b < c.body.box_count; ++b)
    if (only_box < 0 || b == only_box) c.body.boxes[static_cast<std::size_t>(b)].density_kgpm3 *= factor;
  return c;
}

inline double rel_error(const Mat3& a, const Mat3& b) { return (a - b).norm() / b.norm(); }

}  // namespace spinhold::estimator::testing
