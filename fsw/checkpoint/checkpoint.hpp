#pragma once
// Checkpoint of what the flight task has learned (docs/sdd/checkpoint.md, CKP-xx): a
// fixed-size record encoded to a fixed-size byte array, little-endian, in the order of
// fields() below, closed by a CRC-32 over everything before it. Pure: no heap, no OS, no
// exceptions; the board support stores the bytes (bsp/checkpoint_store.hpp).
//
// A new field is one line in fields(), a member below and kFormatVersion + 1: records of
// another version are rejected (the task falls back to the telemetry-only warm start).
#include <array>
#include <cstddef>
#include <cstdint>

namespace spinhold::checkpoint {

inline constexpr std::uint32_t kMagic = 0x4B434853u;  ///< "SHCK" in the byte order below
inline constexpr std::uint16_t kFormatVersion = 1;
inline constexpr int kMaxZones = 16;                  ///< = massprops::kMaxBoxes
/// How often spinhold-fsw and the simulator keep a checkpoint unless told otherwise [s].
inline constexpr double kDefaultPeriod_s = 10.0;
inline constexpr int kCovarianceTerms = kMaxZones * (kMaxZones + 1) / 2;  ///< upper triangle

/// CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF).
class Crc32 {
 public:
  void add(const std::uint8_t* data, std::size_t n);
  void add_u32(std::uint32_t v);  ///< little-endian
  void add_f64(double v);         ///< its IEEE-754 bits, little-endian
  std::uint32_t value() const { return ~state_; }

 private:
  std::uint32_t state_{0xFFFFFFFFu};
};
std::uint32_t crc32(const std::uint8_t* data, std::size_t n);

/// The learned state. Values are the flight task's (fsw/estimator, fsw/reference).
struct Record {
  std::uint32_t fingerprint{0};  ///< of the configuration and design (task::fingerprint)
  std::uint32_t cycle{0};        ///< task cycles run when it was taken
  double time_s{0.0};            ///< FSW time then (since init)
  // The extraction then, to check the record against the drill telemetry at restart.
  double core_bottom_z_m{0.0};
  double stored_kg{0.0};
  double discarded_kg{0.0};
  // Density correction: zone scales k and their covariance P (upper triangle, row by row).
  std::uint8_t zone_count{0};
  std::array<double, kMaxZones> zone_scale{};
  std::array<double, kCovarianceTerms> zone_covariance{};
  std::uint8_t load_cells_quarantined{0};  ///< 0 or 1
  // Stored-fraction (split) estimate.
  std::uint32_t split_samples{0};  ///< baselines measured (0: the prior's split)
  double split_fraction{0.0};      ///< in [0, 1]
  double split_rate_ps{0.0};
  // Standby spin identification (reference::SpinTest: what identified_inertia uses).
  std::uint8_t spin_verdict{0};  ///< reference::SpinVerdict
  std::array<double, 3> spin_mean_rate_radps{};  ///< x, y, z
};

/// The order of the encoded fields (after magic, version and length; before the CRC).
/// f is called with a reference to each scalar field in turn.
template <class R, class F>
constexpr void fields(R& r, F&& f) {
  f(r.fingerprint);
  f(r.cycle);
  f(r.time_s);
  f(r.core_bottom_z_m);
  f(r.stored_kg);
  f(r.discarded_kg);
  f(r.zone_count);
  for (auto& k : r.zone_scale) f(k);
  for (auto& p : r.zone_covariance) f(p);
  f(r.load_cells_quarantined);
  f(r.split_samples);
  f(r.split_fraction);
  f(r.split_rate_ps);
  f(r.spin_verdict);
  for (auto& w : r.spin_mean_rate_radps) f(w);
}

namespace detail {
struct SizeCounter {
  std::size_t n{0};
  template <class T>
  constexpr void operator()(const T&) {
    n += sizeof(T);
  }
};
constexpr std::size_t payload_bytes() {
  Record r{};
  SizeCounter c;
  fields(r, c);
  return c.n;
}
}  // namespace detail

/// Header: magic (u32), format version (u16), record length (u16). Trailer: CRC-32 (u32).
inline constexpr std::size_t kHeaderBytes = 8;
inline constexpr std::size_t kBytes = kHeaderBytes + detail::payload_bytes() + 4;
static_assert(kBytes <= 0xFFFF, "the length field is 16 bits");
using Bytes = std::array<std::uint8_t, kBytes>;

/// Encodes r into out (always kBytes).
void encode(const Record& r, Bytes& out);

/// Why a record was not used: the 4-bit STAT_Checkpoint values (docs/icd.md).
enum class Status : std::uint8_t {
  kNone = 0,         ///< no checkpoint offered
  kPending = 1,      ///< decoded and checked; waits for the first drill sample
  kRestored = 2,     ///< applied at the warm start
  kUnused = 3,       ///< valid, but the extraction had not started: an ordinary start
  kBadLength = 4,
  kBadCrc = 5,
  kBadVersion = 6,   ///< wrong magic or format version
  kBadFingerprint = 7,  ///< taken with another configuration or design
  kBadValue = 8,     ///< a non-finite or out-of-range field
  kAheadOfTelemetry = 9,  ///< the record's extraction is beyond the drill telemetry's
};

/// Decodes n bytes into r and checks framing and values (CKP-03..CKP-06): length, CRC,
/// magic/version, fingerprint == expected_fingerprint, every value finite and in range,
/// zone_count <= expected_zones. Returns kPending on success; otherwise the reason (r is then
/// unspecified). Never asserts, whatever the bytes.
Status decode(const std::uint8_t* data, std::size_t n, std::uint32_t expected_fingerprint,
              int expected_zones, Record& r);

/// Short text of a status, for logs ("restored", "rejected: CRC", ...).
const char* to_string(Status s);

}  // namespace spinhold::checkpoint
