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

// Intel layout: bit k of the raw value sits at frame bit start_bit + k, frame bit b being
// bit (b % 8) of byte b / 8. Work a byte chunk at a time (at most 9 iterations).
void put_raw(std::uint8_t* data, std::uint16_t start_bit, std::uint8_t length, std::uint64_t raw) {
  if (((start_bit | length) & 7u) == 0) {  // whole bytes (most of the dictionary): no masking
    for (unsigned i = 0; i < length / 8u; ++i) {
      data[start_bit / 8u + i] = static_cast<std::uint8_t>(raw >> (8u * i));
    }
    return;
  }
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
  if (((start_bit | length) & 7u) == 0) {
    for (unsigned i = 0; i < length / 8u; ++i) {
      raw |= static_cast<std::uint64_t>(data[start_bit / 8u + i]) << (8u * i);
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

CodecError encode_signal(const SignalDef& s, double phys, std::uint8_t* data) {
  if (!std::isfinite(phys)) return CodecError::kNotFinite;
  const double raw_d = (phys - s.offset) / s.factor;
  // Within half a step of the limit is rounding to the resolution, not clamping.
  if (!(raw_d > static_cast<double>(raw_min(s)) - 0.5) ||
      !(raw_d < static_cast<double>(raw_max(s)) + 0.5)) {
    return CodecError::kOutOfRange;
  }
  const std::int64_t raw = std::llround(raw_d);
  put_raw(data, s.start_bit, s.length, static_cast<std::uint64_t>(raw));
  return CodecError::kNone;
}

CodecError decode_signal(const SignalDef& s, const std::uint8_t* data, double& phys) {
  const std::uint64_t u = get_raw(data, s.start_bit, s.length);
  std::int64_t raw = 0;
  if (s.is_signed && s.length < 64 && ((u >> (s.length - 1)) & 1u) != 0) {
    raw = static_cast<std::int64_t>(u | (~std::uint64_t{0} << s.length));  // sign-extend
  } else {
    raw = static_cast<std::int64_t>(u);
  }
  if (raw < raw_min(s) || raw > raw_max(s)) return CodecError::kOutOfRange;
  phys = static_cast<double>(raw) * s.factor + s.offset;
  return CodecError::kNone;
}

}  // namespace spinhold::can
