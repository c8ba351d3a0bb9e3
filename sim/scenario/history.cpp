#include "sim/scenario/history.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/scenario/error.hpp"
#include "sim/scenario/reader.hpp"

namespace spinhold::scenario {

Timeline::Timeline(const Scenario& s)
    : model_(std::make_unique<massprops::Model>()),
      profiles_(std::make_unique<massprops::Profiles>()),
      start_s_(s.profile_start_s) {
  const massprops::InitResult m = model_->init(s.config);
  const massprops::InitResult p = m.ok() ? profiles_->init(*model_, s.profile) : m;
  if (!p.ok()) {
    throw ScenarioError(s.file, {Diagnostic{"", 0, 0, std::string("mass-property model: ") +
                                                          massprops::status_text(p.status)}});
  }
}

massprops::MassProperties Timeline::at(double t_s, massprops::Side side) const {
  massprops::ExtractionState state;
  massprops::MassProperties out;
  evaluate(t_s, side, state, out);
  return out;
}

void Timeline::evaluate(double t_s, massprops::Side side, massprops::ExtractionState& state,
                        massprops::MassProperties& out) const {
  massprops::Status st = profiles_->state(*model_, t_s - start_s_, side, state);
  if (st == massprops::Status::kOk) st = model_->evaluate(state, out);
  if (st != massprops::Status::kOk) {
    throw std::runtime_error("mass-property evaluation failed at t = " + format_number(t_s) +
                             " s: " + massprops::status_text(st));
  }
  // x * 0 is NaN exactly when x is infinite or NaN, so the sum is 0 exactly when all are
  // finite (one pass, no branch per value).
  double probe = out.mass_kg * 0.0;
  for (const double* v : {out.inertia_G_kgm2.data(), out.inertia_G_rate_kgm2ps.data()})
    for (int i = 0; i < 9; ++i) probe += v[i] * 0.0;
  for (const double* v : {out.h_rel_Nms.data(), out.barycenter_acceleration_mps2.data()})
    for (int i = 0; i < 3; ++i) probe += v[i] * 0.0;
  if (probe != 0.0) {
    throw std::runtime_error("mass-property evaluation at t = " + format_number(t_s) +
                             " s gave a non-finite value");
  }
}

namespace {
// k * dt counts as reaching the duration within this relative tolerance, so that e.g.
// 12000 * 0.1 s ends a 1200 s run instead of adding a record 2e-13 s before its end.
constexpr double kEndTol = 1e-9;
}  // namespace

std::size_t output_count(double duration_s, double dt_s) {
  const double steps = std::ceil(duration_s / dt_s * (1.0 - kEndTol));  // k = 0 .. steps-1 below
  return static_cast<std::size_t>(steps) + 1;
}

void for_each_massprops_record(const Scenario& s, double dt_s,
                               const std::function<void(const HistoryRecord&)>& visit) {
  const Timeline line(s);
  const std::size_t n = output_count(s.run.duration_s, dt_s);
  HistoryRecord r;
  for (std::size_t k = 0; k < n; ++k) {
    r.t_s = k + 1 == n ? s.run.duration_s : static_cast<double>(k) * dt_s;
    r.mp = line.at(r.t_s);
    visit(r);
  }
}

std::vector<HistoryRecord> massprops_history(const Scenario& s, double dt_s) {
  std::vector<HistoryRecord> out;
  out.reserve(output_count(s.run.duration_s, dt_s));
  for_each_massprops_record(s, dt_s, [&out](const HistoryRecord& r) { out.push_back(r); });
  return out;
}

}  // namespace spinhold::scenario
