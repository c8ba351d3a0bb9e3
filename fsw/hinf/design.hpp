#pragma once
// The data of one discrete Glover–McFarlane H∞ loop-shaping controller, as written by
// `spinhold synth` into a generated header (fsw/hinf/generated/*.hpp). The runtime
// (fsw/hinf/controller.hpp) is driven only by this type: a new design is a new header.
//
// Structure (all matrices row-major, zero-padded beyond `order`):
//
//   y      = W2 · δω                          δω = ω_measured − ω_ref   [rad/s]
//   r      = C x̂ − y                          innovation
//   u_s    = F x̂ + L r                        shaped-plant input (SLICOT's +Ks: u_s = Ks y)
//   τ      = W1c · x_w + W1d · u_s            feedback torque about G   [N·m]
//   τ_sat  = clamp(τ, ±limit) per axis
//   u_s'   = W1d⁻¹ (τ_sat − W1c · x_w)        shaped input actually achieved
//   x̂⁺    = A x̂ + B u_s' + H r               observer of the discrete shaped plant
//   x_w⁺   = Ha · x_w + Hb · τ_sat            W1 in Hanus (self-conditioned) form
//
// Sign convention: τ is the torque to ADD to the feed-forward torque. The design is done with
// SLICOT's positive-feedback convention (u_s = +Ks·y with y = Gs·u_s), and y here is the plant
// output deviation δω itself, so no sign flip is needed anywhere: τ_total = τ_ff + τ.
// Without saturation u_s' = u_s and x_w⁺ = x_w + T·u_s, the W1 integrator.
#include <array>

namespace spinhold::hinf {

inline constexpr int kAxes = 3;
/// Largest observer order a design may have (3 plant + 3 W1 + 3 delay states, plus spare).
inline constexpr int kMaxOrder = 12;

struct Design {
  int order{0};                 ///< observer states in use, 1..kMaxOrder
  double sample_time_s{0.0};    ///< the period `step` must be called with
  /// true: the design assumed a one-sample computation delay, i.e. the torque returned by a
  /// step is applied from the next sample on. false: applied at once (within the sample).
  bool one_sample_delay{false};
  std::array<double, kMaxOrder * kMaxOrder> obs_a{};   ///< A   (order × order)
  std::array<double, kMaxOrder * kAxes> obs_b{};       ///< B   (order × 3)
  std::array<double, kAxes * kMaxOrder> obs_c{};       ///< C   (3 × order)
  std::array<double, kMaxOrder * kAxes> obs_h{};       ///< H   (order × 3), observer gain
  std::array<double, kAxes * kMaxOrder> fb_f{};        ///< F   (3 × order)
  std::array<double, kAxes * kAxes> fb_l{};            ///< L   (3 × 3), direct feedthrough
  std::array<double, kAxes * kAxes> w2{};              ///< W2  (3 × 3), static output weight
  std::array<double, kAxes * kAxes> w1_c{};            ///< W1c [N·m per state unit]
  std::array<double, kAxes * kAxes> w1_d{};            ///< W1d [N·m per shaped-input unit]
  std::array<double, kAxes * kAxes> w1_d_inv{};        ///< W1d⁻¹
  std::array<double, kAxes * kAxes> hanus_a{};         ///< Ha = Φw − Γw W1d⁻¹ W1c
  std::array<double, kAxes * kAxes> hanus_b{};         ///< Hb = Γw W1d⁻¹
  /// Bumpless start: the state that, with δω = 0, makes the first output equal a given
  /// torque τ0:  x_w = Pw · τ0,  x̂ = Px · x_w.
  std::array<double, kAxes * kAxes> init_w1_from_torque{};   ///< Pw (3 × 3)
  std::array<double, kMaxOrder * kAxes> init_obs_from_w1{};  ///< Px (order × 3)
};

}  // namespace spinhold::hinf
