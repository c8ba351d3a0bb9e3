#pragma once
// Generic DBC-style signal packing: little-endian (Intel, DBC "@1") bit fields, linear
// scaling phys = raw * factor + offset, physical limits [min, max]. Out-of-range values are
// reported, never clamped. Requirements: docs/sdd/can.md (CAN-xx).
#include <cstdint>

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

/// Round half away from zero, usable in constant expressions (std::llround is not).
[[nodiscard]] constexpr std::int64_t round_to_int64(double v) {
  return v >= 0.0 ? static_cast<std::int64_t>(v + 0.5) : -static_cast<std::int64_t>(-v + 0.5);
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

/// Raw bit field access (no range checks beyond the field; data must hold the field).
void put_raw(std::uint8_t* data, std::uint16_t start_bit, std::uint8_t length, std::uint64_t raw);
[[nodiscard]] std::uint64_t get_raw(const std::uint8_t* data, std::uint16_t start_bit,
                                    std::uint8_t length);

/// Smallest and largest raw integers allowed by the signal's physical limits.
[[nodiscard]] inline std::int64_t raw_min(const SignalDef& s) { return s.raw_lo; }
[[nodiscard]] inline std::int64_t raw_max(const SignalDef& s) { return s.raw_hi; }

/// Physical value -> raw field in data. Error (data untouched) if not finite or out of range.
[[nodiscard]] CodecError encode_signal(const SignalDef& s, double phys, std::uint8_t* data);
/// Raw field in data -> physical value. Error (phys untouched) if the raw value is beyond
/// the signal's limits.
[[nodiscard]] CodecError decode_signal(const SignalDef& s, const std::uint8_t* data, double& phys);

}  // namespace spinhold::can
