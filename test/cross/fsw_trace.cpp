// spinhold_fsw_trace: a deterministic trace of flight computations, printed on one machine and
// compared on another (docs/sdd/cross.md XC-10). The cross build runs the host's trace tool and
// its own (under qemu-user) and checks that every value agrees within a stated tolerance.
//
//   spinhold_fsw_trace                      print the trace, one "name value [scale]" line per value
//   spinhold_fsw_trace --compare FILE [--rel-tol X]
//                                           compare with a trace printed elsewhere; passes if
//                                           every |value - reference| <= X * scale (X = 1e-9)
//
// Values are printed as C99 hex floats (%a), so a trace carries every bit of every double.
// A value's scale is the largest |reference value| of its signal, or, for a value that is a
// small difference of large terms, the size of those terms (printed as the third column).
// This is test code (heap and exceptions allowed); the traced functions are flight code.
#include <algorithm>
#include <array>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fsw/common/linalg.hpp"
#include "fsw/estimator/estimator.hpp"
#include "fsw/feedforward/feedforward.hpp"
#include "fsw/hinf/controller.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"
#include "sim/profiles/reference_case.hpp"
#include "fsw/reference/torque_free.hpp"
#include "test/unit/fsw/estimator/truth.hpp"
#if defined(SPINHOLD_TRACE_TASK)
#include "fsw/can/dictionary.hpp"
#include "fsw/task/config_parser.hpp"
#include "fsw/task/task.hpp"
#endif

namespace {

struct Entry {
  std::string name;  // "<signal>[<index>]"
  double value;
  // Magnitude of the quantities the value is computed from, when larger than the signal's own
  // (a difference of large numbers, e.g. an innovation); 0: the signal's own scale.
  double scale;
};

class Trace {
 public:
  void put(const std::string& signal, int index, double value, double scale = 0.0) {
    entries_.push_back({signal + "[" + std::to_string(index) + "]", value, scale});
  }
  void put(const std::string& signal, int index, const spinhold::Vec3& v) {
    for (int k = 0; k < 3; ++k) put(signal + "." + "xyz"[k], index, v[k]);
  }
  void put(const std::string& signal, int index, const spinhold::Mat3& m) {  // upper triangle
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c) put(signal + "." + "xyz"[r] + "xyz"[c], index, m(r, c));
  }
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

// --- traced sections -------------------------------------------------------------------------

// Rigid-body spin with the shared linear-algebra types: Euler's equations with a small body
// torque, RK4 at the flight sample time. Exercises Eigen's fixed-size products, the 3x3 inverse
// and libm (sin, cos) on the target.
void trace_linalg(Trace& t) {
  using spinhold::Mat3;
  using spinhold::Vec3;
  Mat3 inertia_kgm2;
  inertia_kgm2 << 4.2e9, 1.0e7, -3.0e6,
                  1.0e7, 5.1e9, 2.0e6,
                  -3.0e6, 2.0e6, 6.3e9;
  const Mat3 inverse = inertia_kgm2.inverse();
  const auto omega_dot = [&](const Vec3& w, double time_s) {
    const Vec3 torque_Nm{50.0 * std::sin(0.01 * time_s), -20.0 * std::cos(0.02 * time_s), 5.0};
    return Vec3{inverse * (torque_Nm - spinhold::skew(w) * (inertia_kgm2 * w))};
  };
  Vec3 w_radps{1.0e-4, -2.0e-5, 3.5e-4};
  const double dt_s = 0.1;
  for (int step = 0; step <= 2000; ++step) {
    const double time_s = dt_s * step;
    if (step % 200 == 0) {
      t.put("linalg.omega_radps", step, w_radps);
      t.put("linalg.h_Nms", step, Vec3{inertia_kgm2 * w_radps});
      t.put("linalg.energy_J", step, 0.5 * w_radps.dot(inertia_kgm2 * w_radps));
    }
    const Vec3 k1 = omega_dot(w_radps, time_s);
    const Vec3 k2 = omega_dot(w_radps + 0.5 * dt_s * k1, time_s + 0.5 * dt_s);
    const Vec3 k3 = omega_dot(w_radps + 0.5 * dt_s * k2, time_s + 0.5 * dt_s);
    const Vec3 k4 = omega_dot(w_radps + dt_s * k3, time_s + dt_s);
    w_radps += dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

// The mass-property estimator on the reference case with a prior 30 % too dense and noisy load
// cells (the truth telemetry of the estimator's tests), the torque-free reference from the
// captured spin and the feed-forward torque from the estimate, at the 10 Hz task rate.
bool trace_estimator(Trace& t) {
  namespace est = spinhold::estimator;
  constexpr double kDt_s = 0.1;
  constexpr double kDuration_s = 600.0;
  est::testing::Truth truth;
  est::Estimator estimator;
  if (!truth.init(spinhold::massprops::reference_config(), kDuration_s) ||
      !estimator.init(est::testing::scaled_prior(1.3), est::Config{}, kDt_s).ok()) {
    std::fprintf(stderr, "spinhold_fsw_trace: estimator section: initialisation refused\n");
    return false;
  }
  spinhold::reference::TorqueFree ref = spinhold::reference::make_reference(
      estimator.initial_inertia_kgm2(), spinhold::massprops::thesis_spin_radps());
  est::testing::Noise noise;
  const int cycles = static_cast<int>(kDuration_s / kDt_s);
  for (int k = 1; k <= cycles; ++k) {
    est::DrillSample sample = truth.sample(k * kDt_s);
    sample.stored_kg += noise.normal();
    sample.discarded_kg += noise.normal();
    if (estimator.update(&sample) != est::Status::kOk || !spinhold::reference::propagate(ref, kDt_s)) {
      std::fprintf(stderr, "spinhold_fsw_trace: estimator section: cycle %d refused\n", k);
      return false;
    }
    const spinhold::Vec3 rate_radps = spinhold::reference::rate_radps(ref);
    const spinhold::Vec3 accel_radps2 = spinhold::reference::acceleration_radps2(ref);
    const spinhold::Vec3 torque_Nm =
        spinhold::feedforward::torque_Nm(estimator.mass_state(), rate_radps, accel_radps2);
    if (k % 300 != 0) continue;
    const spinhold::massprops::MassProperties& p = estimator.properties();
    t.put("est.mass_kg", k, p.mass_kg);
    t.put("est.core_mass_kg", k, p.core_mass_kg);
    t.put("est.barycenter_m", k, p.barycenter_m);
    t.put("est.inertia_G_kgm2", k, p.inertia_G_kgm2);
    t.put("est.inertia_G_rate_kgm2ps", k, p.inertia_G_rate_kgm2ps);
    // measured - predicted arrived mass: a difference of two numbers of the size of the mass
    // weighed, whose rounding it inherits.
    t.put("est.h_rel_Nms", k, p.h_rel_Nms);
    t.put("est.h_rel_rate_Nm", k, p.h_rel_rate_Nm);
    t.put("est.innovation_kg", k, estimator.innovation_kg(),
          std::fabs(sample.stored_kg + sample.discarded_kg));
    t.put("est.crossed_density_scale", k, estimator.crossed_density_scale());
    t.put("ref.rate_radps", k, spinhold::reference::rate_radps(ref));
    t.put("ref.energy_J", k, spinhold::reference::kinetic_energy_J(ref));
    // The torque is a small sum of large terms (I w', dI/dt w, w x (I w)): it inherits their
    // rounding, so its scale is the size of those terms.
    const double term_Nm =
        p.inertia_G_kgm2.norm() * (rate_radps.squaredNorm() + accel_radps2.norm()) +
        p.inertia_G_rate_kgm2ps.norm() * rate_radps.norm() + p.h_rel_rate_Nm.norm() +
        rate_radps.norm() * p.h_rel_Nms.norm();
    for (int a = 0; a < 3; ++a) t.put(std::string("ff.torque_Nm.") + "xyz"[a], k, torque_Nm[a], term_Nm);
  }
  return true;
}

// The generated H-infinity controller closing the loop on a rigid body (the reference case's
// initial inertia): initial rate error 1e-4 rad/s per axis and a constant 20 N m disturbance,
// torque limited to +-300 N m (saturates for the first minutes: exercises the anti-windup path).
bool trace_controller(Trace& t) {
  namespace hinf = spinhold::hinf;
  using spinhold::Mat3;
  using spinhold::Vec3;
  const hinf::Design& design = hinf::generated::kReference;
  spinhold::massprops::Model model;
  if (hinf::check_design(design) != hinf::Status::kOk ||
      !model.init(spinhold::massprops::reference_config()).ok()) {
    std::fprintf(stderr, "spinhold_fsw_trace: controller section: initialisation refused\n");
    return false;
  }
  const Mat3 inertia_kgm2 = model.initial().inertia_G_kgm2;
  const Mat3 inverse = inertia_kgm2.inverse();
  const double dt_s = design.sample_time_s;
  spinhold::reference::TorqueFree ref =
      spinhold::reference::make_reference(inertia_kgm2, spinhold::massprops::thesis_spin_radps());
  Vec3 w_radps = spinhold::massprops::thesis_spin_radps() + Vec3::Constant(1e-4);
  const Vec3 disturbance_Nm{20.0, -20.0, 10.0};
  const Vec3 limit_Nm = Vec3::Constant(300.0);
  hinf::State state = hinf::reset();
  for (int k = 0; k <= 3000; ++k) {
    const Vec3 error_radps = w_radps - spinhold::reference::rate_radps(ref);
    hinf::State next;
    hinf::Output out;
    if (hinf::step(design, state, error_radps, limit_Nm, next, out) != hinf::Status::kOk) {
      std::fprintf(stderr, "spinhold_fsw_trace: controller section: step %d refused\n", k);
      return false;
    }
    state = next;
    if (k % 100 == 0) {
      // omega - omega_ref: a difference of rates of the size of the spin, whose rounding it
      // inherits.
      for (int a = 0; a < 3; ++a)
        t.put(std::string("ctl.rate_error_radps.") + "xyz"[a], k, error_radps[a], w_radps.norm());
      t.put("ctl.torque_Nm", k, out.torque_Nm);
      t.put("ctl.unsaturated_torque_Nm", k, out.unsaturated_torque_Nm);
      t.put("ctl.saturated_axes", k, static_cast<double>(out.saturated_axes));
    }
    // Plant over one period with the torque held (zero-order hold), RK4 in four sub-steps.
    const Vec3 torque_Nm = out.torque_Nm + disturbance_Nm;
    const auto w_dot = [&](const Vec3& w) {
      return Vec3{inverse * (torque_Nm - w.cross(inertia_kgm2 * w))};
    };
    const double h_s = dt_s / 4.0;
    for (int sub = 0; sub < 4; ++sub) {
      const Vec3 k1 = w_dot(w_radps);
      const Vec3 k2 = w_dot(w_radps + 0.5 * h_s * k1);
      const Vec3 k3 = w_dot(w_radps + 0.5 * h_s * k2);
      const Vec3 k4 = w_dot(w_radps + h_s * k3);
      w_radps += h_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    if (!spinhold::reference::propagate(ref, dt_s)) {
      std::fprintf(stderr, "spinhold_fsw_trace: controller section: reference refused\n");
      return false;
    }
  }
  return true;
}

#if defined(SPINHOLD_TRACE_TASK)
// The flight task itself, cycle by cycle through its CAN frames (codec, E2E, faults, modes,
// estimator, reference, feed-forward, controller): the reference scenario's FSW configuration
// with a prior 30 % too dense, a 15 s standby (spin capture), then a 600 s extraction. The
// plant is the exact variable-mass rigid body d/dt(I w + h) = tau - w x (I w + h) with the
// truth mass properties, driven by the torque decoded from the task's command frame.
bool trace_task(Trace& t) {
  namespace est = spinhold::estimator;
  namespace can = spinhold::can;
  using spinhold::Mat3;
  using spinhold::Vec3;
  constexpr double kDt_s = 0.1;
  constexpr double kDuration_s = 600.0;
  constexpr int kStandbyCycles = 150;
  const std::string path = std::string(SPINHOLD_SOURCE_DIR) + "/sim/fsw-config/reference.cfg";
  std::vector<char> text;
  if (FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.insert(text.end(), buf, buf + n);
    std::fclose(f);
  }
  spinhold::task::FswConfig cfg;
  spinhold::task::ConfigError err;
  if (text.empty() || !spinhold::task::parse_config(text.data(), text.size(), cfg, err)) {
    std::fprintf(stderr, "spinhold_fsw_trace: task section: %s: line %d %s: %s\n", path.c_str(),
                 err.line, err.key, err.reason);
    return false;
  }
  for (int b = 0; b < cfg.prior.body.box_count; ++b)
    cfg.prior.body.boxes[static_cast<std::size_t>(b)].density_kgpm3 *= 1.3;
  auto state = std::make_unique<spinhold::task::State>();
  est::testing::Truth truth;
  if (spinhold::task::init(*state, cfg, spinhold::hinf::generated::kReference).status !=
          spinhold::task::InitStatus::kOk ||
      !truth.init(spinhold::massprops::reference_config(), kDuration_s)) {
    std::fprintf(stderr, "spinhold_fsw_trace: task section: initialisation refused\n");
    return false;
  }
  // Plant: angular velocity from the truth mass properties at time te of the extraction.
  const auto w_dot = [&](double te_s, const Vec3& w, const Vec3& torque_Nm) {
    const spinhold::massprops::MassProperties p = truth.props(std::max(te_s, 0.0));
    const Mat3& inertia = p.inertia_G_kgm2;
    const Vec3 h_total = inertia * w + p.h_rel_Nms;
    const Vec3 rhs = torque_Nm - p.inertia_G_rate_kgm2ps * w - p.h_rel_rate_Nm - w.cross(h_total);
    return Vec3{inertia.ldlt().solve(rhs)};
  };
  Vec3 w_radps = spinhold::massprops::thesis_spin_radps();
  Vec3 torque_Nm = Vec3::Zero();
  can::E2eP01ProtectState rate_tx, drill_tx, ground_tx;
  est::testing::Noise noise;
  const int cycles = kStandbyCycles + static_cast<int>(kDuration_s / kDt_s);
  for (int k = 0; k < cycles; ++k) {
    const double te_s = (k - kStandbyCycles) * kDt_s;  // extraction time, < 0 in standby
    can::RateTelemetry rate;
    rate.sample = static_cast<std::uint32_t>(k);
    // One statement per draw: the order in which function arguments are evaluated is
    // unspecified (GCC evaluates them in a different order on x86-64 and ARM).
    Vec3 gyro_noise_radps;
    for (int a = 0; a < 3; ++a) gyro_noise_radps[a] = 1e-8 * noise.normal();
    rate.rate_radps = w_radps + gyro_noise_radps;
    can::DrillTelemetry drill;
    drill.sample = static_cast<std::uint32_t>(k);
    const est::DrillSample d = truth.sample(std::max(te_s, 0.0));
    drill.state = te_s < 0.0 ? can::DrillState::kIdle : can::DrillState::kExtracting;
    drill.core_bottom_pos_m = d.core_bottom_z_m;
    drill.core_bottom_rate_mps = d.core_bottom_rate_mps;
    drill.stored_mass_kg = std::max(d.stored_kg + 0.5 * noise.normal(), 0.0);
    drill.discarded_mass_kg = std::max(d.discarded_kg + 0.5 * noise.normal(), 0.0);
    can::GroundCommand ground;
    ground.sequence = static_cast<std::uint32_t>(k);
    std::array<can::CanFrame, 3> rx{};
    std::array<can::CanFrame, spinhold::task::kTxFrames> tx{};
    int tx_count = 0;
    can::TorqueCommand command;
    if (!can::encode_protected(rate, rate_tx, rx[0]).ok() ||
        !can::encode_protected(drill, drill_tx, rx[1]).ok() ||
        !can::encode_protected(ground, ground_tx, rx[2]).ok()) {
      std::fprintf(stderr, "spinhold_fsw_trace: task section: cycle %d: encode refused\n", k);
      return false;
    }
    const spinhold::task::Outputs out = spinhold::task::cycle(
        *state, rx.data(), static_cast<int>(rx.size()), static_cast<std::uint32_t>(k), 0, false,
        tx, tx_count);
    if (tx_count < 1 || !can::decode(tx[0], command).ok()) {
      std::fprintf(stderr, "spinhold_fsw_trace: task section: cycle %d: no torque command\n", k);
      return false;
    }
    torque_Nm = command.torque_Nm;
    if (k % 50 == 0) {
      const spinhold::task::Telemetry& tm = out.telemetry;
      t.put("task.mode", k, static_cast<double>(out.mode));
      t.put("task.faults_active", k, static_cast<double>(out.faults_active));
      t.put("task.command_Nm", k, torque_Nm);
      t.put("task.torque_ff_Nm", k, tm.torque_ff_Nm);
      t.put("task.torque_fb_Nm", k, tm.torque_fb_Nm);
      t.put("task.rate_ref_radps", k, tm.rate_ref_radps);
      t.put("task.mass_kg", k, tm.mass_kg);
      t.put("task.inertia_G_kgm2", k, tm.inertia_G_kgm2);
      t.put("task.density_scale", k, tm.density_scale);
      for (int a = 0; a < 3; ++a)  // omega - omega_ref: scale is the spin
        t.put(std::string("task.rate_error_radps.") + "xyz"[a], k,
              w_radps[a] - tm.rate_ref_radps[a], w_radps.norm());
    }
    // Plant over one period, torque held, RK4 in four sub-steps.
    const double h_s = kDt_s / 4.0;
    for (int sub = 0; sub < 4; ++sub) {
      const double ts = te_s + sub * h_s;
      const Vec3 k1 = w_dot(ts, w_radps, torque_Nm);
      const Vec3 k2 = w_dot(ts + 0.5 * h_s, w_radps + 0.5 * h_s * k1, torque_Nm);
      const Vec3 k3 = w_dot(ts + 0.5 * h_s, w_radps + 0.5 * h_s * k2, torque_Nm);
      const Vec3 k4 = w_dot(ts + h_s, w_radps + h_s * k3, torque_Nm);
      w_radps += h_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  return true;
}
#endif

bool make_trace(Trace& t) {
  trace_linalg(t);
  if (!trace_estimator(t) || !trace_controller(t)) return false;
#if defined(SPINHOLD_TRACE_TASK)
  if (!trace_task(t)) return false;
#endif
  return true;
}

// --- compare ---------------------------------------------------------------------------------

std::string signal_of(const std::string& name) { return name.substr(0, name.find('[')); }

// Distance in units in the last place between two finite doubles of any sign.
std::uint64_t ulp_distance(double a, double b) {
  const auto ordered = [](double x) {
    std::int64_t i;
    std::memcpy(&i, &x, sizeof i);
    return i < 0 ? INT64_MIN - i : i;
  };
  const std::int64_t ia = ordered(a);
  const std::int64_t ib = ordered(b);
  return ia > ib ? static_cast<std::uint64_t>(ia) - static_cast<std::uint64_t>(ib)
                 : static_cast<std::uint64_t>(ib) - static_cast<std::uint64_t>(ia);
}

bool read_trace(const char* path, std::vector<Entry>& out) {
  FILE* f = std::fopen(path, "r");
  if (f == nullptr) {
    std::fprintf(stderr, "spinhold_fsw_trace: cannot open reference trace %s: %s\n", path,
                 std::strerror(errno));
    return false;
  }
  char text[512];
  int line = 0;
  bool ok = true;
  while (ok && std::fgets(text, sizeof text, f) != nullptr) {
    ++line;
    char name[256];
    char number[64];
    char scale[64] = "0";
    const int n = std::sscanf(text, "%255s %63s %63s", name, number, scale);
    char* end_v = nullptr;
    char* end_s = nullptr;
    const double v = (n >= 2) ? std::strtod(number, &end_v) : 0.0;
    const double sc = std::strtod(scale, &end_s);
    if (n < 2 || *end_v != '\0' || end_v == number || *end_s != '\0' || end_s == scale) {
      std::fprintf(stderr, "spinhold_fsw_trace: %s line %d: expected 'name value [scale]'\n",
                   path, line);
      ok = false;
    } else {
      out.push_back({name, v, sc});
    }
  }
  std::fclose(f);
  return ok;
}

// Agreement of one group of signals ("est", "ff", ...) with the reference.
struct Agreement {
  std::size_t values{0};
  std::size_t identical{0};
  std::uint64_t max_ulp{0};  // over values of the same sign
  double max_scaled{0.0};  // largest |diff| / scale
  std::string worst{"-"};
};

int compare(const std::vector<Entry>& mine, const char* path, double rel_tol) {
  std::vector<Entry> ref;
  if (!read_trace(path, ref)) return 2;
  if (ref.size() != mine.size()) {
    std::fprintf(stderr, "FAIL: reference %s has %zu values, this build %zu\n", path, ref.size(),
                 mine.size());
    return 1;
  }
  std::map<std::string, double> scale;  // per signal: the largest |reference value|
  for (const Entry& e : ref) {
    double& s = scale[signal_of(e.name)];
    s = std::fmax(s, std::fabs(e.value));
  }
  std::map<std::string, Agreement> groups;
  int failures = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const Entry& r = ref[i];
    const Entry& m = mine[i];
    if (r.name != m.name) {
      std::fprintf(stderr, "FAIL: value %zu is %s here but %s in the reference\n", i,
                   m.name.c_str(), r.name.c_str());
      return 1;
    }
    if (!std::isfinite(m.value) || !std::isfinite(r.value)) {
      std::fprintf(stderr, "FAIL: %s not finite (here %a, reference %a)\n", m.name.c_str(),
                   m.value, r.value);
      ++failures;
      continue;
    }
    Agreement& g = groups[r.name.substr(0, r.name.find('.'))];
    ++g.values;
    if (std::memcmp(&r.value, &m.value, sizeof(double)) == 0) ++g.identical;
    // ulp only where it means something: both values non-zero with the same sign.
    if (r.value * m.value > 0.0) g.max_ulp = std::max(g.max_ulp, ulp_distance(r.value, m.value));
    const double s = std::fmax(scale[signal_of(r.name)], std::fabs(r.scale));
    const double d = (s > 0.0) ? std::fabs(m.value - r.value) / s : 0.0;
    if (d > g.max_scaled) {
      g.max_scaled = d;
      g.worst = r.name;
    }
    if (d > rel_tol) {
      std::fprintf(stderr, "FAIL: %s here %.17g, reference %.17g: |diff|/scale %.3g > %.3g\n",
                   r.name.c_str(), m.value, r.value, d, rel_tol);
      ++failures;
    }
  }
  std::printf("compared %zu values with %s, tolerance |diff| <= %.3g x signal scale\n",
              ref.size(), path, rel_tol);
  std::printf("%-8s %7s %10s %12s %12s  %s\n", "group", "values", "identical", "max ulp",
              "max diff/sc", "worst");
  for (const auto& [name, g] : groups) {
    std::printf("%-8s %7zu %10zu %12" PRIu64 " %12.3g  %s\n", name.c_str(), g.values,
                g.identical, g.max_ulp, g.max_scaled, g.worst.c_str());
  }
  return failures == 0 ? 0 : 1;
}

int usage() {
  std::fprintf(stderr, "usage: spinhold_fsw_trace [--compare FILE [--rel-tol X]]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const char* reference = nullptr;
  double rel_tol = 1e-9;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--compare") == 0 && i + 1 < argc) {
      reference = argv[++i];
    } else if (std::strcmp(argv[i], "--rel-tol") == 0 && i + 1 < argc) {
      char* end = nullptr;
      rel_tol = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(rel_tol >= 0.0)) {
        std::fprintf(stderr, "spinhold_fsw_trace: --rel-tol '%s' is not a number >= 0\n",
                     argv[i]);
        return 2;
      }
    } else {
      return usage();
    }
  }
  Trace trace;
  if (!make_trace(trace)) return 1;
  if (reference != nullptr) return compare(trace.entries(), reference, rel_tol);
  for (const Entry& e : trace.entries()) {
    if (e.scale != 0.0) {
      std::printf("%s %a %a\n", e.name.c_str(), e.value, e.scale);
    } else {
      std::printf("%s %a\n", e.name.c_str(), e.value);
    }
  }
  return 0;
}
