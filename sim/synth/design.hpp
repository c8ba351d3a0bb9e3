#pragma once
// Glover–McFarlane H∞ loop-shaping synthesis for the spin-rate plant (requirements SYN-xx in
// docs/sdd/synth.md). Ground code: dynamic Eigen, exceptions. Every failure is a SynthError
// whose message says what is wrong and why; nothing is clamped.
#include <string>

#include <Eigen/Dense>

#include "fsw/hinf/design.hpp"
#include "sim/synth/lti.hpp"

namespace spinhold::synth {

enum class Diagonalizer { kInertia, kSvd };
/// How the discrete shaped plant is made (SYN-16): the whole continuous Gs by ZOH, or the
/// plant by ZOH (held torque) and the weight W1 by Tustin.
enum class WeightDiscretisation { kZohShapedPlant, kTustin };

/// What a design file (TOML) says, in SI units.
struct DesignSpec {
  std::string name{"design"};          ///< C++ identifier stem of the generated data
  std::string source{"<memory>"};      ///< where it came from, for messages
  std::string scenario;                ///< scenario file the plant came from, or empty
  Eigen::Matrix3d inertia_kgm2{Eigen::Matrix3d::Identity()};  ///< about G, body axes
  Eigen::Vector3d omega0_radps{Eigen::Vector3d::Zero()};      ///< reference spin at t = 0
  Diagonalizer diagonalizer{Diagonalizer::kInertia};
  double crossover_radps{0.0};         ///< ωc
  double integral_corner_radps{0.0};   ///< a (W1 integrator corner), 0 < a < ωc
  Eigen::Matrix3d w2{Eigen::Matrix3d::Identity()};  ///< static output weight
  double sample_time_s{0.1};
  bool computation_delay{false};       ///< append z⁻¹ to the discrete shaped plant
  WeightDiscretisation weight_discretisation{WeightDiscretisation::kZohShapedPlant};
  double gamma_factor{1.1};            ///< γ = factor · γ_min, > 1
};

/// Largest ωc·T the discrete design accepts (sampling at least 20× the crossover).
inline constexpr double kMaxCrossoverTimesT = 0.1 * 3.14159265358979323846;
/// Smallest SLICOT reciprocal condition estimate accepted for a Riccati solve.
inline constexpr double kMinRcond = 1e-13;
/// Largest accepted relative Riccati residual.
inline constexpr double kMaxRiccatiResidual = 1e-12;

DesignSpec parse_design_text(const std::string& toml_text, const std::string& source);
DesignSpec parse_design_file(const std::string& path);
/// Throws SynthError if the spec is physically or numerically unusable.
void validate(const DesignSpec& spec);

/// Linearised plant, angular-momentum state e = H − H_ref: A = [H]× I⁻¹ − [ω]×, B = 1, C = I⁻¹.
StateSpace plant_momentum_form(const Eigen::Matrix3d& inertia, const Eigen::Vector3d& omega0);
/// The same plant with state δω: A = I⁻¹([Iω]× − [ω]× I), B = I⁻¹, C = 1.
StateSpace plant_rate_form(const Eigen::Matrix3d& inertia, const Eigen::Vector3d& omega0);

/// W1 = W·(s + a)/s as x_w' = u_s, τ = aW x_w + W u_s.
struct Weights {
  Eigen::Matrix3d w_static;   ///< W
  double a{0.0};
  Eigen::Matrix3d w2;
  StateSpace w1;              ///< continuous W1
};
Weights make_weights(const DesignSpec& spec, const StateSpace& plant);

/// One loop-shaping design (continuous or discrete) on a balanced shaped plant.
struct LoopShaping {
  StateSpace gs;                 ///< shaped plant (balanced coordinates)
  Eigen::MatrixXd x, z;          ///< control and filter Riccati solutions
  double rcond_x{0.0}, rcond_z{0.0};
  double residual_x{0.0}, residual_z{0.0};  ///< relative residuals
  double min_eig_x{0.0}, min_eig_z{0.0};
  double gamma_min{0.0}, eps_max{0.0}, gamma{0.0};
  /// Observer form: x̂⁺ = A x̂ + B u + H (C x̂ − y), u = F x̂ + L (C x̂ − y)  (L = 0 continuous).
  Eigen::MatrixXd h, f, l;
  StateSpace ks;                 ///< observer form as a state-space system y → u (+Ks)
  StateSpace ks_closed_form;     ///< McFarlane–Glover / Walker closed-form realisation
  StateSpace ks_slicot;          ///< SB10ID / SB10ZD
  NormResult n_norm;             ///< ‖N‖∞ of [I; Ks](I − Gs Ks)⁻¹[I Gs]
  Eigen::VectorXcd cl_poles;     ///< closed loop (Gs, Ks)
  Eigen::VectorXcd observer_poles, feedback_poles;
};

/// Everything `spinhold synth` computes; `runtime` is what goes into the flight header.
struct SynthResult {
  DesignSpec spec;
  StateSpace plant;              ///< momentum form, physical units
  Weights weights;
  Eigen::VectorXd balance;       ///< x_physical = diag(balance) · x_balanced (shaped plant)
  LoopShaping cont, disc;
  StateSpace k_cont;             ///< physical controller δω → τ, W1·Ks·W2 (continuous)
  StateSpace k_disc;             ///< the flight controller as an LTI system (from `runtime`)
  hinf::Design runtime;
  /// max relative difference of W2·G_d·K_flight and Gs_d·Ks_d·W2 on a frequency grid
  double flight_loop_difference{0.0};
};

/// Runs the whole synthesis and its self-checks. Throws SynthError on any failure.
SynthResult synthesize(const DesignSpec& spec);

/// The physical plant sampled with held torque (ZOH, period t_s), in the shaped plant's balanced
/// state coordinates x_physical = diag(balance.head(3)) · x; optionally with z⁻¹ at its input.
StateSpace sampled_plant(const StateSpace& plant, const Eigen::VectorXd& balance, double t_s,
                         bool computation_delay);

/// The flight controller data as the LTI system δω → τ it implements without saturation.
StateSpace runtime_as_lti(const hinf::Design& d);

/// Relative residuals of the Riccati equations as solved (definitions in synth.md, SYN-05).
double care_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& x);
double dare_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& x);

/// Continuous / discrete loop-shaping design on a given (already scaled) shaped plant.
LoopShaping design_continuous(const StateSpace& gs, double gamma_factor);
LoopShaping design_discrete(const StateSpace& gs, double gamma_factor);

}  // namespace spinhold::synth
