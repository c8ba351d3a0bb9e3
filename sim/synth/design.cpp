#include "sim/synth/design.hpp"

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "fsw/massprops/model.hpp"
#include "sim/scenario/scenario.hpp"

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

// ---- TOML reading -------------------------------------------------------------------------

[[noreturn]] void bad(const std::string& source, const std::string& key, const std::string& why) {
  throw SynthError(source + ": " + key + ": " + why);
}

void check_keys(const toml::table& t, const std::string& where, const std::set<std::string>& ok,
                const std::string& source) {
  for (const auto& [k, v] : t) {
    (void)v;
    const std::string key(k.str());
    if (ok.count(key) == 0) {
      bad(source, where.empty() ? key : where + "." + key, "unknown key (misspelt?)");
    }
  }
}

double get_number(const toml::node_view<const toml::node>& n, const std::string& key,
                  const std::string& source) {
  const auto v = n.value<double>();
  if (!v || !(n.is_floating_point() || n.is_integer())) {
    bad(source, key, "must be a number");
  }
  if (!std::isfinite(*v)) {
    bad(source, key, "must be finite");
  }
  return *v;
}

Vector3d get_vec3(const toml::node_view<const toml::node>& n, const std::string& key,
                  const std::string& source) {
  const toml::array* arr = n.as_array();
  if (arr == nullptr || arr->size() != 3) {
    bad(source, key, "must be an array of 3 numbers");
  }
  Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    v(static_cast<Index>(i)) =
        get_number(toml::node_view<const toml::node>(arr->get(i)), key + "[" + std::to_string(i) + "]", source);
  }
  return v;
}

Matrix3d get_mat3(const toml::node_view<const toml::node>& n, const std::string& key,
                  const std::string& source) {
  const toml::array* arr = n.as_array();
  if (arr == nullptr || arr->size() != 3) {
    bad(source, key, "must be a 3x3 array of arrays [[..],[..],[..]]");
  }
  Matrix3d m;
  for (std::size_t i = 0; i < 3; ++i) {
    m.row(static_cast<Index>(i)) =
        get_vec3(toml::node_view<const toml::node>(arr->get(i)), key + "[" + std::to_string(i) + "]", source)
            .transpose();
  }
  return m;
}

const toml::table& get_table(const toml::table& root, const std::string& key, const std::string& source) {
  const toml::table* t = root[key].as_table();
  if (t == nullptr) {
    bad(source, "[" + key + "]", "missing table");
  }
  return *t;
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

// Inertia about G and body rate at t = 0 of a scenario (before any extraction).
void plant_from_scenario(const std::string& path, DesignSpec& s) {
  scenario::Scenario sc;
  try {
    sc = scenario::load_scenario(path);
  } catch (const std::exception& e) {
    throw SynthError(s.source + ": plant.scenario: " + e.what());
  }
  massprops::Model model;
  const massprops::InitResult init = model.init(sc.config);
  if (!init.ok()) {
    throw SynthError(s.source + ": plant.scenario: " + path + ": mass-property model rejects the "
                     "configuration (box " + std::to_string(init.box) + ")");
  }
  s.inertia_kgm2 = model.initial().inertia_G_kgm2;
  s.omega0_radps = sc.spin.omega0_radps;
  s.scenario = path;
}

}  // namespace

// ---- input ----------------------------------------------------------------------------------

DesignSpec parse_design_text(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw SynthError(os.str());
  }
  DesignSpec s;
  s.source = source;
  check_keys(root, "", {"name", "plant", "weights", "discrete", "synthesis"}, source);
  if (auto n = root["name"]; n) {
    const auto v = n.value<std::string>();
    if (!v || !n.is_string()) {
      bad(source, "name", "must be a string");
    }
    s.name = *v;
  }

  const toml::table& plant = get_table(root, "plant", source);
  check_keys(plant, "plant", {"inertia_kgm2", "omega0_radps", "scenario"}, source);
  if (auto sc = plant["scenario"]; sc) {
    if (!sc.is_string()) {
      bad(source, "plant.scenario", "must be a string (path of a scenario file)");
    }
    if (plant["inertia_kgm2"] || plant["omega0_radps"]) {
      bad(source, "plant.scenario", "give either a scenario or inertia_kgm2 + omega0_radps, not both");
    }
    const std::filesystem::path rel(*sc.value<std::string>());
    const std::filesystem::path path = rel.is_absolute() ? rel : std::filesystem::path(source).parent_path() / rel;
    plant_from_scenario(path.string(), s);
  } else {
    if (!plant["inertia_kgm2"]) {
      bad(source, "plant.inertia_kgm2", "missing (3x3 inertia about G, kg m^2)");
    }
    if (!plant["omega0_radps"]) {
      bad(source, "plant.omega0_radps", "missing (body rate at t = 0, rad/s)");
    }
    s.inertia_kgm2 = get_mat3(plant["inertia_kgm2"], "plant.inertia_kgm2", source);
    s.omega0_radps = get_vec3(plant["omega0_radps"], "plant.omega0_radps", source);
  }

  const toml::table& w = get_table(root, "weights", source);
  check_keys(w, "weights",
             {"diagonalizer", "crossover_radps", "integral_corner_radps", "integral_corner_ratio", "w2"},
             source);
  if (auto d = w["diagonalizer"]; d) {
    const auto v = d.value<std::string>();
    if (!v || !d.is_string() || (*v != "inertia" && *v != "svd")) {
      bad(source, "weights.diagonalizer", "must be \"inertia\" or \"svd\"");
    }
    s.diagonalizer = *v == "svd" ? Diagonalizer::kSvd : Diagonalizer::kInertia;
  }
  if (!w["crossover_radps"]) {
    bad(source, "weights.crossover_radps", "missing (crossover ωc, rad/s)");
  }
  s.crossover_radps = get_number(w["crossover_radps"], "weights.crossover_radps", source);
  const bool has_a = static_cast<bool>(w["integral_corner_radps"]);
  const bool has_ratio = static_cast<bool>(w["integral_corner_ratio"]);
  if (has_a == has_ratio) {
    bad(source, "weights.integral_corner_radps",
        "give exactly one of integral_corner_radps (a) or integral_corner_ratio (a/ωc)");
  }
  s.integral_corner_radps =
      has_a ? get_number(w["integral_corner_radps"], "weights.integral_corner_radps", source)
            : get_number(w["integral_corner_ratio"], "weights.integral_corner_ratio", source) *
                  s.crossover_radps;
  if (w["w2"]) {
    s.w2 = get_mat3(w["w2"], "weights.w2", source);
  }

  if (const toml::table* d = root["discrete"].as_table(); d != nullptr) {
    check_keys(*d, "discrete", {"sample_time_s", "computation_delay"}, source);
    if ((*d)["sample_time_s"]) {
      s.sample_time_s = get_number((*d)["sample_time_s"], "discrete.sample_time_s", source);
    }
    if (auto cdl = (*d)["computation_delay"]; cdl) {
      if (!cdl.is_boolean()) {
        bad(source, "discrete.computation_delay", "must be true or false");
      }
      s.computation_delay = *cdl.value<bool>();
    }
  }
  if (const toml::table* y = root["synthesis"].as_table(); y != nullptr) {
    check_keys(*y, "synthesis", {"gamma_factor"}, source);
    if ((*y)["gamma_factor"]) {
      s.gamma_factor = get_number((*y)["gamma_factor"], "synthesis.gamma_factor", source);
    }
  }
  validate(s);
  return s;
}

DesignSpec parse_design_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw SynthError(path + ": cannot open design file");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_design_text(ss.str(), path);
}

void validate(const DesignSpec& s) {
  const std::string& src = s.source;
  const bool ident = !s.name.empty() && (std::isalpha(static_cast<unsigned char>(s.name[0])) != 0 || s.name[0] == '_') &&
                     s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") == std::string::npos;
  if (!ident) {
    bad(src, "name", "\"" + s.name + "\" is not a C++ identifier (letters, digits, _)");
  }
  const Matrix3d& in = s.inertia_kgm2;
  if (!in.allFinite()) {
    bad(src, "plant.inertia_kgm2", "must be finite");
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      if (std::abs(in(i, j) - in(j, i)) > 1e-9 * in.norm()) {
        bad(src, "plant.inertia_kgm2",
            "is not symmetric: I(" + std::to_string(i) + "," + std::to_string(j) + ") = " + fmt(in(i, j)) +
                " but I(" + std::to_string(j) + "," + std::to_string(i) + ") = " + fmt(in(j, i)));
      }
    }
  }
  const Vector3d ev = Eigen::SelfAdjointEigenSolver<Matrix3d>(0.5 * (in + in.transpose())).eigenvalues();
  if (!(ev(0) > 0.0)) {
    bad(src, "plant.inertia_kgm2",
        "is not positive definite (principal moments " + fmt(ev(0)) + ", " + fmt(ev(1)) + ", " +
            fmt(ev(2)) + " kg m^2)");
  }
  if (ev(0) + ev(1) < ev(2) * (1.0 - 1e-12)) {
    bad(src, "plant.inertia_kgm2",
        "violates the triangle inequality I1 + I2 >= I3 (principal moments " + fmt(ev(0)) + ", " +
            fmt(ev(1)) + ", " + fmt(ev(2)) + "): no rigid body has this inertia");
  }
  if (!s.omega0_radps.allFinite()) {
    bad(src, "plant.omega0_radps", "must be finite");
  }
  if (!(s.crossover_radps > 0.0)) {
    bad(src, "weights.crossover_radps", "must be > 0 (got " + fmt(s.crossover_radps) + ")");
  }
  if (!(s.integral_corner_radps > 0.0 && s.integral_corner_radps < s.crossover_radps)) {
    bad(src, "weights.integral_corner_radps",
        "the integral corner a must satisfy 0 < a < ωc (got a = " + fmt(s.integral_corner_radps) +
            " rad/s, ωc = " + fmt(s.crossover_radps) + " rad/s)");
  }
  if (!s.w2.allFinite()) {
    bad(src, "weights.w2", "must be finite");
  }
  if (!(s.sample_time_s > 0.0)) {
    bad(src, "discrete.sample_time_s", "must be > 0 (got " + fmt(s.sample_time_s) + ")");
  }
  if (s.crossover_radps * s.sample_time_s > kMaxCrossoverTimesT) {
    bad(src, "discrete.sample_time_s",
        "too slow for the crossover: ωc·T = " + fmt(s.crossover_radps * s.sample_time_s) + " > " +
            fmt(kMaxCrossoverTimesT) + " (sampling must be at least 20 times the crossover; lower "
            "ωc or sample faster)");
  }
  if (!(s.gamma_factor > 1.0)) {
    bad(src, "synthesis.gamma_factor",
        "must be > 1 (got " + fmt(s.gamma_factor) + "): the optimal controller (factor 1) is "
        "singular in discrete time and needs descriptor reduction");
  }
}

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

  // McFarlane–Glover closed form (positive feedback, D = 0).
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

  // Walker's closed form.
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

hinf::Design make_runtime(const DesignSpec& s, const StateSpace& plant, const Eigen::VectorXd& dscale,
                          const StateSpace& gsd6_bal, const LoopShaping& disc) {
  const double t = s.sample_time_s;
  // Held-torque plant over one period, state scaled like the shaped plant's first 3 states.
  const Eigen::Vector3d de = dscale.head(3);
  StateSpace pb = plant;
  pb.a = de.cwiseInverse().asDiagonal() * plant.a * de.asDiagonal();
  pb.b = de.cwiseInverse().asDiagonal() * plant.b;
  pb.c = plant.c * de.asDiagonal();
  const StateSpace pd = c2d_zoh(pb, t);
  const Matrix3d gamma_u = de.asDiagonal() * pd.b;                     // physical Γ_u
  const MatrixXd phi = dscale.asDiagonal() * gsd6_bal.a * dscale.cwiseInverse().asDiagonal();
  const MatrixXd gam = dscale.asDiagonal() * gsd6_bal.b;
  const Matrix3d phi_ew = phi.block(0, 3, 3, 3);
  const Matrix3d gam_e = gam.topRows(3);
  // The torque held over the period that moves the plant exactly as the ZOH shaped plant does.
  const Eigen::PartialPivLU<Matrix3d> glu(gamma_u);
  const Matrix3d w1c = glu.solve(phi_ew);
  const Matrix3d w1d = glu.solve(gam_e);
  const Matrix3d w1d_inv = w1d.inverse();
  const Matrix3d phi_w = phi.block(3, 3, 3, 3);   // identity: W1 integrator
  const Matrix3d gam_w = gam.block(3, 0, 3, 3);   // T·1
  const Index n = disc.gs.order();
  MatrixXd px = MatrixXd::Zero(n, 3);
  for (int j = 0; j < 3; ++j) {
    px(3 + j, j) = 1.0 / dscale(3 + j);
  }
  const Matrix3d qm = w1c + w1d * (disc.f + disc.l * disc.gs.c) * px;
  const Eigen::JacobiSVD<Matrix3d> qsv(qm);
  if (!(qsv.singularValues()(2) > 1e-12 * qsv.singularValues()(0))) {
    throw SynthError("bumpless initialisation map is singular (controller has no integral action?)");
  }
  hinf::Design d{};
  d.order = static_cast<int>(n);
  d.sample_time_s = t;
  d.one_sample_delay = s.computation_delay;
  constexpr Index kN = hinf::kMaxOrder;
  put(d.obs_a, disc.gs.a, kN);
  put(d.obs_b, disc.gs.b, 3);
  put(d.obs_c, disc.gs.c, kN);
  put(d.obs_h, disc.h, 3);
  put(d.fb_f, disc.f, kN);
  put(d.fb_l, disc.l, 3);
  put(d.w2, s.w2, 3);
  put(d.w1_c, w1c, 3);
  put(d.w1_d, w1d, 3);
  put(d.w1_d_inv, w1d_inv, 3);
  put(d.hanus_a, phi_w - gam_w * w1d_inv * w1c, 3);
  put(d.hanus_b, gam_w * w1d_inv, 3);
  put(d.init_w1_from_torque, qm.inverse(), 3);
  put(d.init_obs_from_w1, px, 3);
  return d;
}

}  // namespace

SynthResult synthesize(const DesignSpec& spec) {
  validate(spec);
  SynthResult r;
  r.spec = spec;
  r.plant = plant_momentum_form(spec.inertia_kgm2, spec.omega0_radps);
  r.weights = make_weights(spec, r.plant);

  // Shaped plant Gs = W2 G W1 with state (e, x_w), then balanced (TB01ID) before any solve.
  const Matrix3d& w = r.weights.w_static;
  StateSpace gs;
  gs.a = MatrixXd::Zero(6, 6);
  gs.a.topLeftCorner(3, 3) = r.plant.a;
  gs.a.topRightCorner(3, 3) = r.plant.b * r.weights.a * w;
  gs.b = MatrixXd(6, 3);
  gs.b.topRows(3) = r.plant.b * w;
  gs.b.bottomRows(3) = Matrix3d::Identity();
  gs.c = MatrixXd::Zero(3, 6);
  gs.c.leftCols(3) = spec.w2 * r.plant.c;
  gs.d = MatrixXd::Zero(3, 3);
  r.balance = slicot::balance(gs.a, gs.b, gs.c);

  r.cont = design_continuous(gs, spec.gamma_factor);
  const StateSpace gsd6 = c2d_zoh(gs, spec.sample_time_s);
  const StateSpace gsd = spec.computation_delay ? append_input_delay(gsd6) : gsd6;
  r.disc = design_discrete(gsd, spec.gamma_factor);

  // Physical continuous controller δω → τ: W1 · Ks · W2.
  StateSpace w2s;
  w2s.a = MatrixXd::Zero(0, 0);
  w2s.b = MatrixXd::Zero(0, 3);
  w2s.c = MatrixXd::Zero(3, 0);
  w2s.d = spec.w2;
  r.k_cont = series(series(w2s, r.cont.ks), r.weights.w1);

  r.runtime = make_runtime(spec, r.plant, r.balance, gsd6, r.disc);
  r.k_disc = runtime_as_lti(r.runtime);

  // The flight controller on the sampled plant must reproduce the design loop exactly.
  StateSpace pb = r.plant;
  const Eigen::Vector3d de = r.balance.head(3);
  pb.a = de.cwiseInverse().asDiagonal() * r.plant.a * de.asDiagonal();
  pb.b = de.cwiseInverse().asDiagonal() * r.plant.b;
  pb.c = r.plant.c * de.asDiagonal();
  StateSpace pd = c2d_zoh(pb, spec.sample_time_s);
  if (spec.computation_delay) {
    pd = append_input_delay(pd);
  }
  // Loop gains: W2·G_d·K_flight (held torque) must equal Gs_d·Ks_d·W2 as transfer functions.
  StateSpace w2d = w2s;
  w2d.ts = spec.sample_time_s;
  const StateSpace l_true = series(series(r.k_disc, pd), w2d);
  const StateSpace l_design = series(series(w2d, r.disc.ks), r.disc.gs);
  double worst = 0.0;
  for (const double wv : log_grid(1e-3 * spec.integral_corner_radps, 0.999 * M_PI / spec.sample_time_s, 200)) {
    const Eigen::MatrixXcd a1 = freq(l_true, wv);
    worst = std::max(worst, (a1 - freq(l_design, wv)).norm() / a1.norm());
  }
  r.flight_loop_difference = worst;
  if (!(worst < 1e-8)) {
    throw SynthError("internal check failed: the flight controller data on the sampled plant does "
                     "not reproduce the discrete design loop (relative loop-gain difference " + fmt(worst) + ")");
  }
  return r;
}

}  // namespace spinhold::synth
