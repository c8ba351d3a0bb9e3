#pragma once
// Linear time-invariant systems for the ground synthesis (dynamic-size Eigen, heap allowed).
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace spinhold::synth {

/// A design that cannot be made, or input that is wrong: the message says what and why.
/// The command line turns it into exit status 2.
struct SynthError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// x' = A x + B u, y = C x + D u (continuous, ts = 0) or x⁺ = A x + B u (discrete, ts > 0).
struct StateSpace {
  Eigen::MatrixXd a, b, c, d;
  double ts{0.0};
  [[nodiscard]] Eigen::Index order() const { return a.rows(); }
  [[nodiscard]] Eigen::Index inputs() const { return b.cols(); }
  [[nodiscard]] Eigen::Index outputs() const { return c.rows(); }
  [[nodiscard]] bool discrete() const { return ts > 0.0; }
};

/// Frequency responses of one system at many frequencies: A is reduced once to upper
/// Hessenberg form by an orthogonal similarity (SLICOT TB05AD), after which each response
/// costs O(n²(m + p)) instead of an LU of sI − A. The similarity's rounding (relative to ‖A‖,
/// discrete: to ‖A − I‖) moves a defective pole by O(√ε): next to one, as in a series
/// connection of integrators at ω ≪ 1, use freq(), whose LU keeps A's exact zeros. At a pole
/// (sI − A exactly singular) every entry is NaN. One object is not for concurrent use.
class FrequencyResponse {
 public:
  explicit FrequencyResponse(const StateSpace& g);
  /// C (sI − A)⁻¹ B + D with s = jω (continuous) or z = e^{jωT} (discrete), ω in rad/s.
  Eigen::MatrixXcd operator()(double w_radps);
  [[nodiscard]] bool discrete() const { return ts_ > 0.0; }
  [[nodiscard]] double sample_time_s() const { return ts_; }

 private:
  Eigen::MatrixXd h_, b_, c_;  ///< Q'AQ (discrete: Q'(A − I)Q; upper Hessenberg), Q'B, CQ
  Eigen::MatrixXd d_;
  double ts_{0.0};
};

/// Frequency response at ω [rad/s]: C (sI − A)⁻¹ B + D with s = jω, or z = e^{jωT}, by an LU
/// of sI − A.
Eigen::MatrixXcd freq(const StateSpace& g, double w_radps);
/// Largest singular value of the frequency response.
double sigma_max(const StateSpace& g, double w_radps);
Eigen::VectorXd singular_values(const StateSpace& g, double w_radps);

/// Series connection y = g2(g1(u)).
StateSpace series(const StateSpace& g1, const StateSpace& g2);
/// Zero-order-hold discretisation with period T (matrix exponential of [A B; 0 0]·T).
StateSpace c2d_zoh(const StateSpace& g, double t_s);
/// Appends a one-sample delay at the input of a discrete system (order + inputs).
StateSpace append_input_delay(const StateSpace& g);

/// Closed loop of plant G (D = 0) with controller K in POSITIVE feedback, u = K y, as the
/// map N = [I; K](I − G K)⁻¹ [I G] from (v_y, v_u) to (y, u).
StateSpace ncf_closed_loop(const StateSpace& g, const StateSpace& k);
/// State matrix of the positive-feedback loop u = K y, y = G u (G with D = 0).
Eigen::MatrixXd closed_loop_a(const StateSpace& g, const StateSpace& k);

Eigen::VectorXcd poles(const StateSpace& g);
/// max Re(p) (continuous) or max |p| (discrete).
double stability_abscissa(const StateSpace& g);

struct NormResult {
  double norm{0.0};       ///< ‖G‖∞ (achieved lower bound; the upper bound is norm·(1+2·tol))
  double peak_radps{0.0};  ///< frequency of the peak (physical rad/s; discrete: θ/T)
  int iterations{0};
};
/// H∞ norm of a stable system by the Bruinsma–Steinbuch two-step Hamiltonian algorithm.
/// Discrete systems are mapped to continuous by the bilinear transform z = (1+s)/(1−s),
/// which leaves the norm unchanged (the unit circle maps to the imaginary axis).
NormResult hinf_norm(const StateSpace& g, double rel_tol = 1e-10);

/// Logarithmic grid of n points from w0 to w1.
std::vector<double> log_grid(double w0, double w1, int n);

/// Matches two sets of complex numbers (poles) and returns the largest distance relative to
/// max(1e-300, |p|) over the matched pairs; infinity if the sizes differ.
double pole_set_distance(const Eigen::VectorXcd& p, const Eigen::VectorXcd& q);

}  // namespace spinhold::synth
