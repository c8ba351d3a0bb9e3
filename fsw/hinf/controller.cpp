#include "fsw/hinf/controller.hpp"

#include <cmath>
#include <limits>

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

// Rows i and i + 1 of m (row-major, `cols` columns) times x[0..len) side by side (a Pair,
// fsw/common/linalg.hpp): each lane keeps its own row's sum from 0.0 in index order, the
// scalar form's bits.
template <int Len, std::size_t K>
[[gnu::always_inline]] inline Pair rows2_times(const std::array<double, K>& m, const int cols,
                                               const int i, const double* x) {
  Pair acc = {0.0, 0.0};
  for (int j = 0; j < Len; ++j) {
    const Pair mij = {m[static_cast<std::size_t>(i * cols + j)],
                      m[static_cast<std::size_t>((i + 1) * cols + j)]};
    acc += mij * x[j];
  }
  return acc;
}

// Rows i and i + 1 of a 3 x 3 matrix times v, in mul3's form (m0 v0 + m1 v1) + m2 v2.
[[gnu::always_inline]] inline Pair rows2_mul3(const std::array<double, kAxes * kAxes>& m,
                                              const int i, const double* v) {
  const auto u = static_cast<std::size_t>(i * kAxes);
  const Pair c0 = {m[u], m[u + kAxes]};
  const Pair c1 = {m[u + 1], m[u + kAxes + 1]};
  const Pair c2 = {m[u + 2], m[u + kAxes + 2]};
  return (c0 * v[0] + c1 * v[1]) + c2 * v[2];
}

// The arithmetic of one step for a design of order N: loops over the N states in use only
// (the padding is zero, so it would only cost work), every sum in index order. One
// instantiation per possible order, chosen at run time from Design::order (step), so the
// compiler unrolls the short fixed-length sums. Rows go two at a time (rows2_times), which
// halves the multiplications and additions issued without changing a bit.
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
  // Rows i of m (cols columns) times x[0..len), from 0.0 in index order: the odd row left over.
  const auto row_times = [&](const auto& m, const int cols, const int i, const double* x,
                             const int len) {
    double acc = 0.0;
    for (int j = 0; j < len; ++j) acc += at(m, cols, i, j) * x[j];
    return acc;
  };
  // The state is read once, into locals, before anything is stored: loads from it that
  // follow the stores into the new state can otherwise collide with them in the store
  // buffer's address check (4 KiB aliasing, depending on where the two happen to lie).
  double xhat[n];
  for (int j = 0; j < n; ++j) xhat[j] = state.observer[static_cast<std::size_t>(j)];
  const Vec3 w1_state = state.w1;
  const double e[kAxes] = {rate_error_radps[0], rate_error_radps[1], rate_error_radps[2]};
  // innovation = C x - W2 e; u_s = F x + L innovation (rows 0-1 as a pair, row 2 alone),
  // each product in the form of the scalar code: sums over x from 0.0, 3 x 3 ones as mul3.
  double innovation[kAxes];
  {
    const Pair cx = rows2_times<n>(d.obs_c, kMaxOrder, 0, xhat);
    const Pair r = cx - rows2_mul3(d.w2, 0, e);
    innovation[0] = r[0];
    innovation[1] = r[1];
    innovation[2] = row_times(d.obs_c, kMaxOrder, 2, xhat, n) - mul3(d.w2, rate_error_radps, 2);
  }
  double u_s[kAxes];
  {
    const Pair r = rows2_times<n>(d.fb_f, kMaxOrder, 0, xhat) + rows2_mul3(d.fb_l, 0, innovation);
    u_s[0] = r[0];
    u_s[1] = r[1];
    const Vec3 inn(innovation[0], innovation[1], innovation[2]);
    u_s[2] = row_times(d.fb_f, kMaxOrder, 2, xhat, n) + mul3(d.fb_l, inn, 2);
  }
  const Vec3 u_s_v(u_s[0], u_s[1], u_s[2]);
  Vec3 torque;
  for (int i = 0; i < kAxes; ++i) torque[i] = mul3(d.w1_c, w1_state, i) + mul3(d.w1_d, u_s_v, i);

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
  double u_s_applied[kAxes];
  for (int i = 0; i < kAxes; ++i) u_s_applied[i] = mul3(d.w1_d_inv, achieved, i);
  // x+ = (A x + B u_s') + H innovation, written element by element straight into next (which
  // may be the state read above): a local State copied at the end would be read back as
  // packets right after its elements were stored one by one, a store-forwarding stall per
  // packet.
  int i = 0;
  for (; i + 1 < n; i += 2) {
    const Pair r = (rows2_times<n>(d.obs_a, kMaxOrder, i, xhat) +
                    rows2_times<kAxes>(d.obs_b, kAxes, i, u_s_applied)) +
                   rows2_times<kAxes>(d.obs_h, kAxes, i, innovation);
    next.observer[static_cast<std::size_t>(i)] = r[0];
    next.observer[static_cast<std::size_t>(i + 1)] = r[1];
  }
  if (i < n) {
    next.observer[static_cast<std::size_t>(i)] =
        (row_times(d.obs_a, kMaxOrder, i, xhat, n) + row_times(d.obs_b, kAxes, i, u_s_applied, kAxes)) +
        row_times(d.obs_h, kAxes, i, innovation, kAxes);
  }
  for (int k = n; k < kMaxOrder; ++k) next.observer[static_cast<std::size_t>(k)] = 0.0;  // HINF-11
  for (int k = 0; k < kAxes; ++k) {
    next.w1[k] = mul3(d.hanus_a, w1_state, k) + mul3(d.hanus_b, torque_sat, k);
  }
  for (int k = 0; k < kAxes; ++k) {
    out.torque_Nm[k] = torque_sat[k];
    out.unsaturated_torque_Nm[k] = torque[k];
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
  // x * 0 is NaN exactly when x is infinite or NaN: the sum of the products is 0 exactly when
  // every input is finite (one pass, pairs side by side, no branch per value).
  Pair probe = {rate_error_radps[0] * 0.0, state.w1[0] * 0.0};
  probe += Pair{rate_error_radps[1], rate_error_radps[2]} * 0.0;
  probe += Pair{state.w1[1], state.w1[2]} * 0.0;
  static_assert(kMaxOrder % 2 == 0, "the observer goes in pairs");
  for (std::size_t k = 0; k < kMaxOrder; k += 2)
    probe += Pair{state.observer[k], state.observer[k + 1]} * 0.0;
  if (probe[0] + probe[1] != 0.0) {
    return fault(Status::kNonFiniteInput);
  }
  for (int i = 0; i < kAxes; ++i) {
    // Not (0 <= limit <= max): negative, infinite or NaN.
    if (!(torque_limit_Nm[i] >= 0.0 && torque_limit_Nm[i] <= std::numeric_limits<double>::max())) {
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
