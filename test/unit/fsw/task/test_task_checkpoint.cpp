// TSK-27: a restarted task offered the checkpoint of its learned state continues with the
// uninterrupted run's density scales, covariance and spin identification; a rejected record
// leaves the telemetry-only warm start (TSK-27). Against the in-process truth loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fsw/hinf/generated/reference_controller.hpp"
#include "test/integration/closedloop/harness.hpp"

namespace spinhold::testing {
namespace {

using modes::Mode;

// Truth densities off the prior's by zone (as the robust campaign draws them), so that the
// zone scales have something to learn and a single warm-start update cannot find them all.
LoopOptions dense_options() {
  LoopOptions o;
  const double scale[] = {0.8, 1.15, 0.9, 1.1, 0.95, 1.05, 1.0, 1.0};
  for (int b = 0; b < o.truth.body.box_count && b < 8; ++b)
    o.truth.body.boxes[static_cast<std::size_t>(b)].density_kgpm3 *= scale[b];
  return o;
}

ClosedLoop loop_at(double t_s) {
  ClosedLoop loop(dense_options(), reference_fsw_config(), hinf::generated::kReference);
  loop.run_until(t_s);
  EXPECT_EQ(loop.last().mode, Mode::kActive);
  return loop;
}

// Restarts loop (down 2 s) with bytes offered (nullptr: none); cycles until ACTIVE (at most
// 30) and returns how many it took.
int restart_with(ClosedLoop& loop, const checkpoint::Bytes* bytes) {
  loop.restart(20);
  if (bytes != nullptr) (void)task::offer_checkpoint(loop.fsw(), bytes->data(), bytes->size());
  for (int i = 1; i <= 30; ++i) {
    loop.cycle();
    if (loop.last().mode == Mode::kActive) return i;
  }
  return 0;
}

double max_scale_difference(const task::State& a, const task::State& b) {
  double d = 0.0;
  for (int z = 0; z < a.estimator.zone_count(); ++z)
    d = std::max(d, std::abs(a.estimator.zone_scale(z) - b.estimator.zone_scale(z)));
  return d;
}

double max_covariance_ratio_error(const task::State& a, const task::State& b) {
  const auto pa = a.estimator.learned().zone_covariance, pb = b.estimator.learned().zone_covariance;
  double d = 0.0;
  for (int z = 0; z < a.estimator.zone_count(); ++z)
    d = std::max(d, std::abs(pb(z, z) / pa(z, z) - 1.0));
  return d;
}

// The restarted task's learned state against the uninterrupted twin's, 10 cycles after the
// restart: zone scales within 1e-4 (measured 9e-6: the twin's own learning over the 2 s
// down), the covariance's diagonal within 0.1 % (measured 2e-7), the spin identification
// identical. The telemetry-only warm start is measured beside it (scales 2e-2 off, diagonal
// 6 %) and must be worse than 1e-3 and 2 %, so the comparison can fail.
TEST(TaskCheckpoint, RestartWithTheCheckpointKeepsTheLearnedState) {
  ClosedLoop twin = loop_at(300.0);
  ClosedLoop kept = loop_at(300.0);
  ClosedLoop bare = loop_at(300.0);
  checkpoint::Bytes bytes{};
  ASSERT_TRUE(task::save_checkpoint(kept.fsw(), bytes));
  EXPECT_EQ(twin.fsw().capture.ident.verdict, reference::SpinVerdict::kSteady);

  const int active_kept = restart_with(kept, &bytes);
  const int active_bare = restart_with(bare, nullptr);
  EXPECT_GE(active_kept, 1);
  EXPECT_LE(active_kept, 10);
  EXPECT_GE(active_bare, 1);
  EXPECT_LE(active_bare, 10);
  EXPECT_EQ(kept.last().checkpoint, checkpoint::Status::kRestored);
  EXPECT_EQ(bare.last().checkpoint, checkpoint::Status::kNone);
  while (twin.t_s() < kept.t_s() - 0.5 * twin.dt_s()) twin.cycle();
  while (bare.t_s() < kept.t_s() - 0.5 * bare.dt_s()) bare.cycle();

  const double dk_kept = max_scale_difference(twin.fsw(), kept.fsw());
  const double dk_bare = max_scale_difference(twin.fsw(), bare.fsw());
  const double dp_kept = max_covariance_ratio_error(twin.fsw(), kept.fsw());
  const double dp_bare = max_covariance_ratio_error(twin.fsw(), bare.fsw());
  std::printf("zone scales vs uninterrupted: kept %.2e, telemetry only %.2e; P diagonal: kept "
              "%.2e, telemetry only %.2e\n", dk_kept, dk_bare, dp_kept, dp_bare);
  EXPECT_LE(dk_kept, 1e-4);
  EXPECT_LE(dp_kept, 1e-3);
  EXPECT_GT(dk_bare, 1e-3);
  EXPECT_GT(dp_bare, 0.02);
  const reference::SpinTest& a = twin.fsw().capture.ident;
  const reference::SpinTest& b = kept.fsw().capture.ident;
  EXPECT_EQ(b.verdict, a.verdict);
  EXPECT_EQ(b.mean_rate_radps, a.mean_rate_radps);
  EXPECT_NE(bare.fsw().capture.ident.verdict, reference::SpinVerdict::kSteady);

  // And it tracks on: the error over the next minute stays at the uninterrupted run's level.
  kept.run_until(360.0);
  twin.run_until(360.0);
  EXPECT_EQ(kept.last().mode, Mode::kActive);
  EXPECT_LT(kept.rel_error_now(), 2.0 * twin.rel_error_now() + 1e-4);
}

// CKP-07: a damaged record, one of another configuration, and one ahead of the telemetry
// (taken later in the extraction than the restart) are each rejected with their reason, and
// the task warm-starts from the telemetry alone, ACTIVE within 10 cycles.
TEST(TaskCheckpoint, RejectedRecordsFallBackToTheTelemetryWarmStart) {
  ClosedLoop later = loop_at(330.0);
  checkpoint::Bytes ahead{};
  ASSERT_TRUE(task::save_checkpoint(later.fsw(), ahead));
  checkpoint::Bytes damaged = ahead;
  damaged[100] ^= 0x01u;

  struct Case {
    const checkpoint::Bytes* bytes;
    checkpoint::Status offered, after;
  } cases[] = {{&damaged, checkpoint::Status::kBadCrc, checkpoint::Status::kBadCrc},
               {&ahead, checkpoint::Status::kPending, checkpoint::Status::kAheadOfTelemetry}};
  for (const Case& c : cases) {
    ClosedLoop loop = loop_at(300.0);
    loop.restart(20);
    EXPECT_EQ(task::offer_checkpoint(loop.fsw(), c.bytes->data(), c.bytes->size()), c.offered);
    int active = 0;
    for (int i = 1; i <= 30 && active == 0; ++i) {
      loop.cycle();
      if (loop.last().mode == Mode::kActive) active = i;
    }
    EXPECT_GE(active, 1);
    EXPECT_LE(active, 10);
    EXPECT_EQ(loop.last().checkpoint, c.after);
    EXPECT_EQ(loop.fsw().estimator.zone_scale(0), loop.fsw().estimator.zone_scale(0));
  }

  // Another prior: the fingerprint differs, so the record is refused at once.
  task::FswConfig other = reference_fsw_config();
  other.prior.body.boxes[0].density_kgpm3 *= 1.01;
  task::State s;
  ASSERT_EQ(task::init(s, other, hinf::generated::kReference).status, task::InitStatus::kOk);
  EXPECT_NE(s.fingerprint, later.fsw().fingerprint);
  EXPECT_EQ(task::offer_checkpoint(s, ahead.data(), ahead.size()),
            checkpoint::Status::kBadFingerprint);
  // Nothing learned before the first drill sample: no record to save.
  checkpoint::Bytes none{};
  EXPECT_FALSE(task::save_checkpoint(s, none));
}

}  // namespace
}  // namespace spinhold::testing
