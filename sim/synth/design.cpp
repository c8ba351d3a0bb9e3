// The synthesis pipeline of docs/sdd/synth.md, one function per step: plant (1), weights (2),
// shaped plant and its scaling (3), continuous design (4), discrete shaped plant and design (5),
// flight data (6) and the check that the flight data reproduce the design loop (7).
// Formulas: /work/shared/reference/hinf-loop-shaping.md §2 (continuous), §3 (discrete).
#include "sim/synth/design.hpp"
#include "sim/synth/parallel.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <sstream>

#include "sim/synth/slicot.hpp"

namespace spinhold::synth {
namespace {

using Eigen::Index;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using cd = std::complex<double>;

Matrix3d skew3(const Vector3d& v) {
  Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// ---- numerics helpers ----------------------------------------------------------------------

double rho(const MatrixXd& m) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<MatrixXd>(m, false).eigenvalues();
  double r = 0.0;
  for (Index i = 0; i < ev.size(); ++i) {
    r = std::max(r, std::abs(ev(i)));
  }
  return r;
}

double min_sym_eig(const MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (m + m.transpose())).eigenvalues()(0);
}

Eigen::VectorXcd eig(const MatrixXd& m) { return Eigen::EigenSolver<MatrixXd>(m, false).eigenvalues(); }

// PBH test at every eigenvalue on or outside the stability boundary: rank [A − λI, B] = n.
void check_pbh(const MatrixXd& a, const MatrixXd& b, bool discrete, const std::string& what,
               const std::string& property) {
  const Index n = a.rows();
  const Eigen::VectorXcd ev = eig(a);
  const double scale = std::max({a.norm(), b.norm(), 1e-300});
  for (Index i = 0; i < n; ++i) {
    const bool critical = discrete ? std::abs(ev(i)) >= 1.0 - 1e-9 : ev(i).real() >= -1e-9 * scale;
    if (!critical) {
      continue;
    }
    Eigen::MatrixXcd m(n, n + b.cols());
    m.leftCols(n) = a.cast<cd>() - ev(i) * Eigen::MatrixXcd::Identity(n, n);
    m.rightCols(b.cols()) = b.cast<cd>();
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXcd>(m).singularValues();
    const double ratio = sv(n - 1) / scale;
    if (ratio < 1e-10) {
      std::ostringstream os;
      os << what << " is not " << property << ": the mode at " << (discrete ? "z = " : "s = ")
         << fmt(ev(i).real()) << (ev(i).imag() >= 0 ? "+" : "") << fmt(ev(i).imag())
         << "i is on or beyond the stability boundary and "
         << (property == "stabilisable" ? "cannot be moved by the inputs" : "is invisible in the outputs")
         << " (PBH test: smallest singular value / norm = " << fmt(ratio)
         << "). Check that W1 and W2 are invertible.";
      throw SynthError(os.str());
    }
  }
}

void check_riccati(LoopShaping& ls, const std::string& kind) {
  auto check_one = [&](const char* name, double rcond, double residual, double min_eig,
                       const MatrixXd& x) {
    if (!(rcond >= kMinRcond)) {
      throw SynthError(kind + " " + name + "-Riccati equation is ill-conditioned: SLICOT SB02OD "
                       "reciprocal condition estimate " + fmt(rcond) + " < " + fmt(kMinRcond) +
                       " (shaped plant badly scaled, or crossover far from the plant dynamics, "
                       "e.g. ωc·T tiny)");
    }
    if (!(residual <= kMaxRiccatiResidual)) {
      throw SynthError(kind + " " + name + "-Riccati residual " + fmt(residual) + " exceeds " +
                       fmt(kMaxRiccatiResidual) + " (ill-conditioned solve)");
    }
    if (min_eig < -1e-10 * std::max(1.0, x.norm())) {
      throw SynthError(kind + " " + name + "-Riccati solution is not positive semidefinite "
                       "(smallest eigenvalue " + fmt(min_eig) + ")");
    }
  };
  check_one("X", ls.rcond_x, ls.residual_x, ls.min_eig_x, ls.x);
  check_one("Z", ls.rcond_z, ls.residual_z, ls.min_eig_z, ls.z);
}

void finish(LoopShaping& ls, const std::string& kind) {
  ls.n_norm = hinf_norm(ncf_closed_loop(ls.gs, ls.ks));
  ls.cl_poles = eig(closed_loop_a(ls.gs, ls.ks));
  const bool discrete = ls.gs.discrete();
  const double margin = discrete ? 1.0 : 0.0;
  for (Index i = 0; i < ls.cl_poles.size(); ++i) {
    const double v = discrete ? std::abs(ls.cl_poles(i)) : ls.cl_poles(i).real();
    if (!(v < margin)) {
      throw SynthError(kind + " closed loop is not stable (pole " + fmt(ls.cl_poles(i).real()) +
                       "+" + fmt(ls.cl_poles(i).imag()) + "i): internal error");
    }
  }
  if (!(ls.n_norm.norm >= ls.gamma_min * (1.0 - 1e-8) && ls.n_norm.norm <= ls.gamma * (1.0 + 1e-8))) {
    throw SynthError(kind + " design check failed: ‖N‖∞ = " + fmt(ls.n_norm.norm) +
                     " is not within [γ_min, γ] = [" + fmt(ls.gamma_min) + ", " + fmt(ls.gamma) +
                     "] (numerically unreliable design)");
  }
}

}  // namespace

// ---- plant and weights ---------------------------------------------------------------------

StateSpace plant_momentum_form(const Matrix3d& inertia, const Vector3d& omega0) {
  const Matrix3d inv = inertia.inverse();
  StateSpace g;
  g.a = skew3(inertia * omega0) * inv - skew3(omega0);
  g.b = Matrix3d::Identity();
  g.c = inv;
  g.d = Matrix3d::Zero();
  return g;
}

StateSpace plant_rate_form(const Matrix3d& inertia, const Vector3d& omega0) {
  const Matrix3d inv = inertia.inverse();
  StateSpace g;
  g.a = inv * (skew3(inertia * omega0) - skew3(omega0) * inertia);
  g.b = inv;
  g.c = Matrix3d::Identity();
  g.d = Matrix3d::Zero();
  return g;
}

Weights make_weights(const DesignSpec& s, const StateSpace& plant) {
  const double wc = s.crossover_radps;
  const double a = s.integral_corner_radps;
  Weights w;
  w.a = a;
  w.w2 = s.w2;
  if (s.diagonalizer == Diagonalizer::kInertia) {
    w.w_static = wc * wc / std::sqrt(wc * wc + a * a) * s.inertia_kgm2;
  } else {
    // Real approximation of G(jωc)⁻¹ (ALIGN-style): each column of the (SVD) inverse is
    // rotated by the phase that makes it as real as possible, then its real part is kept.
    const Eigen::MatrixXcd g0 = freq(plant, wc);
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(g0, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::MatrixXcd ginv = svd.matrixV() * svd.singularValues().cwiseInverse().asDiagonal() *
                                  svd.matrixU().adjoint();
    Matrix3d r;
    for (int j = 0; j < 3; ++j) {
      const Eigen::VectorXcd y = ginv.col(j);
      const double theta = 0.5 * std::arg((y.transpose() * y)(0));
      Eigen::Vector3d col = (y * std::exp(cd(0.0, -theta))).real();
      if (col(j) < 0.0) {
        col = -col;
      }
      r.col(j) = col;
    }
    w.w_static = wc / std::sqrt(wc * wc + a * a) * r;
  }
  const Eigen::JacobiSVD<Matrix3d> sv(w.w_static);
  if (!(sv.singularValues()(2) > 1e-12 * sv.singularValues()(0))) {
    throw SynthError(s.source + ": weights.diagonalizer: the diagonaliser W is singular; the "
                     "Hanus form of W1 needs it invertible");
  }
  w.w1.a = Matrix3d::Zero();
  w.w1.b = Matrix3d::Identity();
  w.w1.c = a * w.w_static;
  w.w1.d = w.w_static;
  return w;
}

// ---- Riccati residuals ---------------------------------------------------------------------

double care_residual(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& x) {
  const MatrixXd xbbx = x * b * b.transpose() * x;
  const MatrixXd r = a.transpose() * x + x * a - xbbx + q;
  return r.norm() / ((a.transpose() * x).norm() + (x * a).norm() + xbbx.norm() + q.norm());
}

double dare_residual(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const MatrixXd& x) {
  const Index m = b.cols();
  const MatrixXd axa = a.transpose() * x * a;
  const MatrixXd axb = a.transpose() * x * b;
  const MatrixXd corr = axb * (MatrixXd::Identity(m, m) + b.transpose() * x * b).ldlt().solve(axb.transpose());
  const MatrixXd r = axa - corr + q - x;
  return r.norm() / (axa.norm() + corr.norm() + q.norm() + x.norm());
}

// ---- the two designs -----------------------------------------------------------------------

namespace {

// What both designs start from: the normalised coprime-factor design's two Riccati equations
// for the shaped plant, control (X: A, B, C'C) and filter (Z: A', C', BB'), continuous or
// discrete, solved by SLICOT SB02OD and checked (stabilisable and detectable first; residuals,
// rcond and X, Z >= 0 after); then gamma_min = sqrt(1 + rho(XZ)), eps_max and gamma.
LoopShaping riccati_stage(const StateSpace& gs, const double factor, const bool discrete) {
  LoopShaping ls;
  ls.gs = gs;
  const MatrixXd& a = ls.gs.a;
  const MatrixXd& b = ls.gs.b;
  const MatrixXd& c = ls.gs.c;
  const char* plant = discrete ? "discrete shaped plant" : "continuous shaped plant";
  check_pbh(a, b, discrete, plant, "stabilisable");
  check_pbh(a.transpose(), c.transpose(), discrete, plant, "detectable");
  const MatrixXd q = c.transpose() * c;
  const MatrixXd bb = b * b.transpose();
  const auto solve = discrete ? slicot::dare : slicot::care;
  const auto residual = discrete ? dare_residual : care_residual;
  const auto xs = solve(a, b, q, discrete ? "discrete control Riccati equation (X)"
                                          : "continuous control Riccati equation (X)");
  const auto zs = solve(a.transpose(), c.transpose(), bb,
                        discrete ? "discrete filter Riccati equation (Z)"
                                 : "continuous filter Riccati equation (Z)");
  ls.x = xs.x;
  ls.z = zs.x;
  ls.rcond_x = xs.rcond;
  ls.rcond_z = zs.rcond;
  ls.residual_x = residual(a, b, q, ls.x);
  ls.residual_z = residual(a.transpose(), c.transpose(), bb, ls.z);
  ls.min_eig_x = min_sym_eig(ls.x);
  ls.min_eig_z = min_sym_eig(ls.z);
  check_riccati(ls, discrete ? "discrete" : "continuous");
  ls.gamma_min = std::sqrt(1.0 + rho(ls.x * ls.z));
  ls.eps_max = 1.0 / ls.gamma_min;
  ls.gamma = factor * ls.gamma_min;
  return ls;
}

}  // namespace

LoopShaping design_continuous(const StateSpace& gs, double factor) {
  LoopShaping ls = riccati_stage(gs, factor, false);
  const MatrixXd& a = gs.a;
  const MatrixXd& b = gs.b;
  const MatrixXd& c = gs.c;
  const Index n = gs.order();
  const Index m = gs.inputs();
  const MatrixXd xz = ls.x * ls.z;
  const double g2 = ls.gamma * ls.gamma;
  const MatrixXd eye = MatrixXd::Identity(n, n);

  // McFarlane–Glover closed form (positive feedback, D = 0; reference note §2).
  const MatrixXd f = -b.transpose() * ls.x;
  const MatrixXd lt = ((1.0 - g2) * eye + xz).transpose();
  const MatrixXd lzc = lt.partialPivLu().solve(ls.z * c.transpose());
  ls.ks_closed_form.a = a + b * f + g2 * lzc * c;
  ls.ks_closed_form.b = g2 * lzc;
  ls.ks_closed_form.c = b.transpose() * ls.x;
  ls.ks_closed_form.d = MatrixXd::Zero(m, c.rows());

  // Observer form (Sefton–Glover): x̂' = A x̂ + B u + H (C x̂ − y), u = Kobs x̂.
  ls.h = -ls.z * c.transpose();
  ls.f = -b.transpose() * ((1.0 - 1.0 / g2) * eye - xz / g2).partialPivLu().solve(ls.x);
  ls.l = MatrixXd::Zero(m, c.rows());
  ls.ks.a = a + b * ls.f + ls.h * c;
  ls.ks.b = -ls.h;
  ls.ks.c = ls.f;
  ls.ks.d = ls.l;
  ls.observer_poles = eig(a + ls.h * c);
  ls.feedback_poles = eig(a + b * ls.f);

  ls.ks_slicot = slicot::sb10id(gs, factor);
  finish(ls, "continuous");
  return ls;
}

LoopShaping design_discrete(const StateSpace& gs, double factor) {
  LoopShaping ls = riccati_stage(gs, factor, true);
  const MatrixXd& a = gs.a;
  const MatrixXd& b = gs.b;
  const MatrixXd& c = gs.c;
  const Index n = gs.order();
  const Index p = gs.outputs();
  const double g2 = ls.gamma * ls.gamma;
  const MatrixXd eye = MatrixXd::Identity(n, n);

  // Walker's closed form (reference note §3).
  const MatrixXd w = (g2 - 1.0) * eye - ls.z * ls.x;
  const MatrixXd bxwi = (w.transpose().partialPivLu().solve((b.transpose() * ls.x).transpose())).transpose();  // B'X W⁻¹
  const MatrixXd hkf = -a * ls.z * c.transpose() * (MatrixXd::Identity(p, p) + c * ls.z * c.transpose()).inverse();
  const MatrixXd mm = eye + g2 * b * bxwi;
  const Eigen::PartialPivLU<MatrixXd> mlu(mm);
  ls.ks_closed_form.ts = gs.ts;
  ls.ks_closed_form.a = mlu.solve(a + hkf * c);
  ls.ks_closed_form.b = mlu.solve(hkf);
  ls.ks_closed_form.c = g2 * bxwi * ls.ks_closed_form.a;
  ls.ks_closed_form.d = g2 * bxwi * ls.ks_closed_form.b;

  // Observer form: x̂⁺ = A x̂ + B u + Hkf (C x̂ − y), u = F x̂ + L (C x̂ − y).
  const MatrixXd f0 = -g2 * (mm.transpose().partialPivLu().solve(bxwi.transpose())).transpose();  // −γ² B'XW⁻¹M⁻¹
  ls.h = hkf;
  ls.f = f0 * a;
  ls.l = f0 * hkf;
  ls.ks.ts = gs.ts;
  ls.ks.a = a + b * (ls.f + ls.l * c) + hkf * c;
  ls.ks.b = -(b * ls.l + hkf);
  ls.ks.c = ls.f + ls.l * c;
  ls.ks.d = -ls.l;
  ls.observer_poles = eig(a + hkf * c);
  ls.feedback_poles = eig(a + b * ls.f);

  ls.ks_slicot = slicot::sb10zd(gs, factor);
  finish(ls, "discrete");
  return ls;
}

// ---- flight data ---------------------------------------------------------------------------

StateSpace runtime_as_lti(const hinf::Design& d) {
  const Index n = d.order;
  constexpr int kN = hinf::kMaxOrder;
  auto mat = [](const auto& arr, Index rows, Index cols, Index stride) {
    MatrixXd m(rows, cols);
    for (Index i = 0; i < rows; ++i) {
      for (Index j = 0; j < cols; ++j) {
        m(i, j) = arr[static_cast<std::size_t>(i * stride + j)];
      }
    }
    return m;
  };
  const MatrixXd a = mat(d.obs_a, n, n, kN), b = mat(d.obs_b, n, 3, 3), c = mat(d.obs_c, 3, n, kN),
                 h = mat(d.obs_h, n, 3, 3), f = mat(d.fb_f, 3, n, kN), l = mat(d.fb_l, 3, 3, 3),
                 w2 = mat(d.w2, 3, 3, 3), wc = mat(d.w1_c, 3, 3, 3), wd = mat(d.w1_d, 3, 3, 3),
                 ha = mat(d.hanus_a, 3, 3, 3), hb = mat(d.hanus_b, 3, 3, 3);
  const MatrixXd g1 = f + l * c;   // u_s = g1 x̂ + g2 δω
  const MatrixXd g2 = -l * w2;
  StateSpace k;
  k.ts = d.sample_time_s;
  k.a = MatrixXd::Zero(n + 3, n + 3);
  k.a.topLeftCorner(n, n) = a + b * g1 + h * c;
  k.a.bottomLeftCorner(3, n) = hb * wd * g1;
  k.a.bottomRightCorner(3, 3) = ha + hb * wc;
  k.b = MatrixXd(n + 3, 3);
  k.b.topRows(n) = b * g2 - h * w2;
  k.b.bottomRows(3) = hb * wd * g2;
  k.c = MatrixXd(3, n + 3);
  k.c.leftCols(n) = wd * g1;
  k.c.rightCols(3) = wc;
  k.d = wd * g2;
  return k;
}

namespace {

template <std::size_t K>
void put(std::array<double, K>& dst, const MatrixXd& m, Index stride) {
  for (Index i = 0; i < m.rows(); ++i) {
    for (Index j = 0; j < m.cols(); ++j) {
      dst[static_cast<std::size_t>(i * stride + j)] = m(i, j);
    }
  }
}

// Step 3: Gs = W2 G W1 with state (e, x_w): e' = A e + B(aW x_w + W u_s), x_w' = u_s, y = W2 C e.
StateSpace shaped_plant(const StateSpace& plant, const Weights& w) {
  StateSpace gs;
  gs.a = MatrixXd::Zero(6, 6);
  gs.a.topLeftCorner(3, 3) = plant.a;
  gs.a.topRightCorner(3, 3) = plant.b * w.a * w.w_static;
  gs.b = MatrixXd(6, 3);
  gs.b.topRows(3) = plant.b * w.w_static;
  gs.b.bottomRows(3) = Matrix3d::Identity();
  gs.c = MatrixXd::Zero(3, 6);
  gs.c.leftCols(3) = w.w2 * plant.c;
  gs.d = MatrixXd::Zero(3, 3);
  return gs;
}

// Step 5, weight by Tustin: the plant block of the balanced Gs by ZOH (held torque), the
// weight block x_w' = u_s, τ = aW x_w + W u_s by Tustin, s = (2/T)(z − 1)/(z + 1):
// x_w⁺ = x_w + T u_s, τ = aW x_w + W(1 + aT/2) u_s (balanced: x_w scaled by D_w).
StateSpace zoh_plant_tustin_weight(const StateSpace& plant, const StateSpace& gs,
                                   const Eigen::VectorXd& dscale, const Weights& w, double t) {
  const Eigen::Vector3d dw = dscale.tail(3);
  StateSpace p;  // balanced plant block with torque input
  p.a = gs.a.topLeftCorner(3, 3);
  p.b = dscale.head(3).cwiseInverse().asDiagonal() * plant.b;
  p.c = gs.c.leftCols(3);
  p.d = Matrix3d::Zero();
  const StateSpace pd = c2d_zoh(p, t);
  const Matrix3d wc = w.a * w.w_static * dw.asDiagonal();             // τ from balanced x_w
  const Matrix3d wd = w.w_static * (1.0 + 0.5 * w.a * t);             // τ from u_s
  const Matrix3d bw = t * dw.cwiseInverse().asDiagonal() * Matrix3d::Identity();
  StateSpace g;
  g.ts = t;
  g.a = MatrixXd::Identity(6, 6);
  g.a.topLeftCorner(3, 3) = pd.a;
  g.a.topRightCorner(3, 3) = pd.b * wc;
  g.b = MatrixXd(6, 3);
  g.b.topRows(3) = pd.b * wd;
  g.b.bottomRows(3) = bw;
  g.c = MatrixXd::Zero(3, 6);
  g.c.leftCols(3) = pd.c;
  g.d = MatrixXd::Zero(3, 3);
  return g;
}

// Step 5: the discrete shaped plant without the computation delay.
StateSpace discrete_shaped_plant(const DesignSpec& s, const StateSpace& plant,
                                 const StateSpace& gs_balanced, const Eigen::VectorXd& dscale,
                                 const Weights& w) {
  return s.weight_discretisation == WeightDiscretisation::kTustin
             ? zoh_plant_tustin_weight(plant, gs_balanced, dscale, w, s.sample_time_s)
             : c2d_zoh(gs_balanced, s.sample_time_s);
}

// Step 6, first half: the discrete W1 that the runtime applies as a held torque,
// τ = W1c x_w + W1d u_s with W1c = Γu⁻¹ Φ_ew, W1d = Γu⁻¹ Γ_e: it moves the plant exactly as
// the discrete shaped plant's weight does (for a Tustin weight, W1c = aW and W1d = W(1 + aT/2)).
struct DiscreteWeight {
  Matrix3d w1c, w1d;
  Matrix3d phi_w, gam_w;  ///< x_w⁺ = Φ_w x_w + Γ_w u_s (physical x_w)
};
DiscreteWeight held_torque_weight(const StateSpace& plant, const Eigen::VectorXd& dscale,
                                  const StateSpace& gsd6_bal, double t) {
  const Matrix3d gamma_u = dscale.head(3).asDiagonal() * sampled_plant(plant, dscale, t, false).b;
  const MatrixXd phi = dscale.asDiagonal() * gsd6_bal.a * dscale.cwiseInverse().asDiagonal();
  const MatrixXd gam = dscale.asDiagonal() * gsd6_bal.b;
  const Eigen::PartialPivLU<Matrix3d> glu(gamma_u);
  DiscreteWeight w;
  w.w1c = glu.solve(Matrix3d(phi.block(0, 3, 3, 3)));
  w.w1d = glu.solve(Matrix3d(gam.topRows(3)));
  w.phi_w = phi.block(3, 3, 3, 3);   // identity: W1 integrator
  w.gam_w = gam.block(3, 0, 3, 3);   // T·1
  return w;
}

// Step 6: the flight data: discrete observer form, W1 as held torque, its Hanus form
// (x_w⁺ = (Φ_w − Γ_w W1d⁻¹ W1c) x_w + Γ_w W1d⁻¹ τ_sat) and the bumpless initialisation maps.
hinf::Design make_runtime(const DesignSpec& s, const DiscreteWeight& w, const Eigen::VectorXd& dscale,
                          const LoopShaping& disc) {
  const Matrix3d w1d_inv = w.w1d.inverse();
  const Index n = disc.gs.order();
  MatrixXd px = MatrixXd::Zero(n, 3);   // observer state of the weight from a physical x_w
  for (int j = 0; j < 3; ++j) {
    px(3 + j, j) = 1.0 / dscale(3 + j);
  }
  const Matrix3d qm = w.w1c + w.w1d * (disc.f + disc.l * disc.gs.c) * px;
  const Eigen::JacobiSVD<Matrix3d> qsv(qm);
  if (!(qsv.singularValues()(2) > 1e-12 * qsv.singularValues()(0))) {
    throw SynthError("bumpless initialisation map is singular (controller has no integral action?)");
  }
  hinf::Design d{};
  d.order = static_cast<int>(n);
  d.sample_time_s = s.sample_time_s;
  d.one_sample_delay = s.computation_delay;
  constexpr Index kN = hinf::kMaxOrder;
  put(d.obs_a, disc.gs.a, kN);
  put(d.obs_b, disc.gs.b, 3);
  put(d.obs_c, disc.gs.c, kN);
  put(d.obs_h, disc.h, 3);
  put(d.fb_f, disc.f, kN);
  put(d.fb_l, disc.l, 3);
  put(d.w2, s.w2, 3);
  put(d.w1_c, w.w1c, 3);
  put(d.w1_d, w.w1d, 3);
  put(d.w1_d_inv, w1d_inv, 3);
  put(d.hanus_a, w.phi_w - w.gam_w * w1d_inv * w.w1c, 3);
  put(d.hanus_b, w.gam_w * w1d_inv, 3);
  put(d.init_w1_from_torque, qm.inverse(), 3);
  put(d.init_obs_from_w1, px, 3);
  return d;
}

StateSpace static_gain(const MatrixXd& k, double ts) {
  StateSpace g;
  g.a = MatrixXd::Zero(0, 0);
  g.b = MatrixXd::Zero(0, k.cols());
  g.c = MatrixXd::Zero(k.rows(), 0);
  g.d = k;
  g.ts = ts;
  return g;
}

// Step 7: W2·G_d·K_flight (held torque) must equal Gs_d·Ks_d·W2 as transfer functions; returns
// the largest relative difference on a grid up to Nyquist.
double flight_loop_difference(const SynthResult& r) {
  const DesignSpec& spec = r.spec;
  const StateSpace pd = sampled_plant(r.plant, r.balance, spec.sample_time_s, spec.computation_delay);
  const StateSpace w2d = static_gain(spec.w2, spec.sample_time_s);
  const StateSpace l_true = series(series(r.k_disc, pd), w2d);
  const StateSpace l_design = series(series(w2d, r.disc.ks), r.disc.gs);
  double worst = 0.0;
  for (const double wv : log_grid(1e-3 * spec.integral_corner_radps, 0.999 * M_PI / spec.sample_time_s, 200)) {
    const Eigen::MatrixXcd a1 = freq(l_true, wv);
    worst = std::max(worst, (a1 - freq(l_design, wv)).norm() / a1.norm());
  }
  return worst;
}

}  // namespace

StateSpace sampled_plant(const StateSpace& plant, const Eigen::VectorXd& balance, double t,
                         bool computation_delay) {
  const Eigen::Vector3d de = balance.head(3);
  StateSpace pb = plant;
  pb.a = de.cwiseInverse().asDiagonal() * plant.a * de.asDiagonal();
  pb.b = de.cwiseInverse().asDiagonal() * plant.b;
  pb.c = plant.c * de.asDiagonal();
  const StateSpace pd = c2d_zoh(pb, t);
  return computation_delay ? append_input_delay(pd) : pd;
}

SynthResult synthesize(const DesignSpec& spec) {
  validate(spec);
  SynthResult r;
  r.spec = spec;
  r.plant = plant_momentum_form(spec.inertia_kgm2, spec.omega0_radps);          // step 1
  r.weights = make_weights(spec, r.plant);                                       // step 2
  StateSpace gs = shaped_plant(r.plant, r.weights);                              // step 3
  r.balance = slicot::balance(gs.a, gs.b, gs.c);
  // Steps 4 and 5, the continuous and the discrete design, are independent: one per core.
  const StateSpace gsd6 = discrete_shaped_plant(spec, r.plant, gs, r.balance, r.weights);
  parallel_for(2, [&](const std::size_t i) {
    if (i == 0) {
      r.cont = design_continuous(gs, spec.gamma_factor);                         // step 4
    } else {
      r.disc = design_discrete(spec.computation_delay ? append_input_delay(gsd6) : gsd6,
                               spec.gamma_factor);                               // step 5
    }
  });
  // Physical continuous controller δω → τ: W1 · Ks · W2.
  r.k_cont = series(series(static_gain(spec.w2, 0.0), r.cont.ks), r.weights.w1);
  r.runtime = make_runtime(spec, held_torque_weight(r.plant, r.balance, gsd6, spec.sample_time_s),
                           r.balance, r.disc);                                   // step 6
  r.k_disc = runtime_as_lti(r.runtime);
  r.flight_loop_difference = flight_loop_difference(r);                          // step 7
  if (!(r.flight_loop_difference < 1e-8)) {
    throw SynthError("internal check failed: the flight controller data on the sampled plant does "
                     "not reproduce the discrete design loop (relative loop-gain difference " +
                     fmt(r.flight_loop_difference) + ")");
  }
  return r;
}

}  // namespace spinhold::synth
