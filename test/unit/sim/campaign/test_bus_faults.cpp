// The bus fault model (docs/sdd/sim.md SIM-17): loss within binomial bounds, exact delay,
// Gilbert–Elliott bursts of the configured mean length, corruption seen by the E2E check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "fsw/can/dictionary.hpp"
#include "sim/simulator/faults.hpp"

namespace sim = spinhold::simulator;
namespace can = spinhold::can;

namespace {

// Records what reaches the FSW's side.
class Recorder final : public sim::FswLink {
 public:
  bool send(const can::CanFrame& f) override {
    frames.push_back(f);
    return true;
  }
  bool receive(can::CanFrame&, std::int64_t) override { return false; }
  std::uint64_t rx_dropped() const override { return 0; }
  std::vector<can::CanFrame> frames;
};

can::CanFrame tick(std::uint32_t k) {
  can::LockstepTick t;
  t.step = k;
  can::CanFrame f;
  can::E2eP01ProtectState st{};
  EXPECT_TRUE(can::encode_protected(t, st, f).ok());
  return f;
}

// A sensor frame carrying its sequence number in bytes 0..3 (not E2E-protected: the tests
// that need the CRC build real ones).
can::CanFrame numbered(std::uint32_t n) {
  can::CanFrame f;
  f.id = can::kIdRateTelemetry;
  f.len = 8;
  std::memcpy(f.data.data(), &n, 4);
  return f;
}
std::uint32_t number_of(const can::CanFrame& f) {
  std::uint32_t n = 0;
  std::memcpy(&n, f.data.data(), 4);
  return n;
}

// Sends `cycles` cycles of `per_cycle` numbered frames then a tick.
void drive(sim::FaultyLink& link, int cycles, int per_cycle) {
  std::uint32_t n = 0;
  for (int k = 0; k < cycles; ++k) {
    for (int i = 0; i < per_cycle; ++i) link.send(numbered(n++));
    link.send(tick(static_cast<std::uint32_t>(k)));
  }
}

}  // namespace

// SIM-17: independent loss at p: the count that arrives is within 5 sigma of the binomial mean.
TEST(BusFaults, LossRateWithinBinomialBounds) {
  Recorder rec;
  sim::BusFaultParams p;
  p.loss_p = 0.1;
  sim::FaultyLink link(rec, p, 11, 0.1, 0.0);
  const int cycles = 20000, per = 2;
  drive(link, cycles, per);
  const double n = cycles * per;
  std::size_t arrived = 0;
  for (const auto& f : rec.frames) arrived += f.id == can::kIdRateTelemetry ? 1 : 0;
  const double lost = n - static_cast<double>(arrived);
  EXPECT_NEAR(lost, n * 0.1, 5.0 * std::sqrt(n * 0.1 * 0.9));
  EXPECT_EQ(link.counters().lost, static_cast<std::uint64_t>(lost));
  // Every tick passes.
  EXPECT_EQ(rec.frames.size() - arrived, static_cast<std::size_t>(cycles));
}

// SIM-17: a delay of d cycles: every frame sent before tick k reaches the FSW after tick
// k + d - 1 and before tick k + d, i.e. among the inputs of cycle k + d; order kept.
TEST(BusFaults, DelayIsExactInCycles) {
  Recorder rec;
  sim::BusFaultParams p;
  p.delay_cycles = 2;
  sim::FaultyLink link(rec, p, 12, 0.1, 0.0);
  drive(link, 50, 3);
  int ticks_seen = 0;
  std::uint32_t expect = 0;
  for (const auto& f : rec.frames) {
    if (f.id == can::kIdLockstepTick) {
      ++ticks_seen;
      continue;
    }
    const std::uint32_t n = number_of(f);
    EXPECT_EQ(n, expect++);
    const int sent_cycle = static_cast<int>(n / 3);
    EXPECT_EQ(ticks_seen, sent_cycle + 2) << "frame " << n;
  }
  EXPECT_EQ(expect, 48u * 3u);  // the last two cycles' frames are still in flight
}

// SIM-17: Gilbert–Elliott bursts: the runs of consecutive lost frames have the configured
// mean length (geometric on 1, 2, ...), within 5 standard errors.
TEST(BusFaults, BurstsHaveTheConfiguredMeanLength) {
  Recorder rec;
  sim::BusFaultParams p;
  p.burst_p = 0.01;
  p.burst_mean_frames = 5.0;
  sim::FaultyLink link(rec, p, 13, 0.1, 0.0);
  const int cycles = 100000, per = 2;
  drive(link, cycles, per);
  // Runs of missing sequence numbers among the frames that arrived.
  std::vector<double> runs;
  std::uint32_t next = 0;
  for (const auto& f : rec.frames) {
    if (f.id != can::kIdRateTelemetry) continue;
    const std::uint32_t n = number_of(f);
    if (n > next) runs.push_back(static_cast<double>(n - next));
    next = n + 1;
  }
  ASSERT_GT(runs.size(), 500u);
  double mean = 0.0;
  for (double r : runs) mean += r;
  mean /= static_cast<double>(runs.size());
  // Two bursts can touch (re-entry right after leaving, p = 0.01): they count as one run,
  // which lengthens the mean by about 1 %; the bound covers it.
  const double sd = std::sqrt(1.0 - 1.0 / 5.0) * 5.0;  // geometric: sqrt(1 - q) / q, q = 1/5
  EXPECT_NEAR(mean, 5.0, 5.0 * sd / std::sqrt(static_cast<double>(runs.size())) + 0.1);
  const auto& c = link.counters();
  EXPECT_NEAR(static_cast<double>(c.burst_lost) / static_cast<double>(c.bursts), 5.0,
              5.0 * sd / std::sqrt(static_cast<double>(c.bursts)));
}

// SIM-17: a corrupted frame fails the receiver's E2E check as a CRC error, every time (CRC-8
// sees every single-bit error); the same frames uncorrupted pass.
TEST(BusFaults, CorruptionIsDetectedByE2e) {
  for (const double p : {0.0, 1.0}) {
    Recorder rec;
    sim::BusFaultParams bp;
    bp.corrupt_p = p;
    sim::FaultyLink link(rec, bp, 14, 0.1, 0.0);
    can::E2eP01ProtectState tx{};
    for (std::uint32_t k = 0; k < 200; ++k) {
      can::RateTelemetry m;
      m.sample = k;
      m.sensor_ok = true;
      m.rate_radps = spinhold::Vec3(1e-4, -2e-4, 3e-4 + 1e-7 * k);
      can::CanFrame f;
      ASSERT_TRUE(can::encode_protected(m, tx, f).ok());
      link.send(f);
      link.send(tick(k));
    }
    can::E2eP01CheckState rx{};
    int crc_errors = 0, ok = 0;
    for (const auto& f : rec.frames) {
      if (f.id != can::kIdRateTelemetry) continue;
      can::RateTelemetry m;
      const can::RxResult r = can::receive(&f, rx, m);
      if (r.e2e == can::E2eStatus::kWrongCrc) ++crc_errors;
      else if (r.codec.ok()) ++ok;
    }
    if (p == 0.0) {
      EXPECT_EQ(crc_errors, 0);
      EXPECT_EQ(ok, 200);
    } else {
      EXPECT_EQ(crc_errors, 200);
      EXPECT_EQ(link.counters().corrupted, 200u);
    }
  }
}

// SIM-17: the same seed gives the same faults; duplicates, floods and the fault window.
TEST(BusFaults, SameSeedSameFaultsAndTheOtherKinds) {
  sim::BusFaultParams p;
  p.loss_p = 0.05;
  p.duplicate_p = 0.1;
  p.reorder_p = 0.1;
  p.jitter_cycles = 2;
  p.flood_frames_per_cycle = 3;
  p.start_s = 1.0;  // cycles 10.. only
  Recorder a, b;
  sim::FaultyLink la(a, p, 15, 0.1, 0.0), lb(b, p, 15, 0.1, 0.0);
  drive(la, 100, 2);
  drive(lb, 100, 2);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(a.frames[i].id, b.frames[i].id);
    EXPECT_EQ(a.frames[i].data, b.frames[i].data);
  }
  const auto& c = la.counters();
  EXPECT_GT(c.duplicated, 0u);
  EXPECT_GT(c.reordered, 0u);
  EXPECT_EQ(c.flood_frames, 90u * 3u);  // cycles 10..99
  EXPECT_EQ(c.frames, 90u * 2u);
  // Before the window the first 20 frames and 10 ticks pass in order, untouched.
  for (std::uint32_t i = 0, n = 0; i < 30; ++i) {
    if (a.frames[i].id == can::kIdLockstepTick) continue;
    EXPECT_EQ(number_of(a.frames[i]), n++);
  }
}
