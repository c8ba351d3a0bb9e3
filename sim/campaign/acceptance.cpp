#include "sim/campaign/acceptance.hpp"

#include <cmath>
#include <cstdio>

namespace spinhold::campaign {

const char* expect_name(Expect e) {
  switch (e) {
    case Expect::kDetect: return "detect";
    case Expect::kTolerate: return "tolerate";
    case Expect::kEither: break;
  }
  return "either";
}

Verdict judge(const CaseCriteria& criteria, const RunResult& r) {
  Verdict v;
  auto miss = [&v](const std::string& what) {
    v.why += (v.why.empty() ? "" : "; ") + what;
  };
  auto num = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return std::string(b);
  };
  if (!r.ok) {
    miss("the run failed: " + r.error);
    return v;
  }
  const auto& m = r.metrics;
  const double detect = m[kCyclesToDetect];
  const double peak = m[kPeakErrorRel];
  const bool detected = detect >= 0.0 && detect <= criteria.detect_within_cycles;
  const bool tolerated = peak <= kToleratePeakRel;  // false for NaN
  const std::string detect_text =
      detect < 0.0 ? "not detected" : "detected after " + num(detect) + " cycles";
  const std::string detect_need = " (need <= " + std::to_string(criteria.detect_within_cycles) + ")";
  const std::string peak_text = "peak error " + num(peak) + " (need <= " + num(kToleratePeakRel) + ")";
  switch (criteria.expect) {
    case Expect::kDetect:
      if (!detected) miss(detect_text + detect_need);
      break;
    case Expect::kTolerate:
      if (!tolerated) miss(peak_text);
      break;
    case Expect::kEither:
      if (!detected && !tolerated) miss(detect_text + detect_need + " and " + peak_text);
      break;
  }
  const double recover = m[kCyclesToRecover];
  if (criteria.recovers && !std::isnan(recover) &&
      !(recover >= 0.0 && recover <= kRecoverWithinCycles))
    miss((recover < 0.0 ? std::string("not back in ACTIVE")
                        : "back in ACTIVE after " + num(recover) + " cycles") +
         " (need <= " + std::to_string(kRecoverWithinCycles) + " after the fault ends)");
  if (m[kNonFiniteCmds] > 0) miss(num(m[kNonFiniteCmds]) + " non-finite commands");
  if (m[kOutOfLimitCmds] > 0) miss(num(m[kOutOfLimitCmds]) + " out-of-limit commands");
  if (m[kOutsideActiveCmds] > 0) miss(num(m[kOutsideActiveCmds]) + " commands outside ACTIVE");
  v.pass = v.why.empty();
  return v;
}

}  // namespace spinhold::campaign
