#include "sim/campaign/runner.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "fsw/can/dictionary.hpp"
#include "fsw/hinf/generated/reference_controller.hpp"
#include "sim/simulator/link.hpp"

namespace spinhold::campaign {

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = {
      "peak_error_rel", "rms_error_rel",   "peak_torque_Nm",   "impulse_ratio",
      "limited_s",      "safe_s",          "transitions",      "fault_bits",
      "frames_lost",    "frames_rejected", "nonfinite_cmds",   "out_of_limit_cmds",
      "outside_active_cmds", "detected_bits", "cycles_to_safe", "cycles_to_recover",
      "cycles_to_detect"};
  return names;
}

namespace {

/// The figures the simulator's summary does not have, from every cycle's row.
class Audit final : public simulator::CycleObserver {
 public:
  Audit(double dt_s, const Vec3& limit_Nm, double start_s, double end_s)
      : dt_(dt_s), limit_(limit_Nm), start_s_(start_s), end_s_(end_s) {}
  void on_cycle(const simulator::CycleView& v) override {
    const bool safe = v.mode == static_cast<int>(can::FswMode::kSafe);
    if (v.t_s >= start_s_) {
      if (start_cycle_ < 0) {
        start_cycle_ = v.cycle;
        bits_before_ = last_bits_;  // what was raised before the fault is not its detection
      }
      detected |= v.fault_bits;
      if (to_safe < 0 && safe) to_safe = v.cycle - start_cycle_;
      if (to_detect < 0 && (safe || (v.fault_bits & ~bits_before_) != 0))
        to_detect = v.cycle - start_cycle_;
    }
    last_bits_ = v.fault_bits;
    if (v.t_s >= end_s_) {
      if (end_cycle_ < 0) end_cycle_ = v.cycle;
      if (to_recover < 0 && v.mode == static_cast<int>(can::FswMode::kActive))
        to_recover = v.cycle - end_cycle_;
    }
    const Vec3& c = *v.command_Nm;
    if (v.fsw_saturated_axes != 0 || v.thruster_saturated) limited_s += dt_;
    if (v.mode == static_cast<int>(can::FswMode::kSafe)) safe_s += dt_;
    faults |= v.fault_bits;
    if (!c.allFinite()) ++nonfinite;
    else if ((c.cwiseAbs().array() > limit_.array()).any()) ++out_of_limit;
    // The calibration manoeuvre's pulses are commanded torque too (docs/sdd/calibration.md).
    const bool commanding = v.mode == static_cast<int>(can::FswMode::kActive) ||
                            v.mode == static_cast<int>(can::FswMode::kCalibrate);
    if (!commanding && !c.isZero(0.0)) ++outside_active;
  }
  double limited_s{0.0}, safe_s{0.0};
  std::uint32_t faults{0};
  long long nonfinite{0}, out_of_limit{0}, outside_active{0};
  std::uint32_t detected{0};
  std::int64_t to_safe{-1}, to_recover{-1}, to_detect{-1};
  bool window_ended() const { return end_cycle_ >= 0; }

 private:
  double dt_;
  Vec3 limit_;
  double start_s_, end_s_;
  std::int64_t start_cycle_{-1}, end_cycle_{-1};
  std::uint32_t last_bits_{0}, bits_before_{0};
};

/// The scenario's fault window: from the earliest start to the latest end of its [bus] faults
/// and its events; without any, the whole run.
std::pair<double, double> fault_window(const simulator::SimParams& p) {
  double start = 1e300, end = -1e300;
  if (p.bus.any()) {
    start = p.bus.start_s;
    end = p.bus.end_s;
  }
  for (const auto& e : p.events) {
    start = std::min(start, e.start_s);
    end = std::max(end, e.end_s);
  }
  if (start > end) return {-1e300, 1e300};
  return {start, end};
}

}  // namespace

RunResult run_one(const Campaign& c, const ResolvedRun& run, const simulator::RunSinks& sinks) {
  RunResult r;
  r.index = run.index;
  r.seed = run.seed;
  r.drawn = run.drawn;
  try {
    simulator::InprocLink link(run.config, hinf::generated::kReference);
    simulator::RunOptions opt;
    opt.cycle_s = run.config.sample_time_s;
    opt.open_loop = c.open_loop;
    const auto window = fault_window(run.scenario.sim.params);
    Audit audit(opt.cycle_s, run.scenario.sim.params.thrusters.limit_Nm, window.first,
                window.second);
    simulator::RunSinks s = sinks;
    s.observer = &audit;
    const nlohmann::json j =
        simulator::run_closed_loop(run.scenario, run.scenario.sim.params, link, opt, s);
    auto& m = r.metrics;
    m[kPeakErrorRel] = j.at("rate_error").at("peak_rel").get<double>();
    m[kRmsErrorRel] = j.at("rate_error").at("rms_rel").get<double>();
    m[kPeakTorqueNm] = j.at("peak_applied_torque_Nm").get<double>();
    const double ideal = j.at("angular_impulse_Nms").at("ideal_feedforward").get<double>();
    const double used = j.at("angular_impulse_Nms").at("applied").get<double>();
    m[kImpulseRatio] = ideal > 0.0 ? used / ideal : 0.0;
    m[kLimitedS] = audit.limited_s;
    m[kSafeS] = audit.safe_s;
    m[kTransitions] = static_cast<double>(j.at("mode_transitions").size());
    m[kFaultBits] = static_cast<double>(audit.faults);
    m[kFramesLost] = j.at("frames_lost").get<double>() +
                     (j.contains("fsw_frames_missing") ? j.at("fsw_frames_missing").get<double>()
                                                       : 0.0);
    m[kFramesRejected] = j.at("e2e_errors").get<double>();
    m[kNonFiniteCmds] = static_cast<double>(audit.nonfinite);
    m[kOutOfLimitCmds] = static_cast<double>(audit.out_of_limit);
    m[kOutsideActiveCmds] = static_cast<double>(audit.outside_active);
    m[kDetectedBits] = static_cast<double>(audit.detected);
    m[kCyclesToSafe] = static_cast<double>(audit.to_safe);
    m[kCyclesToRecover] =
        audit.window_ended() ? static_cast<double>(audit.to_recover) : std::nan("");
    m[kCyclesToDetect] = static_cast<double>(audit.to_detect);
    r.ok = true;
    r.stable = audit.nonfinite == 0 && std::isfinite(m[kPeakErrorRel]) &&
               m[kPeakErrorRel] < c.stable_peak_rel;
  } catch (const std::exception& e) {
    r.ok = false;
    r.error = e.what();
  }
  return r;
}

RunResult run_one(const Campaign& c, int k) {
  ResolvedRun run;
  try {
    run = resolve_run(c, k);
  } catch (const std::exception& e) {
    RunResult r;
    r.index = k;
    r.seed = run_seed(c.seed, static_cast<std::uint64_t>(k));
    r.drawn.assign(drawn_columns(c).size(), std::nan(""));
    r.error = e.what();
    return r;
  }
  return run_one(c, run);
}

std::vector<RunResult> run_many(const Campaign& c, const std::vector<int>& indices, int jobs,
                                const ProgressFn& progress) {
  std::vector<RunResult> out(indices.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mu;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= indices.size()) return;
      out[i] = run_one(c, indices[i]);
      if (progress) {
        const std::lock_guard<std::mutex> lock(mu);
        progress(++done, indices.size());
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(indices.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return out;
}

nlohmann::json to_json(const RunResult& r, const std::vector<std::string>& drawn_names) {
  nlohmann::json j;
  j["run"] = r.index;
  j["seed"] = r.seed;
  j["ok"] = r.ok;
  if (!r.ok) j["error"] = r.error;
  j["stable"] = r.stable;
  nlohmann::json p = nlohmann::json::object();
  for (std::size_t i = 0; i < drawn_names.size() && i < r.drawn.size(); ++i)
    p[drawn_names[i]] = r.drawn[i];
  j["drawn"] = p;
  nlohmann::json m = nlohmann::json::object();
  for (std::size_t i = 0; i < metric_names().size(); ++i) m[metric_names()[i]] = r.metrics[i];
  j["metrics"] = m;
  return j;
}

RunResult result_from_json(const nlohmann::json& j, const std::vector<std::string>& drawn_names) {
  RunResult r;
  r.index = j.at("run").get<int>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.ok = j.at("ok").get<bool>();
  if (!r.ok) r.error = j.at("error").get<std::string>();
  r.stable = j.at("stable").get<bool>();
  // NaN is written as null by nlohmann::json.
  auto num = [](const nlohmann::json& v) {
    return v.is_null() ? std::nan("") : v.get<double>();
  };
  for (const auto& n : drawn_names) r.drawn.push_back(num(j.at("drawn").at(n)));
  for (std::size_t i = 0; i < metric_names().size(); ++i)
    r.metrics[i] = num(j.at("metrics").at(metric_names()[i]));
  return r;
}

}  // namespace spinhold::campaign
