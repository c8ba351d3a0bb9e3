#pragma once
// Generic DBC-style signal packing: little-endian (Intel, DBC "@1") bit fields, linear
// scaling phys = raw * factor + offset, physical limits [min, max]. Out-of-range values are
// reported, never clamped. Requirements: docs/sdd/can.md (CAN-xx).
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "bsp/can_frame.hpp"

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
  double factor;              ///< > 0
  double offset;
  double min;                 ///< physical limits, inclusive
  double max;
  const char* unit;
  SignalRole role;
  std::int64_t raw_lo;        ///< round((min - offset) / factor), precomputed (see make_signal)
  std::int64_t raw_hi;        ///< round((max - offset) / factor)
};

/// Round half away from zero (what std::llround does), usable in constant expressions.
/// Precondition: |v| < 2^63 (not NaN). Why not floor(v + 0.5): the sum itself rounds
/// (0.49999999999999994 + 0.5 == 1.0, and above 2^52 it can land on the wrong integer).
/// Truncation and the remainder v - trunc(v) are both exact instead.
[[nodiscard]] constexpr std::int64_t round_to_int64(double v) {
  const auto t = static_cast<std::int64_t>(v);  // toward zero
  // Exact: t is 0, or within a factor of two of v (Sterbenz), and v's own truncation.
  const double rest = v - static_cast<double>(t);
  return rest >= 0.5 ? t + 1 : (rest <= -0.5 ? t - 1 : t);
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

/// A frame payload as eight little-endian 64-bit words: frame bit b (bit b % 8 of byte b / 8,
/// the Intel layout) is bit b % 64 of word b / 64. A field of up to 64 bits lies in one word
/// or straddles two, so it is read and written with whole-word shifts and masks.
using PayloadWords = std::array<std::uint64_t, kMaxFdLen / 8>;

// Every spinhold target (x86-64, aarch64, armhf) is little-endian, so a payload word is a
// plain copy of its eight bytes. A big-endian port would swap the bytes in the two functions
// below.
static_assert(std::endian::native == std::endian::little, "payload words assume little-endian");

/// The first ceil(len_bytes / 8) words of bytes (the rest zero). len_bytes <= kMaxFdLen.
[[nodiscard]] inline PayloadWords to_words(const std::array<std::uint8_t, kMaxFdLen>& bytes,
                                           std::size_t len_bytes = kMaxFdLen) {
  PayloadWords w{};
  std::memcpy(w.data(), bytes.data(), 8 * ((len_bytes + 7) / 8));
  return w;
}

/// Writes the first ceil(len_bytes / 8) words into bytes (whole words: up to 7 bytes past
/// len_bytes). len_bytes <= kMaxFdLen.
inline void to_bytes(const PayloadWords& w, std::size_t len_bytes,
                     std::array<std::uint8_t, kMaxFdLen>& bytes) {
  std::memcpy(bytes.data(), w.data(), 8 * ((len_bytes + 7) / 8));
}

[[nodiscard]] constexpr std::uint64_t field_mask(std::uint8_t length) {
  return length >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << length) - 1u;
}

/// Writes raw's low `length` bits (1..64) to frame bits start_bit .. start_bit + length - 1,
/// which must lie in the payload (< 512). Other bits are left unchanged. Intel layout: bit k
/// of the raw value sits at frame bit start_bit + k.
constexpr void put_raw(PayloadWords& w, std::uint16_t start_bit, std::uint8_t length,
                       std::uint64_t raw) {
  const std::size_t i = start_bit / 64u;
  const unsigned shift = start_bit % 64u;
  const std::uint64_t mask = field_mask(length);
  raw &= mask;
  w[i] = (w[i] & ~(mask << shift)) | (raw << shift);
  if (shift + length > 64u) {  // the field's top bits start word i + 1 (shift > 0 here)
    w[i + 1] = (w[i + 1] & ~(mask >> (64u - shift))) | (raw >> (64u - shift));
  }
}

/// Reads the field put_raw writes (zero-extended).
[[nodiscard]] constexpr std::uint64_t get_raw(const PayloadWords& w, std::uint16_t start_bit,
                                              std::uint8_t length) {
  const std::size_t i = start_bit / 64u;
  const unsigned shift = start_bit % 64u;
  std::uint64_t raw = w[i] >> shift;
  if (shift + length > 64u) raw |= w[i + 1] << (64u - shift);
  return raw & field_mask(length);
}

/// Smallest and largest raw integers allowed by the signal's physical limits.
[[nodiscard]] constexpr std::int64_t raw_min(const SignalDef& s) { return s.raw_lo; }
[[nodiscard]] constexpr std::int64_t raw_max(const SignalDef& s) { return s.raw_hi; }

/// Physical value -> raw field in w: raw = round((phys - offset) / factor), half away from
/// zero. Error (w untouched) if phys is not finite, or beyond a limit by half a step or more.
/// Inline so that a signal known at compile time folds to constants (dictionary.hpp).
[[nodiscard]] inline CodecError encode_signal(const SignalDef& s, double phys, PayloadWords& w) {
  // Division, not multiplication by 1 / factor: the decimal factors are not powers of two,
  // so the product would round differently from the quotient near half steps.
  const double raw_d = (phys - s.offset) / s.factor;
  // Within half a step of a limit is rounding to the resolution, not clamping. NaN and
  // infinities fail the comparison too; only then is the reason told apart.
  if (!(raw_d > static_cast<double>(raw_min(s)) - 0.5) ||
      !(raw_d < static_cast<double>(raw_max(s)) + 0.5)) {
    return std::isfinite(phys) ? CodecError::kOutOfRange : CodecError::kNotFinite;
  }
  // In range, so |raw_d| < 2^63: the rounding cannot overflow.
  put_raw(w, s.start_bit, s.length, static_cast<std::uint64_t>(round_to_int64(raw_d)));
  return CodecError::kNone;
}

/// Raw field in w -> phys = raw * factor + offset. Error (phys untouched) if the raw value
/// is beyond the signal's limits.
[[nodiscard]] inline CodecError decode_signal(const SignalDef& s, const PayloadWords& w,
                                              double& phys) {
  const std::uint64_t u = get_raw(w, s.start_bit, s.length);
  std::int64_t raw = static_cast<std::int64_t>(u);
  if (s.is_signed) {  // sign-extend: the field's top bit to bit 63, then back (arithmetic)
    const unsigned unused = 64u - s.length;
    raw = static_cast<std::int64_t>(u << unused) >> unused;
  }
  if (raw < raw_min(s) || raw > raw_max(s)) return CodecError::kOutOfRange;
  phys = static_cast<double>(raw) * s.factor + s.offset;
  return CodecError::kNone;
}

}  // namespace spinhold::can
