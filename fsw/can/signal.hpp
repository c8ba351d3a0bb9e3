#pragma once
// Generic DBC-style signal packing: little-endian (Intel, DBC "@1") bit fields, linear
// scaling phys = raw * factor + offset, physical limits [min, max]. Out-of-range values are
// reported, never clamped. Requirements: docs/sdd/can.md (CAN-xx).
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "fsw/can/frame.hpp"

namespace spinhold::can {

enum class SignalRole : std::uint8_t {
  kData = 0,      ///< packed/unpacked by the codec
  kE2eCrc = 1,    ///< written by E2E protection
  kE2eCounter = 2,
};

/// One signal, field for field what the DBC's SG_ line says.
struct SignalDef {
  const char* name;           ///< DBC signal name
  std::uint16_t start_bit;    ///< Intel start bit: LSB position, byte * 8 + bit
  std::uint8_t length;        ///< bits, 1..64
  bool is_signed;             ///< two's complement raw value
  double factor;
  double offset;
  double min;                 ///< physical limits, inclusive
  double max;
  const char* unit;
  SignalRole role;
  std::int64_t raw_lo;        ///< round((min - offset) / factor), precomputed (see make_signal)
  std::int64_t raw_hi;        ///< round((max - offset) / factor)
};

/// Round half away from zero (what std::llround does), exact and usable in constant
/// expressions. Precondition: |v| < 2^63 (not NaN). Why not floor(v + 0.5): the sum itself
/// rounds (0.49999999999999994 + 0.5 == 1.0, and above 2^52 it can land on the wrong
/// integer). Truncation and the remainder v - trunc(v) are both exact instead.
[[nodiscard]] constexpr std::int64_t round_to_int64(double v) {
  const auto t = static_cast<std::int64_t>(v);  // toward zero
  // Exact: t is 0, or within a factor of two of v (Sterbenz), and v's own truncation.
  const double rest = v - static_cast<double>(t);
  return rest >= 0.5 ? t + 1 : (rest <= -0.5 ? t - 1 : t);
}

/// The same as round_to_int64 in four instructions instead of eight, for the encoder (not
/// constexpr: copysign). Precondition as there. trunc(v + copysign(h, v)) with h the double
/// just below one half: for v >= 0 with fraction f, f >= 0.5 lifts the sum to at least the
/// next integer (at 0.5 exactly, 1 - 2^-54 is a tie that rounds to the even 1.0), f < 0.5
/// leaves it below (the sum's rounding cannot bridge the gap of at least one ulp of v plus
/// 2^-54); the negative side is its mirror image. test_codec_equivalence checks it against
/// std::llround.
[[nodiscard, gnu::always_inline]] inline std::int64_t round_half_away(double v) {
  constexpr double kBelowHalf = 0.49999999999999994;  // 0.5 - 2^-54
  return static_cast<std::int64_t>(v + std::copysign(kBelowHalf, v));
}

/// A signal with its raw limits derived from the physical ones.
[[nodiscard]] constexpr SignalDef make_signal(const char* name, std::uint16_t start_bit,
                                              std::uint8_t length, bool is_signed, double factor,
                                              double offset, double min, double max,
                                              const char* unit, SignalRole role) {
  return {name, start_bit, length, is_signed, factor, offset, min, max, unit, role,
          round_to_int64((min - offset) / factor), round_to_int64((max - offset) / factor)};
}

enum class CodecError : std::uint8_t {
  kNone = 0,
  kNotFinite,     ///< NaN or infinity on encode
  kOutOfRange,    ///< physical value beyond [min, max] (by more than half a step) on encode,
                  ///< or raw value beyond the limits on decode
  kWrongId,       ///< frame identifier is not this message's
  kWrongLength,   ///< payload length differs from the message's
  kWrongFormat,   ///< classic/FD or standard/extended flag differs from the message's
};

[[nodiscard]] const char* to_string(CodecError e);

/// Outcome of encoding or decoding one message: the first failing signal's index in the
/// message's table (-1 for frame-level errors or none).
struct CodecResult {
  CodecError error{CodecError::kNone};
  std::int8_t signal{-1};
  [[nodiscard]] bool ok() const { return error == CodecError::kNone; }
};

// The codec is inline, forced where the compiler allows it (GCC's heuristics drop it in
// large callers): with a signal the compiler knows (the dictionary's tables), a whole-byte
// field becomes one load or store and the limits become immediate operands.
// (Frames are little-endian; so are the hosts and the flight targets, where a whole-byte
// field is a plain memory copy. A big-endian build takes the byte loop.)

/// Writes raw's low `length` bits to frame bits start_bit .. start_bit + length - 1 (no range
/// checks beyond the field; data must hold the field). Other bits are left unchanged.
/// Intel layout: bit k of the raw value sits at frame bit start_bit + k, frame bit b being
/// bit (b % 8) of byte b / 8.
[[gnu::always_inline]] inline void put_raw(std::uint8_t* data, std::uint16_t start_bit,
                                           std::uint8_t length, std::uint64_t raw) {
  if (((start_bit | length) & 7u) == 0) {  // whole bytes (most of the dictionary): no masking
    std::uint8_t* const p = data + start_bit / 8u;
    const unsigned n = length / 8u;
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(p, &raw, n);  // one store where the length is known
    } else {
      for (unsigned i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(raw >> (8u * i));
    }
    return;
  }
  // A byte chunk at a time (at most 9 iterations).
  unsigned done = 0;
  unsigned pos = start_bit;
  while (done < length) {
    const unsigned bit = pos % 8;
    const unsigned take = (8 - bit) < (length - done) ? (8 - bit) : (length - done);
    const auto mask = static_cast<std::uint8_t>(((1u << take) - 1u) << bit);
    const auto chunk = static_cast<std::uint8_t>(((raw >> done) << bit) & mask);
    data[pos / 8] = static_cast<std::uint8_t>((data[pos / 8] & ~mask) | chunk);
    done += take;
    pos += take;
  }
}

/// Reads the field put_raw writes (zero-extended).
[[nodiscard, gnu::always_inline]] inline std::uint64_t get_raw(const std::uint8_t* data,
                                                               std::uint16_t start_bit,
                                                               std::uint8_t length) {
  std::uint64_t raw = 0;
  if (((start_bit | length) & 7u) == 0) {
    const std::uint8_t* const p = data + start_bit / 8u;
    const unsigned n = length / 8u;
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(&raw, p, n);  // one load where the length is known
    } else {
      for (unsigned i = 0; i < n; ++i) raw |= static_cast<std::uint64_t>(p[i]) << (8u * i);
    }
    return raw;
  }
  unsigned done = 0;
  unsigned pos = start_bit;
  while (done < length) {
    const unsigned bit = pos % 8;
    const unsigned take = (8 - bit) < (length - done) ? (8 - bit) : (length - done);
    const std::uint64_t chunk = (static_cast<unsigned>(data[pos / 8]) >> bit) & ((1u << take) - 1u);
    raw |= chunk << done;
    done += take;
    pos += take;
  }
  return raw;
}

/// Smallest and largest raw integers allowed by the signal's physical limits.
[[nodiscard]] constexpr std::int64_t raw_min(const SignalDef& s) { return s.raw_lo; }
[[nodiscard]] constexpr std::int64_t raw_max(const SignalDef& s) { return s.raw_hi; }

/// Physical value -> raw field in data. Error (data untouched) if not finite or out of range.
/// The raw value is the physical one scaled and rounded half away from zero.
[[nodiscard, gnu::always_inline]] inline CodecError encode_signal(const SignalDef& s, double phys,
                                                                  std::uint8_t* data) {
  const double raw_d = (phys - s.offset) / s.factor;
  // Within half a step of the limit is rounding to the resolution, not clamping. A value
  // that is not finite always fails this test (the bounds are finite), so it is told
  // apart only here, off the normal path.
  if (!(raw_d > static_cast<double>(raw_min(s)) - 0.5) ||
      !(raw_d < static_cast<double>(raw_max(s)) + 0.5)) {
    return std::isfinite(phys) ? CodecError::kOutOfRange : CodecError::kNotFinite;
  }
  // In range, so |raw_d| < 2^63: the rounding cannot overflow.
  put_raw(data, s.start_bit, s.length, static_cast<std::uint64_t>(round_half_away(raw_d)));
  return CodecError::kNone;
}

/// Raw field in data -> physical value. Error (phys untouched) if the raw value is beyond
/// the signal's limits.
[[nodiscard, gnu::always_inline]] inline CodecError decode_signal(const SignalDef& s,
                                                                  const std::uint8_t* data,
                                                                  double& phys) {
  const std::uint64_t u = get_raw(data, s.start_bit, s.length);
  std::int64_t raw = static_cast<std::int64_t>(u);
  if (s.is_signed) {  // sign-extend: the field's top bit to bit 63, then back (arithmetic)
    const unsigned unused = 64u - s.length;
    raw = static_cast<std::int64_t>(u << unused) >> unused;
  }
  if (raw < raw_min(s) || raw > raw_max(s)) return CodecError::kOutOfRange;
  const double scaled = static_cast<double>(raw) * s.factor;
  // Adding a zero offset changes nothing where the product cannot be -0 (factor > 0): skip
  // it then, which the compiler may not do by itself.
  phys = s.offset == 0.0 && s.factor > 0.0 ? scaled : scaled + s.offset;
  return CodecError::kNone;
}

}  // namespace spinhold::can
