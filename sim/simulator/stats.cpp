#include "sim/simulator/stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace spinhold::simulator {

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  // The mean first: the selections below reorder v (the sum in the original order is what a
  // reader recomputing it from the samples gets).
  p.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  const auto index = [&v](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q / 100.0 * static_cast<double>(v.size())));
    return std::min(v.size() - 1, k == 0 ? 0 : k - 1);
  };
  // Two selections instead of a sort (linear time): the 99th rank, then the median among the
  // values at or below it.
  const auto i99 = v.begin() + static_cast<std::ptrdiff_t>(index(99.0));
  std::nth_element(v.begin(), i99, v.end());
  p.p99 = *i99;
  p.max = *std::max_element(i99, v.end());
  const auto i50 = v.begin() + static_cast<std::ptrdiff_t>(index(50.0));
  std::nth_element(v.begin(), i50, i99);
  p.p50 = *i50;
  return p;
}

nlohmann::json to_json(const Percentiles& p) {
  return {{"count", p.count}, {"p50", p.p50}, {"p99", p.p99}, {"max", p.max}, {"mean", p.mean}};
}

}  // namespace spinhold::simulator
