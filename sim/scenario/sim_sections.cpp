// The scenario sections of the simulator: [sim], [sensors.gyro], [sensors.drill], [thrusters]
// (docs/scenario.md; requirements SIM-0x in docs/sdd/sim.md). All optional; defaults in
// sim/simulator/params.hpp. Owned by the simulator; called from parse_scenario().
#include <cmath>
#include <filesystem>

#include "sim/scenario/sim_sections.hpp"

namespace spinhold::scenario {

namespace {

void non_negative(TableReader& t, std::string_view key, double& field) {
  if (auto v = t.number_or(key, field)) {
    if (t.check(*v >= 0.0, key, "must not be negative (got " + format_number(*v) + ")"))
      field = *v;
  }
}

// A sensor's own sample rate: the ICD carries 1 to 20 Hz (a frame every 100 ms cycle, two at
// 20 Hz; docs/icd.md). Outside it the sample instants leave the simulator's time grid
// (1e10 Hz) or the run (1e-300 Hz).
void sensor_rate(TableReader& t, double& field) {
  if (auto v = t.number_or("rate_hz", field)) {
    if (t.check(*v >= kMinSensorRate_Hz && *v <= kMaxSensorRate_Hz, "rate_hz",
                "must be in [1, 20] Hz, the sensor rates the ICD carries (got " +
                    format_number(*v) + ")"))
      field = *v;
  }
}

void optional_vec3(TableReader& t, std::string_view key, Vec3& field) {
  if (!t.has(key)) return;
  if (auto v = t.vec3(key)) field = *v;
}

}  // namespace

void read_sim_sections(TableReader& root, SimSection& sim, const std::string& scenario_file,
                       double run_duration_s) {
  auto& p = sim.params;
  if (auto t = root.table("sim", false)) {
    if (auto v = t->string("plant", std::string("full"))) {
      if (*v == "full") p.plant = simulator::PlantVariant::kFull;
      else if (*v == "quasi-static") p.plant = simulator::PlantVariant::kQuasiStatic;
      else if (*v == "thesis") p.plant = simulator::PlantVariant::kThesis;
      else t->fail("plant", "must be \"full\", \"quasi-static\" or \"thesis\" (got \"" + *v + "\")");
    }
    if (auto v = t->number_or("seed", 1.0)) {
      if (t->check(*v >= 0.0 && *v <= 9007199254740992.0 && std::floor(*v) == *v, "seed",
                   "must be a whole number in [0, 2^53] (got " + format_number(*v) + ")"))
        p.seed = static_cast<std::uint64_t>(*v);
    }
    if (auto v = t->number_or("standby_s", p.standby_s)) {
      // Bounded by the run it precedes: a standby of 1e300 s would never reach t = 0.
      const bool bounded = !(run_duration_s > 0.0) || *v <= run_duration_s;
      if (t->check(*v >= 0.0 && std::isfinite(*v), "standby_s",
                   "must be a finite number of seconds >= 0 (got " + format_number(*v) + ")") &&
          t->check(bounded, "standby_s",
                   "must not exceed the run it precedes, [run].duration_s = " +
                       format_number(run_duration_s) + " s (got " + format_number(*v) + ")"))
        p.standby_s = *v;
    }
    if (auto v = t->string("fsw_config", std::string())) {
      // Relative to the scenario file's folder, so a scenario names its FSW configuration
      // wherever it is run from.
      if (!v->empty()) {
        const std::filesystem::path f(*v);
        sim.fsw_config = f.is_absolute()
                             ? *v
                             : (std::filesystem::path(scenario_file).parent_path() / f)
                                   .lexically_normal()
                                   .string();
      }
    }
    t->finish();
  }
  if (auto sensors = root.table("sensors", false)) {
    if (auto g = sensors->table("gyro", false)) {
      sensor_rate(*g, p.gyro.rate_hz);
      non_negative(*g, "noise_sigma_radps", p.gyro.noise_sigma_radps);
      optional_vec3(*g, "bias_radps", p.gyro.bias_radps);
      non_negative(*g, "bias_walk_radps_per_sqrts", p.gyro.bias_walk_radps_per_sqrts);
      non_negative(*g, "quantum_radps", p.gyro.quantum_radps);
      non_negative(*g, "range_radps", p.gyro.range_radps);
      optional_vec3(*g, "scale_error", p.gyro.scale_error);
      g->check((p.gyro.scale_error.array() > -1.0).all(), "scale_error",
               "each axis must keep a positive scale factor (scale error > -1)");
      optional_vec3(*g, "misalignment_rad", p.gyro.misalignment_rad);
      g->check(p.gyro.misalignment_rad.norm() <= 0.1, "misalignment_rad",
               "a misalignment is a small rotation: at most 0.1 rad");
      g->finish();
    }
    if (auto d = sensors->table("drill", false)) {
      sensor_rate(*d, p.drill.rate_hz);
      if (auto v = d->number_or("load_cell_rate_hz", p.drill.load_cell_rate_hz)) {
        if (d->check(*v == 0.0 || (*v >= kMinSensorRate_Hz && *v <= kMaxSensorRate_Hz),
                     "load_cell_rate_hz",
                     "must be 0 (with the encoder) or in [1, 20] Hz (got " + format_number(*v) +
                         ")"))
          p.drill.load_cell_rate_hz = *v;
      }
      // Biases of either sign (the reader takes only finite numbers).
      if (auto v = d->number_or("position_bias_m", 0.0)) p.drill.position_bias_m = *v;
      if (auto v = d->number_or("velocity_bias_mps", 0.0)) p.drill.velocity_bias_mps = *v;
      if (auto v = d->number_or("mass_bias_kg", 0.0)) p.drill.mass_bias_kg = *v;
      non_negative(*d, "position_sigma_m", p.drill.position_sigma_m);
      non_negative(*d, "position_quantum_m", p.drill.position_quantum_m);
      non_negative(*d, "velocity_sigma_mps", p.drill.velocity_sigma_mps);
      non_negative(*d, "velocity_quantum_mps", p.drill.velocity_quantum_mps);
      non_negative(*d, "mass_sigma_kg", p.drill.mass_sigma_kg);
      non_negative(*d, "mass_quantum_kg", p.drill.mass_quantum_kg);
      d->finish();
    }
    sensors->finish();
  }
  if (auto b = root.table("bus", false)) {
    auto& f = p.bus;
    auto probability = [&](std::string_view key, double& field) {
      if (auto v = b->number_or(key, field))
        if (b->check(*v >= 0.0 && *v <= 1.0, key,
                     "a probability must be in [0, 1] (got " + format_number(*v) + ")"))
          field = *v;
    };
    auto cycles = [&](std::string_view key, int& field) {
      if (auto v = b->number_or(key, field))
        if (b->check(*v >= 0.0 && *v <= 1000.0 && std::floor(*v) == *v, key,
                     "must be a whole number of cycles in [0, 1000] (got " + format_number(*v) +
                         ")"))
          field = static_cast<int>(*v);
    };
    probability("loss_p", f.loss_p);
    probability("burst_p", f.burst_p);
    if (auto v = b->number_or("burst_mean_frames", f.burst_mean_frames))
      if (b->check(*v == 0.0 || *v >= 1.0, "burst_mean_frames",
                   "a burst is at least one frame (0: no bursts; got " + format_number(*v) + ")"))
        f.burst_mean_frames = *v;
    cycles("delay_cycles", f.delay_cycles);
    cycles("jitter_cycles", f.jitter_cycles);
    probability("duplicate_p", f.duplicate_p);
    probability("reorder_p", f.reorder_p);
    probability("corrupt_p", f.corrupt_p);
    probability("wrong_length_p", f.wrong_length_p);
    cycles("flood_frames_per_cycle", f.flood_frames_per_cycle);
    if (auto v = b->number_or("flood_id", f.flood_id))
      if (b->check(*v >= 0.0 && *v <= 0x7ff && std::floor(*v) == *v, "flood_id",
                   "must be an 11-bit identifier"))
        f.flood_id = static_cast<std::uint32_t>(*v);
    if (auto v = b->number_or("bus_off_start_s", f.bus_off_start_s)) f.bus_off_start_s = *v;
    non_negative(*b, "bus_off_s", f.bus_off_s);
    if (auto v = b->number_or("start_s", f.start_s)) f.start_s = *v;
    if (auto v = b->number_or("end_s", f.end_s)) f.end_s = *v;
    b->check(f.start_s < f.end_s, "end_s", "the fault window must end after it starts");
    b->finish();
  }
  if (auto t = root.table("thrusters", false)) {
    auto& th = p.thrusters;
    optional_vec3(*t, "limit_Nm", th.limit_Nm);
    t->check((th.limit_Nm.array() > 0.0).all(), "limit_Nm", "every axis limit must be positive");
    if (auto v = t->number_or("latency_cycles", th.latency_cycles)) {
      if (t->check(*v >= 0.0 && *v <= 100.0 && std::floor(*v) == *v, "latency_cycles",
                   "must be a whole number of cycles in [0, 100] (got " + format_number(*v) + ")"))
        th.latency_cycles = static_cast<int>(*v);
    }
    optional_vec3(*t, "misalignment_rad", th.misalignment_rad);
    t->check(th.misalignment_rad.norm() <= 0.1, "misalignment_rad",
             "a misalignment is a small rotation: at most 0.1 rad");
    optional_vec3(*t, "scale_error", th.scale_error);
    t->check((th.scale_error.array() > -1.0).all(), "scale_error",
             "each axis must keep a positive gain (scale error > -1)");
    t->finish();
  }
}

}  // namespace spinhold::scenario
