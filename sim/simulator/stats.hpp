#pragma once
// Order statistics of measured durations (round trips, cycle-start jitter).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace spinhold::simulator {

struct Percentiles {
  std::size_t count{0};
  double p50{0.0}, p99{0.0}, max{0.0}, mean{0.0};
};

/// Nearest-rank percentiles (p-th: the smallest value with at least p % of the samples at
/// or below it). Empty input gives all zeros.
Percentiles percentiles(std::vector<double> samples);

nlohmann::json to_json(const Percentiles& p);

}  // namespace spinhold::simulator
