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
  out << "t_s,omega_x_radps,omega_y_radps,omega_z_radps,"
         "omega_ref_x_radps,omega_ref_y_radps,omega_ref_z_radps,"
         "err_x_radps,err_y_radps,err_z_radps,err_norm_radps,attitude_err_deg,"
         "cmd_x_Nm,cmd_y_Nm,cmd_z_Nm,applied_x_Nm,applied_y_Nm,applied_z_Nm,"
         "ff_ideal_x_Nm,ff_ideal_y_Nm,ff_ideal_z_Nm,saturated,"
         "I_true_xx,I_true_yy,I_true_zz,I_true_xy,I_true_xz,I_true_yz,"
         "cg_true_x_m,cg_true_y_m,cg_true_z_m,mass_true_kg,"
         "I_est_xx,I_est_yy,I_est_zz,I_est_xy,I_est_xz,I_est_yz,"
         "cg_est_x_m,cg_est_y_m,cg_est_z_m,mass_est_kg,density_scale_est,mode,fault_bits\n";
}

void write_csv_row(std::ostream& out, const CycleRecord& r) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", r.t_s);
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
    gp << "set datafile separator ','\n"
          "set terminal png size 1200,700\n"
          "set key outside right\n"
          "set grid\n"
          "set xlabel 'time [s]'\n"
          "set output 'rate_error.png'\n"
          "set title 'rate error |w - w_ref|'\n"
          "set ylabel 'rad/s'\n"
          "plot 'timeseries.csv' every ::1 using 1:8 with lines title 'x', '' every ::1 using 1:9 "
          "with lines title 'y', '' every ::1 using 1:10 with lines title 'z', '' every ::1 "
          "using 1:11 with lines lw 2 title '|e|'\n"
          "set output 'torque.png'\n"
          "set title 'torque: commanded (thin) and applied (thick)'\n"
          "set ylabel 'N m'\n"
          "plot for [i=0:2] 'timeseries.csv' every ::1 using 1:(column(13+i)) with lines "
          "title sprintf('cmd %s', word('x y z', i+1)), for [i=0:2] '' every ::1 using "
          "1:(column(16+i)) with lines lw 2 title sprintf('applied %s', word('x y z', i+1)), "
          "for [i=0:2] '' every ::1 using 1:(column(19+i)) with lines dt 2 title "
          "sprintf('ideal ff %s', word('x y z', i+1))\n"
          "set output 'inertia.png'\n"
          "set title 'inertia about G: true (solid) and estimated (dashed)'\n"
          "set ylabel 'kg m^2'\n"
          "plot for [i=0:2] 'timeseries.csv' every ::1 using 1:(column(23+i)) with lines "
          "title sprintf('true I_%s', word('xx yy zz', i+1)), for [i=0:2] '' every ::1 using "
          "1:(column(33+i)) with lines dt 2 lw 2 title sprintf('est I_%s', word('xx yy zz', "
          "i+1))\n";
  }
  const std::string cmd = "cd '" + dir + "' && gnuplot plots.gp 2> plots.log";
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    throw std::runtime_error("gnuplot failed (exit " + std::to_string(rc) + "), see " + dir +
                             "/plots.log; is gnuplot-nox installed?");
}

}  // namespace spinhold::simulator
