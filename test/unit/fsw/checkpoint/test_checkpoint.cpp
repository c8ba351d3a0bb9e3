// Checkpoint record: byte layout, CRC-32, round trip and every rejection (docs/sdd/checkpoint.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "fsw/checkpoint/checkpoint.hpp"

namespace spinhold::checkpoint {
namespace {

constexpr std::uint32_t kPrint = 0x12345678u;
constexpr int kZones = 5;

Record sample_record() {
  Record r;
  r.fingerprint = kPrint;
  r.cycle = 9000;
  r.time_s = 900.0;
  r.core_bottom_z_m = -3.25;
  r.stored_kg = 51234.5;
  r.discarded_kg = 160000.25;
  r.zone_count = kZones;
  for (int i = 0; i < kMaxZones; ++i) r.zone_scale[static_cast<std::size_t>(i)] = 1.0 + 0.01 * i;
  for (int i = 0; i < kCovarianceTerms; ++i)
    r.zone_covariance[static_cast<std::size_t>(i)] = 1e-4 / (1 + i);
  r.load_cells_quarantined = 1;
  r.split_samples = 77;
  r.split_fraction = 0.24;
  r.split_rate_ps = -1e-5;
  r.spin_verdict = 1;
  r.spin_mean_rate_radps = {1e-5, -2e-6, 2.4e-4};
  return r;
}

// Re-seals a modified record with a correct CRC (to reach the checks behind the CRC).
void reseal(Bytes& b) {
  const std::uint32_t c = crc32(b.data(), kBytes - 4);
  for (int i = 0; i < 4; ++i) b[kBytes - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(c >> (8 * i));
}

Status decode_bytes(const Bytes& b, Record& out) {
  return decode(b.data(), b.size(), kPrint, kZones, out);
}

// Bit by bit, from the polynomial's definition (no table): the independent route.
std::uint32_t crc32_bitwise(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int b = 0; b < 8; ++b) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

// CKP-02: the CRC is CRC-32/IEEE: the catalogue's check value, and a bitwise implementation
// over the whole record.
TEST(Checkpoint, Crc32IsIeee) {
  const char* check = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(check), 9), 0xCBF43926u);
  Bytes b{};
  encode(sample_record(), b);
  EXPECT_EQ(crc32(b.data(), b.size()), crc32_bitwise(b.data(), b.size()));
  Crc32 c;
  c.add_u32(0x04030201u);
  const std::uint8_t le[4] = {1, 2, 3, 4};
  EXPECT_EQ(c.value(), crc32(le, 4));  // add_u32 is little-endian
}

// CKP-01: the header and the first fields sit where the field table says, little-endian.
TEST(Checkpoint, LayoutIsTheDocumentedOne) {
  Bytes b{};
  const Record r = sample_record();
  encode(r, b);
  EXPECT_EQ(kBytes, 1315u);
  EXPECT_EQ(b[0], 'S');
  EXPECT_EQ(b[1], 'H');
  EXPECT_EQ(b[2], 'C');
  EXPECT_EQ(b[3], 'K');
  EXPECT_EQ(b[4] | (b[5] << 8), kFormatVersion);
  EXPECT_EQ(static_cast<std::size_t>(b[6] | (b[7] << 8)), kBytes);
  EXPECT_EQ(b[8] | (b[9] << 8) | (b[10] << 16) | (static_cast<std::uint32_t>(b[11]) << 24), kPrint);
  double t = 0.0;  // time_s at offset 16
  std::uint64_t u = 0;
  for (int i = 0; i < 8; ++i) u |= static_cast<std::uint64_t>(b[16 + static_cast<std::size_t>(i)]) << (8 * i);
  std::memcpy(&t, &u, 8);
  EXPECT_EQ(t, 900.0);
  EXPECT_EQ(b[48], kZones);  // zone_count after three masses/positions
}

// CKP-03: what goes in comes out, bit for bit.
TEST(Checkpoint, RoundTrip) {
  const Record r = sample_record();
  Bytes b{};
  encode(r, b);
  Record d;
  ASSERT_EQ(decode_bytes(b, d), Status::kPending);
  Bytes again{};
  encode(d, again);
  EXPECT_EQ(b, again);
  EXPECT_EQ(d.cycle, r.cycle);
  EXPECT_EQ(d.zone_scale, r.zone_scale);
  EXPECT_EQ(d.zone_covariance, r.zone_covariance);
  EXPECT_EQ(d.split_rate_ps, r.split_rate_ps);
  EXPECT_EQ(d.spin_mean_rate_radps, r.spin_mean_rate_radps);
}

// CKP-04: every way a record can be wrong has its reason; none asserts.
TEST(Checkpoint, RejectsWithAReason) {
  Bytes good{};
  encode(sample_record(), good);
  Record d;
  EXPECT_EQ(decode(good.data(), kBytes - 1, kPrint, kZones, d), Status::kBadLength);
  EXPECT_EQ(decode(good.data(), 0, kPrint, kZones, d), Status::kBadLength);
  EXPECT_EQ(decode(nullptr, kBytes, kPrint, kZones, d), Status::kBadLength);
  // Any single flipped bit, anywhere, fails the CRC.
  for (std::size_t i = 0; i < kBytes; i += 7) {
    Bytes b = good;
    b[i] ^= static_cast<std::uint8_t>(1u << (i % 8));
    EXPECT_EQ(decode_bytes(b, d), Status::kBadCrc) << "byte " << i;
  }
  {
    Bytes b = good;
    b[4] = static_cast<std::uint8_t>(kFormatVersion + 1);
    reseal(b);
    EXPECT_EQ(decode_bytes(b, d), Status::kBadVersion);
    b = good;
    b[0] = 'X';
    reseal(b);
    EXPECT_EQ(decode_bytes(b, d), Status::kBadVersion);
    b = good;
    b[6] = static_cast<std::uint8_t>(b[6] + 1);
    reseal(b);
    EXPECT_EQ(decode_bytes(b, d), Status::kBadLength);
  }
  EXPECT_EQ(decode(good.data(), kBytes, kPrint + 1, kZones, d), Status::kBadFingerprint);
  // Values: non-finite, and out of their range.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto bad = [&](auto change) {
    Record r = sample_record();
    change(r);
    Bytes b{};
    encode(r, b);
    return decode_bytes(b, d);
  };
  EXPECT_EQ(bad([&](Record& r) { r.time_s = nan; }), Status::kBadValue);
  EXPECT_EQ(bad([&](Record& r) { r.zone_covariance[100] = inf; }), Status::kBadValue);
  EXPECT_EQ(bad([&](Record& r) { r.spin_mean_rate_radps[2] = -inf; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.zone_count = kZones + 1; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.zone_scale[0] = 0.0; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.zone_scale[2] = 2e3; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.zone_covariance[0] = -1e-9; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.split_fraction = 1.5; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.split_rate_ps = 2.0; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.stored_kg = -1.0; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.core_bottom_z_m = 0.5; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.spin_verdict = 3; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.load_cells_quarantined = 2; }), Status::kBadValue);
  EXPECT_EQ(bad([](Record& r) { r.spin_mean_rate_radps[0] = 2.0; }), Status::kBadValue);
  // Unused zones' scales are padding: not checked.
  EXPECT_EQ(bad([](Record& r) { r.zone_scale[kZones] = 0.0; }), Status::kPending);
}

// CKP-04: arbitrary bytes never decode (nor crash).
TEST(Checkpoint, ArbitraryBytesAreRejected) {
  Bytes b{};
  std::uint64_t x = 0x9E3779B97F4A7C15u;
  Record d;
  for (int trial = 0; trial < 200; ++trial) {
    for (auto& byte : b) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      byte = static_cast<std::uint8_t>(x);
    }
    EXPECT_NE(decode_bytes(b, d), Status::kPending);
  }
}

TEST(Checkpoint, EveryStatusHasAText) {
  for (int s = 0; s <= 9; ++s)
    EXPECT_STRNE(to_string(static_cast<Status>(s)), "unknown") << s;
}

}  // namespace
}  // namespace spinhold::checkpoint
