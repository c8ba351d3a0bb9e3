#pragma once
// Truth plant: rotational dynamics of the drilled body with angular momentum as the state
// (docs/model.md section 4, requirements PL-xx in docs/sdd/plant.md). Ground code.
//
//   dH/dt = -omega x H + tau,   omega = I(t)^-1 (H - h(t)),   dq/dt = 1/2 q (x) (0, omega)
//
// H is the body-frame angular momentum, q = q_NB rotates body components into inertial ones
// (v_N = q * v_B). Variants:
//   kFull         about G with I_G(t) and the relative angular momentum h(t) (the physics);
//   kQuasiStatic  about G with h = 0;
//   kThesis       the thesis's D-point model: I_D(t), h = 0 (for comparison only).
// The torque is about G (for a pure couple the reference point does not matter; the thesis
// variant applies it about D unchanged).
//
// Integration: classical RK4 with sub-steps no longer than `max_step_s`, split so that every
// breakpoint (times where I, h or their rates jump) is stepped onto exactly. Each sub-step
// uses the mass properties at its start (one-sided limit from after), its middle, and its
// end (limit from before). The source is called once per distinct instant: the middle serves
// both middle stages, and the end of a sub-step that is not a breakpoint (where both limits
// are the same value) also serves as the start of the next one and as mass_properties().
#include <functional>
#include <vector>

#include <Eigen/Geometry>

#include "fsw/common/linalg.hpp"
#include "fsw/massprops/model.hpp"
#include "sim/profiles/profiles.hpp"

namespace spinhold::plant {

enum class Variant { kFull, kQuasiStatic, kThesis };

/// Human-readable variant name ("FULL", "QS", "THESIS").
const char* variant_name(Variant v);

/// Mass properties as a function of time (one-sided at discontinuities). Throws on failure.
using MassPropsSource =
    std::function<massprops::MassProperties(double t_s, massprops::Side side)>;

/// The same, writing the mass properties into `out` (no copy of the result on the way).
using MassPropsInto =
    std::function<void(double t_s, massprops::Side side, massprops::MassProperties& out)>;

/// A source that evaluates `model` along `profiles` (both copied into the closure).
/// Throws std::runtime_error if an evaluation fails.
MassPropsSource profile_source(const massprops::Model& model, const massprops::Profiles& profiles);

/// A source with constant mass properties (e.g. the torque-free reference body).
MassPropsSource constant_source(const massprops::MassProperties& mp);

/// What a torque callback sees at one RK stage: time (and which one-sided limit, at a
/// breakpoint), the stage state and the mass properties the plant uses there.
struct Stage {
  double t_s;
  massprops::Side side;
  const Vec3& h_body_Nms;
  const Eigen::Quaterniond& q_nb;
  const Vec3& omega_radps;
  const massprops::MassProperties& mass_properties;
};

/// Torque about G (N m, body frame) evaluated at every RK stage (for feed-forward tests and
/// continuous-time controllers).
using TorqueFn = std::function<Vec3(const Stage& stage)>;

/// Where the two middle RK4 stages of a sub-step get the variant's inertia and relative
/// momentum from.
enum class Midpoint {
  kExact,    ///< the source, evaluated at the middle (the default)
  kHermite,  ///< cubic Hermite interpolation of the end values and their rates (dI/dt, dh/dt
             ///< in MassProperties): O(dt^4) at the middle, so RK4 stays fourth order, with one
             ///< source call per sub-step instead of two. Applies to step(); step_with()
             ///< evaluates the middle, as its torque callback may read any mass property there.
};

struct PlantOptions {
  Variant variant{Variant::kFull};
  double max_step_s{1.0};           // longest RK4 sub-step
  std::vector<double> breakpoints;  // stepped onto exactly (any order; duplicates allowed)
  Midpoint midpoint{Midpoint::kExact};
};

/// Inverse of a symmetric positive-definite 3x3 matrix from its lower triangle, by cofactors
/// (the plant's solves; for condition number k it is exact to about k ulps, and inertias are
/// well conditioned). Returns false, leaving `inv` unchanged, when the matrix is not positive
/// definite (Sylvester: a leading minor is not > 0) or not finite.
bool symmetric_inverse(const Mat3& a, Mat3& inv);

/// Breakpoints of a profile, for PlantOptions::breakpoints.
std::vector<double> profile_breakpoints(const massprops::Profiles& profiles);

class Plant {
 public:
  /// Starts at t0 with body rate omega0 and attitude q0. The initial state is
  /// H = I(t0) omega0 + h(t0) with the variant's I and h (I_D for kThesis).
  /// Throws std::invalid_argument on a non-positive max_step_s or non-finite input.
  Plant(PlantOptions options, MassPropsSource source, double t0_s, const Vec3& omega0_radps,
        const Eigen::Quaterniond& q0 = Eigen::Quaterniond::Identity());
  /// The same with a source that writes in place.
  Plant(PlantOptions options, MassPropsInto source, double t0_s, const Vec3& omega0_radps,
        const Eigen::Quaterniond& q0 = Eigen::Quaterniond::Identity());

  /// Advances by dt_s > 0 with a torque held constant over the interval (zero-order hold).
  void step(double dt_s, const Vec3& torque_Nm);
  /// Advances by dt_s > 0 with the torque evaluated at every RK stage.
  void step_with(double dt_s, const TorqueFn& torque);

  /// Adds an angular impulse (N m s, body frame) to H at the current time: the limit of a
  /// torque pulse that no finite torque can replace (e.g. the jump of h at a density interface
  /// with instantaneous transfer). Throws std::invalid_argument if not finite.
  void apply_impulse(const Vec3& impulse_Nms);

  double t_s() const { return t_s_; }
  Variant variant() const { return opt_.variant; }
  /// Body-frame angular momentum state (about G; about D for kThesis).
  const Vec3& h_body_Nms() const { return h_body_; }
  const Eigen::Quaterniond& attitude() const { return q_; }
  /// Inertial angular momentum R(q) H: constant when no torque acts.
  Vec3 h_inertial_Nms() const { return q_ * h_body_; }
  /// Body rate at the current time (limit from after).
  const Vec3& omega_radps() const { return omega_; }
  /// Rotational kinetic energy of the rigid part, 1/2 omega^T I omega.
  double kinetic_energy_J() const;
  /// Mass properties at the current time (limit from after). After construction and after
  /// every step they are the value of the source's latest call, made at t_s() (with the limit
  /// from before where t_s() is not a breakpoint: the same value), so a caller that records
  /// what its source computed alongside (e.g. the extraction state) can reuse it.
  const massprops::MassProperties& mass_properties() const { return now().mp; }
  /// The inertia and relative momentum the variant uses, from a MassProperties.
  const Mat3& variant_inertia(const massprops::MassProperties& mp) const {
    return opt_.variant == Variant::kThesis ? mp.inertia_D_kgm2 : mp.inertia_G_kgm2;
  }
  Vec3 variant_h(const massprops::MassProperties& mp) const {
    return opt_.variant == Variant::kFull ? mp.h_rel_Nms : Vec3::Zero();
  }

 private:
  /// The mass properties at one instant with what every RK stage there needs: the variant's
  /// inertia inverted once and its relative momentum.
  struct Point {
    massprops::MassProperties mp;
    Mat3 inertia_inv{Mat3::Identity()};
    Vec3 h_rel{Vec3::Zero()};
  };
  void evaluate(double t, massprops::Side side, Point& out) const;
  /// out.inertia_inv = inertia^-1; throws std::runtime_error naming t if that is impossible.
  static void invert(const Mat3& inertia, double t, Point& out);
  /// The middle t_mid of a sub-step of length dt from a to b by Midpoint::kHermite (out.mp is
  /// not set: only step_with()'s callbacks read it, and they get evaluated middles).
  void interpolate_middle(const Point& a, const Point& b, double t_mid, double dt,
                          Point& out) const;
  /// One RK4 step from t_s_ to t_end; `end_is_breakpoint` asks for the limit from after to be
  /// evaluated there for what follows.
  void substep(double t_end, bool end_is_breakpoint, const TorqueFn* torque, const Vec3& hold);
  /// The RK4 update of h_body_ and q_ over dt from now() through mid (at t_mid) to end (at
  /// t_end); torque(point, t, side, h, q, w) is the torque at each stage.
  template <class StageTorque>
  void rk4(const Point& mid, double t_mid, const Point& end, double t_end, double dt,
           const StageTorque& torque);
  void advance(double dt_s, const TorqueFn* torque, const Vec3& hold);
  const Point& now() const { return points_[now_]; }

  PlantOptions opt_;
  MassPropsInto source_;
  double t_s_{0.0};
  Vec3 h_body_{Vec3::Zero()};
  Eigen::Quaterniond q_{Eigen::Quaterniond::Identity()};
  Point points_[2];  // points_[now_]: at t_s_ (limit from after); the other: the step's end
  int now_{0};
  Point mid_;        // the middle of the sub-step being taken
  Vec3 omega_{Vec3::Zero()};  // body rate at t_s_
  std::vector<double> cuts_;  // scratch of step(), kept to reuse its storage
  std::size_t bp_first_{0};   // index of the first breakpoint the last step looked at
};

}  // namespace spinhold::plant
