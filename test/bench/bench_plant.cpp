// Cost of the truth plant: one RK4 second of the FULL model during extraction.
#include <benchmark/benchmark.h>

#include "sim/profiles/reference_case.hpp"
#include "sim/plant/plant.hpp"

namespace spinhold::plant {
namespace {

void BM_PlantStep1s(benchmark::State& state) {
  massprops::Model m;
  (void)m.init(massprops::reference_config(1.5, -22.0, 30.0));
  massprops::Profiles p;
  (void)p.init(m, massprops::reference_profile(1200.0, true));
  PlantOptions o;
  o.breakpoints = profile_breakpoints(p);
  Plant plant(o, profile_source(m, p), 0.0, massprops::thesis_spin_radps());
  for (auto _ : state) {
    plant.step(1.0, Vec3::Zero());
    if (plant.t_s() > 1230.0) {
      state.PauseTiming();
      plant = Plant(o, profile_source(m, p), 0.0, massprops::thesis_spin_radps());
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_PlantStep1s);

}  // namespace
}  // namespace spinhold::plant
