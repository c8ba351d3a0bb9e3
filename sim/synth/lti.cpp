#include "sim/synth/lti.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <unsupported/Eigen/MatrixFunctions>

#include "sim/synth/slicot.hpp"

namespace spinhold::synth {
namespace {

using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using cd = std::complex<double>;

double sigma_max_of(const MatrixXcd& m) {
  if (m.size() == 0) {
    return 0.0;
  }
  return Eigen::JacobiSVD<MatrixXcd>(m).singularValues()(0);
}

// Continuous-time Bruinsma–Steinbuch on (A, B, C, D); A must be stable.
NormResult bs_continuous(const StateSpace& g, double tol) {
  const Index n = g.order();
  const Index m = g.inputs();
  const Index p = g.outputs();
  NormResult r;
  FrequencyResponse response(g);
  auto sig = [&](double w) { return sigma_max_of(response(w)); };

  // Initial lower bound: ω = ∞ (D), ω = 0 and the pole with the largest |Im/Re|/|λ|.
  double gl = sigma_max_of(g.d.cast<cd>());
  r.peak_radps = std::numeric_limits<double>::infinity();
  const double s0 = sig(0.0);
  if (s0 > gl) {
    gl = s0;
    r.peak_radps = 0.0;
  }
  const Eigen::VectorXcd lam = Eigen::EigenSolver<MatrixXd>(g.a, false).eigenvalues();
  double best = -1.0;
  double wp = 0.0;
  for (Index i = 0; i < lam.size(); ++i) {
    const double mag = std::abs(lam(i));
    const double ratio = (std::abs(lam(i).real()) > 0.0) ? std::abs(lam(i).imag() / lam(i).real()) / std::max(mag, 1e-300)
                                                         : std::numeric_limits<double>::infinity();
    if (ratio > best) {
      best = ratio;
      wp = lam(i).imag() != 0.0 ? std::abs(lam(i).imag()) : mag;
    }
  }
  if (lam.size() > 0) {
    const double sp = sig(wp);
    if (sp > gl) {
      gl = sp;
      r.peak_radps = wp;
    }
  }

  // A coarse logarithmic sweep over the span of the pole magnitudes seeds the lower bound
  // near the global peak, so the Hamiltonian iteration starts in the right region even when
  // several local peaks are close in height.
  double lo = std::numeric_limits<double>::infinity();
  double hi = 0.0;
  for (Index i = 0; i < lam.size(); ++i) {
    const double mag = std::abs(lam(i));
    if (mag > 0.0) {
      lo = std::min(lo, mag);
      hi = std::max(hi, mag);
    }
  }
  if (hi > 0.0) {
    for (const double w : log_grid(lo * 1e-2, hi * 1e2, 400)) {
      const double sw = sig(w);
      if (sw > gl) {
        gl = sw;
        r.peak_radps = w;
      }
    }
  }

  const MatrixXd dd = g.d.transpose() * g.d;
  for (int it = 0; it < 60; ++it) {
    r.iterations = it + 1;
    const double gam = (1.0 + 2.0 * tol) * gl;
    const MatrixXd rinv = (gam * gam * MatrixXd::Identity(m, m) - dd).inverse();
    const MatrixXd a1 = g.a + g.b * rinv * g.d.transpose() * g.c;
    MatrixXd h(2 * n, 2 * n);
    h.topLeftCorner(n, n) = a1;
    h.topRightCorner(n, n) = g.b * rinv * g.b.transpose();
    h.bottomLeftCorner(n, n) =
        -g.c.transpose() * (MatrixXd::Identity(p, p) + g.d * rinv * g.d.transpose()) * g.c;
    h.bottomRightCorner(n, n) = -a1.transpose();
    const Eigen::VectorXcd ev = Eigen::EigenSolver<MatrixXd>(h, false).eigenvalues();
    const double hn = h.norm();
    std::vector<double> ws;
    for (Index i = 0; i < ev.size(); ++i) {
      // Liberal test: a false candidate only costs one extra evaluation of σ.
      if (std::abs(ev(i).real()) <= 1e-7 * (hn + std::abs(ev(i))) && ev(i).imag() >= 0.0) {
        ws.push_back(ev(i).imag());
      }
    }
    if (ws.empty()) {
      break;
    }
    // ω = 0 bounds the first interval: a low-frequency plateau at the current bound would
    // otherwise hide behind a missed eigenvalue at 0 (seen on a real design).
    ws.push_back(0.0);
    std::sort(ws.begin(), ws.end());
    std::vector<double> probe;
    if (ws.size() == 1) {
      probe.push_back(ws[0]);
    }
    for (std::size_t i = 0; i + 1 < ws.size(); ++i) {
      probe.push_back(0.5 * (ws[i] + ws[i + 1]));
    }
    double new_gl = gl;
    for (const double w : probe) {
      const double s = sig(w);
      if (s > new_gl) {
        new_gl = s;
        r.peak_radps = w;
      }
    }
    if (!(new_gl > gam)) {
      gl = std::max(gl, new_gl);
      break;
    }
    gl = new_gl;
  }
  r.norm = gl;
  return r;
}

}  // namespace

FrequencyResponse::FrequencyResponse(const StateSpace& g)
    : h_(g.a), b_(g.b), c_(g.c), d_(g.d), ts_(g.ts) {
  if (g.order() == 0) {
    return;
  }
  // Discrete: zI − A = (z − 1)I − (A − I). A sampled system's A is I + O(T); reducing A − I
  // (exact: Sterbenz) keeps the rounding of the similarity relative to ‖A − I‖ rather than to
  // 1, which at ωT ~ 1e-7 next to poles at z = 1 is the difference between 1e-11 and 1e-5.
  if (discrete()) {
    h_.diagonal().array() -= 1.0;
  }
  // The reduction happens on a first evaluation; |f| beyond ‖A‖₁ is no eigenvalue, so fI − A
  // is regular there and the call cannot stop before reducing.
  MatrixXcd unused;
  const double f = 2.0 * (h_.cwiseAbs().colwise().sum().maxCoeff() + 1.0);
  if (!slicot::tb05ad(false, cd(f, 0.0), h_, b_, c_, unused)) {
    throw std::logic_error("FrequencyResponse: TB05AD found fI - A singular beyond the spectrum");
  }
}

Eigen::MatrixXcd FrequencyResponse::operator()(double w) {
  if (h_.rows() == 0) {
    return d_.cast<cd>();
  }
  // z − 1 = e^{jωT} − 1 without cancellation: −2 sin²(ωT/2) + j sin ωT.
  const double half = 0.5 * w * ts_;
  const cd s = discrete() ? cd(-2.0 * std::sin(half) * std::sin(half), std::sin(w * ts_)) : cd(0.0, w);
  MatrixXcd g;
  if (!slicot::tb05ad(true, s, h_, b_, c_, g)) {
    return MatrixXcd::Constant(d_.rows(), d_.cols(), cd(std::numeric_limits<double>::quiet_NaN(), 0.0));
  }
  g += d_.cast<cd>();
  return g;
}

Eigen::MatrixXcd freq(const StateSpace& g, double w) {
  const Index n = g.order();
  const cd s = g.discrete() ? std::exp(cd(0.0, w * g.ts)) : cd(0.0, w);
  if (n == 0) {
    return g.d.cast<cd>();
  }
  const MatrixXcd lhs = s * MatrixXcd::Identity(n, n) - g.a.cast<cd>();
  return g.c.cast<cd>() * lhs.partialPivLu().solve(g.b.cast<cd>()) + g.d.cast<cd>();
}

double sigma_max(const StateSpace& g, double w) { return sigma_max_of(freq(g, w)); }

Eigen::VectorXd singular_values(const StateSpace& g, double w) {
  return Eigen::JacobiSVD<MatrixXcd>(freq(g, w)).singularValues();
}

StateSpace series(const StateSpace& g1, const StateSpace& g2) {
  if (g1.outputs() != g2.inputs() || g1.ts != g2.ts) {
    throw std::logic_error("series: size or sample-time mismatch");
  }
  const Index n1 = g1.order();
  const Index n2 = g2.order();
  StateSpace s;
  s.ts = g1.ts;
  s.a = MatrixXd::Zero(n1 + n2, n1 + n2);
  s.a.topLeftCorner(n1, n1) = g1.a;
  s.a.bottomLeftCorner(n2, n1) = g2.b * g1.c;
  s.a.bottomRightCorner(n2, n2) = g2.a;
  s.b = MatrixXd(n1 + n2, g1.inputs());
  s.b.topRows(n1) = g1.b;
  s.b.bottomRows(n2) = g2.b * g1.d;
  s.c = MatrixXd(g2.outputs(), n1 + n2);
  s.c.leftCols(n1) = g2.d * g1.c;
  s.c.rightCols(n2) = g2.c;
  s.d = g2.d * g1.d;
  return s;
}

StateSpace c2d_zoh(const StateSpace& g, double t) {
  const Index n = g.order();
  const Index m = g.inputs();
  MatrixXd big = MatrixXd::Zero(n + m, n + m);
  big.topLeftCorner(n, n) = g.a * t;
  big.topRightCorner(n, m) = g.b * t;
  const MatrixXd e = big.exp();
  StateSpace d;
  d.a = e.topLeftCorner(n, n);
  d.b = e.topRightCorner(n, m);
  d.c = g.c;
  d.d = g.d;
  d.ts = t;
  return d;
}

StateSpace append_input_delay(const StateSpace& g) {
  const Index n = g.order();
  const Index m = g.inputs();
  StateSpace s;
  s.ts = g.ts;
  s.a = MatrixXd::Zero(n + m, n + m);
  s.a.topLeftCorner(n, n) = g.a;
  s.a.topRightCorner(n, m) = g.b;
  s.b = MatrixXd::Zero(n + m, m);
  s.b.bottomRows(m).setIdentity();
  s.c = MatrixXd::Zero(g.outputs(), n + m);
  s.c.leftCols(n) = g.c;
  s.d = g.d;
  return s;
}

StateSpace ncf_closed_loop(const StateSpace& g, const StateSpace& k) {
  // y = C x + v_y, u = Ck xk + Dk y, x' = A x + B (u + v_u), xk' = Ak xk + Bk y.
  const Index n = g.order();
  const Index nk = k.order();
  const Index p = g.outputs();
  const Index m = g.inputs();
  StateSpace s;
  s.ts = g.ts;
  s.a = closed_loop_a(g, k);
  s.b = MatrixXd::Zero(n + nk, p + m);
  s.b.topLeftCorner(n, p) = g.b * k.d;
  s.b.topRightCorner(n, m) = g.b;
  s.b.bottomLeftCorner(nk, p) = k.b;
  s.c = MatrixXd::Zero(p + m, n + nk);
  s.c.topLeftCorner(p, n) = g.c;
  s.c.bottomLeftCorner(m, n) = k.d * g.c;
  s.c.bottomRightCorner(m, nk) = k.c;
  s.d = MatrixXd::Zero(p + m, p + m);
  s.d.topLeftCorner(p, p).setIdentity();
  s.d.bottomLeftCorner(m, p) = k.d;
  return s;
}

Eigen::MatrixXd closed_loop_a(const StateSpace& g, const StateSpace& k) {
  const Index n = g.order();
  const Index nk = k.order();
  MatrixXd a(n + nk, n + nk);
  a.topLeftCorner(n, n) = g.a + g.b * k.d * g.c;
  a.topRightCorner(n, nk) = g.b * k.c;
  a.bottomLeftCorner(nk, n) = k.b * g.c;
  a.bottomRightCorner(nk, nk) = k.a;
  return a;
}

Eigen::VectorXcd poles(const StateSpace& g) {
  if (g.order() == 0) {
    return Eigen::VectorXcd(0);
  }
  return Eigen::EigenSolver<MatrixXd>(g.a, false).eigenvalues();
}

double stability_abscissa(const StateSpace& g) {
  const Eigen::VectorXcd p = poles(g);
  double v = -std::numeric_limits<double>::infinity();
  for (Index i = 0; i < p.size(); ++i) {
    v = std::max(v, g.discrete() ? std::abs(p(i)) : p(i).real());
  }
  return v;
}

NormResult hinf_norm(const StateSpace& g, double tol) {
  if (!g.discrete()) {
    return bs_continuous(g, tol);
  }
  const Index n = g.order();
  const MatrixXd ipa = MatrixXd::Identity(n, n) + g.a;
  const Eigen::PartialPivLU<MatrixXd> lu(ipa);
  StateSpace c;
  c.a = lu.solve(g.a - MatrixXd::Identity(n, n));
  c.b = std::sqrt(2.0) * lu.solve(g.b);
  c.c = std::sqrt(2.0) * (ipa.transpose().partialPivLu().solve(g.c.transpose())).transpose();
  c.d = g.d - g.c * lu.solve(g.b);
  NormResult r = bs_continuous(c, tol);
  r.peak_radps = std::isinf(r.peak_radps) ? M_PI / g.ts : 2.0 * std::atan(r.peak_radps) / g.ts;
  return r;
}

std::vector<double> log_grid(double w0, double w1, int n) {
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    w[static_cast<std::size_t>(i)] =
        w0 * std::pow(w1 / w0, n > 1 ? static_cast<double>(i) / (n - 1) : 0.0);
  }
  return w;
}

double pole_set_distance(const Eigen::VectorXcd& p, const Eigen::VectorXcd& q) {
  if (p.size() != q.size()) {
    return std::numeric_limits<double>::infinity();
  }
  double scale = 0.0;
  for (Index i = 0; i < p.size(); ++i) {
    scale = std::max(scale, std::abs(p(i)));
  }
  std::vector<bool> used(static_cast<std::size_t>(q.size()), false);
  double worst = 0.0;
  for (Index i = 0; i < p.size(); ++i) {
    Index best = -1;
    double bd = std::numeric_limits<double>::infinity();
    for (Index j = 0; j < q.size(); ++j) {
      if (!used[static_cast<std::size_t>(j)] && std::abs(p(i) - q(j)) < bd) {
        bd = std::abs(p(i) - q(j));
        best = j;
      }
    }
    used[static_cast<std::size_t>(best)] = true;
    worst = std::max(worst, bd / std::max(std::abs(p(i)), 1e-9 * scale));
  }
  return worst;
}

}  // namespace spinhold::synth
