#include "sim/simulator/truth.hpp"

#include <stdexcept>

namespace spinhold::simulator {
namespace {

using massprops::MassProperties;

Mat3 variant_inertia(PlantVariant v, const MassProperties& mp) {
  return v == PlantVariant::kThesis ? mp.inertia_D_kgm2 : mp.inertia_G_kgm2;
}

}  // namespace

plant::Variant to_plant_variant(PlantVariant v) {
  switch (v) {
    case PlantVariant::kFull: return plant::Variant::kFull;
    case PlantVariant::kQuasiStatic: return plant::Variant::kQuasiStatic;
    case PlantVariant::kThesis: return plant::Variant::kThesis;
  }
  throw std::invalid_argument("unknown plant variant");
}

Truth::Truth(const scenario::Scenario& s, PlantVariant variant, double max_step_s, double t0_s,
             plant::Midpoint midpoint)
    : timeline_(s),
      reference_(variant_inertia(variant, timeline_.at(0.0)), s.spin.omega0_radps),
      inertia0_(variant_inertia(variant, timeline_.at(0.0))),
      inertia0_inv_(inertia0_.inverse()),
      omega0_norm_(s.spin.omega0_radps.norm()),
      duration_s_(s.profile.duration_s) {
  plant::PlantOptions opt;
  opt.variant = to_plant_variant(variant);
  opt.max_step_s = max_step_s;
  opt.midpoint = midpoint;
  opt.breakpoints = plant::profile_breakpoints(timeline_.profiles());
  for (double& b : opt.breakpoints) b += timeline_.profile_start_s();
  plant_ = std::make_unique<plant::Plant>(
      opt,
      [this](double t, massprops::Side side) {
        MassProperties mp;
        timeline_.evaluate(t, side, state_, mp);
        state_t_s_ = t;
        return mp;
      },
      t0_s, s.spin.omega0_radps);
}

void Truth::advance_to(double t_end_s, const Vec3& torque_Nm) {
  const double dt = t_end_s - plant_->t_s();
  if (!(dt > 0.0)) throw std::logic_error("Truth::advance_to: time must increase");
  plant_->step(dt, torque_Nm);
  reference_.advance(dt);
}

TruthSample Truth::sample() const {
  TruthSample s;
  s.t_s = plant_->t_s();
  // The plant's latest evaluation was at its current time (plant.hpp), and with it the
  // extraction state for the drill sensors.
  if (state_t_s_ != s.t_s) throw std::logic_error("truth: extraction state not at plant time");
  const massprops::ExtractionState& st = state_;
  const double tp = s.t_s - timeline_.profile_start_s();
  const MassProperties& mp = plant_->mass_properties();
  const Mat3& inertia = plant_->variant_inertia(mp);
  const Vec3 h_rel = plant_->variant_h(mp);
  s.omega_radps = plant_->omega_radps();
  s.omega_ref_radps = reference_.omega_radps();
  s.attitude_error_rad = attitude_angle_rad(plant_->attitude(), reference_.attitude());
  s.inertia_kgm2 = inertia;
  s.cg_m = mp.barycenter_m;
  s.mass_kg = mp.mass_kg;

  // Exact feed-forward with the true quantities of the variant (physics note §6).
  const Vec3& wr = s.omega_ref_radps;
  const Mat3 inertia_rate = plant_->variant() == plant::Variant::kThesis
                                ? mp.inertia_D_rate_kgm2ps
                                : mp.inertia_G_rate_kgm2ps;
  const bool full = plant_->variant() == plant::Variant::kFull;
  const Vec3 h_rate = full ? mp.h_rel_rate_Nm : Vec3::Zero();
  const Vec3 wr_dot = -inertia0_inv_ * wr.cross(inertia0_ * wr);
  s.feedforward_ideal_Nm =
      inertia_rate * wr + inertia * wr_dot + h_rate + wr.cross(inertia * wr + h_rel);

  s.drill.bottom_z_m = st.core_bottom_z_m;
  s.drill.bottom_rate_mps = st.core_bottom_rate_mps;
  s.drill.stored_kg = mp.stored_mass_kg;
  s.drill.discarded_kg = mp.discarded_mass_kg;
  s.drill_state = tp < 0.0 ? can::DrillState::kIdle
                  : tp < duration_s_ ? can::DrillState::kExtracting
                                     : can::DrillState::kDone;
  return s;
}

}  // namespace spinhold::simulator
