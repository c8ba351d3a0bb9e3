#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim/synth/output.hpp"
#include "sim/synth/parallel.hpp"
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

// The physical loop of plant G and controller K (positive feedback u = K y), both 3 × 3. The
// margins take the responses from freq() (an LU per ω): their low-frequency crossings, at
// |L| ~ 1e6 next to the integrators, need its accuracy (see FrequencyResponse).
struct Loop {
  const StateSpace& plant;
  const StateSpace& controller;
  Loop(const StateSpace& g, const StateSpace& k) : plant(g), controller(k) {
    if (g.inputs() != 3 || g.outputs() != 3 || k.inputs() != 3 || k.outputs() != 3) {
      throw std::logic_error("margins: plant and controller must be 3 x 3 (three spin axes)");
    }
  }
  [[nodiscard]] Eigen::Matrix3cd g(double w) const { return freq(plant, w); }
  [[nodiscard]] Eigen::Matrix3cd k(double w) const { return freq(controller, w); }
  // Sensitivity at the plant input (at_input) or output of the negative-feedback loop
  // L = −KG / −GK.
  [[nodiscard]] Eigen::Matrix3cd sens(double w, bool at_input) const {
    const Eigen::Matrix3cd gj = g(w);
    const Eigen::Matrix3cd kj = k(w);
    return (Eigen::Matrix3cd::Identity() - (at_input ? Eigen::Matrix3cd(kj * gj) : Eigen::Matrix3cd(gj * kj)))
        .inverse();
  }
  // Loop i alone with the other two closed: 1/S_ii − 1.
  [[nodiscard]] cd loop_at_a_time(double w, bool at_input, int i) const { return 1.0 / sens(w, at_input)(i, i) - 1.0; }
};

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
LoopMargins scalar_margins(const Loop& loop, bool at_input, int i, const std::vector<double>& ws,
                           const std::vector<Eigen::Matrix3cd>& s_grid) {
  LoopMargins m;
  m.gain_margin_lower_db = -kInf;
  m.gain_margin_upper_db = kInf;
  m.phase_margin_deg = kInf;
  auto l = [&](double w) { return loop.loop_at_a_time(w, at_input, i); };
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
  if (loop.plant.discrete()) {
    crossing(l(kPi / loop.plant.ts));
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

// Gnuplot data block $<kind><index>: ω, then σ_i in dB.
void write_block(std::ostream& f, char kind, std::size_t index, const std::vector<double>& ws,
                 const std::vector<Eigen::Vector3d>& sv) {
  f << "$" << kind << index << " << EOD\n";
  // std::to_chars writes what %.9g would, without printf's locale and format parsing.
  auto put = [&f](const double v) {
    char buf[32];
    f.write(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9).ptr - buf);
  };
  for (std::size_t i = 0; i < ws.size(); ++i) {
    put(ws[i]);
    for (Index j = 0; j < sv[i].size(); ++j) {
      f << ' ';
      put(db(std::max(sv[i](j), 1e-300)));
    }
    f << "\n";
  }
  f << "EOD\n";
}

// The settings every plot of the run shares (sent when gnuplot starts), after the terminal.
const char* const kPlotSettings =
    "set logscale x\nset grid\nset key outside right\n"
    "set xlabel 'frequency [rad/s]'\nset ylabel 'singular values [dB]'\nset format x '1e%T'\n"
    // s1..s3 in three distinct colours; continuous wide and translucent, discrete thin and
    // dashed (dashtype renders in svg and pngcairo) on top, so both stay visible where they coincide.
    "set linetype 1 lc rgb '#0072b2'\nset linetype 2 lc rgb '#d55e00'\n"
    "set linetype 3 lc rgb '#009e73'\n"
    "set linetype 4 lc rgb '#990072b2'\nset linetype 5 lc rgb '#99d55e00'\n"
    "set linetype 6 lc rgb '#99009e73'\n";

// One singular-value plot as gnuplot commands: continuous (solid) and discrete (dashed)
// curves on their grids, data inline.
std::string sv_plot(const std::filesystem::path& dir, const char* ext, std::size_t index, const std::string& stem,
                    const std::string& title, const std::vector<double>& wc,
                    const std::vector<Eigen::Vector3d>& sv_c, const std::vector<double>& wd,
                    const std::vector<Eigen::Vector3d>& sv_d) {
  std::ostringstream f;
  write_block(f, 'c', index, wc, sv_c);
  write_block(f, 'd', index, wd, sv_d);
  const double w_lo = std::min(wc.front(), wd.front());
  const double w_hi = std::max(wc.back(), wd.back());
  f << "set output '" << (dir / (stem + "." + ext)).string() << "'\n"
    << "set title '" << title << "'\n"
    << "set xrange [" << w_lo << ":" << w_hi << "]\n"
    << "plot";
  for (int j = 0; j < 3; ++j) {
    f << (j == 0 ? " " : ", ") << "$c" << index << " using 1:" << j + 2 << " with lines lt " << j + 4
      << " lw 5 title 'continuous s" << j + 1 << "'";
  }
  for (int j = 0; j < 3; ++j) {
    f << ", $d" << index << " using 1:" << j + 2 << " with lines lt " << j + 1
      << " lw 1.5 dashtype (10,5) title 'discrete s" << j + 1 << "'";
  }
  f << "\n";
  return f.str();
}

// The five plots' singular values on one grid: G, Gs, the loop gain −GK and S, T at the
// output. Each system's responses come from one Hessenberg reduction.
struct PlotCurves {
  std::vector<Eigen::Vector3d> g, gs, l, s, t;
};
PlotCurves plot_curves(const std::vector<double>& ws, const StateSpace& plant, const StateSpace& gs,
                       const StateSpace& k) {
  FrequencyResponse g_response(plant);
  FrequencyResponse k_response(k);
  FrequencyResponse gs_response(gs);
  PlotCurves c;
  auto sv = [](const Eigen::Matrix3cd& m) {
    return Eigen::Vector3d(Eigen::JacobiSVD<Eigen::Matrix3cd>(m).singularValues());
  };
  for (const double w : ws) {
    const Eigen::Matrix3cd gj = g_response(w);
    const Eigen::Matrix3cd kj = k_response(w);
    const Eigen::Matrix3cd lj = -gj * kj;
    const Eigen::Matrix3cd sj = (Eigen::Matrix3cd::Identity() + lj).inverse();
    c.g.push_back(sv(gj));
    c.gs.push_back(sv(gs_response(w)));
    c.l.push_back(sv(lj));
    c.s.push_back(sv(sj));
    c.t.push_back(sv(Eigen::Matrix3cd::Identity() - sj));
  }
  return c;
}

}  // namespace

namespace {

// σ̄(M) = √λmax(MᴴM): the largest singular value to a few ulps without the complex SVD's
// magnitudes (std::abs of a complex is hypot, the SVD's largest cost).
double sigma_max3(const Eigen::Matrix3cd& m) {
  const Eigen::Matrix3cd mhm = m.adjoint() * m;
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3cd>(mhm, Eigen::EigenvaluesOnly).eigenvalues()(2));
}

}  // namespace

MarginReport margins(const StateSpace& g, const StateSpace& k, unsigned threads) {
  MarginReport mr;
  const Loop loop(g, k);
  const double w_lo = 1e-8;
  const double w_hi = g.discrete() ? kPi / g.ts * 0.999999 : 1e3;
  const std::vector<double> ws = log_grid(w_lo, w_hi, 3000);
  // Per ω on the cores: both sensitivities and σ̄(S − T) = σ̄(2S − I) on each side.
  std::vector<Eigen::Matrix3cd> s_in(ws.size()), s_out(ws.size());
  std::vector<double> smt_in(ws.size()), smt_out(ws.size());
  parallel_for(ws.size(), [&](std::size_t j) {
    const Eigen::Matrix3cd gj = loop.g(ws[j]);
    const Eigen::Matrix3cd kj = loop.k(ws[j]);
    s_in[j] = (Eigen::Matrix3cd::Identity() - kj * gj).inverse();
    s_out[j] = (Eigen::Matrix3cd::Identity() - gj * kj).inverse();
    smt_in[j] = sigma_max3(2.0 * s_in[j] - Eigen::Matrix3cd::Identity());
    smt_out[j] = sigma_max3(2.0 * s_out[j] - Eigen::Matrix3cd::Identity());
  }, threads);
  // The six loops (input x, y, z, output x, y, z), each with its own crossings.
  parallel_for(6, [&](std::size_t l) {
    const bool at_input = l < 3;
    const int i = static_cast<int>(l % 3);
    (at_input ? mr.input : mr.output)[i] = scalar_margins(loop, at_input, i, ws, at_input ? s_in : s_out);
  }, threads);
  mr.multiloop_disk_alpha_input = 2.0 / *std::max_element(smt_in.begin(), smt_in.end());
  mr.multiloop_disk_alpha_output = 2.0 / *std::max_element(smt_out.begin(), smt_out.end());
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
  const std::array<std::pair<const StateSpace*, const std::vector<double>*>, 4> other = {
      {{&r.cont.ks_closed_form, &wc}, {&r.cont.ks_slicot, &wc}, {&r.disc.ks_closed_form, &wd},
       {&r.disc.ks_slicot, &wd}}};
  std::array<double, 4> diff{};
  parallel_for(diff.size(), [&](std::size_t i) {
    diff[i] = tf_difference(i < 2 ? r.cont.ks : r.disc.ks, *other[i].first, *other[i].second);
  });
  j["checks"] = {
      {"continuous_observer_vs_closed_form", diff[0]},
      {"continuous_observer_vs_slicot_sb10id", diff[1]},
      {"discrete_observer_vs_walker", diff[2]},
      {"discrete_observer_vs_slicot_sb10zd", diff[3]},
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

const char* extension(const PlotFormat format) { return format == PlotFormat::kPng ? "png" : "svg"; }

Plotter start_plots(const PlotFormat format) {
  const char* terminal = format == PlotFormat::kPng ? "set terminal pngcairo size 900,560 noenhanced font ',10'\n"
                                                    : "set terminal svg size 900,560 noenhanced font ',10' background rgb 'white'\n";
  return Plotter(std::string(terminal) + kPlotSettings);
}

void write_outputs(const SynthResult& r, const std::string& dir_s, const PlotFormat format) {
  Plotter plotter = start_plots(format);
  write_outputs(r, dir_s, plotter, format);
}

void write_outputs(const SynthResult& r, const std::string& dir_s, Plotter& plotter, const PlotFormat format) {
  namespace fs = std::filesystem;
  const fs::path dir(dir_s);
  fs::create_directories(dir);

  // Plots first, so that gnuplot draws them while the report is computed: G, Gs, loop gain,
  // S and T (output side), continuous solid, discrete dashed.
  const std::vector<double> wc = grid(r, false, 300);
  const std::vector<double> wd = grid(r, true, 300);
  const StateSpace pd = sampled_plant(r.plant, r.balance, r.spec.sample_time_s, r.spec.computation_delay);
  {
    std::array<PlotCurves, 2> cd_curves;   // continuous, discrete
    parallel_for(2, [&](std::size_t i) {
      cd_curves[i] = i == 0 ? plot_curves(wc, r.plant, r.cont.gs, r.k_cont) : plot_curves(wd, pd, r.disc.gs, r.k_disc);
    });
    const PlotCurves& c = cd_curves[0];
    const PlotCurves& d = cd_curves[1];
    const char* ext = extension(format);
    plotter.send(sv_plot(dir, ext, 0, "sv_plant", "plant G (torque to rate error)", wc, c.g, wd, d.g));
    plotter.send(sv_plot(dir, ext, 1, "sv_shaped", "shaped plant Gs = W2 G W1", wc, c.gs, wd, d.gs));
    plotter.send(sv_plot(dir, ext, 2, "sv_loop", "loop gain -G K (output)", wc, c.l, wd, d.l));
    plotter.send(sv_plot(dir, ext, 3, "sv_sensitivity", "output sensitivity S", wc, c.s, wd, d.s));
    plotter.send(sv_plot(dir, ext, 4, "sv_complementary", "complementary sensitivity T", wc, c.t, wd, d.t));
  }

  const nlohmann::json j = report_json(r);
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
     << "## Plots\n\n";
  const std::array<std::array<const char*, 2>, 5> plots{{{"G", "sv_plant"}, {"Gs", "sv_shaped"}, {"L", "sv_loop"},
                                                          {"S", "sv_sensitivity"}, {"T", "sv_complementary"}}};
  for (const auto& [label, stem] : plots) {
    md << "![" << label << "](" << stem << "." << extension(format) << ")\n";
  }
  std::ofstream(dir / "report.md") << md.str();
  plotter.finish(dir.string());
}

}  // namespace spinhold::synth
