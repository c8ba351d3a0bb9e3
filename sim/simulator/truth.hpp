#pragma once
// The truth side of a simulation: the scenario's plant (sim/plant) stepping exactly onto the
// profile breakpoints, the torque-free reference, the ideal feed-forward, and what the
// sensors see. Ground code (SIM-02).
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "fsw/can/dictionary.hpp"
#include "fsw/common/linalg.hpp"
#include "sim/plant/plant.hpp"
#include "sim/scenario/history.hpp"
#include "sim/scenario/scenario.hpp"
#include "sim/simulator/params.hpp"
#include "sim/simulator/reference.hpp"
#include "sim/simulator/sensors.hpp"

namespace spinhold::simulator {

plant::Variant to_plant_variant(PlantVariant v);

/// The truth at one instant.
struct TruthSample {
  double t_s{0.0};
  Vec3 omega_radps{Vec3::Zero()};
  Vec3 omega_ref_radps{Vec3::Zero()};
  /// From the true attitude to the reference one; the attitude error is angle_rad() of it
  /// (left to the caller: it costs an atan2).
  AttitudeOffset attitude_offset{};
  Mat3 inertia_kgm2{Mat3::Zero()};  ///< the variant's inertia (I_G; I_D for thesis)
  Vec3 cg_m{Vec3::Zero()};
  double mass_kg{0.0};               ///< total mass
  Vec3 feedforward_ideal_Nm{Vec3::Zero()};
  DrillTruth drill{};
  can::DrillState drill_state{can::DrillState::kIdle};
};

/// Mass properties of a timeline on a grid of exact evaluations, cubic Hermite in between
/// (SIM-02). The nodes are the multiples of the spacing and every breakpoint (where the exact
/// one-sided limits are used); between two nodes each quantity the simulator's truth uses is
/// interpolated from its values and analytic rates at both ends: I_G (or I_D for the thesis
/// variant) and h, with their rates as the interpolants' derivatives; d_G (not its rate), the
/// stored and discarded masses (rates: the arrival flows), the core bottom and its rate (rates:
/// its rate and acceleration; the acceleration itself is not given); the mass is interpolated
/// linearly. Every other field is NaN between
/// nodes. Queries must not go back in time by more than the current interval (the plant
/// only advances); one exact evaluation per node, however many queries fall between.
class ResampledMassProps {
 public:
  ResampledMassProps(const scenario::Timeline& timeline, bool thesis_inertia, double spacing_s);
  /// Mass properties and the extraction state at t (one-sided at a breakpoint).
  void evaluate(double t_s, massprops::Side side, massprops::ExtractionState& state,
                massprops::MassProperties& out);

 private:
  struct Node {
    double t_s{0.0};
    massprops::ExtractionState state{};
    massprops::MassProperties mp{};
  };
  void exact(double t_s, massprops::Side side, Node& out) const;
  /// Makes [a_, b_] the interval that holds t_s (with side), evaluating new nodes as needed.
  void seek(double t_s, massprops::Side side);
  void interpolate(double t_s, massprops::ExtractionState& state,
                   massprops::MassProperties& out) const;

  const scenario::Timeline& timeline_;
  bool thesis_;
  double spacing_s_;
  std::vector<double> breakpoints_;  // scenario times, ascending
  std::size_t bp_after_{0};          // the first breakpoint after a_'s time (after seek())
  Node a_{}, b_{};  // a_: limit from after at its time, b_: limit from before at its time
  bool started_{false};
};

class Truth {
 public:
  /// max_step_s: longest plant sub-step (the plant also stops on every breakpoint).
  /// Starts at scenario time t0_s (<= 0: before the extraction) with the scenario's spin.
  /// midpoint: how the plant's RK4 middle stages get the mass properties (plant.hpp; the
  /// Hermite route costs one evaluation per sub-step, and agrees with the exact one to
  /// <= 1e-10 of |omega0| along the reference scenario, test_truth.cpp).
  /// resample_s > 0: the mass model is evaluated exactly only on a grid of that spacing
  /// (multiples of resample_s, and every breakpoint with both one-sided limits); in between,
  /// the plant and the sample get cubic Hermite interpolants built from the nodes' values and
  /// analytic rates (ResampledMassProps). 0: exact evaluation at every plant step end.
  Truth(const scenario::Scenario& s, PlantVariant variant, double max_step_s, double t0_s,
        plant::Midpoint midpoint = plant::Midpoint::kHermite, double resample_s = 0.0);
  Truth(const Truth&) = delete;  // the plant's source refers to this object
  Truth& operator=(const Truth&) = delete;

  /// Advances to t_end_s > t_s() with the torque held constant.
  void advance_to(double t_end_s, const Vec3& torque_Nm);
  double t_s() const { return plant_->t_s(); }
  /// The truth now. Evaluates nothing: the plant's mass properties at t_s() and the extraction
  /// state they came from serve it.
  TruthSample sample() const;
  /// The same, written into `out` (every field).
  void sample(TruthSample& out) const;
  /// Norm of the initial spin (for relative errors).
  double omega0_norm() const { return omega0_norm_; }

 private:
  scenario::Timeline timeline_;
  std::unique_ptr<ResampledMassProps> resampled_;  // null: exact at every step end
  // The extraction state of the plant source's latest call, and its time (the drill truth).
  massprops::ExtractionState state_{};
  double state_t_s_{0.0};
  std::unique_ptr<plant::Plant> plant_;
  TruthReference reference_;
  Mat3 inertia0_;
  Mat3 inertia0_inv_;
  double omega0_norm_;
  double duration_s_;
};

}  // namespace spinhold::simulator
