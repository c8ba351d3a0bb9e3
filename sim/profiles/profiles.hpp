#pragma once
// Extraction profiles and the exact extraction state they imply (docs/model.md section 2,
// requirements MP-2x in docs/sdd/massprops.md).
//
// Drill bottom: quintic z(t), from z_b0 with rate v0 and acceleration a0 at t = 0 to
// z = zdot = zddot = 0 at t = T (v0 = a0 = 0: from rest). Before t = 0 it rests at z_b0, after T
// at 0. Stored fraction: cubic alpha(t) = alpha0 + (alpha1 - alpha0)(3u^2 - 2u^3), u = t/T, held
// outside [0, T].
//
// Profiles::state() gives the model's ExtractionState at any t, with stored/discarded
// masses and the material in transit integrated exactly (5-point Gauss-Legendre on each
// polynomial piece between flow breakpoints; cumulative sums at the breakpoints make it
// O(breakpoints) per call, independent of t).
#include <array>

#include "fsw/massprops/model.hpp"

namespace spinhold::massprops {

/// Which one-sided limit to take at a discontinuity in time. An integrator stepping from
/// t0 to t1 evaluates at t0 with kAfter and at t1 with kBefore.
enum class Side : std::uint8_t { kAfter, kBefore };

struct ProfileParams {
  double duration_s{0.0};        // T
  double start_rate_mps{0.0};    // v0 = zdot(0+) of the drill bottom
  double start_accel_mps2{0.0};  // a0 = zddot(0+)
  double alpha_start{0.1};       // alpha0
  double alpha_end{1.0};         // alpha1
};

/// A quintic on [0, T] in u = t/T: z(u) = sum c_k u^k, with z, zdot, zddot prescribed at both
/// ends (zero at T).
struct Quintic {
  std::array<double, 6> c{};
  double duration_s{1.0};
  /// From z(0) = z0, zdot(0) = v0, zddot(0) = a0 to z = zdot = zddot = 0 at T.
  static Quintic to_rest(double z0_m, double v0_mps, double a0_mps2, double duration_s);
  double value(double t_s) const;  // z at t in [0, T] (no clamping outside)
  double rate(double t_s) const;
  double accel(double t_s) const;
};

/// Drill-bottom kinematics at one instant.
struct DrillState {
  double z_m{0.0};
  double rate_mps{0.0};
  double accel_mps2{0.0};
};

/// Most breakpoints: t = 0, contact, one per interface, T, and each of those shifted by tau.
inline constexpr int kMaxFlowBreaks = kMaxSegments + 3;
inline constexpr int kMaxBreakpoints = 2 * kMaxFlowBreaks;

class Profiles {
 public:
  /// Validates the profile parameters against the model (duration > 0, alpha in [0, 1], the
  /// drill bottom never above the surface and never moving down) and builds the flow
  /// breakpoints and cumulative arrived masses. No reference to the model is kept: pass the
  /// same model (same densities) to state(); re-initialise after Model::set_density_scale.
  InitResult init(const Model& model, const ProfileParams& params);

  bool initialised() const { return initialised_; }
  const ProfileParams& params() const { return params_; }
  double duration_s() const { return params_.duration_s; }

  /// Drill-bottom kinematics at t (one-sided at t = 0 when v0 or a0 are non-zero).
  DrillState drill(double t_s, Side side = Side::kAfter) const;
  /// Stored fraction alpha and its rate at t.
  void stored_fraction(double t_s, double& alpha, double& alpha_rate_ps) const;

  /// The complete extraction state at t: core kinematics (with the contact rule of
  /// Model::core_from_drill), alpha, arrived masses, material in transit and arrival rates.
  Status state(const Model& model, double t_s, Side side, ExtractionState& out) const;

  /// Convenience: state() followed by Model::evaluate().
  Status evaluate(const Model& model, double t_s, Side side, MassProperties& out) const;

  /// Times where some model output or its rate is discontinuous, sorted ascending, without
  /// duplicates: 0, the contact time, interface arrivals at the mouth, T, and (tau > 0) each of
  /// them plus tau. An integrator must step exactly onto these.
  int breakpoint_count() const { return n_break_; }
  double breakpoint_s(int i) const { return breaks_[static_cast<std::size_t>(i)]; }

  /// Time at which the drill reaches the lowest core material (0 unless z_b0 is below it).
  double contact_time_s() const { return contact_s_; }
  /// Number of density interfaces crossed by the drill, and when interface i (at original
  /// depth interface_depth_m(i), numbered from the mouth down) reaches the mouth.
  int interface_count() const { return n_flow_ - 2 - (contact_s_ > 0.0 ? 1 : 0); }
  double interface_time_s(int i) const;
  double interface_depth_m(int i) const;

 private:
  // Mouth flow on piece j = [flow_t_[j], flow_t_[j+1]] is lambda(seg) * zdot(t), polynomial.
  int piece_at(double t_s, Side side) const;
  // Exact integrals over [a, b] inside one piece of mdot_k(s) * {1, u, u^2}, u = (t - s)/tau
  // (kMoments false: only the integral of mdot_k, acc[k][0]; the others are left untouched).
  template <bool kMoments>
  void integrate_piece(const Model& model, int piece, double a, double b, double t_s,
                       double tau, std::array<std::array<double, 3>, 2>& acc) const;
  double alpha_at(double t_s) const;  // stored_fraction() without the rate
  double drill_rate_mps(double t_s) const;   // z_.rate(t) from the cached derivative
  double drill_accel_mps2(double t_s) const; // z_.accel(t) from the cached derivative

  ProfileParams params_{};
  Quintic z_{};
  std::array<double, 6> dz_{};   // coefficients of dz/du and d2z/du2 (u = t/T), cached because
  std::array<double, 6> ddz_{};  // every state() needs them several times
  double zb0_{0.0};
  double contact_s_{0.0};
  bool initialised_{false};
  int n_flow_{0};                                      // flow breaks: 0, [contact], interfaces, T
  std::array<double, kMaxFlowBreaks> flow_t_{};
  std::array<int, kMaxFlowBreaks> flow_seg_{};         // segment at the mouth after break j (-1: no contact)
  std::array<double, kMaxFlowBreaks> flow_depth_{};    // interface depth of break j
  std::array<std::array<double, 2>, kMaxFlowBreaks> cum_arrived_{};  // integral of mdot_k from 0 to break j
  int n_break_{0};
  std::array<double, kMaxBreakpoints> breaks_{};
};

}  // namespace spinhold::massprops
