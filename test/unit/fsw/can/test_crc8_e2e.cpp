// CRC-8 SAE J1850 and AUTOSAR E2E Profile 1: published vectors, an independent bitwise CRC,
// and every receiver status transition. Requirements: docs/sdd/e2e.md.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "fsw/can/crc8.hpp"
#include "fsw/can/e2e_p01.hpp"

namespace {

using namespace spinhold::can;

// Independent route: MSB-first long division by x^8 + x^4 + x^3 + x^2 + 1, bit by bit.
std::uint8_t crc_bitwise(const std::vector<std::uint8_t>& bytes, std::uint8_t init, std::uint8_t xorout) {
  unsigned reg = init;
  for (std::uint8_t b : bytes) {
    for (int i = 7; i >= 0; --i) {
      const unsigned in = (b >> i) & 1u;
      const unsigned top = (reg >> 7) & 1u;
      reg = (reg << 1) & 0xFFu;
      if ((top ^ in) != 0) reg ^= 0x1Du;
    }
  }
  return static_cast<std::uint8_t>(reg ^ xorout);
}

TEST(Crc8, CatalogueCheckValue) {  // E2E-01
  const std::uint8_t s[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc8_sae_j1850(s, sizeof s, 0, true), 0x4B);
  EXPECT_EQ(crc_bitwise({s, s + 9}, 0xFF, 0xFF), 0x4B);
}

TEST(Crc8, AutosarSpecExamples) {  // E2E-01: Crc_CalculateCRC8 table of the AUTOSAR CRC spec
  const std::vector<std::vector<std::uint8_t>> in = {
      {0x00, 0x00, 0x00, 0x00}, {0xF2, 0x01, 0x83}, {0x0F, 0xAA, 0x00, 0x55},
      {0x00, 0xFF, 0x55, 0x11}, {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF},
      {0x92, 0x6B, 0x55}, {0xFF, 0xFF, 0xFF, 0xFF}};
  const std::uint8_t want[] = {0x59, 0x37, 0x79, 0xB8, 0xCB, 0x8C, 0x74};
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(crc8_sae_j1850(in[i].data(), in[i].size(), 0, true), want[i]) << i;
    EXPECT_EQ(crc_bitwise(in[i], 0xFF, 0xFF), want[i]) << i;
  }
}

TEST(Crc8, ChainingEqualsOneCall) {  // E2E-01
  const std::uint8_t s[] = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
  for (std::size_t cut = 0; cut <= sizeof s; ++cut) {
    const std::uint8_t a = crc8_sae_j1850(s, cut, 0, true);
    EXPECT_EQ(crc8_sae_j1850(s + cut, sizeof s - cut, a, false), crc8_sae_j1850(s, sizeof s, 0, true));
  }
}

TEST(Crc8, TableMatchesBitwiseForEveryLengthAndStartRegister) {  // E2E-01
  std::vector<std::uint8_t> d(64);
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<std::uint8_t>(0x9E * i + 0x37 * (i >> 3));
  for (std::size_t len = 0; len <= d.size(); ++len) {
    const std::vector<std::uint8_t> in(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(len));
    for (unsigned start = 0; start < 256; ++start) {
      const auto reg = static_cast<std::uint8_t>(start);
      ASSERT_EQ(crc8_update(reg, d.data(), len), crc_bitwise(in, reg, 0x00)) << len << " " << start;
    }
  }
  // Every byte value in every position.
  for (std::size_t pos = 0; pos < 16; ++pos) {
    for (unsigned v = 0; v < 256; ++v) {
      std::vector<std::uint8_t> z(16);
      z[pos] = static_cast<std::uint8_t>(v);
      ASSERT_EQ(crc8_update(0, z.data(), z.size()), crc_bitwise(z, 0x00, 0x00)) << pos;
    }
  }
}

E2eP01Config vector_config() {
  E2eP01Config c;
  c.data_id = 0x123;
  c.data_id_mode = E2eDataIdMode::kBoth;
  c.data_length_bits = 64;
  c.crc_offset_bits = 0;
  c.counter_offset_bits = 8;
  return c;
}

TEST(E2eP01, PublishedVectorsDataId0x123) {  // E2E-02
  const E2eP01Config c = vector_config();
  E2eP01ProtectState tx;
  std::array<std::uint8_t, 8> d{};
  ASSERT_TRUE(e2e_p01_protect(c, tx, d.data()));
  EXPECT_EQ(d[0], 0xCC);
  EXPECT_EQ(d[1], 0x00);
  d = {};
  ASSERT_TRUE(e2e_p01_protect(c, tx, d.data()));
  EXPECT_EQ(d[0], 0x91);
  EXPECT_EQ(d[1], 0x01);
}

// The CRC covers [ID low, ID high (mode dependent), data bytes except the CRC byte], with a
// zero start and no final XOR: recomputed here bit by bit for every mode and counter.
TEST(E2eP01, CrcMatchesIndependentLayoutInEveryMode) {  // E2E-03
  std::array<std::uint8_t, 12> d{};
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<std::uint8_t>(0x11 * i + 7);
  for (auto mode : {E2eDataIdMode::kBoth, E2eDataIdMode::kAlt, E2eDataIdMode::kLow,
                    E2eDataIdMode::kNibble}) {
    E2eP01Config c;
    c.data_id = 0x0ABC;
    c.data_id_mode = mode;
    c.data_length_bits = 96;
    c.crc_offset_bits = 16;  // CRC not first: exercises both data spans
    c.counter_offset_bits = 8;
    c.data_id_nibble_offset_bits = 12;
    ASSERT_TRUE(e2e_p01_config_valid(c));
    for (std::uint8_t ctr = 0; ctr <= 14; ++ctr) {
      std::vector<std::uint8_t> in;
      switch (mode) {
        case E2eDataIdMode::kBoth: in = {0xBC, 0x0A}; break;
        case E2eDataIdMode::kAlt: in = {static_cast<std::uint8_t>(ctr % 2 == 0 ? 0xBC : 0x0A)}; break;
        case E2eDataIdMode::kLow: in = {0xBC}; break;
        case E2eDataIdMode::kNibble: in = {0xBC, 0x00}; break;
      }
      for (std::size_t i = 0; i < d.size(); ++i) {
        if (i != 2) in.push_back(d[i]);
      }
      EXPECT_EQ(e2e_p01_crc(c, ctr, d.data()), crc_bitwise(in, 0x00, 0x00))
          << "mode " << static_cast<int>(mode) << " counter " << int(ctr);
    }
  }
}

// The same over random layouts: any data ID, mode, protected length and CRC byte.
TEST(E2eP01, CrcMatchesIndependentLayoutOnRandomLayouts) {  // E2E-03
  std::mt19937_64 rng(17);
  for (int n = 0; n < 20000; ++n) {
    std::array<std::uint8_t, 30> d{};
    for (auto& x : d) x = static_cast<std::uint8_t>(rng());
    E2eP01Config c;
    c.data_id = static_cast<std::uint16_t>(rng());
    c.data_id_mode = static_cast<E2eDataIdMode>(rng() % 4);
    c.data_length_bits = static_cast<std::uint16_t>(8 * (2 + rng() % 29));
    c.crc_offset_bits = static_cast<std::uint16_t>(8 * (rng() % (c.data_length_bits / 8)));
    const auto counter = static_cast<std::uint8_t>(rng() % 15);
    const auto lo = static_cast<std::uint8_t>(c.data_id & 0xFF);
    const auto hi = static_cast<std::uint8_t>(c.data_id >> 8);
    std::vector<std::uint8_t> in;
    switch (c.data_id_mode) {
      case E2eDataIdMode::kBoth: in = {lo, hi}; break;
      case E2eDataIdMode::kAlt: in = {counter % 2 == 0 ? lo : hi}; break;
      case E2eDataIdMode::kLow: in = {lo}; break;
      case E2eDataIdMode::kNibble: in = {lo, 0}; break;
    }
    for (std::size_t i = 0; i < c.data_length_bits / 8u; ++i) {
      if (i != c.crc_offset_bits / 8u) in.push_back(d[i]);
    }
    ASSERT_EQ(e2e_p01_crc(c, counter, d.data()), crc_bitwise(in, 0x00, 0x00)) << n;
  }
}

TEST(E2eP01, CounterRunsZeroToFourteenAndWraps) {  // E2E-04
  const E2eP01Config c = vector_config();
  E2eP01ProtectState tx;
  std::array<std::uint8_t, 8> d{};
  for (int i = 0; i < 40; ++i) {
    ASSERT_TRUE(e2e_p01_protect(c, tx, d.data()));
    EXPECT_EQ(e2e_p01_read_counter(c, d.data()), i % 15);
  }
}

TEST(E2eP01, NibbleModeWritesAndChecksTheIdNibble) {  // E2E-03
  E2eP01Config c = vector_config();
  c.data_id_mode = E2eDataIdMode::kNibble;
  c.data_id_nibble_offset_bits = 12;
  E2eP01ProtectState tx;
  std::array<std::uint8_t, 8> d{};
  ASSERT_TRUE(e2e_p01_protect(c, tx, d.data()));
  EXPECT_EQ(d[1] >> 4, 0x1);  // low nibble of the high ID byte 0x01
  E2eP01CheckState rx;
  EXPECT_EQ(e2e_p01_check(c, rx, d.data(), true), E2eStatus::kInitial);
  ASSERT_TRUE(e2e_p01_protect(c, tx, d.data()));
  d[1] = static_cast<std::uint8_t>((d[1] & 0x0F) | 0x20);  // wrong nibble
  d[0] = e2e_p01_crc(c, 1, d.data());                      // with a CRC that matches it
  EXPECT_EQ(e2e_p01_check(c, rx, d.data(), true), E2eStatus::kWrongCrc);
}

TEST(E2eP01, InvalidConfigurationsAreRejected) {  // E2E-05
  E2eP01Config c = vector_config();
  EXPECT_TRUE(e2e_p01_config_valid(c));
  auto bad = [&](auto edit) {
    E2eP01Config b = c;
    edit(b);
    return !e2e_p01_config_valid(b);
  };
  EXPECT_TRUE(bad([](E2eP01Config& b) { b.data_length_bits = 248; }));
  EXPECT_TRUE(bad([](E2eP01Config& b) { b.data_length_bits = 60; }));
  EXPECT_TRUE(bad([](E2eP01Config& b) { b.crc_offset_bits = 4; }));
  EXPECT_TRUE(bad([](E2eP01Config& b) { b.counter_offset_bits = 6; }));
  EXPECT_TRUE(bad([](E2eP01Config& b) { b.counter_offset_bits = 4; }));  // inside the CRC byte
  EXPECT_TRUE(bad([](E2eP01Config& b) { b.crc_offset_bits = 64; }));
  EXPECT_TRUE(bad([](E2eP01Config& b) { b.max_delta_counter_init = 15; }));
  E2eP01ProtectState tx{15};
  std::array<std::uint8_t, 8> d{};
  EXPECT_FALSE(e2e_p01_protect(c, tx, d.data()));
  E2eP01Config b = c;
  b.data_length_bits = 0;
  E2eP01CheckState rx;
  EXPECT_EQ(e2e_p01_check(b, rx, d.data(), true), E2eStatus::kBadArgument);
  EXPECT_TRUE(rx.wait_for_first_data);
}

// A sender and a receiver driven cycle by cycle.
class Link : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg = vector_config();
    cfg.max_delta_counter_init = 1;
    cfg.max_no_new_or_repeated_data = 2;
    cfg.sync_counter_init = 2;
  }
  std::array<std::uint8_t, 8> next() {
    std::array<std::uint8_t, 8> d{};
    d[5] = static_cast<std::uint8_t>(tx.counter * 3);
    EXPECT_TRUE(e2e_p01_protect(cfg, tx, d.data()));
    return d;
  }
  E2eStatus rx_frame(const std::array<std::uint8_t, 8>& d) { return e2e_p01_check(cfg, rx, d.data(), true); }
  E2eStatus rx_nothing() { return e2e_p01_check(cfg, rx, nullptr, false); }
  E2eP01Config cfg;
  E2eP01ProtectState tx;
  E2eP01CheckState rx;
};

TEST_F(Link, InitialThenOk) {  // E2E-06
  EXPECT_EQ(rx_frame(next()), E2eStatus::kInitial);
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(rx_frame(next()), E2eStatus::kOk) << i;  // across counter wrap-arounds
    EXPECT_EQ(rx.lost_data, 0);
  }
}

TEST_F(Link, NoNewDataBeforeAnyFrameAndBetweenFrames) {  // E2E-07
  EXPECT_EQ(rx_nothing(), E2eStatus::kNoNewData);
  EXPECT_TRUE(rx.wait_for_first_data);
  EXPECT_EQ(rx_frame(next()), E2eStatus::kInitial);
  EXPECT_EQ(rx_nothing(), E2eStatus::kNoNewData);
  // INITIAL does not reset the count: the empty cycles before and after the first frame.
  EXPECT_EQ(rx.no_new_or_repeated_data_counter, 2);
  EXPECT_EQ(rx_frame(next()), E2eStatus::kOk);
  EXPECT_EQ(rx.no_new_or_repeated_data_counter, 0);
}

TEST_F(Link, RepeatedFrame) {  // E2E-08
  rx_frame(next());
  const auto d = next();
  EXPECT_EQ(rx_frame(d), E2eStatus::kOk);
  EXPECT_EQ(rx_frame(d), E2eStatus::kRepeated);
  EXPECT_EQ(rx.no_new_or_repeated_data_counter, 1);
  EXPECT_EQ(rx_frame(next()), E2eStatus::kOk);
}

TEST_F(Link, OneLostFrameIsOkSomeLostWithinMaxDelta) {  // E2E-09
  rx_frame(next());
  rx_frame(next());
  (void)next();  // lost on the bus
  // MaxDeltaCounterInit 1 grows to 2 at this call: delta 2 accepted.
  EXPECT_EQ(rx_frame(next()), E2eStatus::kOkSomeLost);
  EXPECT_EQ(rx.lost_data, 1);
  EXPECT_EQ(rx_frame(next()), E2eStatus::kOk);
}

TEST_F(Link, ToleranceGrowsWithCyclesWithoutData) {  // E2E-09
  rx_frame(next());
  rx_frame(next());
  (void)next();
  (void)next();
  (void)next();
  // Three frames lost (delta 4) but the receiver saw two empty cycles: 1 + 1 + 1 + 1 = 4.
  EXPECT_EQ(rx_nothing(), E2eStatus::kNoNewData);
  EXPECT_EQ(rx_nothing(), E2eStatus::kNoNewData);
  EXPECT_EQ(rx_frame(next()), E2eStatus::kOkSomeLost);
  EXPECT_EQ(rx.lost_data, 3);
}

TEST_F(Link, TooManyLostIsWrongSequenceThenSyncThenOk) {  // E2E-10
  rx_frame(next());
  rx_frame(next());
  for (int i = 0; i < 3; ++i) (void)next();
  EXPECT_EQ(rx_frame(next()), E2eStatus::kWrongSequence);  // delta 4 > 2
  // Locked in on the new counter; SyncCounterInit = 2 valid frames re-synchronise.
  EXPECT_EQ(rx_frame(next()), E2eStatus::kSync);
  EXPECT_EQ(rx_frame(next()), E2eStatus::kSync);
  EXPECT_EQ(rx_frame(next()), E2eStatus::kOk);
}

TEST_F(Link, WithoutSyncPhaseWrongSequenceKeepsOldReference) {  // E2E-10
  cfg.sync_counter_init = 0;
  rx_frame(next());
  rx_frame(next());
  const std::uint8_t ref = rx.last_valid_counter;
  for (int i = 0; i < 3; ++i) (void)next();
  EXPECT_EQ(rx_frame(next()), E2eStatus::kWrongSequence);
  EXPECT_EQ(rx.last_valid_counter, ref);
}

TEST_F(Link, TooLongSilenceForcesResynchronisation) {  // E2E-11
  rx_frame(next());
  rx_frame(next());
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rx_nothing(), E2eStatus::kNoNewData);  // 3 > 2
  EXPECT_EQ(rx_frame(next()), E2eStatus::kSync);  // delta 1 but after too long a gap
  EXPECT_EQ(rx_frame(next()), E2eStatus::kSync);
  EXPECT_EQ(rx_frame(next()), E2eStatus::kOk);
}

TEST_F(Link, CorruptedFrameIsWrongCrcAndChangesNothing) {  // E2E-12
  rx_frame(next());
  auto d = next();
  const E2eP01CheckState before = rx;
  for (std::size_t byte = 0; byte < d.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto bad = d;
      bad[byte] = static_cast<std::uint8_t>(bad[byte] ^ (1u << bit));
      E2eP01CheckState s = before;
      EXPECT_EQ(e2e_p01_check(cfg, s, bad.data(), true), E2eStatus::kWrongCrc) << byte << ":" << bit;
      EXPECT_EQ(s.last_valid_counter, before.last_valid_counter);
    }
  }
  // A frame of another data ID (masquerade) fails too.
  E2eP01Config other = cfg;
  other.data_id = 0x124;
  E2eP01ProtectState tx2{tx.counter};
  std::array<std::uint8_t, 8> m{};
  ASSERT_TRUE(e2e_p01_protect(other, tx2, m.data()));
  EXPECT_EQ(rx_frame(m), E2eStatus::kWrongCrc);
  EXPECT_EQ(rx_frame(d), E2eStatus::kOk);
}

TEST_F(Link, CounterFifteenIsRejectedEvenWithMatchingCrc) {  // E2E-12
  rx_frame(next());
  std::array<std::uint8_t, 8> d{};
  d[1] = 0x0F;
  d[0] = e2e_p01_crc(cfg, 15, d.data());
  EXPECT_EQ(rx_frame(d), E2eStatus::kWrongCrc);
}

TEST_F(Link, UsableStatuses) {  // E2E-13
  EXPECT_TRUE(e2e_data_usable(E2eStatus::kOk));
  EXPECT_TRUE(e2e_data_usable(E2eStatus::kOkSomeLost));
  for (auto s : {E2eStatus::kInitial, E2eStatus::kSync, E2eStatus::kRepeated, E2eStatus::kNoNewData,
                 E2eStatus::kWrongCrc, E2eStatus::kWrongSequence, E2eStatus::kBadArgument}) {
    EXPECT_FALSE(e2e_data_usable(s)) << to_string(s);
  }
}

}  // namespace
