// MP-30: cost of the mass-property model (docs/model.md, "Cost").
#include <benchmark/benchmark.h>

#include "sim/profiles/reference_case.hpp"

namespace spinhold::massprops {
namespace {

struct Reference {
  Model model;
  Profiles profiles;
  Reference() {
    (void)model.init(reference_config(1.5, -22.0, 30.0));
    (void)profiles.init(model, reference_profile(1200.0, true));
  }
};

// Model::evaluate alone, from a given extraction state (what the flight estimator calls).
void BM_ModelEvaluate(benchmark::State& state) {
  const Reference r;
  ExtractionState s;
  (void)r.profiles.state(r.model, 600.0, Side::kAfter, s);
  MassProperties mp;
  for (auto _ : state) {
    benchmark::DoNotOptimize(r.model.evaluate(s, mp));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ModelEvaluate);

// Profiles::evaluate: extraction state from the profiles (exact transit window) + evaluate.
void BM_ProfileEvaluate(benchmark::State& state) {
  const Reference r;
  MassProperties mp;
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(r.profiles.evaluate(r.model, t, Side::kAfter, mp));
    benchmark::ClobberMemory();
    t = t < 1230.0 ? t + 1.0 : 0.0;
  }
}
BENCHMARK(BM_ProfileEvaluate);

// A 20-min history at 1 s: 1201 evaluations (the `spinhold massprops` workload, without I/O).
void BM_History20MinAt1s(benchmark::State& state) {
  const Reference r;
  MassProperties mp;
  for (auto _ : state) {
    for (int i = 0; i <= 1200; ++i) {
      benchmark::DoNotOptimize(r.profiles.evaluate(r.model, static_cast<double>(i), Side::kAfter, mp));
    }
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_History20MinAt1s)->Unit(benchmark::kMicrosecond);

// Initialisation: validation, cross-sections and depth tables; and a density rescale.
void BM_ModelInit(benchmark::State& state) {
  const Config c = reference_config(1.5, -22.0, 30.0);
  Model m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.init(c));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ModelInit)->Unit(benchmark::kMicrosecond);

void BM_SetDensityScale(benchmark::State& state) {
  Reference r;
  DensityScale k = unit_density_scale();
  k[0] = 1.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(r.model.set_density_scale(k));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SetDensityScale);

}  // namespace
}  // namespace spinhold::massprops
