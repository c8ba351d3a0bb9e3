#pragma once
// Corrected mass-property model of a box body under core-drill extraction (docs/model.md,
// requirements MP-xx in docs/sdd/massprops.md).
//
// Frame B: origin D at the drill mouth on the top face, z out of the surface, drill on the z
// axis. The core is the material inside the cylinder x^2 + y^2 <= r^2 between the lowest
// material on the axis (zeta_low = max(z_b0, bottom of the body under the drill)) and the
// mouth. It is lifted rigidly; its bottom is at core_bottom_z in [zeta_low, 0]. Material that
// crosses z = 0 leaves the mouth A = D = 0 and travels on straight paths at constant speed to
// the store point (fraction alpha) or the discard point (1 - alpha), arriving after the
// transit time tau. tau = 0 is the thesis's instantaneous transfer.
//
// Initialisation validates the configuration and builds cumulative tables along depth, so an
// evaluation costs O(segments) = O(1) in the history length. No heap, no exceptions.
#include <array>
#include <cstdint>

#include "fsw/common/linalg.hpp"
#include "fsw/massprops/config.hpp"
#include "fsw/massprops/status.hpp"

namespace spinhold::massprops {

/// Most depth segments (slabs between box z faces crossed by the drill).
inline constexpr int kMaxSegments = 2 * kMaxBoxes + 1;

/// Per-box multiplicative density correction (1 = the configured density).
using DensityScale = std::array<double, kMaxBoxes>;

/// A density scale of 1 for every box.
DensityScale unit_density_scale();

/// Moments of a plane region: area integrals of 1, x, y, x^2, y^2, xy (m^2 .. m^4).
struct AreaMoments {
  double a{0.0};
  double x{0.0};
  double y{0.0};
  double xx{0.0};
  double yy{0.0};
  double xy{0.0};
};

/// Exact moments of disc(0, r) intersected with the rectangle [x0,x1] x [y0,y1] (to ~1e-14
/// relative: piecewise Gauss-Legendre in the angle, split where the circle meets an edge).
AreaMoments disc_rect_moments(double radius_m, double x0, double x1, double y0, double y1);

/// Mass moments about D of a part: m, S = integral r dm, P = integral r r^T dm.
struct Moments {
  double m_kg{0.0};
  Vec3 s_kgm{Vec3::Zero()};
  Mat3 p_kgm2{Mat3::Zero()};
};

/// One conveyor path from the mouth A = 0 to its end point d (store or discard). u = (t-s)/tau
/// is the fraction of the path travelled by material that left the mouth at time s. With
/// tau = 0 only `arrived_kg` is used.
struct PathState {
  double arrived_kg{0.0};          // mass that has reached the end point
  double transit_kg{0.0};          // integral over s in [t-tau, t] of mdot(s) ds
  double transit_u1_kg{0.0};       // integral of mdot(s) u ds
  double transit_u2_kg{0.0};       // integral of mdot(s) u^2 ds
  double arrival_kgps{0.0};        // mdot(t - tau): rate of arrival at the end point
  double arrival_rate_kgps2{0.0};  // its time derivative (checked, not needed by evaluate():
                                   // the arrivals' second-order terms cancel)
};

/// Everything that changes during extraction, at one instant.
struct ExtractionState {
  double core_bottom_z_m{0.0};          // bottom of the lifted material, in [zeta_low, 0]
  double core_bottom_rate_mps{0.0};     // its rate (>= 0 while lifting)
  double core_bottom_accel_mps2{0.0};   // its acceleration
  double stored_fraction{0.0};          // alpha: fraction of the mouth flow sent to the store
  double stored_fraction_rate_ps{0.0};  // d alpha / dt
  PathState store{};
  PathState discard{};
  // Which depth segment is at the mouth, for one-sided limits at a density interface
  // (Profiles sets it; -1: found from core_bottom_z_m, ties resolved to the later side).
  int mouth_segment{-1};
};

/// Model outputs at one instant (B components, SI).
struct MassProperties {
  double mass_kg{0.0};                // total (constant when the state is consistent)
  double core_mass_kg{0.0};           // material still in the hole
  double transit_mass_kg{0.0};        // material on the conveyor paths
  double stored_mass_kg{0.0};         // arrived at the store point
  double discarded_mass_kg{0.0};      // arrived at the discard point
  double bookkeeping_residual_kg{0.0};  // M_core0 - (core + transit + stored + discarded)
  double outflow_kgps{0.0};           // mass flow through the mouth, lambda * zdot
  Vec3 barycenter_m{Vec3::Zero()};                  // d_G
  Vec3 barycenter_velocity_mps{Vec3::Zero()};       // d_G dot (in B)
  Vec3 barycenter_acceleration_mps2{Vec3::Zero()};  // d_G ddot (in B; one-sided at interfaces)
  Moments about_D{};                   // (m, S, P) of the whole system about D
  Mat3 inertia_D_kgm2{Mat3::Zero()};   // I_D = tr(P) 1 - P + lander's own inertia
  Mat3 inertia_D_rate_kgm2ps{Mat3::Zero()};
  Mat3 inertia_G_kgm2{Mat3::Zero()};   // I_G by Huygens-Steiner
  Mat3 inertia_G_rate_kgm2ps{Mat3::Zero()};
  Vec3 h_rel_Nms{Vec3::Zero()};        // relative angular momentum of moving mass about G
  Vec3 h_rel_rate_Nm{Vec3::Zero()};    // its body-frame time derivative
  Vec3 h_core_Nms{Vec3::Zero()};       // part of h from the lifted core
  Vec3 h_transit_Nms{Vec3::Zero()};    // part of h from material in transit (or teleported)
};

class Model {
 public:
  /// Validates `cfg` and builds the depth tables with unit density scale. On failure the
  /// model stays uninitialised and the result says what and where.
  InitResult init(const Config& cfg);

  /// Rebuilds the tables with box densities multiplied by `scale[i]` (geometry checks are
  /// not repeated; O(boxes * segments), no allocation). Every factor must be finite and > 0.
  /// Profiles built on this model must be re-initialised afterwards (their flow tables
  /// depend on the densities).
  Status set_density_scale(const DensityScale& scale);

  bool initialised() const { return initialised_; }
  const Config& config() const { return cfg_; }
  const DensityScale& density_scale() const { return scale_; }

  /// Evaluates all outputs at one instant. O(segments). Returns kStateOutOfRange if the
  /// core bottom is outside [zeta_low, 0] or alpha outside [0, 1] by more than rounding.
  Status evaluate(const ExtractionState& state, MassProperties& out) const;

  /// Core-bottom state from the drill-bottom state: the drill lifts the core only once it
  /// reaches the lowest material (thesis's -25 m case); below it the core is at rest at
  /// zeta_low. The stored fraction and path fields of `out` are left unchanged.
  void core_from_drill(double drill_z_m, double drill_rate_mps, double drill_accel_mps2,
                       ExtractionState& out) const;

  // --- Derived constants -----------------------------------------------------------------
  double core_bottom_min_z_m() const { return zeta_[0]; }  // zeta_low
  double initial_core_mass_kg() const { return core0_.m_kg; }
  double total_mass_kg() const { return total_mass_kg_; }
  /// Whole system before extraction (core in place, nothing moving).
  const MassProperties& initial() const { return initial_; }
  /// The fixed part: rock with the core removed, plus the lander (about D).
  const Moments& fixed_part() const { return fixed_; }
  const Mat3& lander_inertia_kgm2() const { return cfg_.lander.inertia_about_center_kgm2; }

  // --- Depth tables (for the profiles and the tests) -------------------------------------
  /// Segments between zeta_boundary(k) and zeta_boundary(k+1), k in [0, segment_count()).
  int segment_count() const { return n_seg_; }
  double zeta_boundary_m(int k) const { return zeta_[static_cast<std::size_t>(k)]; }
  /// Mass per unit depth lambda of segment k (kg/m).
  double line_density_kgpm(int k) const { return section_[static_cast<std::size_t>(k)].a; }
  /// Segment containing original depth zeta, ties to the lower segment (the one that reaches
  /// the mouth later). Clamped to the valid range of indices.
  int segment_at(double zeta_m) const;
  /// Core mass still in the hole when the core bottom is at z (z in [zeta_low, 0]).
  double core_mass_at_kg(double core_bottom_z_m) const;
  /// Density-weighted cross-section of segment k (kg/m .. kg m).
  const AreaMoments& section_moments(int k) const { return section_[static_cast<std::size_t>(k)]; }
  /// Moments about D of the core with its bottom at z and segment seg at the mouth, as
  /// evaluate() forms them (for the tests).
  Moments core_moments_at(double core_bottom_z_m, int seg) const;

 private:
  struct Cumulative {  // integrals over original depth from zeta_low to a segment start
    double m0, m1, m2, x0, x1, y0, y1, jxx, jyy, jxy;
  };
  Cumulative cumulative_at(double zeta_top_m, int seg) const;
  /// Adds a section's moments over a depth interval (d0, d1, d2: integrals of 1, zeta, zeta^2).
  static void accumulate(Cumulative& c, const AreaMoments& s, double d0, double d1, double d2);
  // evaluate() after its checks (the state is inside the domain): docs/model.md §1-§3.
  void compute(const ExtractionState& state, MassProperties& out) const;
  // The lifted core's (m, S, P) from the cumulative integrals (docs/model.md §2).
  Moments core_moments(const Cumulative& c, double lift_m) const;
  void rebuild_tables();

  Config cfg_{};
  DensityScale scale_{};
  bool initialised_{false};
  std::array<AreaMoments, kMaxBoxes> box_disc_{};   // disc x box cross-section, unit density
  std::array<Moments, kMaxBoxes> box_full_{};       // whole box, unit density
  int n_seg_{0};
  std::array<double, kMaxSegments + 1> zeta_{};
  std::array<std::uint32_t, kMaxSegments> seg_boxes_{};  // bit i: box i covers the segment
  std::array<AreaMoments, kMaxSegments> section_{};      // density-weighted cross-section
  std::array<Cumulative, kMaxSegments + 1> cum_{};
  Moments core0_{};
  Moments fixed_{};
  double total_mass_kg_{0.0};
  MassProperties initial_{};
};

}  // namespace spinhold::massprops
