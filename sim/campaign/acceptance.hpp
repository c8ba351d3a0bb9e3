#pragma once
// Acceptance of a fault-matrix case (CMP-18..CMP-20, docs/campaign.md "Fault matrices"): from
// the figures of its run, whether the fault was detected quickly enough or tolerated, whether
// the loop recovered after the fault ended, and whether every command kept the invariants.
#include <string>
#include <vector>

#include "sim/campaign/runner.hpp"
#include "sim/campaign/spec.hpp"

namespace spinhold::campaign {

/// The criteria (issue 16 item 6), the same for every case but the detection budget.
inline constexpr int kDetectWithinCycles = 3;       ///< fault start -> first new bit or SAFE (default)
inline constexpr double kToleratePeakRel = 5e-3;    ///< peak |omega - omega_ref| / |omega0|
inline constexpr int kRecoverWithinCycles = 10;     ///< fault end -> ACTIVE

/// What a case asks for (from its [[case]] table).
struct CaseCriteria {
  Expect expect{Expect::kEither};
  bool recovers{true};
  int detect_within_cycles{kDetectWithinCycles};  ///< the case's stated detection time
};

struct Verdict {
  bool pass{false};
  std::string why;  ///< empty when it passes; otherwise each criterion missed, "; " between
};

/// Judges one case's run:
///  - detection: 0 <= cycles_to_detect <= detect_within_cycles; tolerance: peak_error_rel <=
///    kToleratePeakRel; `expect` says which of them is needed (either: one of the two);
///  - recovery, when `recovers` and the fault ends within the run (cycles_to_recover not NaN):
///    0 <= cycles_to_recover <= kRecoverWithinCycles;
///  - invariants: the run completed, and no non-finite, out-of-limit or outside-ACTIVE command.
Verdict judge(const CaseCriteria& criteria, const RunResult& r);

const char* expect_name(Expect e);

}  // namespace spinhold::campaign
