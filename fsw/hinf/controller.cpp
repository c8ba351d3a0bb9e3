#include "fsw/hinf/controller.hpp"

#include <cmath>

namespace spinhold::hinf {
namespace {

using MatN = Eigen::Matrix<double, kMaxOrder, kMaxOrder, Eigen::RowMajor>;
using MatN3 = Eigen::Matrix<double, kMaxOrder, kAxes, Eigen::RowMajor>;
using Mat3N = Eigen::Matrix<double, kAxes, kMaxOrder, Eigen::RowMajor>;
using Mat33 = Eigen::Matrix<double, kAxes, kAxes, Eigen::RowMajor>;
using VecN = Eigen::Matrix<double, kMaxOrder, 1>;

template <typename M, std::size_t K>
Eigen::Map<const M> view(const std::array<double, K>& a) {
  static_assert(static_cast<std::size_t>(M::RowsAtCompileTime * M::ColsAtCompileTime) == K);
  return Eigen::Map<const M>(a.data());
}

template <std::size_t K>
bool all_finite(const std::array<double, K>& a) {
  for (std::size_t i = 0; i < K; ++i) {
    if (!std::isfinite(a[i])) {
      return false;
    }
  }
  return true;
}

// The padding beyond `order` is zero (checked by check_design), so the full fixed-size
// products equal the order-sized ones of docs/sdd/hinf.md, "What a step computes", and the
// observer's states beyond the order stay zero.
bool padding_is_zero(const Design& d) {
  for (int i = d.order; i < kMaxOrder; ++i) {
    if (!view<MatN>(d.obs_a).row(i).isZero(0.0) || !view<MatN>(d.obs_a).col(i).isZero(0.0) ||
        !view<MatN3>(d.obs_b).row(i).isZero(0.0) || !view<MatN3>(d.obs_h).row(i).isZero(0.0) ||
        !view<MatN3>(d.init_obs_from_w1).row(i).isZero(0.0) ||
        !view<Mat3N>(d.obs_c).col(i).isZero(0.0) || !view<Mat3N>(d.fb_f).col(i).isZero(0.0)) {
      return false;
    }
  }
  return true;
}

}  // namespace

Status check_design(const Design& d) {
  if (d.order < 1 || d.order > kMaxOrder || !(d.sample_time_s > 0.0) ||
      !std::isfinite(d.sample_time_s)) {
    return Status::kBadDesign;
  }
  const bool finite = all_finite(d.obs_a) && all_finite(d.obs_b) && all_finite(d.obs_c) &&
                      all_finite(d.obs_h) && all_finite(d.fb_f) && all_finite(d.fb_l) &&
                      all_finite(d.w2) && all_finite(d.w1_c) && all_finite(d.w1_d) &&
                      all_finite(d.w1_d_inv) && all_finite(d.hanus_a) && all_finite(d.hanus_b) &&
                      all_finite(d.init_w1_from_torque) && all_finite(d.init_obs_from_w1);
  return finite && padding_is_zero(d) ? Status::kOk : Status::kBadDesign;
}

State reset() { return State{}; }

Status bumpless_init(const Design& d, const Vec3& torque_Nm, State& state) {
  const Status design_status = check_design(d);
  if (design_status != Status::kOk) {
    return design_status;
  }
  if (!torque_Nm.allFinite()) {
    return Status::kNonFiniteInput;
  }
  State s{};
  s.w1 = view<Mat33>(d.init_w1_from_torque) * torque_Nm;
  Eigen::Map<VecN>(s.observer.data()) = view<MatN3>(d.init_obs_from_w1) * s.w1;
  state = s;
  return Status::kOk;
}

Status step(const Design& d, const State& state, const Vec3& rate_error_radps,
            const Vec3& torque_limit_Nm, State& next, Output& out) {
  // On a fault: the state unchanged, zero torque.
  const auto fault = [&](const Status st) {
    out = Output{};
    next = state;  // a self-assignment when they are the same object
    return st;
  };
  // The design is checked by the caller at start-up (check_design); the cheap structural
  // part is repeated here so a corrupted order can never make the padding matter.
  if (d.order < 1 || d.order > kMaxOrder) {
    return fault(Status::kBadDesign);
  }
  const Eigen::Map<const VecN> xhat(state.observer.data());
  if (!rate_error_radps.allFinite() || !state.w1.allFinite() || !xhat.allFinite()) {
    return fault(Status::kNonFiniteInput);
  }
  for (int i = 0; i < kAxes; ++i) {
    if (!std::isfinite(torque_limit_Nm[i]) || !(torque_limit_Nm[i] >= 0.0)) {
      return fault(Status::kBadLimit);
    }
  }

  // docs/sdd/hinf.md, "What a step computes":
  //   y = W2 δω;  r = C x̂ − y;  u_s = F x̂ + L r;  τ = W1c x_w + W1d u_s
  const Vec3& x_w = state.w1;
  const Vec3 y = view<Mat33>(d.w2) * rate_error_radps;
  const Vec3 r = view<Mat3N>(d.obs_c) * xhat - y;
  const Vec3 u_s = view<Mat3N>(d.fb_f) * xhat + view<Mat33>(d.fb_l) * r;
  const Vec3 torque = view<Mat33>(d.w1_c) * x_w + view<Mat33>(d.w1_d) * u_s;

  // τ_sat = clamp(τ, ±limit) per axis
  Vec3 torque_sat = torque;
  std::uint8_t mask = 0;
  for (int i = 0; i < kAxes; ++i) {
    const double lim = torque_limit_Nm[i];
    if (torque[i] > lim) {
      torque_sat[i] = lim;
      mask = static_cast<std::uint8_t>(mask | (1U << i));
    } else if (torque[i] < -lim) {
      torque_sat[i] = -lim;
      mask = static_cast<std::uint8_t>(mask | (1U << i));
    }
  }

  // Anti-windup: the observer and W1 see what was actually applied.
  //   u_s' = W1d⁻¹ (τ_sat − W1c x_w);  x̂⁺ = A x̂ + B u_s' + H r;  x_w⁺ = Ha x_w + Hb τ_sat
  const Vec3 u_s_applied = view<Mat33>(d.w1_d_inv) * (torque_sat - view<Mat33>(d.w1_c) * x_w);
  // Row by row over the order: the rows beyond it are zero, and so are those states.
  State s;
  for (int i = 0; i < d.order; ++i) {
    s.observer[static_cast<std::size_t>(i)] = view<MatN>(d.obs_a).row(i).dot(xhat) +
                                              view<MatN3>(d.obs_b).row(i).dot(u_s_applied) +
                                              view<MatN3>(d.obs_h).row(i).dot(r);
  }
  s.w1 = view<Mat33>(d.hanus_a) * x_w + view<Mat33>(d.hanus_b) * torque_sat;

  next = s;  // after every read of `state`, which may be the same object
  out.torque_Nm = torque_sat;
  out.unsaturated_torque_Nm = torque;
  out.saturated_axes = mask;
  return Status::kOk;
}

}  // namespace spinhold::hinf
