#include "sim/simulator/truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

ResampledMassProps::ResampledMassProps(const scenario::Timeline& timeline, bool thesis_inertia,
                                       double spacing_s)
    : timeline_(timeline), thesis_(thesis_inertia), spacing_s_(spacing_s) {
  if (!(spacing_s > 0.0) || !std::isfinite(spacing_s))
    throw std::invalid_argument("resampled mass properties: spacing must be > 0");
  breakpoints_ = plant::profile_breakpoints(timeline_.profiles());  // ascending
  for (double& b : breakpoints_) b += timeline_.profile_start_s();
}

void ResampledMassProps::exact(double t_s, massprops::Side side, Node& out) const {
  out.t_s = t_s;
  timeline_.evaluate(t_s, side, out.state, out.mp);
}

void ResampledMassProps::seek(double t_s, massprops::Side side) {
  // The breakpoints are visited in ascending order (nodes only advance): bp_after_ is kept
  // as std::upper_bound's answer for the latest start, without a search.
  const std::size_t n_bp = breakpoints_.size();
  auto next_node = [this, n_bp](double t) {
    // The next multiple of the spacing (not one rounding away), or an earlier breakpoint.
    double g = (std::floor(t / spacing_s_) + 1.0) * spacing_s_;
    if (g - t <= 1e-9 * std::max(1.0, std::fabs(t))) g += spacing_s_;
    while (bp_after_ < n_bp && breakpoints_[bp_after_] <= t) ++bp_after_;
    return bp_after_ < n_bp && breakpoints_[bp_after_] < g ? breakpoints_[bp_after_] : g;
  };
  // Whether t (>= the latest start) is a breakpoint: std::binary_search from bp_after_ on.
  auto is_breakpoint = [this, n_bp](double t) {
    std::size_t i = bp_after_;
    while (i < n_bp && breakpoints_[i] < t) ++i;
    return i < n_bp && breakpoints_[i] == t;
  };
  if (!started_) {
    exact(t_s, massprops::Side::kAfter, a_);
    exact(next_node(t_s), massprops::Side::kBefore, b_);
    started_ = true;
  }
  while (t_s > b_.t_s || (t_s == b_.t_s && side == massprops::Side::kAfter)) {
    // b_ becomes the start: at a breakpoint its limit from after is another value.
    if (is_breakpoint(b_.t_s))
      exact(b_.t_s, massprops::Side::kAfter, a_);
    else
      a_ = b_;
    exact(next_node(a_.t_s), massprops::Side::kBefore, b_);
  }
}

void ResampledMassProps::interpolate(double t_s, massprops::ExtractionState& st,
                                     massprops::MassProperties& out) const {
  const double h = b_.t_s - a_.t_s;
  const double f = (t_s - a_.t_s) / h;
  const double g = 1.0 - f;
  // Cubic Hermite basis and its derivative in t.
  const double h00 = (1.0 + 2.0 * f) * g * g, h10 = h * f * g * g;
  const double h01 = f * f * (3.0 - 2.0 * f), h11 = -h * f * f * g;
  const double d00 = -6.0 * f * g / h, d10 = g * (1.0 - 3.0 * f);
  const double d01 = -d00, d11 = f * (3.0 * f - 2.0);
  // y = the interpolant (or its derivative) from the nodes' values y0, y1 and rates r0, r1,
  // evaluated straight into the output field (no temporary copied over).
  const auto value = [&](auto& y, const auto& y0, const auto& r0, const auto& y1,
                         const auto& r1) { y = h00 * y0 + h10 * r0 + h01 * y1 + h11 * r1; };
  const auto rate = [&](auto& y, const auto& y0, const auto& r0, const auto& y1,
                        const auto& r1) { y = d00 * y0 + d10 * r0 + d01 * y1 + d11 * r1; };
  const massprops::MassProperties& a = a_.mp;
  const massprops::MassProperties& b = b_.mp;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  // Every field is written below (a value or NaN): no reset first.
  out.core_mass_kg = out.transit_mass_kg = out.bookkeeping_residual_kg = out.outflow_kgps = nan;
  out.barycenter_velocity_mps.setConstant(nan);
  out.barycenter_acceleration_mps2.setConstant(nan);
  out.about_D.m_kg = nan;
  out.about_D.s_kgm.setConstant(nan);
  out.about_D.p_kgm2.setConstant(nan);
  out.h_core_Nms.setConstant(nan);
  out.h_transit_Nms.setConstant(nan);
  out.mass_kg = g * a.mass_kg + f * b.mass_kg;
  value(out.stored_mass_kg, a.stored_mass_kg, a_.state.store.arrival_kgps, b.stored_mass_kg,
        b_.state.store.arrival_kgps);
  value(out.discarded_mass_kg, a.discarded_mass_kg, a_.state.discard.arrival_kgps,
        b.discarded_mass_kg, b_.state.discard.arrival_kgps);
  value(out.barycenter_m, a.barycenter_m, a.barycenter_velocity_mps, b.barycenter_m,
        b.barycenter_velocity_mps);
  // The variant's inertia (about D for the thesis, about G otherwise) and its rate; the other
  // pair is not interpolated.
  using MP = massprops::MassProperties;
  Mat3 MP::*const inertia = thesis_ ? &MP::inertia_D_kgm2 : &MP::inertia_G_kgm2;
  Mat3 MP::*const inertia_rate = thesis_ ? &MP::inertia_D_rate_kgm2ps : &MP::inertia_G_rate_kgm2ps;
  value(out.*inertia, a.*inertia, a.*inertia_rate, b.*inertia, b.*inertia_rate);
  rate(out.*inertia_rate, a.*inertia, a.*inertia_rate, b.*inertia, b.*inertia_rate);
  (thesis_ ? out.inertia_G_kgm2 : out.inertia_D_kgm2).setConstant(nan);
  (thesis_ ? out.inertia_G_rate_kgm2ps : out.inertia_D_rate_kgm2ps).setConstant(nan);
  value(out.h_rel_Nms, a.h_rel_Nms, a.h_rel_rate_Nm, b.h_rel_Nms, b.h_rel_rate_Nm);
  rate(out.h_rel_rate_Nm, a.h_rel_Nms, a.h_rel_rate_Nm, b.h_rel_Nms, b.h_rel_rate_Nm);

  const massprops::ExtractionState& sa = a_.state;
  const massprops::ExtractionState& sb = b_.state;
  value(st.core_bottom_z_m, sa.core_bottom_z_m, sa.core_bottom_rate_mps, sb.core_bottom_z_m,
        sb.core_bottom_rate_mps);
  value(st.core_bottom_rate_mps, sa.core_bottom_rate_mps, sa.core_bottom_accel_mps2,
        sb.core_bottom_rate_mps, sb.core_bottom_accel_mps2);
  st.core_bottom_accel_mps2 = st.stored_fraction = st.stored_fraction_rate_ps = nan;
  st.store.arrived_kg = out.stored_mass_kg;
  st.discard.arrived_kg = out.discarded_mass_kg;
  for (massprops::PathState* p : {&st.store, &st.discard})
    p->transit_kg = p->transit_u1_kg = p->transit_u2_kg = p->arrival_kgps =
        p->arrival_rate_kgps2 = nan;
  st.mouth_segment = sa.mouth_segment;
}

void ResampledMassProps::evaluate(double t_s, massprops::Side side,
                                  massprops::ExtractionState& state,
                                  massprops::MassProperties& out) {
  // The plant's usual query, strictly inside the current interval: interpolated, and every
  // test below would come to that.
  if (started_ && t_s > a_.t_s && t_s < b_.t_s) {
    interpolate(t_s, state, out);
    return;
  }
  if (started_ && t_s < a_.t_s) {
    timeline_.evaluate(t_s, side, state, out);  // behind the interval: not on the plant's path
    return;
  }
  seek(t_s, side);
  if (t_s == a_.t_s && side == massprops::Side::kBefore) {
    timeline_.evaluate(t_s, side, state, out);  // a_ holds the limit from after
    return;
  }
  const Node* n = t_s == a_.t_s ? &a_ : t_s == b_.t_s ? &b_ : nullptr;
  if (n != nullptr) {  // a node: the exact values
    state = n->state;
    out = n->mp;
    return;
  }
  interpolate(t_s, state, out);
}

Truth::Truth(const scenario::Scenario& s, PlantVariant variant, double max_step_s, double t0_s,
             plant::Midpoint midpoint, double resample_s)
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
  if (resample_s > 0.0)
    resampled_ = std::make_unique<ResampledMassProps>(timeline_, variant == PlantVariant::kThesis,
                                                      resample_s);
  plant_ = std::make_unique<plant::Plant>(
      opt,
      plant::MassPropsInto([this](double t, massprops::Side side, MassProperties& mp) {
        if (resampled_)
          resampled_->evaluate(t, side, state_, mp);
        else
          timeline_.evaluate(t, side, state_, mp);
        state_t_s_ = t;
      }),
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
  sample(s);
  return s;
}

void Truth::sample(TruthSample& s) const {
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
  s.attitude_offset = attitude_offset(plant_->attitude(), reference_.attitude());
  s.inertia_kgm2 = inertia;
  s.cg_m = mp.barycenter_m;
  s.mass_kg = mp.mass_kg;

  // Exact feed-forward with the true quantities of the variant (physics note §6).
  const Vec3& wr = s.omega_ref_radps;
  // A reference, not a copy: products reading a just-copied matrix stall on store forwarding.
  const Mat3& inertia_rate = plant_->variant() == plant::Variant::kThesis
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
}

}  // namespace spinhold::simulator
