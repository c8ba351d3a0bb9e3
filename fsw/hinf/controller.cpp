#include "fsw/hinf/controller.hpp"

#include <cmath>

namespace spinhold::hinf {
namespace {

using MatN3 = Eigen::Matrix<double, kMaxOrder, kAxes, Eigen::RowMajor>;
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

bool finite3(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// The arithmetic of one step for a design of order N: loops over the N states in use only
// (the padding is zero, so it would only cost work), every sum in index order. One
// instantiation per possible order, chosen at run time from Design::order (step), so the
// compiler unrolls the short fixed-length sums.
template <int N>
[[gnu::noinline]] void step_order(const Design& d, const State& state,
                                  const Vec3& rate_error_radps, const Vec3& torque_limit_Nm,
                                  State& next, Output& out) {
  constexpr int n = N;
  const auto at = [](const auto& m, const int cols, const int i, const int j) {
    return m[static_cast<std::size_t>(i * cols + j)];
  };
  const auto mul3 = [&](const std::array<double, kAxes * kAxes>& m, const Vec3& v, const int i) {
    return (at(m, kAxes, i, 0) * v[0] + at(m, kAxes, i, 1) * v[1]) + at(m, kAxes, i, 2) * v[2];
  };
  // The state is read once, into locals, before anything is stored: loads from it that
  // follow the stores into the new state can otherwise collide with them in the store
  // buffer's address check (4 KiB aliasing, depending on where the two happen to lie).
  std::array<double, static_cast<std::size_t>(n)> xhat;
  for (std::size_t j = 0; j < xhat.size(); ++j) xhat[j] = state.observer[j];
  const Vec3 w1_state = state.w1;
  const auto x = [&](const int j) { return xhat[static_cast<std::size_t>(j)]; };
  Vec3 innovation;
  Vec3 u_s;
  Vec3 torque;
  for (int i = 0; i < kAxes; ++i) {
    double cx = 0.0;
    for (int j = 0; j < n; ++j) cx += at(d.obs_c, kMaxOrder, i, j) * x(j);
    innovation[i] = cx - mul3(d.w2, rate_error_radps, i);
  }
  for (int i = 0; i < kAxes; ++i) {
    double fx = 0.0;
    for (int j = 0; j < n; ++j) fx += at(d.fb_f, kMaxOrder, i, j) * x(j);
    u_s[i] = fx + mul3(d.fb_l, innovation, i);
  }
  for (int i = 0; i < kAxes; ++i) torque[i] = mul3(d.w1_c, w1_state, i) + mul3(d.w1_d, u_s, i);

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
  Vec3 achieved;  // tau_sat - W1c x_w
  for (int i = 0; i < kAxes; ++i) achieved[i] = torque_sat[i] - mul3(d.w1_c, w1_state, i);
  Vec3 u_s_applied;
  for (int i = 0; i < kAxes; ++i) u_s_applied[i] = mul3(d.w1_d_inv, achieved, i);
  // Written element by element straight into next and out (which may be the state read
  // above): a local State copied at the end would be read back as packets right after its
  // elements were stored one by one, a store-forwarding stall per packet.
  for (int i = 0; i < n; ++i) {
    double ax = 0.0;
    for (int j = 0; j < n; ++j) ax += at(d.obs_a, kMaxOrder, i, j) * x(j);
    double bu = 0.0;
    double hr = 0.0;
    for (int j = 0; j < kAxes; ++j) {
      bu += at(d.obs_b, kAxes, i, j) * u_s_applied[j];
      hr += at(d.obs_h, kAxes, i, j) * innovation[j];
    }
    next.observer[static_cast<std::size_t>(i)] = (ax + bu) + hr;
  }
  for (int i = n; i < kMaxOrder; ++i) next.observer[static_cast<std::size_t>(i)] = 0.0;  // HINF-11
  for (int i = 0; i < kAxes; ++i) {
    next.w1[i] = mul3(d.hanus_a, w1_state, i) + mul3(d.hanus_b, torque_sat, i);
  }
  for (int i = 0; i < kAxes; ++i) {
    out.torque_Nm[i] = torque_sat[i];
    out.unsaturated_torque_Nm[i] = torque[i];
  }
  out.saturated_axes = mask;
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
  return finite ? Status::kOk : Status::kBadDesign;
}

State reset() { return State{}; }

Status bumpless_init(const Design& d, const Vec3& torque_Nm, State& state) {
  const Status design_status = check_design(d);
  if (design_status != Status::kOk) {
    return design_status;
  }
  if (!finite3(torque_Nm)) {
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
  // On a fault: the state unchanged, zero torque (step_order writes every field otherwise).
  const auto fault = [&](const Status st) {
    out = Output{};
    next = state;  // a self-assignment when they are the same object
    return st;
  };
  // The design is checked by the caller at start-up (check_design); the cheap structural
  // part is repeated here so a corrupted order can never index past the arrays.
  if (d.order < 1 || d.order > kMaxOrder) {
    return fault(Status::kBadDesign);
  }
  if (!finite3(rate_error_radps) || !finite3(state.w1) || !all_finite(state.observer)) {
    return fault(Status::kNonFiniteInput);
  }
  for (int i = 0; i < kAxes; ++i) {
    if (!std::isfinite(torque_limit_Nm[i]) || torque_limit_Nm[i] < 0.0) {
      return fault(Status::kBadLimit);
    }
  }

  // A switch rather than a table of function pointers: every call stays visible to the
  // call-graph (recursion) check.
  static_assert(kMaxOrder == 12, "one case per possible order");
  const Vec3& e = rate_error_radps;
  const Vec3& lim = torque_limit_Nm;
  switch (d.order) {
    case 1: step_order<1>(d, state, e, lim, next, out); break;
    case 2: step_order<2>(d, state, e, lim, next, out); break;
    case 3: step_order<3>(d, state, e, lim, next, out); break;
    case 4: step_order<4>(d, state, e, lim, next, out); break;
    case 5: step_order<5>(d, state, e, lim, next, out); break;
    case 6: step_order<6>(d, state, e, lim, next, out); break;
    case 7: step_order<7>(d, state, e, lim, next, out); break;
    case 8: step_order<8>(d, state, e, lim, next, out); break;
    case 9: step_order<9>(d, state, e, lim, next, out); break;
    case 10: step_order<10>(d, state, e, lim, next, out); break;
    case 11: step_order<11>(d, state, e, lim, next, out); break;
    default: step_order<12>(d, state, e, lim, next, out); break;  // order == 12 (checked above)
  }
  return Status::kOk;
}

}  // namespace spinhold::hinf
