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

// Both walk the field a byte chunk at a time: at most 9 iterations for 64 bits.
void put_raw(std::uint8_t* data, std::uint16_t start_bit, std::uint8_t length, std::uint64_t raw) {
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

std::uint64_t get_raw(const std::uint8_t* data, std::uint16_t start_bit, std::uint8_t length) {
  std::uint64_t raw = 0;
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
