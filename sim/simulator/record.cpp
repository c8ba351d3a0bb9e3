#include "sim/simulator/record.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace spinhold::simulator {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798154814105;

void num(std::ostream& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ",%.17g", v);
  out << buf;
}
void vec(std::ostream& out, const Vec3& v) {
  for (int i = 0; i < 3; ++i) num(out, v[i]);
}
void inertia(std::ostream& out, const Mat3& m) {
  num(out, m(0, 0)); num(out, m(1, 1)); num(out, m(2, 2));
  num(out, m(0, 1)); num(out, m(0, 2)); num(out, m(1, 2));
}

}  // namespace

void write_csv_header(std::ostream& out) {
  // <quantity>[_<qualifier>]_<unit>[_<component>], as `spinhold massprops` names its columns;
  // counts, flags and enums have no unit.
  out << "cycle,t_s,omega_radps_x,omega_radps_y,omega_radps_z,"
         "omega_ref_radps_x,omega_ref_radps_y,omega_ref_radps_z,"
         "rate_error_radps_x,rate_error_radps_y,rate_error_radps_z,rate_error_norm_radps,"
         "attitude_error_deg,"
         "torque_command_Nm_x,torque_command_Nm_y,torque_command_Nm_z,"
         "torque_applied_Nm_x,torque_applied_Nm_y,torque_applied_Nm_z,"
         "torque_ff_ideal_Nm_x,torque_ff_ideal_Nm_y,torque_ff_ideal_Nm_z,saturated,"
         "inertia_G_true_kgm2_xx,inertia_G_true_kgm2_yy,inertia_G_true_kgm2_zz,"
         "inertia_G_true_kgm2_xy,inertia_G_true_kgm2_xz,inertia_G_true_kgm2_yz,"
         "barycenter_true_m_x,barycenter_true_m_y,barycenter_true_m_z,mass_true_kg,"
         "inertia_G_est_kgm2_xx,inertia_G_est_kgm2_yy,inertia_G_est_kgm2_zz,"
         "inertia_G_est_kgm2_xy,inertia_G_est_kgm2_xz,inertia_G_est_kgm2_yz,"
         "barycenter_est_m_x,barycenter_est_m_y,barycenter_est_m_z,mass_est_kg,"
         "density_scale_est,mode,fault_bits\n";
}

void write_csv_row(std::ostream& out, const CycleRecord& r) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%lld,%.17g", static_cast<long long>(r.cycle), r.t_s);
  out << buf;
  const Vec3 err = r.omega_radps - r.omega_ref_radps;
  vec(out, r.omega_radps);
  vec(out, r.omega_ref_radps);
  vec(out, err);
  num(out, err.norm());
  num(out, r.attitude_error_rad * kRadToDeg);
  vec(out, r.command_Nm);
  vec(out, r.applied_Nm);
  vec(out, r.feedforward_ideal_Nm);
  out << ',' << (r.saturated ? 1 : 0);
  inertia(out, r.inertia_true_kgm2);
  vec(out, r.cg_true_m);
  num(out, r.mass_true_kg);
  inertia(out, r.inertia_est_kgm2);
  vec(out, r.cg_est_m);
  num(out, r.mass_est_kg);
  num(out, r.density_scale_est);
  out << ',' << r.mode << ',' << r.fault_bits << '\n';
}

double SummaryBuilder::rms_error_radps() const {
  return n_ > 0 ? std::sqrt(sum_sq_err_ / n_) : 0.0;
}

nlohmann::json SummaryBuilder::to_json(const nlohmann::json& extra) const {
  nlohmann::json j;
  j["cycles"] = n_;
  j["duration_s"] = n_ * dt_;
  j["omega0_norm_radps"] = w0_;
  j["rate_error"] = {{"peak_radps", peak_err_},
                     {"peak_rel", peak_err_ / w0_},
                     {"peak_t_s", peak_err_t_},
                     {"rms_radps", rms_error_radps()},
                     {"rms_rel", rms_error_radps() / w0_}};
  j["attitude_error_deg"] = {{"peak", peak_att_ * kRadToDeg}, {"final", final_att_ * kRadToDeg}};
  j["angular_impulse_Nms"] = {{"applied", impulse_}, {"ideal_feedforward", impulse_ff_}};
  j["peak_applied_torque_Nm"] = peak_applied_;
  j["time_saturated_s"] = saturated_s_;
  nlohmann::json tr = nlohmann::json::array();
  for (const auto& t : transitions_) tr.push_back({{"t_s", t.t_s}, {"from", t.from}, {"to", t.to}});
  j["mode_transitions"] = tr;
  j.update(extra);
  return j;
}

std::string format_summary_table(const nlohmann::json& s) {
  std::ostringstream o;
  char line[160];
  auto row = [&](const char* name, const std::string& value) {
    std::snprintf(line, sizeof line, "  %-34s %s\n", name, value.c_str());
    o << line;
  };
  auto g = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  const auto& e = s.at("rate_error");
  row("simulated time [s]", g(s.at("duration_s").get<double>()));
  row("cycles", std::to_string(s.at("cycles").get<int>()));
  row("peak |w - w_ref| [rad/s]", g(e.at("peak_radps").get<double>()));
  row("peak |w - w_ref| / |w0|", g(e.at("peak_rel").get<double>()));
  row("rms |w - w_ref| / |w0|", g(e.at("rms_rel").get<double>()));
  row("peak attitude error [deg]", g(s.at("attitude_error_deg").at("peak").get<double>()));
  row("angular impulse used [N m s]", g(s.at("angular_impulse_Nms").at("applied").get<double>()));
  row("ideal feed-forward impulse [N m s]",
      g(s.at("angular_impulse_Nms").at("ideal_feedforward").get<double>()));
  row("peak applied torque [N m]", g(s.at("peak_applied_torque_Nm").get<double>()));
  row("time saturated [s]", g(s.at("time_saturated_s").get<double>()));
  row("mode transitions", std::to_string(s.at("mode_transitions").size()));
  for (const char* k : {"overruns", "frames_lost", "e2e_errors"})
    if (s.contains(k)) row(k, std::to_string(s.at(k).get<long long>()));
  if (s.contains("round_trip_us")) {
    const auto& r = s.at("round_trip_us");
    row("tick->command p50/p99/max [us]", g(r.at("p50").get<double>()) + " / " +
                                             g(r.at("p99").get<double>()) + " / " +
                                             g(r.at("max").get<double>()));
  }
  if (s.contains("wall_time_s")) row("wall time [s]", g(s.at("wall_time_s").get<double>()));
  return o.str();
}

void write_plots(const std::string& dir) {
  const std::string script = dir + "/plots.gp";
  {
    std::ofstream gp(script);
    if (!gp) throw std::runtime_error("cannot write " + script);
    // Columns by name (the CSV header); one gnuplot process draws all three files. Truth solid
    // and thin, estimates dashed and drawn over it; each figure has an error panel below.
    gp << R"(set datafile separator ','
set datafile columnheaders
set terminal pngcairo size 1200,800 noenhanced font ',10'
set key outside right
set grid
set autoscale xfix
set linetype 1 lc rgb '#0072b2' lw 1.5
set linetype 2 lc rgb '#d55e00' lw 1.5
set linetype 3 lc rgb '#009e73' lw 1.5
set linetype 4 lc rgb '#000000' lw 2
ax = 'x y z'
set lmargin 12
set rmargin 20

set output 'rate_error.png'
set title 'rate error w - w_ref'
set xlabel 'time [s]'
set ylabel 'rad/s'
plot for [i=1:3] 'timeseries.csv' using 't_s':'rate_error_radps_'.word(ax, i) with lines lt i title word(ax, i), \
     '' using 't_s':'rate_error_norm_radps' with lines lt 4 title '|w - w_ref|'

set output 'torque.png'
set multiplot layout 2,1
set title 'torque: commanded (solid), applied (dotted), ideal feed-forward (dashed)'
unset xlabel
set ylabel 'N m'
plot for [i=1:3] 'timeseries.csv' using 't_s':'torque_command_Nm_'.word(ax, i) with lines lt i title 'command '.word(ax, i), \
     for [i=1:3] '' using 't_s':'torque_applied_Nm_'.word(ax, i) with lines lt i dashtype (2,4) title 'applied '.word(ax, i), \
     for [i=1:3] '' using 't_s':'torque_ff_ideal_Nm_'.word(ax, i) with lines lt i lw 3 dashtype (12,8) title 'ideal ff '.word(ax, i)
set title 'command - ideal feed-forward'
set xlabel 'time [s]'
plot for [i=1:3] 'timeseries.csv' using 't_s':(column('torque_command_Nm_'.word(ax, i)) - column('torque_ff_ideal_Nm_'.word(ax, i))) with lines lt i title word(ax, i)
unset multiplot

set output 'inertia.png'
set multiplot layout 2,1
set title 'inertia about G: true (solid), estimated (dashed)'
unset xlabel
set ylabel 'kg m^2'
c = 'xx yy zz'
plot for [i=1:3] 'timeseries.csv' using 't_s':'inertia_G_true_kgm2_'.word(c, i) with lines lt i title 'true I_'.word(c, i), \
     for [i=1:3] '' using 't_s':'inertia_G_est_kgm2_'.word(c, i) with lines lt i lw 3 dashtype (12,8) title 'est I_'.word(c, i)
set title 'relative estimation error (est - true) / true'
set xlabel 'time [s]'
set ylabel '1'
plot for [i=1:3] 'timeseries.csv' using 't_s':((column('inertia_G_est_kgm2_'.word(c, i)) - column('inertia_G_true_kgm2_'.word(c, i))) / column('inertia_G_true_kgm2_'.word(c, i))) with lines lt i title 'I_'.word(c, i), \
     '' using 't_s':((column('mass_est_kg') - column('mass_true_kg')) / column('mass_true_kg')) with lines lt 4 title 'mass'
unset multiplot
)";
  }
  const std::string cmd = "cd '" + dir + "' && gnuplot plots.gp 2> plots.log";
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    throw std::runtime_error("gnuplot failed (exit " + std::to_string(rc) + "), see " + dir +
                             "/plots.log; is gnuplot-nox installed?");
}

}  // namespace spinhold::simulator
