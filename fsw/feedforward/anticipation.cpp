#include "fsw/feedforward/anticipation.hpp"

#include <algorithm>
#include <cmath>

namespace spinhold::feedforward {
namespace {

// Original depth at the mouth: the core's top, zeta_top = zeta_low - z_bottom (docs/model.md §2).
double zeta_top_m(const massprops::Model& model, const MouthState& s) {
  return model.core_bottom_min_z_m() - s.core_bottom_z_m;
}

bool zero_transit(const massprops::Model& model) {
  return model.config().transfer.transit_time_s == 0.0;
}

// jump_of_h_Nms() at the core rate rate_mps.
Vec3 jump_at_rate(const massprops::Model& model, const int from, const int to,
                  const MouthState& s, const double rate_mps) {
  // h_transit = Pi x d_G with Pi = lambda zdot (alpha d_s + (1 - alpha) d_d) (docs/model.md §3,
  // tau = 0); only lambda is discontinuous, d_G and the core's part of h are continuous.
  const massprops::Config& c = model.config();
  const double dlambda_kgpm = model.line_density_kgpm(to) - model.line_density_kgpm(from);
  const Vec3 path_m = s.stored_fraction * c.transfer.store_m +
                      (1.0 - s.stored_fraction) * c.transfer.discard_m;
  return (dlambda_kgpm * rate_mps * path_m).cross(s.barycenter_m);
}

}  // namespace

bool valid(const AnticipationConfig& c) {
  return c.torque_fraction > 0.0 && c.torque_fraction <= 1.0 && c.min_ramp_s >= 0.1 &&
         c.min_ramp_s <= 600.0 && c.jump_window_s >= 0.0 && c.jump_window_s <= 10.0;
}

Vec3 jump_of_h_Nms(const massprops::Model& model, const int from, const int to,
                   const MouthState& s) {
  return jump_at_rate(model, from, to, s, s.core_bottom_rate_mps);
}

double ramp_s(const AnticipationConfig& cfg, const Vec3& dh_Nms, const Vec3& torque_limit_Nm) {
  // The ramp's torque is dh / (2 T) on each axis: at most torque_fraction of the limit.
  const double t_s =
      (dh_Nms.cwiseAbs().cwiseQuotient(2.0 * cfg.torque_fraction * torque_limit_Nm)).maxCoeff();
  return std::isfinite(t_s) ? std::max(t_s, cfg.min_ramp_s) : cfg.min_ramp_s;
}

namespace {

// next_jump() with the mouth's depth and segment already known.
Jump jump_below(const massprops::Model& model, const MouthState& s, const double top,
                const int seg, const AnticipationConfig& cfg, const Vec3& torque_limit_Nm) {
  Jump j;
  if (seg <= 0) return j;  // the lowest segment: the core ends there, no interface below
  // Lift still to go until the segment's lower face reaches the mouth, and the time to go from
  // 1/2 a t^2 + v t = L: t = 2L / (v + sqrt(v^2 + 2 a L)) (no cancellation), the rate then
  // sqrt(v^2 + 2 a L).
  const double lift_m = std::max(top - model.zeta_boundary_m(seg), 0.0);
  const double v = s.core_bottom_rate_mps, a = s.core_bottom_accel_mps2;
  const double disc = v * v + 2.0 * a * lift_m;
  if (!(disc > 0.0) || !(v + std::sqrt(disc) > 0.0)) return j;  // stops before it
  const double rate_then = std::sqrt(disc);
  j.time_to_go_s = 2.0 * lift_m / (v + rate_then);
  j.dh_Nms = jump_at_rate(model, seg, seg - 1, s, rate_then);
  if (!j.dh_Nms.allFinite() || !std::isfinite(j.time_to_go_s)) return Jump{};
  j.ramp_s = ramp_s(cfg, j.dh_Nms, torque_limit_Nm);
  j.ahead = true;
  return j;
}

}  // namespace

Jump next_jump(const massprops::Model& model, const MouthState& s, const AnticipationConfig& cfg,
               const Vec3& torque_limit_Nm) {
  if (!zero_transit(model)) return Jump{};
  const double top = zeta_top_m(model, s);
  return jump_below(model, s, top, model.segment_at(top), cfg, torque_limit_Nm);
}

Offset plan(Anticipation& a, const massprops::Model& model, const MouthState& s,
            const AnticipationConfig& cfg, const Vec3& torque_limit_Nm, const double dt_s) {
  Offset out;
  if (!zero_transit(model) || !model.initialised()) {
    a = Anticipation{};
    return out;
  }
  const double top = zeta_top_m(model, s);
  const int seg = model.segment_at(top);
  // The mouth has passed into a lower segment: the model's h has jumped this cycle.
  if (a.mouth_segment >= 0 && seg < a.mouth_segment) {
    a.passed_dh_Nms = jump_of_h_Nms(model, a.mouth_segment, seg, s);
    if (!a.passed_dh_Nms.allFinite()) a.passed_dh_Nms.setZero();
    a.passed_ramp_s = ramp_s(cfg, a.passed_dh_Nms, torque_limit_Nm);
    // Time since the face passed the mouth, within this cycle.
    const double past_m = model.zeta_boundary_m(a.mouth_segment) - top;
    const double rate = s.core_bottom_rate_mps;
    a.since_passed_s = rate > 0.0 ? std::min(std::max(past_m / rate, 0.0), dt_s) : 0.0;
  } else if (a.mouth_segment < 0 && seg + 1 < model.segment_count() &&
             s.core_bottom_rate_mps > 0.0) {
    // First call (start-up, or a restart mid-extraction): the face above the mouth may have
    // passed less than a ramp ago. Recompute its ramp back from the state, at this rate.
    a.passed_dh_Nms = jump_of_h_Nms(model, seg + 1, seg, s);
    if (!a.passed_dh_Nms.allFinite()) a.passed_dh_Nms.setZero();
    a.passed_ramp_s = ramp_s(cfg, a.passed_dh_Nms, torque_limit_Nm);
    a.since_passed_s = (model.zeta_boundary_m(seg + 1) - top) / s.core_bottom_rate_mps;
  } else if (a.since_passed_s < a.passed_ramp_s) {
    a.since_passed_s += dt_s;
  }
  a.mouth_segment = seg;

  // c = dh_next (1 - t_go/T)/2 before the next jump, dh_passed ((1 + t/T)/2 - 1) after the
  // last one; c' = dh / (2T) on each ramp.
  Vec3 c = Vec3::Zero(), c_rate = Vec3::Zero();
  if (a.since_passed_s < a.passed_ramp_s) {
    const double t = a.since_passed_s, ramp = a.passed_ramp_s;
    c += a.passed_dh_Nms * (0.5 * t / ramp - 0.5);
    c_rate += a.passed_dh_Nms / (2.0 * ramp);
    out.near_jump = t <= cfg.jump_window_s;
  } else {
    a.passed_dh_Nms.setZero();
    a.passed_ramp_s = a.since_passed_s = 0.0;
  }
  const Jump next = jump_below(model, s, top, seg, cfg, torque_limit_Nm);
  if (next.ahead && next.time_to_go_s < next.ramp_s) {
    c += next.dh_Nms * (0.5 - 0.5 * next.time_to_go_s / next.ramp_s);
    c_rate += next.dh_Nms / (2.0 * next.ramp_s);
    out.near_jump = out.near_jump || next.time_to_go_s <= cfg.jump_window_s;
  }
  if (c.isZero(0.0) && c_rate.isZero(0.0)) return out;
  // d = I^-1 c and d' = I^-1 (c' - I' d) (the 3x3 cofactor inverse: cheaper than a
  // factorisation and two solves).
  Mat3 inv;
  bool invertible = false;
  s.inertia_kgm2.computeInverseWithCheck(inv, invertible);
  if (!invertible) return Offset{};
  out.momentum_Nms = c;
  out.rate_radps = inv * c;
  out.accel_radps2 = inv * (c_rate - s.inertia_rate_kgm2ps * out.rate_radps);
  if (!out.rate_radps.allFinite() || !out.accel_radps2.allFinite()) return Offset{};
  return out;
}

}  // namespace spinhold::feedforward
