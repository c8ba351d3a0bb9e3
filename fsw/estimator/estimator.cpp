#include "fsw/estimator/estimator.hpp"

#include <algorithm>
#include <cmath>

namespace spinhold::estimator {
namespace {

constexpr int kBoxes = massprops::kMaxBoxes;

double sample_age_s(const DrillSample& s) {
  return std::isfinite(s.age_s) ? std::max(s.age_s, 0.0) : 0.0;
}

}  // namespace

massprops::InitResult Estimator::init(const massprops::Config& prior, const Config& cfg,
                                      double dt_s) {
  massprops::InitResult r = model_.init(prior);
  if (!r.ok()) return r;
  const double transit_cycles = prior.transfer.transit_time_s / dt_s;
  if (!valid(cfg) || !(dt_s > 0.0) || !(transit_cycles <= kMaxHistory - 2)) {
    r.status = massprops::Status::kBadTransitTime;
    model_ = massprops::Model{};
    return r;
  }
  cfg_ = cfg;
  dt_s_ = dt_s;
  transit_cycles_ = static_cast<int>(std::lround(transit_cycles));
  split_lead_s_ = transit_cycles_ * dt_s_ + 0.5 * cfg_.split_baseline_cycles * dt_s_;

  // Zones: boxes of bit-identical prior density share one scale factor.
  const massprops::Body& body = prior.body;
  zones_ = 0;
  for (int b = 0; b < body.box_count; ++b) {
    const auto ub = static_cast<std::size_t>(b);
    int zone = -1;
    for (int o = 0; o < b; ++o)
      if (body.boxes[static_cast<std::size_t>(o)].density_kgpm3 == body.boxes[ub].density_kgpm3)
        zone = zone_of_box_[static_cast<std::size_t>(o)];
    if (zone < 0) zone = zones_++;
    zone_of_box_[ub] = zone;
    const massprops::Box& box = body.boxes[ub];
    box_line_density_kgpm_[ub] =
        box.density_kgpm3 * massprops::disc_rect_moments(prior.drill.radius_m, box.min_m.x(),
                                                         box.max_m.x(), box.min_m.y(),
                                                         box.max_m.y())
                                .a;
  }
  crossed_boxes_ = 0;
  const double low = model_.core_bottom_min_z_m();
  for (int b = 0; b < body.box_count; ++b) {
    const auto ub = static_cast<std::size_t>(b);
    if (box_line_density_kgpm_[ub] == 0.0) continue;  // would add exactly zero
    const auto c = static_cast<std::size_t>(crossed_boxes_++);
    crossed_box_[c] = b;
    crossed_top_m_[c] = std::min(body.boxes[ub].max_m.z(), 0.0);
    crossed_bottom_m_[c] = std::max(body.boxes[ub].min_m.z(), low);
  }
  k_ = ZoneVector::Ones();
  k_applied_ = k_;
  const double sc = cfg.density_common_sigma, sz = cfg.density_zone_sigma;
  p_ = ZoneMatrix::Zero();
  for (int i = 0; i < zones_; ++i)
    for (int j = 0; j < zones_; ++j) p_(i, j) = sc * sc + (i == j ? sz * sz : 0.0);

  core_z_m_ = model_.core_bottom_min_z_m();
  rate_mps_ = accel_mps2_ = stored_kg_ = discarded_kg_ = 0.0;
  alpha_arrived_ = cfg.stored_fraction0;
  alpha_rate_ps_ = 0.0;
  alpha_seen_ = 0;
  innovation_kg_ = innovation_sigma_kg_ = 0.0;
  inconsistent_ = false;
  quarantined_ = false;
  rejected_run_ = 0;
  quarantine_cycles_ =
      static_cast<int>(std::min(std::ceil(kQuarantineAfter_s / dt_s - 1e-9), 1.0e6));  // dt_s > 0
  revision_ = 0;
  const Entry start{core_z_m_, 0.0, 0.0, 0.0, 0.0, -1.0, false, 0.0};
  cycles_since_sample_ = 0;
  moments_.fill(0.0);
  history_.fill(start);
  head_ = 0;
  count_ = 1;
  props_[0] = model_.initial();
  props_current_ = 0;
  prior_core_mass_kg_ = model_.initial_core_mass_kg();
  return r;
}

const Estimator::Entry& Estimator::back(int age) const {
  const int a = std::min(std::max(age, 0), count_ - 1);
  return history_[static_cast<std::size_t>(head_ - a + kMaxHistory) %
                  static_cast<std::size_t>(kMaxHistory)];
}

ZoneVector Estimator::extracted_prior_mass_kg(double core_z_m) const {
  // Each crossed box's prior line density times its extracted length (above the depth now at
  // the mouth), summed per zone.
  ZoneVector a = ZoneVector::Zero();
  const double zeta_top = model_.core_bottom_min_z_m() - core_z_m;
  for (int c = 0; c < crossed_boxes_ && c < kBoxes; ++c) {
    const auto uc = static_cast<std::size_t>(c);
    const auto ub = static_cast<std::size_t>(crossed_box_[uc]);
    const double top = crossed_top_m_[uc];
    const double bottom = std::max(crossed_bottom_m_[uc], zeta_top);
    if (top > bottom) a(zone_of_box_[ub]) += box_line_density_kgpm_[ub] * (top - bottom);
  }
  return a;
}

double Estimator::crossed_density_scale() const {
  const ZoneVector a = extracted_prior_mass_kg(core_z_m_);
  const double total = a.sum();
  return total > 0.0 ? k_.dot(a) / total : 1.0;
}

feedforward::MassState Estimator::mass_state() const {
  feedforward::MassState m;
  const massprops::MassProperties& p = properties();
  m.inertia_kgm2 = p.inertia_G_kgm2;
  m.inertia_rate_kgm2ps = p.inertia_G_rate_kgm2ps;
  m.h_Nms = p.h_rel_Nms;
  m.h_rate_Nm = p.h_rel_rate_Nm;
  return m;
}

void Estimator::push(const double z, const double rate, const bool sampled,
                     const double sample_age_s) {
  const double out_kg = model_.core_mass_at_kg(core_z_m_) - model_.core_mass_at_kg(z);
  head_ = (head_ + 1) % kMaxHistory;
  count_ = std::min(count_ + 1, kMaxHistory);
  history_[static_cast<std::size_t>(head_)] =
      Entry{z, rate, out_kg, stored_kg_, discarded_kg_, -1.0, sampled, sample_age_s};
  shift_moments(out_kg);
  core_z_m_ = z;
  rate_mps_ = rate;
}

double Estimator::sampled_acceleration_mps2(const double rate, const double sample_age_s) const {
  // The core-bottom rate's change since the newest sample at least accel_baseline_cycles old
  // (or the oldest one while the history is younger), over the time between the two samples'
  // instants (EST-34): the cycles between them corrected by their ages, as a sensor whose
  // rate does not divide the cycle's has its samples anywhere within a cycle.
  int best = 0;  // age of the chosen earlier sample, in cycles (pre-push: back(age - 1))
  for (int age = 1; age < count_; ++age) {  // bounded by kMaxHistory
    if (!back(age - 1).sampled) continue;
    best = age;
    if (age >= cfg_.accel_baseline_cycles) break;
  }
  if (best == 0) return 0.0;
  const Entry& then = back(best - 1);
  const double cycles_s = best * dt_s_;
  const double span_s = cycles_s + then.sample_age_s - sample_age_s;
  return (rate - then.rate_mps) / (span_s > 0.5 * cycles_s ? span_s : cycles_s);
}

void Estimator::predict_arrivals() {
  // What left the mouth one transit time ago arrives now, split as it was then.
  if (transit_cycles_ <= 0) return;
  const double arrived_kg = back(transit_cycles_).out_kg;
  const double share = split_at_age(transit_cycles_ * dt_s_);
  Entry& e = history_[static_cast<std::size_t>(head_)];
  stored_kg_ = e.stored_kg = back(1).stored_kg + share * arrived_kg;
  discarded_kg_ = e.discarded_kg = back(1).discarded_kg + (1.0 - share) * arrived_kg;
}

bool Estimator::warm_start(const DrillSample& s, const double lift_threshold_m) {
  if (!model_.initialised()) return false;
  const double low = model_.core_bottom_min_z_m();
  massprops::ExtractionState cs{};
  model_.core_from_drill(s.core_bottom_z_m, s.core_bottom_rate_mps, 0.0, cs);
  const double z_now = std::min(std::max(cs.core_bottom_z_m, low), 0.0);
  const double rate = cs.core_bottom_rate_mps;
  const double total_kg = s.stored_kg + s.discarded_kg;
  const double noise_kg = 10.0 * cfg_.load_cell_sigma_kg;
  if (!(z_now - low > lift_threshold_m) && !(total_kg > noise_kg)) return false;
  // The arrived masses are known absolutely; their history is not: hold them (no split
  // increments until a baseline of new readings), and take the split as their ratio.
  stored_kg_ = s.stored_kg;
  discarded_kg_ = s.discarded_kg;
  if (total_kg > noise_kg) {
    alpha_arrived_ = s.stored_kg / total_kg;
    alpha_seen_ = 1;
  }
  // Core positions of the kept history, oldest first, at the sample's rate (clamped to the
  // core's domain), through the previous cycle; update(&sample) adds this one.
  const int ages = std::min(kMaxHistory - 2, transit_cycles_ + cfg_.split_baseline_cycles + 1);
  core_z_m_ = std::min(std::max(z_now - rate * ages * dt_s_, low), 0.0);
  for (int age = ages - 1; age >= 1; --age)
    push(std::min(std::max(z_now - rate * age * dt_s_, low), 0.0), rate, true, 0.0);
  return true;
}

Estimator::Learned Estimator::learned() const {
  Learned l;
  l.zone_scale = k_;
  l.zone_covariance = p_;
  l.load_cells_quarantined = quarantined_;
  l.split_samples = alpha_seen_;
  l.split_fraction = alpha_arrived_;
  l.split_rate_ps = alpha_rate_ps_;
  return l;
}

bool Estimator::restore(const Learned& l) {
  if (!model_.initialised()) return false;
  k_ = l.zone_scale;
  p_ = l.zone_covariance;
  quarantined_ = l.load_cells_quarantined;
  // The split: the record's, once it had measured one (else warm_start's ratio stands).
  if (l.split_samples > 0) {
    alpha_seen_ = l.split_samples;
    alpha_arrived_ = l.split_fraction;
    alpha_rate_ps_ = l.split_rate_ps;
  }
  apply_correction();
  return true;
}

void Estimator::measurement_update(const DrillSample& s) {
  // Scalar measurement of the zone scales k (docs/sdd/estimator.md, "Density correction"):
  // the load cells weigh y = a^T k + noise, a the prior-density zone masses that left the
  // mouth one transit time ago.
  // Sums over the zones in use only (the rest of a, k and P is padding).
  const int n = std::min(zones_, kBoxes);
  const ZoneVector a = extracted_prior_mass_kg(back(transit_cycles_).core_z_m);
  const double measured = s.stored_kg + s.discarded_kg;
  double predicted = 0.0;  // y^ = a^T k
  double pa[kBoxes];       // P a
  for (int i = 0; i < n; ++i) {
    predicted += k_(i) * a(i);
    pa[i] = 0.0;
    for (int j = 0; j < n; ++j) pa[i] += p_(i, j) * a(j);
  }
  double apa = 0.0;  // a^T P a
  for (int i = 0; i < n; ++i) apa += a(i) * pa[i];
  const double lc = cfg_.load_cell_sigma_kg, mf = cfg_.model_sigma_fraction * predicted;
  const double spread2 = apa + 2.0 * lc * lc + mf * mf;  // S = a^T P a + R
  innovation_kg_ = measured - predicted;  // nu = y - y^
  innovation_sigma_kg_ = std::sqrt(spread2);
  const double limit = cfg_.consistency_sigmas * innovation_sigma_kg_;
  const bool rejected = !(std::abs(innovation_kg_) <= limit);
  rejected_run_ = rejected ? std::min(rejected_run_ + 1, quarantine_cycles_) : 0;
  if (rejected_run_ >= quarantine_cycles_) quarantined_ = true;
  inconsistent_ = rejected || quarantined_;
  // Never let an outlier, or cells that kept disagreeing, move the densities. Nor let cells
  // near zero do it: they cannot read below zero, so there they weigh mostly their own clipped
  // noise, whose mean is not zero; the out-flow they see carries no density information
  // until it stands well clear of that floor (EST-33).
  if (inconsistent_ || !(predicted > kLearnAboveSigmas * lc)) return;
  // Kalman update with the gain K = P a / S: k+ = k + K nu, and P+ = P - (P a)(P a)^T / S,
  // the symmetric form of (1 - K a^T) P (exactly symmetric: pa_i pa_j = pa_j pa_i).
  for (int i = 0; i < n; ++i) {
    k_(i) += pa[i] / spread2 * innovation_kg_;
    for (int j = 0; j < n; ++j) p_(i, j) -= pa[i] * pa[j] / spread2;
  }
}

void Estimator::split_update() {
  // Stored fraction from the load-cell increments over the baseline: the split of the
  // material that left the mouth one transit time and half a baseline ago. Its rate comes
  // from two consecutive baselines, smoothed, so the split can be carried forward over the
  // transit window to the mouth.
  const int w = cfg_.split_baseline_cycles;
  const Entry& now = back(0);
  const Entry& then = back(w);
  const double ds = now.stored_kg - then.stored_kg;
  const double dd = now.discarded_kg - then.discarded_kg;
  const double noise = 20.0 * cfg_.load_cell_sigma_kg;  // increments well above the noise only
  if (!(ds + dd > noise)) return;
  const double measured = ds / (ds + dd);
  history_[static_cast<std::size_t>(head_)].alpha_arrived = measured;
  const Entry& prev = back(w);
  if (alpha_seen_ > w && prev.alpha_arrived >= 0.0) {
    const double rate = (measured - prev.alpha_arrived) / (w * dt_s_);
    alpha_rate_ps_ += kSplitRateGain * (rate - alpha_rate_ps_);
  }
  alpha_arrived_ = measured;
  if (alpha_seen_ < 0x7FFFFFFF) ++alpha_seen_;
}

void Estimator::shift_moments(double new_kg) {
  if (transit_cycles_ <= 0) return;
  // Every entry ages by one cycle, u -> u + d: binomial shift of M_p = sum m u^p; then the
  // new entry enters at u = d/2 and the one now a full transit time old leaves. O(1) per cycle
  // instead of a pass over the window; the sums stay exact up to rounding (a few 1e-16 per
  // cycle, relative).
  const double d = 1.0 / transit_cycles_;
  double* m = moments_.data();
  m[3] += 3.0 * d * m[2] + 3.0 * d * d * m[1] + d * d * d * m[0];
  m[2] += 2.0 * d * m[1] + d * d * m[0];
  m[1] += d * m[0];
  const double u_in = 0.5 * d;
  const double u_out = (transit_cycles_ + 0.5) * d;
  const double out_kg = back(transit_cycles_).out_kg;  // zero while the history is young
  double pin = new_kg, pout = out_kg;
  for (int p = 0; p < 4; ++p) {
    m[p] += pin - pout;
    pin *= u_in;
    pout *= u_out;
  }
}

void Estimator::transit_sums(double& s0, double& s1, double& s2, double& d0, double& d1,
                             double& d2) const {
  const int window = std::min(transit_cycles_, count_ - 1);
  if (window <= 0) return;
  const double* m = moments_.data();
  const double du = 1.0 / transit_cycles_;
  double u = 0.5 * du;
  int idx = head_;
  // The split is linear in age, a(age) = a0 - r age with age = u tau, unless clipped at 0 or 1
  // somewhere in the window: then sum entry by entry.
  const double tau_s = transit_cycles_ * dt_s_;
  const double a_new = split_at_age(0.0), a_old = split_at_age(tau_s);
  const double a0 = split_at_age_unclipped(0.0);
  const double r_tau = a0 - split_at_age_unclipped(tau_s);
  if (a_new == split_at_age_unclipped(0.0) && a_old == split_at_age_unclipped(tau_s)) {
    s0 = a0 * m[0] - r_tau * m[1];
    s1 = a0 * m[1] - r_tau * m[2];
    s2 = a0 * m[2] - r_tau * m[3];
  } else {
    for (int j = 0; j < window; ++j) {  // bounded by kMaxHistory
      const double a = split_at_age(u * tau_s);
      const double mj = history_[static_cast<std::size_t>(idx)].out_kg;
      s0 += a * mj;
      s1 += a * mj * u;
      s2 += a * mj * u * u;
      u += du;
      idx = idx == 0 ? kMaxHistory - 1 : idx - 1;
    }
  }
  d0 = m[0] - s0;
  d1 = m[1] - s1;
  d2 = m[2] - s2;
}

double Estimator::split_at_age_unclipped(double age_s) const {
  if (alpha_seen_ == 0) return cfg_.stored_fraction0;
  return alpha_arrived_ + alpha_rate_ps_ * (split_lead_s_ - age_s);
}

double Estimator::split_at_age(double age_s) const {
  return std::min(std::max(split_at_age_unclipped(age_s), 0.0), 1.0);
}

void Estimator::apply_correction() {
  double change = 0.0;
  for (int z = 0; z < zones_; ++z)
    change = std::max(change, std::abs(k_(z) - k_applied_(z)) / k_applied_(z));
  if (change <= 1e-6) return;
  massprops::DensityScale scale = massprops::unit_density_scale();
  for (int b = 0; b < model_.config().body.box_count && b < kBoxes; ++b) {
    const auto ub = static_cast<std::size_t>(b);
    // A correction that would make a density non-positive is not physical: keep 5 % at least.
    scale[ub] = std::max(k_(zone_of_box_[ub]), 0.05);
  }
  if (model_.set_density_scale(scale) != massprops::Status::kOk) return;
  k_applied_ = k_;
  ++revision_;
}

Status Estimator::update(const DrillSample* sample) {
  if (!model_.initialised()) return Status::kNotInitialised;
  const double low = model_.core_bottom_min_z_m();
  double z = core_z_m_, rate = rate_mps_;
  if (sample != nullptr) {
    // Map the drill bottom onto the core (the drill lifts nothing until it reaches material),
    // and keep the core inside its domain: the task's range check has already rejected
    // anything beyond the configured margin, what is left is sensor noise at the ends.
    massprops::ExtractionState cs{};
    model_.core_from_drill(sample->core_bottom_z_m, sample->core_bottom_rate_mps, 0.0, cs);
    // The sample was taken age_s before this cycle, at a time that varies from cycle to cycle
    // when the sensor's rate does not divide the cycle's: carry it to the cycle's instant
    // (EST-34), so that the per-cycle out-flow is not modulated by the sampling phase.
    z = cs.core_bottom_z_m + cs.core_bottom_rate_mps * sample_age_s(*sample);
    rate = cs.core_bottom_rate_mps;
    accel_mps2_ = sampled_acceleration_mps2(rate, sample_age_s(*sample));
    cycles_since_sample_ = 0;
  } else {
    // Dead reckoning between samples (a sensor slower than the cycle, or a lost sample):
    // the core moves on at its rate and, for a sensor period or two, its acceleration (EST-32).
    if (cycles_since_sample_ < kAccelHoldCycles) {
      ++cycles_since_sample_;
      z = core_z_m_ + (rate_mps_ + 0.5 * accel_mps2_ * dt_s_) * dt_s_;
      rate = rate_mps_ + accel_mps2_ * dt_s_;
    } else {
      accel_mps2_ = 0.0;
      z = core_z_m_ + rate_mps_ * dt_s_;
    }
  }
  z = std::min(std::max(z, low), 0.0);
  push(z, rate, sample != nullptr, sample != nullptr ? sample_age_s(*sample) : 0.0);

  if (sample != nullptr) {
    // The load cells too, by what the model says arrived since the sample was taken (EST-34).
    DrillSample now = *sample;
    const double age_s = sample_age_s(*sample);
    const double arriving_kgps = transit_cycles_ > 0 ? back(transit_cycles_).out_kg / dt_s_ : 0.0;
    const double share = split_at_age(transit_cycles_ * dt_s_);
    now.stored_kg += share * arriving_kgps * age_s;
    now.discarded_kg += (1.0 - share) * arriving_kgps * age_s;
    Entry& e = history_[static_cast<std::size_t>(head_)];
    stored_kg_ = e.stored_kg = now.stored_kg;
    discarded_kg_ = e.discarded_kg = now.discarded_kg;
    measurement_update(now);
  }
  if (sample != nullptr && !inconsistent_) {
    split_update();
    apply_correction();
  } else {
    // No load-cell reading this cycle, or one the consistency test rejected (which is not
    // data, EST-30): the arrived masses grow by what the model says arrived.
    predict_arrivals();
  }

  // Material on the conveyors: entries younger than the transit time, at the path fraction
  // u of their mid-cycle age, split by the stored fraction of their time.
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, d0 = 0.0, d1 = 0.0, d2 = 0.0;
  transit_sums(s0, s1, s2, d0, d1, d2);
  massprops::ExtractionState st{};
  model_.core_from_drill(z, rate, accel_mps2_, st);
  st.core_bottom_z_m = z;
  st.stored_fraction = split_at_age(0.0);
  st.stored_fraction_rate_ps = alpha_seen_ > 0 ? alpha_rate_ps_ : 0.0;
  const double tau_s = transit_cycles_ * dt_s_;
  const double a_arr = split_at_age(tau_s);
  // Flow arriving now and its rate, from the entries one transit time old.
  const double arr_kgps = transit_cycles_ > 0 ? back(transit_cycles_).out_kg / dt_s_ : 0.0;
  const double arr_rate_kgps2 =
      transit_cycles_ > 0 ? (back(transit_cycles_ - 1).out_kg - back(transit_cycles_).out_kg) /
                                (dt_s_ * dt_s_)
                          : 0.0;
  auto path = [&](double share, double share_rate, double arrived, double m0, double m1,
                  double m2, massprops::PathState& p) {
    p.arrived_kg = std::max(arrived, 0.0);
    p.transit_kg = m0;
    p.transit_u1_kg = m1;
    p.transit_u2_kg = m2;
    p.arrival_kgps = share * arr_kgps;
    p.arrival_rate_kgps2 = share * arr_rate_kgps2 + share_rate * arr_kgps;
  };
  path(a_arr, st.stored_fraction_rate_ps, stored_kg_, s0, s1, s2, st.store);
  path(1.0 - a_arr, -st.stored_fraction_rate_ps, discarded_kg_, d0, d1, d2, st.discard);
  const int spare = 1 - props_current_;
  massprops::MassProperties& next = props_[static_cast<std::size_t>(spare)];
  if (model_.evaluate(st, next) != massprops::Status::kOk || !next.inertia_G_kgm2.allFinite())
    return Status::kModelError;
  props_current_ = spare;
  return Status::kOk;
}

}  // namespace spinhold::estimator
