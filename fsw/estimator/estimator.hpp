#pragma once
// Mass-property estimator: the on-board mass model (fsw/massprops) driven by drill telemetry,
// with the densities of the zones the core crosses corrected from the mass the load cells
// weigh. Requirements EST-xx in docs/sdd/estimator.md.
//
// Zones: boxes of equal prior density form one zone with one scale factor k_z (estimated
// density = k_z * prior). The scale vector has a Gaussian prior, 1 + common + own, and is
// corrected by a linear Kalman update each cycle: the load cells' stored + discarded mass is
// the mass that left the mouth one transit time ago, sum_z k_z a_z(core position then), with
// a_z the prior-density mass of zone z extracted by then (closed form per box). The
// correction scales the whole zone, so it carries to the core still in the hole and to the
// rock around it. A measurement beyond consistency_sigmas of its predicted spread is not
// used and flags the estimate inconsistent.
#include <array>
#include <cstdint>

#include "fsw/common/linalg.hpp"
#include "fsw/estimator/config.hpp"
#include "fsw/feedforward/feedforward.hpp"
#include "fsw/massprops/model.hpp"

namespace spinhold::estimator {

/// One decoded, range-checked drill telemetry sample.
struct DrillSample {
  double core_bottom_z_m{0.0};
  double core_bottom_rate_mps{0.0};
  double stored_kg{0.0};
  double discarded_kg{0.0};
  double age_s{0.0};  ///< time from the sample's instant to this cycle (the task's sample
                      ///< clock), >= 0: the core is placed at this cycle's instant
};

enum class Status : std::uint8_t {
  kOk = 0,
  kNotInitialised,
  kModelError,  ///< the mass model refused the state (see massprops::Status); estimate held
};

using ZoneVector = Eigen::Matrix<double, massprops::kMaxBoxes, 1>;
using ZoneMatrix = Eigen::Matrix<double, massprops::kMaxBoxes, massprops::kMaxBoxes>;

/// How long the load cells may disagree with the out-flow, without a break, before they are
/// quarantined (load_cells_quarantined()).
inline constexpr double kQuarantineAfter_s = 5.0;

/// The densities learn from the load cells once the predicted arrived mass exceeds this many
/// load-cell sigmas (below, the non-negative cells mostly report their own noise).
inline constexpr double kLearnAboveSigmas = 30.0;

class Estimator {
 public:
  /// Validates the prior (massprops::Model::init) and the tuning against the period dt_s,
  /// builds the zone tables and evaluates the initial mass properties.
  massprops::InitResult init(const massprops::Config& prior, const Config& cfg, double dt_s);

  /// One cycle. sample: this cycle's new drill sample, or nullptr when there is none (a
  /// sensor slower than the cycle, a lost or invalid sample): the core is then dead-reckoned
  /// from its rate and acceleration, and the load cells' masses from the modelled arrivals.
  /// The core acceleration comes from the samples' rates over the time between them.
  Status update(const DrillSample* sample);

  /// Warm start of a task restarted mid-extraction (EST-31, TSK-27): if the sample shows the
  /// extraction under way (core lift above lift_threshold_m, or load cells above their noise),
  /// rebuilds the history up to the previous cycle from its absolute values — the core as if
  /// it had come out at the sample's rate, the load cells at the sample's masses, the split
  /// as their ratio — so that the next update(&sample) weighs the load cells' total against
  /// the whole extraction in one measurement update. Returns false, changing nothing, if the
  /// extraction has not started. Call it right after init, before the first update.
  bool warm_start(const DrillSample& sample, double lift_threshold_m);

  /// What the estimator has learned beyond the drill telemetry's absolute values: the zone
  /// scales k and their covariance P, the quarantine, the split (for a checkpoint, TSK-27).
  struct Learned {
    ZoneVector zone_scale{ZoneVector::Ones()};
    ZoneMatrix zone_covariance{ZoneMatrix::Zero()};
    bool load_cells_quarantined{false};
    int split_samples{0};        ///< split baselines measured (0: the prior's split)
    double split_fraction{0.0};  ///< last measured stored fraction
    double split_rate_ps{0.0};   ///< its smoothed rate
  };
  Learned learned() const;
  /// Takes a learned state back, after warm_start and before the first update, and applies
  /// the density correction to the model at once. Returns false, changing nothing, if the
  /// estimator is not initialised.
  bool restore(const Learned& l);
  /// Core bottom [m] and the load cells' masses [kg] at the last update.
  double core_bottom_z_m() const { return core_z_m_; }
  double stored_kg() const { return stored_kg_; }
  double discarded_kg() const { return discarded_kg_; }
  /// The core bottom's rate [m/s] and acceleration [m/s^2] at the last update, and the
  /// on-board mass model with the density correction (for the anticipation planner).
  double core_bottom_rate_mps() const { return rate_mps_; }
  double core_bottom_accel_mps2() const { return accel_mps2_; }
  const massprops::Model& model() const { return model_; }

  bool initialised() const { return model_.initialised(); }
  /// The current estimate. The reference stays valid, but refers to the estimate of this
  /// cycle only: take it again after the next update().
  const massprops::MassProperties& properties() const {
    return props_[static_cast<std::size_t>(props_current_)];
  }
  /// What the feed-forward needs: I_G, its rate, h and its rate.
  feedforward::MassState mass_state() const;
  /// Inertia about G of the body before extraction with the current density correction.
  const Mat3& initial_inertia_kgm2() const { return model_.initial().inertia_G_kgm2; }
  /// Incremented whenever the density correction is applied to the model.
  std::uint32_t correction_revision() const { return revision_; }

  /// Last measurement update: innovation (measured - predicted arrived mass), its predicted
  /// 1-sigma spread, and whether it failed the consistency test.
  double innovation_kg() const { return innovation_kg_; }
  double innovation_sigma_kg() const { return innovation_sigma_kg_; }
  bool inconsistent() const { return inconsistent_; }
  /// True once the consistency test has failed kQuarantineAfter_s in a row: from then on the
  /// load cells no longer correct the densities and every cycle is flagged inconsistent,
  /// until release_load_cells(). A persistent load-cell fault is so never absorbed later,
  /// when the growing predicted spread of the uncorrected prior would let it pass the test;
  /// a short disagreement only flags the cycles it lasts.
  bool load_cells_quarantined() const { return quarantined_; }
  /// Trusts the load cells again from the next update (ground reset-faults command).
  void release_load_cells() { quarantined_ = false; }

  int zone_count() const { return zones_; }
  double zone_scale(int zone) const { return k_(zone); }
  /// Mass-weighted mean density scale of the material extracted so far (1 before any).
  double crossed_density_scale() const;
  /// Core lift since the start [m] (0 before extraction).
  double lift_m() const { return core_z_m_ - model_.core_bottom_min_z_m(); }
  /// Core mass before extraction according to the prior densities.
  double prior_core_mass_kg() const { return prior_core_mass_kg_; }
  /// Current estimate of the stored fraction alpha.
  double stored_fraction() const { return split_at_age(0.0); }

  /// Unit-scale (prior-density) mass of each zone that has left the hole when the core
  /// bottom is at core_z_m.
  ZoneVector extracted_prior_mass_kg(double core_z_m) const;

 private:
  struct Entry {
    double core_z_m;     // core bottom at the end of the cycle
    double rate_mps;     // core-bottom rate
    double out_kg;       // mass that left the mouth during the cycle
    double stored_kg;    // load cells (last valid)
    double discarded_kg;
    double alpha_arrived;  // stored fraction measured from the arrivals (-1: none)
    bool sampled;          // the entry holds a drill sample (not dead reckoning)
    double sample_age_s;   // sampled: the sample's age at this cycle
  };
  const Entry& back(int age) const;  // age 0: newest; clamped to the oldest kept
  // A cycle's entry and out-flow.
  void push(double core_z_m, double rate_mps, bool sampled, double sample_age_s);
  double sampled_acceleration_mps2(double rate_mps, double sample_age_s) const;
  void predict_arrivals();  // the load cells' masses from the modelled arrivals
  static constexpr int kAccelHoldCycles = 20;  // dead reckoning uses the acceleration this long
  void measurement_update(const DrillSample& s);
  void split_update();
  double split_at_age(double age_s) const;  // stored fraction at the mouth age_s ago
  double split_at_age_unclipped(double age_s) const;
  void shift_moments(double new_kg);
  void transit_sums(double& s0, double& s1, double& s2, double& d0, double& d1, double& d2) const;
  static constexpr double kSplitRateGain = 0.02;
  void apply_correction();

  massprops::Model model_{};
  Config cfg_{};
  double dt_s_{0.1};
  int transit_cycles_{0};
  double split_lead_s_{0.0};  // transit time + half the split baseline [s]
  int zones_{0};
  std::array<int, massprops::kMaxBoxes> zone_of_box_{};
  std::array<double, massprops::kMaxBoxes> box_line_density_kgpm_{};  // prior, per box
  // The boxes the drill disc crosses (non-zero line density), with their depth range clipped
  // to the mouth and to the lowest core material: all extracted_prior_mass_kg() needs.
  int crossed_boxes_{0};
  std::array<int, massprops::kMaxBoxes> crossed_box_{};
  std::array<double, massprops::kMaxBoxes> crossed_top_m_{};     // min(box top, 0)
  std::array<double, massprops::kMaxBoxes> crossed_bottom_m_{};  // max(box bottom, zeta_low)
  ZoneVector k_{ZoneVector::Ones()};
  ZoneVector k_applied_{ZoneVector::Ones()};
  ZoneMatrix p_{ZoneMatrix::Zero()};
  std::array<Entry, kMaxHistory> history_{};
  std::array<double, 4> moments_{};  // sum over the transit window of m u^p, p = 0..3
  int head_{0};        // index of the newest entry
  int count_{0};       // entries filled (<= kMaxHistory)
  double core_z_m_{0.0};
  double rate_mps_{0.0};
  double accel_mps2_{0.0};
  int cycles_since_sample_{0};
  double stored_kg_{0.0};
  double discarded_kg_{0.0};
  double alpha_arrived_{0.0};
  double alpha_rate_ps_{0.0};
  int alpha_seen_{0};
  double prior_core_mass_kg_{0.0};
  double innovation_kg_{0.0};
  double innovation_sigma_kg_{0.0};
  bool inconsistent_{false};
  bool quarantined_{false};
  int rejected_run_{0};       // consecutive failed consistency tests
  int quarantine_cycles_{1};  // kQuarantineAfter_s in cycles
  std::uint32_t revision_{0};
  // Two buffers: update() evaluates into the spare one and switches only on success, so a
  // refused state keeps the last estimate without copying the whole result every cycle.
  std::array<massprops::MassProperties, 2> props_{};
  int props_current_{0};
};

}  // namespace spinhold::estimator
