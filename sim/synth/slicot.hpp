#pragma once
// Thin C++ wrappers over the SLICOT routines the synthesis uses (Fortran ABI: column-major
// arrays, every argument by reference, hidden CHARACTER lengths as size_t at the end,
// LOGICAL as int). Each wrapper checks INFO and throws SynthError naming the routine, the
// INFO value and its documented meaning.
#include <Eigen/Dense>

#include "sim/synth/lti.hpp"

namespace spinhold::synth::slicot {

struct RiccatiSolution {
  Eigen::MatrixXd x;          ///< stabilising solution
  double rcond{0.0};          ///< SB02OD's reciprocal condition estimate
  Eigen::VectorXcd closed_loop_poles;
};

/// Continuous control ARE  A'X + XA − X B B' X + Q = 0  (SB02OD, DICO='C', R = I).
RiccatiSolution care(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const char* what);
/// Discrete control ARE  X = A'XA − A'XB (I + B'XB)⁻¹ B'XA + Q  (SB02OD, DICO='D', R = I).
RiccatiSolution dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const char* what);

/// State balancing of [A B; C 0] by a diagonal similarity of powers of 2 (TB01ID, JOB='A').
/// Returns the scale d with A ← D⁻¹AD, B ← D⁻¹B, C ← CD, i.e. x_original = D x_balanced.
Eigen::VectorXd balance(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c);

/// Positive-feedback loop-shaping controller, continuous (SB10ID) and discrete (SB10ZD).
StateSpace sb10id(const StateSpace& gs, double factor);
StateSpace sb10zd(const StateSpace& gs, double factor);

/// G = C (fI − A)⁻¹ B at a complex f (TB05AD, no balancing). hessenberg = false: A is general
/// and is reduced in place to upper Hessenberg form by an orthogonal similarity Q (A ← Q'AQ,
/// B ← Q'B, C ← CQ; O(n³)); true: A, B, C hold such a reduction already and the evaluation
/// costs O(n²(m + p)). Returns false, g undefined, if fI − A is exactly singular (INFO = 2).
bool tb05ad(bool hessenberg, std::complex<double> f, Eigen::MatrixXd& a, Eigen::MatrixXd& b,
            Eigen::MatrixXd& c, Eigen::MatrixXcd& g);

/// L∞ norm of a stable system by SLICOT AB13DD (used only as an independent check).
double ab13dd(const StateSpace& g, double tol);

}  // namespace spinhold::synth::slicot
