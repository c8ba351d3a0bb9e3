#include "sim/synth/slicot.hpp"

#include <algorithm>
#include <limits>
#include <cstddef>
#include <sstream>
#include <vector>

// SLICOT Fortran entry points (gfortran ABI: hidden CHARACTER lengths are size_t, appended
// in argument order; LOGICAL is a 4-byte int).
extern "C" {
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo,
             const char* jobl, const char* sort, const int* n, const int* m, const int* p,
             const double* a, const int* lda, const double* b, const int* ldb, const double* q,
             const int* ldq, const double* r, const int* ldr, const double* l, const int* ldl,
             double* rcond, double* x, const int* ldx, double* alfar, double* alfai,
             double* beta, double* s, const int* lds, double* t, const int* ldt, double* u,
             const int* ldu, const double* tol, int* iwork, double* dwork, const int* ldwork,
             int* bwork, int* info, std::size_t, std::size_t, std::size_t, std::size_t,
             std::size_t, std::size_t);
void tb01id_(const char* job, const int* n, const int* m, const int* p, double* maxred,
             double* a, const int* lda, double* b, const int* ldb, double* c, const int* ldc,
             double* scale, int* info, std::size_t);
void sb10id_(const int* n, const int* m, const int* np, const double* a, const int* lda,
             const double* b, const int* ldb, const double* c, const int* ldc, const double* d,
             const int* ldd, const double* factor, int* nk, double* ak, const int* ldak,
             double* bk, const int* ldbk, double* ck, const int* ldck, double* dk,
             const int* lddk, double* rcond, int* iwork, double* dwork, const int* ldwork,
             int* bwork, int* info);
void sb10zd_(const int* n, const int* m, const int* np, const double* a, const int* lda,
             const double* b, const int* ldb, const double* c, const int* ldc, const double* d,
             const int* ldd, const double* factor, double* ak, const int* ldak, double* bk,
             const int* ldbk, double* ck, const int* ldck, double* dk, const int* lddk,
             double* rcond, const double* tol, int* iwork, double* dwork, const int* ldwork,
             int* bwork, int* info);
void ab13dd_(const char* dico, const char* jobe, const char* equil, const char* jobd,
             const int* n, const int* m, const int* p, double* fpeak, const double* a,
             const int* lda, const double* e, const int* lde, const double* b, const int* ldb,
             const double* c, const int* ldc, const double* d, const int* ldd, double* gpeak,
             const double* tol, int* iwork, double* dwork, const int* ldwork,
             std::complex<double>* cwork, const int* lcwork, int* info, std::size_t,
             std::size_t, std::size_t, std::size_t);
void tb05ad_(const char* baleig, const char* inita, const int* n, const int* m, const int* p,
             const std::complex<double>* freq, double* a, const int* lda, double* b,
             const int* ldb, double* c, const int* ldc, double* rcond, std::complex<double>* g,
             const int* ldg, double* evre, double* evim, std::complex<double>* hinvb,
             const int* ldhinv, int* iwork, double* dwork, const int* ldwork,
             std::complex<double>* zwork, const int* lzwork, int* info, std::size_t,
             std::size_t);
}

namespace spinhold::synth::slicot {
namespace {

using Eigen::MatrixXd;

int as_int(Eigen::Index v) { return static_cast<int>(v); }
int ld(Eigen::Index v) { return std::max(1, as_int(v)); }

[[noreturn]] void fail(const char* routine, const char* what, int info, const char* meaning) {
  std::ostringstream os;
  os << what << ": SLICOT " << routine << " failed (INFO=" << info << "): " << meaning;
  throw SynthError(os.str());
}

const char* sb02od_meaning(int info) {
  switch (info) {
    case 1: return "the extended matrix pencil is singular (possibly due to rounding errors)";
    case 2: return "the QZ (or QR) algorithm failed";
    case 3: return "reordering of the generalised eigenvalues failed";
    case 4: return "after reordering, roundoff changed complex eigenvalues so that the stable set "
                   "is no longer separated (eigenvalues on or near the stability boundary: "
                   "the plant is not stabilisable/detectable or badly scaled)";
    case 5: return "the computed stable subspace does not have dimension N (a mode on the "
                   "stability boundary: not stabilisable or not detectable)";
    case 6: return "a singular matrix was met computing X (no stabilising solution: the plant "
                   "is not stabilisable or not detectable)";
    default: return "illegal argument";
  }
}

RiccatiSolution solve(char dico, const MatrixXd& a, const MatrixXd& b, const MatrixXd& q,
                      const char* what) {
  const int n = as_int(a.rows());
  const int m = as_int(b.cols());
  const int p = 0;
  MatrixXd r = MatrixXd::Identity(m, m);  // SB02OD writes into Q and R (restored on exit)
  const double l_dummy = 0.0;
  const int one = 1;
  const int lda = ld(n);
  const int ldr = ld(m);
  const int lds = std::max(1, 2 * n + m);
  const int ldu = std::max(1, 2 * n);
  MatrixXd x = MatrixXd::Zero(n, n);
  std::vector<double> alfar(static_cast<std::size_t>(2 * n)), alfai(alfar.size()), beta(alfar.size());
  std::vector<double> s(static_cast<std::size_t>(lds * (2 * n + m)));
  std::vector<double> t(static_cast<std::size_t>(lds * 2 * n));
  std::vector<double> u(static_cast<std::size_t>(ldu * 2 * n));
  std::vector<int> iwork(static_cast<std::size_t>(std::max({1, m, 2 * n})));
  const int ldwork = std::max({7 * (2 * n + 1) + 16, 16 * n, 2 * n + m, 3 * m}) * 4 + 64;
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<int> bwork(static_cast<std::size_t>(std::max(1, 2 * n)));
  MatrixXd qs = 0.5 * (q + q.transpose());
  double rcond = 0.0;
  const double tol = 0.0;
  int info = 0;
  sb02od_(&dico, "B", "N", "U", "Z", "S", &n, &m, &p, a.data(), &lda, b.data(), &lda, qs.data(),
          &lda, r.data(), &ldr, &l_dummy, &one, &rcond, x.data(), &lda, alfar.data(),
          alfai.data(), beta.data(), s.data(), &lds, t.data(), &lds, u.data(), &ldu, &tol,
          iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);
  if (info != 0) {
    fail("SB02OD", what, info, sb02od_meaning(info));
  }
  RiccatiSolution sol;
  sol.x = 0.5 * (x + x.transpose());
  sol.rcond = rcond;
  sol.closed_loop_poles.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    sol.closed_loop_poles(i) = std::complex<double>(alfar[k], alfai[k]) / beta[k];
  }
  return sol;
}

}  // namespace

RiccatiSolution care(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const char* what) {
  return solve('C', a, b, q, what);
}

RiccatiSolution dare(const MatrixXd& a, const MatrixXd& b, const MatrixXd& q, const char* what) {
  return solve('D', a, b, q, what);
}

Eigen::VectorXd balance(MatrixXd& a, MatrixXd& b, MatrixXd& c) {
  const int n = as_int(a.rows());
  const int m = as_int(b.cols());
  const int p = as_int(c.rows());
  const int lda = ld(n);
  const int ldc = ld(p);
  double maxred = 0.0;
  Eigen::VectorXd scale(n);
  int info = 0;
  tb01id_("A", &n, &m, &p, &maxred, a.data(), &lda, b.data(), &lda, c.data(), &ldc,
          scale.data(), &info, 1);
  if (info != 0) {
    fail("TB01ID", "balancing the shaped plant", info, "illegal argument");
  }
  return scale;
}

StateSpace sb10id(const StateSpace& g_in, double factor) {
  const StateSpace g = g_in;  // private copy: SLICOT gets writable arrays
  const int n = as_int(g.order());
  const int m = as_int(g.inputs());
  const int np = as_int(g.outputs());
  const int lda = ld(n);
  const int ldc = ld(np);
  const int ldm = ld(m);
  MatrixXd ak(lda, std::max(1, n)), bk(lda, std::max(1, np)), ck(ldm, std::max(1, n)),
      dk(ldm, std::max(1, np));
  double rcond[2] = {0.0, 0.0};
  int nk = 0;
  std::vector<int> iwork(static_cast<std::size_t>(std::max({2 * n, n * n, m, np, 1})));
  const int ldwork = 2 * (10 * n * n + m * m + np * np + 2 * m * n + 2 * n * np + 4 * n + 5 +
                          std::max(1, 4 * n * n + 8 * n));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<int> bwork(static_cast<std::size_t>(std::max(1, 2 * n)));
  int info = 0;
  sb10id_(&n, &m, &np, g.a.data(), &lda, g.b.data(), &lda, g.c.data(), &ldc, g.d.data(), &ldc,
          &factor, &nk, ak.data(), &lda, bk.data(), &lda, ck.data(), &ldm, dk.data(), &ldm,
          rcond, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info);
  if (info != 0) {
    fail("SB10ID", "continuous loop-shaping controller", info,
         info == 1 ? "the X-Riccati equation was not solved"
         : info == 2 ? "the Z-Riccati equation was not solved"
         : info == 3 ? "eigenvalue/singular value iteration did not converge"
         : info == 6 ? "the closed loop is unstable"
                     : "singular matrix or illegal argument");
  }
  StateSpace k;
  k.a = ak.topLeftCorner(nk, nk);
  k.b = bk.topLeftCorner(nk, np);
  k.c = ck.topLeftCorner(m, nk);
  k.d = dk.topLeftCorner(m, np);
  return k;
}

StateSpace sb10zd(const StateSpace& g_in, double factor) {
  const StateSpace g = g_in;
  const int n = as_int(g.order());
  const int m = as_int(g.inputs());
  const int np = as_int(g.outputs());
  const int lda = ld(n);
  const int ldc = ld(np);
  const int ldm = ld(m);
  MatrixXd ak(lda, std::max(1, n)), bk(lda, std::max(1, np)), ck(ldm, std::max(1, n)),
      dk(ldm, std::max(1, np));
  double rcond[6] = {};
  const double tol = 0.0;
  std::vector<int> iwork(static_cast<std::size_t>(2 * std::max(n, m + np)));
  const int ldwork = 2 * (16 * n * n + 5 * m * m + 7 * np * np + 6 * m * n + 7 * m * np +
                          7 * n * np + 6 * n + 2 * (m + np) +
                          std::max({14 * n + 23, 16 * n, 2 * m - 1, 2 * np - 1}));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<int> bwork(static_cast<std::size_t>(std::max(1, 2 * n)));
  int info = 0;
  sb10zd_(&n, &m, &np, g.a.data(), &lda, g.b.data(), &lda, g.c.data(), &ldc, g.d.data(), &ldc,
          &factor, ak.data(), &lda, bk.data(), &lda, ck.data(), &ldm, dk.data(), &ldm, rcond,
          &tol, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info);
  if (info != 0) {
    fail("SB10ZD", "discrete loop-shaping controller", info,
         info == 1 ? "the P-Riccati equation was not solved"
         : info == 2 ? "the Q-Riccati equation was not solved"
         : info == 4 ? "(gamma^2-1) I - P Q is singular (gamma too close to optimal)"
         : info == 10 ? "the closed loop is unstable"
                      : "singular matrix, non-convergence or illegal argument");
  }
  StateSpace k;
  k.ts = g.ts;
  k.a = ak.topLeftCorner(n, n);
  k.b = bk.topLeftCorner(n, np);
  k.c = ck.topLeftCorner(m, n);
  k.d = dk.topLeftCorner(m, np);
  return k;
}

double ab13dd(const StateSpace& g, double tol) {
  const int n = as_int(g.order());
  const int m = as_int(g.inputs());
  const int p = as_int(g.outputs());
  const int lda = ld(n);
  const int ldc = ld(p);
  double fpeak[2] = {0.0, 1.0};
  double gpeak[2] = {0.0, 0.0};
  const double e_dummy = 0.0;
  const int one = 1;
  std::vector<int> iwork(static_cast<std::size_t>(std::max(1, n)));
  const int ldwork = 2 * std::max(1, 15 * n * n + p * p + m * m + (6 * n + 3) * (p + m) +
                                         4 * p * m + n * m + 22 * n + 7 * std::min(p, m));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  const int lcwork = 2 * std::max(1, (n + m) * (n + p) + 2 * std::min(p, m) + std::max(p, m));
  std::vector<std::complex<double>> cwork(static_cast<std::size_t>(lcwork));
  int info = 0;
  const char dico = g.discrete() ? 'D' : 'C';
  ab13dd_(&dico, "I", "S", "D", &n, &m, &p, fpeak, g.a.data(), &lda, &e_dummy, &one, g.b.data(),
          &lda, g.c.data(), &ldc, g.d.data(), &ldc, gpeak, &tol, iwork.data(), dwork.data(),
          &ldwork, cwork.data(), &lcwork, &info, 1, 1, 1, 1);
  if (info != 0) {
    fail("AB13DD", "L-infinity norm", info, "see SLICOT documentation");
  }
  return gpeak[1] == 0.0 ? std::numeric_limits<double>::infinity() : gpeak[0];
}

bool tb05ad(bool hessenberg, std::complex<double> f, MatrixXd& a, MatrixXd& b, MatrixXd& c,
            Eigen::MatrixXcd& g) {
  const int n = as_int(a.rows());
  const int m = as_int(b.cols());
  const int p = as_int(c.rows());
  const int lda = ld(n);
  const int ldc = ld(p);
  g.resize(p, m);
  Eigen::MatrixXcd hinvb(lda, std::max(1, m));
  double rcond = 0.0;
  std::vector<double> evre(static_cast<std::size_t>(std::max(1, n))), evim(evre.size());
  std::vector<int> iwork(static_cast<std::size_t>(std::max(1, n)));
  const int ldwork = hessenberg ? 1 : std::max(1, 4 * (n - 1 + std::max({n, m, p})));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  const int lzwork = std::max(1, n * n);
  std::vector<std::complex<double>> zwork(static_cast<std::size_t>(lzwork));
  int info = 0;
  tb05ad_(hessenberg ? "N" : "B", hessenberg ? "H" : "G", &n, &m, &p, &f, a.data(), &lda, b.data(), &lda, c.data(),
          &ldc, &rcond, g.data(), &ldc, evre.data(), evim.data(), hinvb.data(), &lda, iwork.data(),
          dwork.data(), &ldwork, zwork.data(), &lzwork, &info, 1, 1);
  if (info == 2) {
    return false;
  }
  if (info != 0 && !(info == 1 && !hessenberg)) {
    fail("TB05AD", "frequency response", info, "illegal argument");
  }
  return true;
}

}  // namespace spinhold::synth::slicot
