#include "fsw/can/signal.hpp"

#include <cmath>

namespace spinhold::can {

const char* to_string(CodecError e) {
  switch (e) {
    case CodecError::kNone: return "none";
    case CodecError::kNotFinite: return "not finite";
    case CodecError::kOutOfRange: return "out of range";
    case CodecError::kWrongId: return "wrong identifier";
    case CodecError::kWrongLength: return "wrong length";
    case CodecError::kWrongFormat: return "wrong frame format";
  }
  return "?";
}

// Both walk the bytes the field touches (1..9). In byte i of them (counted from the field's
// first byte) lie the field's bits from 8 i - shift on, where shift = start_bit % 8.
namespace {
std::uint64_t field_mask(std::uint8_t length) {
  return length >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << length) - 1u;
}
}  // namespace

void put_raw(std::uint8_t* data, std::uint16_t start_bit, std::uint8_t length, std::uint64_t raw) {
  const unsigned shift = start_bit % 8u;
  const unsigned bytes = (shift + length + 7u) / 8u;
  const std::uint64_t mask = field_mask(length);
  raw &= mask;
  std::uint8_t* const p = data + start_bit / 8u;
  p[0] = static_cast<std::uint8_t>((p[0] & ~(mask << shift)) | (raw << shift));
  for (unsigned i = 1; i < bytes; ++i) {
    const unsigned from = 8u * i - shift;  // 1..63
    p[i] = static_cast<std::uint8_t>((p[i] & ~(mask >> from)) | (raw >> from));
  }
}

std::uint64_t get_raw(const std::uint8_t* data, std::uint16_t start_bit, std::uint8_t length) {
  const unsigned shift = start_bit % 8u;
  const unsigned bytes = (shift + length + 7u) / 8u;
  const std::uint8_t* const p = data + start_bit / 8u;
  std::uint64_t raw = std::uint64_t{p[0]} >> shift;
  for (unsigned i = 1; i < bytes; ++i) raw |= std::uint64_t{p[i]} << (8u * i - shift);
  return raw & field_mask(length);
}

CodecError encode_signal(const SignalDef& s, double phys, std::uint8_t* data) {
  if (!std::isfinite(phys)) return CodecError::kNotFinite;
  const double raw_d = (phys - s.offset) / s.factor;
  // Within half a step of a limit is rounding to the resolution, not clamping.
  if (!(raw_d > static_cast<double>(raw_min(s)) - 0.5) ||
      !(raw_d < static_cast<double>(raw_max(s)) + 0.5)) {
    return CodecError::kOutOfRange;
  }
  // In range, so |raw_d| < 2^63: the rounding cannot overflow.
  put_raw(data, s.start_bit, s.length, static_cast<std::uint64_t>(round_to_int64(raw_d)));
  return CodecError::kNone;
}

CodecError decode_signal(const SignalDef& s, const std::uint8_t* data, double& phys) {
  const std::uint64_t u = get_raw(data, s.start_bit, s.length);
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
