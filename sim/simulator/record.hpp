#pragma once
// What the simulator records each FSW cycle, and the summary computed from it (SIM-10, SIM-11).
#include <algorithm>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fsw/common/linalg.hpp"

namespace spinhold::simulator {

/// One row of the time series: the state at the start of cycle k (t = k * dt) and what was
/// commanded and applied during [t, t + dt).
struct CycleRecord {
  std::int64_t cycle{0};                ///< k, counted from the first cycle of the run
  double t_s{0.0};
  Vec3 omega_radps{Vec3::Zero()};       ///< true body rate
  Vec3 omega_ref_radps{Vec3::Zero()};   ///< torque-free reference from the true I_G0, omega0
  double attitude_error_rad{0.0};       ///< angle between true and reference attitude
  Vec3 command_Nm{Vec3::Zero()};        ///< decoded FSW command of this cycle
  Vec3 applied_Nm{Vec3::Zero()};        ///< thruster output during this cycle
  Vec3 feedforward_ideal_Nm{Vec3::Zero()};  ///< exact feed-forward with true quantities
  bool saturated{false};
  Mat3 inertia_true_kgm2{Mat3::Zero()};  ///< I_G, true
  Vec3 cg_true_m{Vec3::Zero()};          ///< d_G, true
  double mass_true_kg{0.0};              ///< total mass, true
  Mat3 inertia_est_kgm2{Mat3::Zero()};   ///< I_G as last reported by the FSW
  Vec3 cg_est_m{Vec3::Zero()};
  double mass_est_kg{0.0};               ///< total mass as estimated by the FSW
  double density_scale_est{0.0};         ///< estimated / prior density of the zones crossed
  int mode{0};                           ///< FSW mode as reported in the command frame
  std::uint32_t fault_bits{0};           ///< FSW fault bits as reported in its status
};

/// Writes the CSV header and one line per record, numbers with 17 significant digits so a
/// file compares bit for bit exactly when the trajectories do.
void write_csv_header(std::ostream& out);
void write_csv_row(std::ostream& out, const CycleRecord& r);

struct ModeTransition {
  double t_s;
  int from;
  int to;
};

/// Accumulates the run's figures of merit.
class SummaryBuilder {
 public:
  SummaryBuilder(double dt_s, double omega0_norm_radps) : dt_(dt_s), w0_(omega0_norm_radps) {}
  /// Reads t_s, omega, omega_ref, attitude_error, applied, feedforward_ideal, saturated and
  /// mode of r (the simulator fills only these when it writes no time series). An attitude
  /// error of NaN counts as below the peak so far (the simulator leaves out the angles that
  /// are, all but the last cycle's).
  void add(const CycleRecord& r);
  double peak_attitude_error_rad() const { return peak_att_; }

  double peak_error_radps() const { return peak_err_; }
  double peak_error_rel() const { return peak_err_ / w0_; }
  double rms_error_radps() const;
  int cycles() const { return n_; }
  const std::vector<ModeTransition>& transitions() const { return transitions_; }

  /// The JSON summary; `extra` (counters of the link, timing) is merged in.
  nlohmann::json to_json(const nlohmann::json& extra) const;

 private:
  double dt_, w0_;
  int n_{0};
  double peak_err_{0.0}, peak_err_t_{0.0}, sum_sq_err_{0.0};
  double peak_att_{0.0}, final_att_{0.0};
  double impulse_{0.0}, impulse_ff_{0.0}, saturated_s_{0.0};
  double peak_applied_{0.0};
  int last_mode_{-1};
  std::vector<ModeTransition> transitions_;
};

// Inline: once a cycle, a few dozen instructions.
inline void SummaryBuilder::add(const CycleRecord& r) {
  const double e = (r.omega_radps - r.omega_ref_radps).norm();
  if (e > peak_err_ || n_ == 0) {
    peak_err_ = e;
    peak_err_t_ = r.t_s;
  }
  sum_sq_err_ += e * e;
  if (r.attitude_error_rad > peak_att_) peak_att_ = r.attitude_error_rad;
  final_att_ = r.attitude_error_rad;
  impulse_ += r.applied_Nm.norm() * dt_;
  impulse_ff_ += r.feedforward_ideal_Nm.norm() * dt_;
  if (r.saturated) saturated_s_ += dt_;
  peak_applied_ = std::max(peak_applied_, r.applied_Nm.cwiseAbs().maxCoeff());
  if (n_ > 0 && r.mode != last_mode_) transitions_.push_back({r.t_s, last_mode_, r.mode});
  last_mode_ = r.mode;
  ++n_;
}

/// A few lines for the terminal.
std::string format_summary_table(const nlohmann::json& summary);

/// Writes plots.gp in dir and runs gnuplot on it, producing rate_error.png, torque.png and
/// inertia.png from timeseries.csv. Throws std::runtime_error when gnuplot fails.
void write_plots(const std::string& dir);

}  // namespace spinhold::simulator
