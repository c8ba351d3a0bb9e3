#pragma once
// CRC-8 SAE J1850 (polynomial 0x1D, initial value 0xFF, final XOR 0xFF), with the chaining
// semantics of AUTOSAR Crc_CalculateCRC8: a call that is not the first one takes the result
// of the previous call as start value (the library undoes the final XOR internally).
#include <array>
#include <cstddef>
#include <cstdint>

namespace spinhold::can {

namespace detail {
// Table-driven MSB-first CRC: one lookup per byte instead of eight shifts.
constexpr std::array<std::uint8_t, 256> make_crc8_table() {
  std::array<std::uint8_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) {
    auto c = static_cast<std::uint8_t>(i);
    for (int b = 0; b < 8; ++b) {
      c = (c & 0x80u) != 0 ? static_cast<std::uint8_t>((c << 1) ^ 0x1Du)
                           : static_cast<std::uint8_t>(c << 1);
    }
    t[i] = c;
  }
  return t;
}
inline constexpr std::array<std::uint8_t, 256> kCrc8Table = make_crc8_table();

// Slicing tables: kCrc8Slice[k][x] is the register after feeding byte x and then k zero
// bytes into a zero register. The CRC is linear, so the register after a block of n <= 8
// bytes is the XOR of kCrc8Slice[n-1-j][byte j] (the old register XORed into byte 0):
// n independent lookups instead of a chain of n dependent ones. 8 x 256 bytes, read-only.
inline constexpr std::size_t kCrc8Slices = 8;
constexpr std::array<std::array<std::uint8_t, 256>, kCrc8Slices> make_crc8_slices() {
  std::array<std::array<std::uint8_t, 256>, kCrc8Slices> s{};
  s[0] = kCrc8Table;
  for (std::size_t k = 1; k < kCrc8Slices; ++k) {
    for (unsigned i = 0; i < 256; ++i) s[k][i] = kCrc8Table[s[k - 1][i]];
  }
  return s;
}
inline constexpr std::array<std::array<std::uint8_t, 256>, kCrc8Slices> kCrc8Slice =
    make_crc8_slices();
}  // namespace detail

/// The bare CRC register after feeding data[0..len) into register value reg (no initial
/// value, no final XOR), one table lookup per byte, each depending on the previous one.
/// Same result as crc8_update; kept as the plain form of the algorithm.
[[nodiscard]] constexpr std::uint8_t crc8_update_bytewise(std::uint8_t reg,
                                                          const std::uint8_t* data,
                                                          std::size_t len) {
  for (std::size_t i = 0; i < len; ++i) {
    reg = detail::kCrc8Table[static_cast<std::uint8_t>(reg ^ data[i])];
  }
  return reg;
}

/// The bare CRC register after feeding data[0..len) into register value reg (no initial
/// value, no final XOR). Sliced by 8: blocks of 8 bytes, then one block of the remaining
/// 0..7 bytes, each block costing one dependent lookup. Inline so that a known length
/// unrolls completely.
[[nodiscard, gnu::always_inline]] constexpr std::uint8_t crc8_update(
    std::uint8_t reg, const std::uint8_t* data, std::size_t len) {
  const auto& s = detail::kCrc8Slice;
  std::size_t i = 0;
  for (; i + 8 <= len; i += 8) {
    reg = static_cast<std::uint8_t>(
        s[7][static_cast<std::uint8_t>(reg ^ data[i])] ^ s[6][data[i + 1]] ^
        s[5][data[i + 2]] ^ s[4][data[i + 3]] ^ s[3][data[i + 4]] ^ s[2][data[i + 5]] ^
        s[1][data[i + 6]] ^ s[0][data[i + 7]]);
  }
  const std::size_t rest = len - i;  // 0..7
  if (rest > 0) {
    auto acc = s[rest - 1][static_cast<std::uint8_t>(reg ^ data[i])];
    for (std::size_t j = 1; j < rest; ++j) {
      acc = static_cast<std::uint8_t>(acc ^ s[rest - 1 - j][data[i + j]]);
    }
    reg = acc;
  }
  return reg;
}

/// CRC-8 SAE J1850 of data[0..len). If first_call, the register starts at 0xFF and
/// start_value is ignored; otherwise the register starts at start_value ^ 0xFF.
/// The returned value has the final XOR 0xFF applied. Catalogue check: "123456789" -> 0x4B.
[[nodiscard]] std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t len,
                                          std::uint8_t start_value, bool first_call);

}  // namespace spinhold::can
