#include "fsw/checkpoint/checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <type_traits>

namespace spinhold::checkpoint {
namespace {

constexpr std::array<std::uint32_t, 256> make_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int b = 0; b < 8; ++b) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<std::uint32_t, 256> kTable = make_table();

template <class T>
std::uint64_t bits_of(T v) {
  if constexpr (std::is_same_v<T, double>) {
    std::uint64_t u = 0;
    std::memcpy(&u, &v, sizeof u);
    return u;
  } else {
    return static_cast<std::uint64_t>(v);
  }
}

template <class T>
T from_bits(std::uint64_t u) {
  if constexpr (std::is_same_v<T, double>) {
    double v = 0.0;
    std::memcpy(&v, &u, sizeof v);
    return v;
  } else {
    return static_cast<T>(u);
  }
}

void put(std::uint8_t* p, std::uint64_t v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t get(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

struct Writer {
  std::uint8_t* p;
  template <class T>
  void operator()(const T& v) {
    put(p, bits_of(v), sizeof(T));
    p += sizeof(T);
  }
};

struct Reader {
  const std::uint8_t* p;
  bool finite{true};
  template <class T>
  void operator()(T& v) {
    v = from_bits<T>(get(p, sizeof(T)));
    p += sizeof(T);
    if constexpr (std::is_same_v<T, double>) finite = finite && std::isfinite(v);
  }
};

bool within(double v, double lo, double hi) { return v >= lo && v <= hi; }

// Value checks beyond finiteness (CKP-05): the ranges a task could have produced.
bool plausible(const Record& r, int expected_zones) {
  if (r.zone_count > expected_zones || r.load_cells_quarantined > 1 || r.spin_verdict > 2)
    return false;
  if (!(r.time_s >= 0.0) || !(r.core_bottom_z_m <= 0.0) || !(r.stored_kg >= 0.0) ||
      !(r.discarded_kg >= 0.0))
    return false;
  if (!within(r.split_fraction, 0.0, 1.0) || !within(r.split_rate_ps, -1.0, 1.0)) return false;
  int idx = 0;  // upper triangle, row by row
  for (int i = 0; i < kMaxZones; ++i) {
    const bool used_i = i < r.zone_count;
    if (used_i && !within(r.zone_scale[static_cast<std::size_t>(i)], 1e-3, 1e3)) return false;
    for (int j = i; j < kMaxZones; ++j, ++idx) {
      const double p = r.zone_covariance[static_cast<std::size_t>(idx)];
      if (i == j && used_i && !within(p, 0.0, 1e6)) return false;
    }
  }
  for (double w : r.spin_mean_rate_radps)
    if (!within(w, -1.0, 1.0)) return false;
  return true;
}

}  // namespace

void Crc32::add(const std::uint8_t* data, std::size_t n) {
  std::uint32_t c = state_;
  for (std::size_t i = 0; i < n; ++i) c = kTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  state_ = c;
}

void Crc32::add_u32(std::uint32_t v) {
  std::uint8_t b[4];
  put(b, v, 4);
  add(b, 4);
}

void Crc32::add_f64(double v) {
  std::uint8_t b[8];
  put(b, bits_of(v), 8);
  add(b, 8);
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  Crc32 c;
  c.add(data, n);
  return c.value();
}

void encode(const Record& r, Bytes& out) {
  std::uint8_t* p = out.data();
  put(p, kMagic, 4);
  put(p + 4, kFormatVersion, 2);
  put(p + 6, kBytes, 2);
  Writer w{p + kHeaderBytes};
  fields(r, w);
  put(p + kBytes - 4, crc32(p, kBytes - 4), 4);
}

Status decode(const std::uint8_t* data, std::size_t n, std::uint32_t expected_fingerprint,
              int expected_zones, Record& r) {
  if (data == nullptr || n != kBytes) return Status::kBadLength;
  // The CRC first: a torn or damaged record is that, whatever its header now says.
  if (crc32(data, kBytes - 4) != get(data + kBytes - 4, 4)) return Status::kBadCrc;
  if (get(data, 4) != kMagic || get(data + 4, 2) != kFormatVersion) return Status::kBadVersion;
  if (get(data + 6, 2) != kBytes) return Status::kBadLength;
  Reader rd{data + kHeaderBytes};
  fields(r, rd);
  if (r.fingerprint != expected_fingerprint) return Status::kBadFingerprint;
  if (!rd.finite || !plausible(r, expected_zones)) return Status::kBadValue;
  return Status::kPending;
}

const char* to_string(Status s) {
  switch (s) {
    case Status::kNone: return "none";
    case Status::kPending: return "pending";
    case Status::kRestored: return "restored";
    case Status::kUnused: return "unused (extraction not under way)";
    case Status::kBadLength: return "rejected: wrong length";
    case Status::kBadCrc: return "rejected: CRC";
    case Status::kBadVersion: return "rejected: magic or format version";
    case Status::kBadFingerprint: return "rejected: another configuration or design";
    case Status::kBadValue: return "rejected: non-finite or out-of-range value";
    case Status::kAheadOfTelemetry: return "rejected: ahead of the drill telemetry";
  }
  return "unknown";
}

}  // namespace spinhold::checkpoint
