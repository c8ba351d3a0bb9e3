#include "sim/campaign/goals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sim/campaign/report.hpp"

namespace spinhold::campaign {

namespace {

// The [goals] keys with their members, in the order they are reported.
struct GoalKey {
  const char* name;
  std::optional<double> Goals::*member;
};
constexpr GoalKey kGoalKeys[] = {
    {"peak_error_rel_p99", &Goals::peak_error_rel_p99},
    {"peak_error_rel_max", &Goals::peak_error_rel_max},
    {"impulse_ratio_p99", &Goals::impulse_ratio_p99},
    {"safe_s_max", &Goals::safe_s_max},
    {"stable_fraction", &Goals::stable_fraction},
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::vector<double> column(const std::vector<RunResult>& results, Metric m) {
  std::vector<double> v;
  v.reserve(results.size());
  for (const auto& r : results) v.push_back(r.ok ? r.metrics[m] : std::nan(""));
  return v;
}

// Spearman of each drawn column with the peak error.
std::vector<double> peak_sensitivity(const std::vector<std::string>& drawn,
                                     const std::vector<RunResult>& results) {
  const auto peak = column(results, kPeakErrorRel);
  std::vector<double> rho;
  for (std::size_t p = 0; p < drawn.size(); ++p) {
    std::vector<double> x;
    for (const auto& r : results) x.push_back(p < r.drawn.size() ? r.drawn[p] : std::nan(""));
    rho.push_back(spearman(x, peak));
  }
  return rho;
}

// Fraction of the runs whose drawn value p is below run r's (ties count half).
double percentile_of(const std::vector<RunResult>& results, std::size_t p, double x) {
  double below = 0.0, n = 0.0;
  for (const auto& o : results) {
    if (p >= o.drawn.size() || !std::isfinite(o.drawn[p])) continue;
    n += 1.0;
    below += o.drawn[p] < x ? 1.0 : o.drawn[p] == x ? 0.5 : 0.0;
  }
  return n > 0.0 ? below / n : 0.5;
}

std::string cause_of(const RunResult& r, const std::vector<std::string>& drawn,
                     const std::vector<RunResult>& results, const std::vector<double>& rho) {
  if (!r.ok) return "did not run: " + r.error;
  const double bad = r.metrics[kNonFiniteCmds] + r.metrics[kOutOfLimitCmds] +
                     r.metrics[kOutsideActiveCmds];
  if (bad > 0.0)
    return fmt("%.0f non-finite, ", r.metrics[kNonFiniteCmds]) +
           fmt("%.0f out-of-limit and ", r.metrics[kOutOfLimitCmds]) +
           fmt("%.0f outside-ACTIVE commands", r.metrics[kOutsideActiveCmds]);
  const auto bits = static_cast<unsigned>(r.metrics[kFaultBits]);
  if (r.metrics[kSafeS] > 0.0)
    return fmt("%.1f s in SAFE", r.metrics[kSafeS]) + "; fault bits raised: " +
           fault_bit_names(bits);
  if (r.metrics[kLimitedS] > 0.0)
    return fmt("%.1f s at the torque limit", r.metrics[kLimitedS]);
  // The drawn values that push the peak error up, by rho * (2u - 1): how far into the harmful
  // tail of the campaign's draws this run is.
  struct Push {
    std::size_t p;
    double u, score;
  };
  std::vector<Push> pushes;
  for (std::size_t p = 0; p < drawn.size() && p < r.drawn.size() && p < rho.size(); ++p) {
    if (!std::isfinite(r.drawn[p]) || std::fabs(rho[p]) < 0.05) continue;
    const double u = percentile_of(results, p, r.drawn[p]);
    pushes.push_back({p, u, rho[p] * (2.0 * u - 1.0)});
  }
  std::stable_sort(pushes.begin(), pushes.end(),
                   [](const Push& a, const Push& b) { return a.score > b.score; });
  std::string line = "no SAFE, no saturation";
  std::string why;
  for (std::size_t i = 0; i < pushes.size() && i < 2 && pushes[i].score > 0.0; ++i) {
    const auto& q = pushes[i];
    if (!why.empty()) why += ", ";
    why += drawn[q.p] + " = " + fmt("%.4g", r.drawn[q.p]) + " (" +
           fmt("%.1f", 100.0 * q.u) + " % of runs below; Spearman with peak error " +
           fmt("%+.2f", rho[q.p]) + ")";
  }
  if (bits != 0) line += "; fault bits raised: " + fault_bit_names(bits);
  return why.empty() ? line + "; no drawn value in a harmful tail"
                     : line + "; likely: " + why;
}

}  // namespace

nlohmann::json to_json(const Goals& g) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& k : kGoalKeys)
    if (const auto& v = g.*(k.member)) j[k.name] = *v;
  return j;
}

Goals goals_from_json(const nlohmann::json& j) {
  Goals g;
  for (const auto& k : kGoalKeys)
    if (j.contains(k.name)) g.*(k.member) = j.at(k.name).get<double>();
  return g;
}

std::vector<GoalCheck> check_goals(const Goals& g, const std::vector<RunResult>& results) {
  std::vector<GoalCheck> out;
  auto at_most = [&](const char* name, double limit, double value) {
    out.push_back({name, limit, value, std::isfinite(value) && value <= limit});
  };
  const auto peak = column(results, kPeakErrorRel);
  if (g.peak_error_rel_p99) at_most("peak_error_rel_p99", *g.peak_error_rel_p99, percentile(peak, 99));
  if (g.peak_error_rel_max) {
    // A run that did not complete has no peak error and fails this goal.
    double worst = percentile(peak, 100);
    for (const auto& r : results)
      if (!r.ok) worst = std::numeric_limits<double>::infinity();
    at_most("peak_error_rel_max", *g.peak_error_rel_max, worst);
  }
  if (g.impulse_ratio_p99)
    at_most("impulse_ratio_p99", *g.impulse_ratio_p99,
            percentile(column(results, kImpulseRatio), 99));
  if (g.safe_s_max) {
    double worst = 0.0;
    for (const auto& r : results)
      worst = std::max(worst, r.ok ? r.metrics[kSafeS] : std::numeric_limits<double>::infinity());
    at_most("safe_s_max", *g.safe_s_max, worst);
  }
  if (g.stable_fraction) {
    std::size_t stable = 0;
    for (const auto& r : results) stable += r.stable ? 1 : 0;
    const double f = results.empty() ? std::nan("")
                                     : static_cast<double>(stable) /
                                           static_cast<double>(results.size());
    out.push_back({"stable_fraction", *g.stable_fraction, f,
                   std::isfinite(f) && f >= *g.stable_fraction});
  }
  return out;
}

std::vector<GoalMiss> goal_misses(const Goals& g, const std::vector<std::string>& drawn,
                                  const std::vector<RunResult>& results) {
  std::vector<GoalMiss> out;
  std::vector<double> rho;  // computed on the first miss only
  for (const auto& r : results) {
    GoalMiss m{r.index, {}, {}};
    auto above = [&](const std::optional<double>& limit, double v) {
      return limit && !(std::isfinite(v) && v <= *limit);
    };
    const double peak = r.ok ? r.metrics[kPeakErrorRel] : std::nan("");
    if (above(g.peak_error_rel_p99, peak)) m.missed.push_back("peak_error_rel_p99");
    if (above(g.peak_error_rel_max, peak)) m.missed.push_back("peak_error_rel_max");
    if (above(g.impulse_ratio_p99, r.ok ? r.metrics[kImpulseRatio] : std::nan("")))
      m.missed.push_back("impulse_ratio_p99");
    if (above(g.safe_s_max, r.ok ? r.metrics[kSafeS] : std::nan("")))
      m.missed.push_back("safe_s_max");
    if (g.stable_fraction && !r.stable) m.missed.push_back("stable_fraction");
    if (m.missed.empty()) continue;
    if (rho.empty()) rho = peak_sensitivity(drawn, results);
    m.cause = cause_of(r, drawn, results, rho);
    out.push_back(std::move(m));
  }
  return out;
}

std::string fault_bit_names(unsigned bits) {
  static const char* const kNames[16] = {
      "rate stale",        "drill stale",          "rate E2E",          "drill E2E",
      "rate range",        "drill range",          "estimate inconsistent", "bus-off",
      "overrun",           "overrun persistent",   "command invalid",   "ground E2E",
      "rate sequence",     "drill sequence",       "actuator",          "sensor data old"};
  std::string out;
  const unsigned active = (bits | (bits >> 16)) & 0xFFFFu;  // latched copies in bits 16..31
  for (int b = 15; b >= 0; --b)
    if ((active >> b) & 1u) {
      if (!out.empty()) out += ", ";
      out += std::string(kNames[b]) + " (" + std::to_string(b) + ")";
    }
  return out.empty() ? "none" : out;
}

}  // namespace spinhold::campaign
