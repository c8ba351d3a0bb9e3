#pragma once
// Generic DBC-style signal packing: little-endian (Intel, DBC "@1") bit fields, linear
// scaling phys = raw * factor + offset, physical limits [min, max]. Out-of-range values are
// reported, never clamped. Requirements: docs/sdd/can.md (CAN-xx).
#include <cstdint>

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

/// Writes raw's low `length` bits to frame bits start_bit .. start_bit + length - 1 (no range
/// checks beyond the field; data must hold the field). Other bits are left unchanged.
/// Intel layout: bit k of the raw value sits at frame bit start_bit + k, frame bit b being
/// bit (b % 8) of byte b / 8.
void put_raw(std::uint8_t* data, std::uint16_t start_bit, std::uint8_t length, std::uint64_t raw);

/// Reads the field put_raw writes (zero-extended).
[[nodiscard]] std::uint64_t get_raw(const std::uint8_t* data, std::uint16_t start_bit,
                                    std::uint8_t length);

/// Smallest and largest raw integers allowed by the signal's physical limits.
[[nodiscard]] constexpr std::int64_t raw_min(const SignalDef& s) { return s.raw_lo; }
[[nodiscard]] constexpr std::int64_t raw_max(const SignalDef& s) { return s.raw_hi; }

/// Physical value -> raw field in data: raw = round((phys - offset) / factor), half away from
/// zero. Error (data untouched) if phys is not finite, or beyond a limit by half a step or more.
[[nodiscard]] CodecError encode_signal(const SignalDef& s, double phys, std::uint8_t* data);

/// Raw field in data -> phys = raw * factor + offset. Error (phys untouched) if the raw value
/// is beyond the signal's limits.
[[nodiscard]] CodecError decode_signal(const SignalDef& s, const std::uint8_t* data, double& phys);

}  // namespace spinhold::can
