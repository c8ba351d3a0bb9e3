#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim/synth/output.hpp"
#include "sim/synth/robustness.hpp"

namespace spinhold::synth {
namespace {

using Eigen::Index;
using Eigen::MatrixXcd;
using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Frequency range of the analysis: four decades below the integral corner to the Nyquist
// frequency (discrete) or two decades above crossover (continuous).
std::vector<double> grid(const SynthResult& r, bool discrete, int n) {
  const double w0 = r.spec.integral_corner_radps * 1e-3;
  const double w1 = discrete ? kPi / r.spec.sample_time_s * 0.999999 : r.spec.crossover_radps * 1e3;
  return log_grid(w0, w1, n);
}

// Sensitivity at the plant input (at = input) or output, negative-feedback loop L = −KG / −GK.
MatrixXcd sens(const StateSpace& g, const StateSpace& k, double w, bool at_input) {
  const MatrixXcd gj = freq(g, w);
  const MatrixXcd kj = freq(k, w);
  const MatrixXcd l = at_input ? MatrixXcd(-kj * gj) : MatrixXcd(-gj * kj);
  return (MatrixXcd::Identity(l.rows(), l.cols()) + l).inverse();
}

cd loop_at_a_time(const StateSpace& g, const StateSpace& k, double w, bool at_input, int i) {
  return 1.0 / sens(g, k, w, at_input)(i, i) - 1.0;
}

double db(double x) { return 20.0 * std::log10(x); }

// Bisection on log ω for a sign change of f between w0 and w1.
template <typename F>
double refine(F f, double w0, double w1) {
  double f0 = f(w0);
  for (int it = 0; it < 60; ++it) {
    const double wm = std::sqrt(w0 * w1);
    const double fm = f(wm);
    if ((fm > 0.0) == (f0 > 0.0)) {
      w0 = wm;
      f0 = fm;
    } else {
      w1 = wm;
    }
  }
  return std::sqrt(w0 * w1);
}

// s_grid: the sensitivity on that side at each ω of ws (computed once for the three loops).
LoopMargins scalar_margins(const StateSpace& g, const StateSpace& k, bool at_input, int i,
                           const std::vector<double>& ws, const std::vector<MatrixXcd>& s_grid) {
  LoopMargins m;
  m.gain_margin_lower_db = -kInf;
  m.gain_margin_upper_db = kInf;
  m.phase_margin_deg = kInf;
  auto l = [&](double w) { return loop_at_a_time(g, k, w, at_input, i); };
  // The loop gain k·L meets −1 where L crosses the negative real axis, at k = 1/|L|: an
  // increase (k > 1) if |L| < 1, a reduction (k < 1) if |L| > 1; the margin on each side is the
  // nearest such k. L is real at ω = 0 (and at Nyquist, discrete): crossings there count too.
  auto crossing = [&m](const cd& lp) {
    if (!(lp.real() < 0.0) || !std::isfinite(std::abs(lp))) {
      return;
    }
    const double k_db = -db(std::abs(lp));
    if (k_db >= 0.0) {
      m.gain_margin_upper_db = std::min(m.gain_margin_upper_db, k_db);
    } else {
      m.gain_margin_lower_db = std::max(m.gain_margin_lower_db, k_db);
    }
  };
  crossing(l(0.0));
  if (g.discrete()) {
    crossing(l(kPi / g.ts));
  }
  double worst_st = 0.0;
  auto on_grid = [&](std::size_t j) { return 1.0 / s_grid[j](i, i) - 1.0; };  // = l(ws[j])
  cd prev = on_grid(0);
  for (std::size_t j = 0; j < ws.size(); ++j) {
    const cd cur = j == 0 ? prev : on_grid(j);
    worst_st = std::max(worst_st, std::abs((1.0 - cur) / (1.0 + cur)));
    if (j > 0) {
      if ((std::abs(prev) - 1.0) * (std::abs(cur) - 1.0) < 0.0) {
        const double wc = refine([&](double w) { return std::abs(l(w)) - 1.0; }, ws[j - 1], ws[j]);
        const double pm = (kPi - std::abs(std::arg(l(wc)))) * 180.0 / kPi;
        if (pm < m.phase_margin_deg) {
          m.phase_margin_deg = pm;
          m.crossover_radps = wc;
        }
      }
      if (prev.imag() * cur.imag() < 0.0 && (prev.real() < 0.0 || cur.real() < 0.0)) {
        const double wp = refine([&](double w) { return l(w).imag(); }, ws[j - 1], ws[j]);
        crossing(l(wp));
      }
    }
    prev = cur;
  }
  m.disk_alpha = 2.0 / worst_st;
  m.disk_gain_margin_db = m.disk_alpha < 2.0 ? db((2.0 + m.disk_alpha) / (2.0 - m.disk_alpha)) : kInf;
  m.disk_phase_margin_deg = 2.0 * std::atan(m.disk_alpha / 2.0) * 180.0 / kPi;
  return m;
}

nlohmann::json margins_json(const LoopMargins& m) {
  auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(v > 0.0 ? "inf" : "-inf");
  };
  return {{"gain_margin_lower_db", num(m.gain_margin_lower_db)},
          {"gain_margin_upper_db", num(m.gain_margin_upper_db)},
          {"phase_margin_deg", num(m.phase_margin_deg)},
          {"crossover_radps", m.crossover_radps},
          {"disk_alpha", num(m.disk_alpha)},
          {"disk_gain_margin_db", num(m.disk_gain_margin_db)},
          {"disk_phase_margin_deg", num(m.disk_phase_margin_deg)}};
}

nlohmann::json poles_json(const Eigen::VectorXcd& p, double ts) {
  nlohmann::json a = nlohmann::json::array();
  for (Index i = 0; i < p.size(); ++i) {
    if (ts > 0.0) {
      const cd s = std::log(p(i)) / ts;
      a.push_back({{"abs_z", std::abs(p(i))}, {"ln_z_over_T_re", s.real()}, {"ln_z_over_T_im", s.imag()}});
    } else {
      a.push_back({{"re", p(i).real()}, {"im", p(i).imag()}});
    }
  }
  return a;
}

nlohmann::json design_json(const LoopShaping& d) {
  return {{"gamma_min", d.gamma_min},
          {"epsilon_max", d.eps_max},
          {"gamma", d.gamma},
          {"hinf_norm_N", d.n_norm.norm},
          {"hinf_norm_N_peak_radps", d.n_norm.peak_radps},
          {"b_margin", 1.0 / d.n_norm.norm},
          {"riccati",
           {{"rcond_x", d.rcond_x},
            {"rcond_z", d.rcond_z},
            {"relative_residual_x", d.residual_x},
            {"relative_residual_z", d.residual_z},
            {"min_eig_x", d.min_eig_x},
            {"min_eig_z", d.min_eig_z}}},
          {"shaped_plant_order", d.gs.order()},
          {"ks_order", d.ks.order()},
          {"closed_loop_poles", poles_json(d.cl_poles, d.gs.ts)},
          {"poles_partition_distance",
           pole_set_distance(d.cl_poles, [&] {
             Eigen::VectorXcd u(d.observer_poles.size() + d.feedback_poles.size());
             u << d.observer_poles, d.feedback_poles;
             return u;
           }())}};
}

// Largest relative difference between two systems' frequency responses on a grid.
double tf_difference(const StateSpace& a, const StateSpace& b, const std::vector<double>& ws) {
  double worst = 0.0;
  for (const double w : ws) {
    const MatrixXcd fa = freq(a, w);
    const MatrixXcd fb = freq(b, w);
    worst = std::max(worst, (fa - fb).norm() / std::max(fa.norm(), 1e-300));
  }
  return worst;
}

std::string fmt(double v, int prec = 7) {
  if (std::isinf(v)) {
    return "∞";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", prec, v);
  return buf;
}

// One singular-value plot: continuous (solid) and discrete (dashed) curves on their grids.
struct SvPlot {
  std::string stem, title;
  std::vector<double> wc;
  std::vector<Eigen::VectorXd> sv_c;
  std::vector<double> wd;
  std::vector<Eigen::VectorXd> sv_d;
};

// Gnuplot data block $<kind><index>: ω, then σ_i in dB.
void write_block(std::ostream& f, char kind, std::size_t index, const std::vector<double>& ws,
                 const std::vector<Eigen::VectorXd>& sv) {
  f << "$" << kind << index << " << EOD\n";
  char buf[32];
  for (std::size_t i = 0; i < ws.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.9g", ws[i]);
    f << buf;
    for (Index j = 0; j < sv[i].size(); ++j) {
      std::snprintf(buf, sizeof buf, " %.9g", db(std::max(sv[i](j), 1e-300)));
      f << buf;
    }
    f << "\n";
  }
  f << "EOD\n";
}

// All plots from one gnuplot script (data inline), one gnuplot process.
void run_gnuplot(const std::filesystem::path& dir, const std::vector<SvPlot>& plots) {
  const std::filesystem::path gp = dir / "plots.gp";
  {
    std::ofstream f(gp);
    f << "set terminal pngcairo size 900,560 noenhanced font ',10'\n"
      << "set logscale x\nset grid\nset key outside right\n"
      << "set xlabel 'frequency [rad/s]'\nset ylabel 'singular values [dB]'\nset format x '1e%T'\n"
      // s1..s3 in three distinct colours; continuous wide and translucent, discrete thin and
      // dashed (dashtype renders in pngcairo) on top, so both stay visible where they coincide.
      << "set linetype 1 lc rgb '#0072b2'\nset linetype 2 lc rgb '#d55e00'\n"
      << "set linetype 3 lc rgb '#009e73'\n"
      << "set linetype 4 lc rgb '#990072b2'\nset linetype 5 lc rgb '#99d55e00'\n"
      << "set linetype 6 lc rgb '#99009e73'\n";
    for (std::size_t p = 0; p < plots.size(); ++p) {
      const SvPlot& pl = plots[p];
      write_block(f, 'c', p, pl.wc, pl.sv_c);
      write_block(f, 'd', p, pl.wd, pl.sv_d);
      const double w_lo = std::min(pl.wc.front(), pl.wd.front());
      const double w_hi = std::max(pl.wc.back(), pl.wd.back());
      f << "set output '" << (dir / (pl.stem + ".png")).string() << "'\n"
        << "set title '" << pl.title << "'\n"
        << "set xrange [" << w_lo << ":" << w_hi << "]\n"
        << "plot";
      const Index n = pl.sv_c.empty() ? 0 : pl.sv_c[0].size();
      for (Index j = 0; j < n; ++j) {
        f << (j == 0 ? " " : ", ") << "$c" << p << " using 1:" << j + 2 << " with lines lt " << j + 4
          << " lw 5 title 'continuous s" << j + 1 << "'";
      }
      for (Index j = 0; j < n; ++j) {
        f << ", $d" << p << " using 1:" << j + 2 << " with lines lt " << j + 1
          << " lw 1.5 dashtype (10,5) title 'discrete s" << j + 1 << "'";
      }
      f << "\n";
    }
  }
  const std::string cmd = "gnuplot '" + gp.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::filesystem::remove(gp);
  if (rc != 0) {
    throw std::runtime_error("gnuplot failed on " + gp.string() + " (is gnuplot-nox installed?)");
  }
}

}  // namespace

MarginReport margins(const StateSpace& g, const StateSpace& k) {
  MarginReport mr;
  const double w_lo = 1e-8;
  const double w_hi = g.discrete() ? kPi / g.ts * 0.999999 : 1e3;
  const std::vector<double> ws = log_grid(w_lo, w_hi, 3000);
  std::vector<MatrixXcd> s_in, s_out;  // sens(g, k, w, true / false) on the grid
  s_in.reserve(ws.size());
  s_out.reserve(ws.size());
  for (const double w : ws) {
    const MatrixXcd gj = freq(g, w);
    const MatrixXcd kj = freq(k, w);
    const MatrixXcd l_in = -kj * gj;
    const MatrixXcd l_out = -gj * kj;
    s_in.push_back((MatrixXcd::Identity(l_in.rows(), l_in.cols()) + l_in).inverse());
    s_out.push_back((MatrixXcd::Identity(l_out.rows(), l_out.cols()) + l_out).inverse());
  }
  for (int i = 0; i < 3; ++i) {
    mr.input[i] = scalar_margins(g, k, true, i, ws, s_in);
    mr.output[i] = scalar_margins(g, k, false, i, ws, s_out);
  }
  double wi = 0.0;
  double wo = 0.0;
  for (std::size_t j = 0; j < ws.size(); ++j) {
    for (int side = 0; side < 2; ++side) {
      const MatrixXcd& s = side == 0 ? s_in[j] : s_out[j];
      const MatrixXcd smt = 2.0 * s - MatrixXcd::Identity(s.rows(), s.cols());   // S − T
      const double v = Eigen::JacobiSVD<MatrixXcd>(smt).singularValues()(0);
      (side == 0 ? wi : wo) = std::max(side == 0 ? wi : wo, v);
    }
  }
  mr.multiloop_disk_alpha_input = 2.0 / wi;
  mr.multiloop_disk_alpha_output = 2.0 / wo;
  return mr;
}

nlohmann::json report_json(const SynthResult& r) {
  nlohmann::json j;
  const DesignSpec& s = r.spec;
  j["design"] = {{"name", s.name},
                 {"diagonalizer", s.diagonalizer == Diagonalizer::kSvd ? "svd" : "inertia"},
                 {"crossover_radps", s.crossover_radps},
                 {"integral_corner_radps", s.integral_corner_radps},
                 {"sample_time_s", s.sample_time_s},
                 {"computation_delay", s.computation_delay},
                 {"weight_discretisation",
                  s.weight_discretisation == WeightDiscretisation::kTustin ? "tustin" : "zoh_shaped_plant"},
                 {"gamma_factor", s.gamma_factor}};
  nlohmann::json inertia = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    inertia.push_back({s.inertia_kgm2(i, 0), s.inertia_kgm2(i, 1), s.inertia_kgm2(i, 2)});
  }
  // Relative to the design file, as the design file names it: the report does not depend on
  // the directory synth ran in.
  const std::string scenario =
      s.scenario.empty() ? std::string()
                         : std::filesystem::path(s.scenario)
                               .lexically_relative(std::filesystem::path(s.source).parent_path())
                               .lexically_normal()
                               .string();
  j["plant"] = {{"scenario", scenario},
                {"inertia_kgm2", inertia},
                {"omega0_radps", {s.omega0_radps(0), s.omega0_radps(1), s.omega0_radps(2)}},
                {"open_loop_poles", poles_json(poles(r.plant), 0.0)}};
  j["continuous"] = design_json(r.cont);
  j["continuous"]["controller_order"] = r.k_cont.order();
  j["discrete"] = design_json(r.disc);
  j["discrete"]["controller_order"] = r.k_disc.order();

  const std::vector<double> wc = grid(r, false, 400);
  const std::vector<double> wd = grid(r, true, 400);
  j["checks"] = {
      {"continuous_observer_vs_closed_form", tf_difference(r.cont.ks, r.cont.ks_closed_form, wc)},
      {"continuous_observer_vs_slicot_sb10id", tf_difference(r.cont.ks, r.cont.ks_slicot, wc)},
      {"discrete_observer_vs_walker", tf_difference(r.disc.ks, r.disc.ks_closed_form, wd)},
      {"discrete_observer_vs_slicot_sb10zd", tf_difference(r.disc.ks, r.disc.ks_slicot, wd)},
      {"flight_data_loop_vs_design_loop", r.flight_loop_difference}};

  const StateSpace pd = sampled_plant(r.plant, r.balance, r.spec.sample_time_s, r.spec.computation_delay);
  const MarginReport mc = margins(r.plant, r.k_cont);
  const MarginReport md = margins(pd, r.k_disc);
  auto mj = [](const MarginReport& m) {
    nlohmann::json o;
    for (int i = 0; i < 3; ++i) {
      o["input"].push_back(margins_json(m.input[i]));
      o["output"].push_back(margins_json(m.output[i]));
    }
    o["multiloop_disk_alpha_input_sigma_bound"] = m.multiloop_disk_alpha_input;
    o["multiloop_disk_alpha_output_sigma_bound"] = m.multiloop_disk_alpha_output;
    return o;
  };
  j["margins"] = {{"continuous", mj(mc)}, {"discrete", mj(md)}};

  const RobustnessResult rb = disperse_inertia(r, 1000, 20261212u, 0.2);
  j["robustness"] = {{"samples", rb.samples},
                     {"stable", rb.stable},
                     {"dispersion_fraction", 0.2},
                     {"seed", 20261212u},
                     {"worst_spectral_radius", rb.worst_spectral_radius}};
  return j;
}

void write_outputs(const SynthResult& r, const std::string& dir_s) {
  namespace fs = std::filesystem;
  const fs::path dir(dir_s);
  fs::create_directories(dir);
  const nlohmann::json j = report_json(r);

  // Plots: G, Gs, loop gain, S and T (output side), continuous solid, discrete dashed.
  const std::vector<double> wc = grid(r, false, 300);
  const std::vector<double> wd = grid(r, true, 300);
  const StateSpace pd = sampled_plant(r.plant, r.balance, r.spec.sample_time_s, r.spec.computation_delay);
  auto sv = [](const std::vector<double>& ws, auto fn) {
    std::vector<Eigen::VectorXd> out;
    for (const double w : ws) {
      out.push_back(Eigen::JacobiSVD<MatrixXcd>(fn(w)).singularValues());
    }
    return out;
  };
  auto g_c = [&](double w) { return freq(r.plant, w); };
  auto g_d = [&](double w) { return freq(pd, w); };
  auto gs_c = [&](double w) { return freq(r.cont.gs, w); };
  auto gs_d = [&](double w) { return freq(r.disc.gs, w); };
  auto l_c = [&](double w) { return MatrixXcd(-freq(r.plant, w) * freq(r.k_cont, w)); };
  auto l_d = [&](double w) { return MatrixXcd(-freq(pd, w) * freq(r.k_disc, w)); };
  auto s_c = [&](double w) { return sens(r.plant, r.k_cont, w, false); };
  auto s_d = [&](double w) { return sens(pd, r.k_disc, w, false); };
  auto t_c = [&](double w) { MatrixXcd s = s_c(w); return MatrixXcd(MatrixXcd::Identity(3, 3) - s); };
  auto t_d = [&](double w) { MatrixXcd s = s_d(w); return MatrixXcd(MatrixXcd::Identity(3, 3) - s); };
  run_gnuplot(dir, {{"sv_plant", "plant G (torque to rate error)", wc, sv(wc, g_c), wd, sv(wd, g_d)},
                    {"sv_shaped", "shaped plant Gs = W2 G W1", wc, sv(wc, gs_c), wd, sv(wd, gs_d)},
                    {"sv_loop", "loop gain -G K (output)", wc, sv(wc, l_c), wd, sv(wd, l_d)},
                    {"sv_sensitivity", "output sensitivity S", wc, sv(wc, s_c), wd, sv(wd, s_d)},
                    {"sv_complementary", "complementary sensitivity T", wc, sv(wc, t_c), wd,
                     sv(wd, t_d)}});

  std::ofstream(dir / "report.json") << j.dump(2) << "\n";
  std::ofstream(dir / header_file_name(r)) << generate_header(r);

  std::ostringstream md;
  const auto& c = j["continuous"];
  const auto& d = j["discrete"];
  md << "# H∞ loop-shaping design `" << r.spec.name << "`\n\n"
     << "Generated by `spinhold synth`. Plant: rate-error model about G in angular-momentum state "
        "(A = [H]× I⁻¹ − [ω]×, B = 1, C = I⁻¹), W1 = W·(s+a)/s with the "
     << (r.spec.diagonalizer == Diagonalizer::kSvd ? "SVD (align) " : "inertia ")
     << "diagonaliser, ωc = " << fmt(r.spec.crossover_radps) << " rad/s, a = "
     << fmt(r.spec.integral_corner_radps) << " rad/s, T = " << fmt(r.spec.sample_time_s)
     << " s, γ factor " << fmt(r.spec.gamma_factor) << ", computation delay "
     << (r.spec.computation_delay ? "modelled" : "not modelled") << ".\n\n"
     << "| quantity | continuous | discrete ("
     << (r.spec.weight_discretisation == WeightDiscretisation::kTustin ? "ZOH plant, Tustin W1"
                                                                       : "ZOH shaped plant")
     << ") |\n|---|---|---|\n"
     << "| γ_min | " << fmt(c["gamma_min"], 10) << " | " << fmt(d["gamma_min"], 10) << " |\n"
     << "| ε_max = 1/γ_min | " << fmt(c["epsilon_max"], 10) << " | " << fmt(d["epsilon_max"], 10) << " |\n"
     << "| γ used | " << fmt(c["gamma"], 10) << " | " << fmt(d["gamma"], 10) << " |\n"
     << "| achieved ‖N‖∞ | " << fmt(c["hinf_norm_N"], 10) << " | " << fmt(d["hinf_norm_N"], 10) << " |\n"
     << "| b = 1/‖N‖∞ | " << fmt(c["b_margin"], 10) << " | " << fmt(d["b_margin"], 10) << " |\n"
     << "| controller order (δω → τ) | " << c["controller_order"] << " | " << d["controller_order"] << " |\n"
     << "| X: rcond, rel. residual | " << fmt(c["riccati"]["rcond_x"], 3) << ", "
     << fmt(c["riccati"]["relative_residual_x"], 3) << " | " << fmt(d["riccati"]["rcond_x"], 3) << ", "
     << fmt(d["riccati"]["relative_residual_x"], 3) << " |\n"
     << "| Z: rcond, rel. residual | " << fmt(c["riccati"]["rcond_z"], 3) << ", "
     << fmt(c["riccati"]["relative_residual_z"], 3) << " | " << fmt(d["riccati"]["rcond_z"], 3) << ", "
     << fmt(d["riccati"]["relative_residual_z"], 3) << " |\n\n";

  md << "## Closed-loop poles\n\nContinuous (s):\n\n| Re | Im |\n|---|---|\n";
  for (const auto& p : c["closed_loop_poles"]) {
    md << "| " << fmt(p["re"]) << " | " << fmt(p["im"]) << " |\n";
  }
  md << "\nDiscrete (z), with the equivalent s = ln z / T:\n\n| abs z | Re(ln z / T) | Im(ln z / T) |\n|---|---|---|\n";
  for (const auto& p : d["closed_loop_poles"]) {
    md << "| " << fmt(p["abs_z"], 12) << " | " << fmt(p["ln_z_over_T_re"]) << " | " << fmt(p["ln_z_over_T_im"]) << " |\n";
  }
  md << "\n## Margins (physical loop, negative-feedback convention L = −GK)\n\n"
     << "Loop at a time (the other two loops closed). Gain margins are signed loop-gain factors: "
        "the loop stays stable for gains between the lower (a reduction, −∞ if none) and the upper "
        "(an increase, +∞ if none) margin; an open-loop-unstable loop has a finite lower margin. "
        "Disk margin symmetric (σ = 0): gains within ± the disk GM.\n\n"
     << "| loop | GM lower [dB] | GM upper [dB] | PM [deg] | crossover [rad/s] | disk α | disk GM [dB] | disk PM [deg] |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  const char* axes[3] = {"x", "y", "z"};
  auto row = [&](const std::string& name, const nlohmann::json& m) {
    auto v = [](const nlohmann::json& x) {
      return x.is_string() ? (x.get<std::string>() == "-inf" ? std::string("−∞") : std::string("+∞"))
                           : fmt(x.get<double>(), 4);
    };
    md << "| " << name << " | " << v(m["gain_margin_lower_db"]) << " | " << v(m["gain_margin_upper_db"])
       << " | " << v(m["phase_margin_deg"]) << " | "
       << v(m["crossover_radps"]) << " | " << v(m["disk_alpha"]) << " | " << v(m["disk_gain_margin_db"])
       << " | " << v(m["disk_phase_margin_deg"]) << " |\n";
  };
  for (const char* kind : {"continuous", "discrete"}) {
    for (const char* side : {"input", "output"}) {
      for (int i = 0; i < 3; ++i) {
        row(std::string(kind) + " " + side + " " + axes[i], j["margins"][kind][side][static_cast<std::size_t>(i)]);
      }
    }
  }
  md << "\nMulti-loop disk margin bound (σ-based, conservative): input α ≥ "
     << fmt(j["margins"]["discrete"]["multiloop_disk_alpha_input_sigma_bound"], 4) << ", output α ≥ "
     << fmt(j["margins"]["discrete"]["multiloop_disk_alpha_output_sigma_bound"], 4) << " (discrete).\n\n"
     << "## Checks\n\n"
     << "| check | value |\n|---|---|\n";
  for (const auto& [k, v] : j["checks"].items()) {
    md << "| " << k << " (max relative difference on a frequency grid) | " << fmt(v.get<double>(), 3) << " |\n";
  }
  md << "| continuous poles vs observer ∪ state-feedback poles | " << fmt(c["poles_partition_distance"], 3) << " |\n"
     << "| discrete poles vs observer ∪ state-feedback poles | " << fmt(d["poles_partition_distance"], 3) << " |\n"
     << "| inertia dispersions ±20 % (seed 20261212): stable | " << j["robustness"]["stable"] << " / "
     << j["robustness"]["samples"] << " (worst |z| " << fmt(j["robustness"]["worst_spectral_radius"], 9) << ") |\n\n"
     << "## Plots\n\n"
     << "![G](sv_plant.png)\n![Gs](sv_shaped.png)\n![L](sv_loop.png)\n![S](sv_sensitivity.png)\n"
     << "![T](sv_complementary.png)\n";
  std::ofstream(dir / "report.md") << md.str();
}

}  // namespace spinhold::synth
