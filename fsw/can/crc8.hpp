#pragma once
// CRC-8 SAE J1850 (polynomial 0x1D, initial value 0xFF, final XOR 0xFF), with the chaining
// semantics of AUTOSAR Crc_CalculateCRC8: a call that is not the first one takes the result
// of the previous call as start value (the library undoes the final XOR internally).
#include <array>
#include <cstddef>
#include <cstdint>

namespace spinhold::can {

namespace detail {
using Table = std::array<std::uint8_t, 256>;

// kTables[0][x]: the register after shifting byte x through the polynomial division (8
// steps), the classic CRC-8 byte table. kTables[k][x]: the register after byte x and then k
// zero bytes (a zero byte takes register r to kTables[0][r]).
constexpr std::array<Table, 8> make_tables() {
  std::array<Table, 8> t{};
  for (unsigned i = 0; i < 256; ++i) {
    auto c = static_cast<std::uint8_t>(i);
    for (int b = 0; b < 8; ++b) {
      c = (c & 0x80u) != 0 ? static_cast<std::uint8_t>((c << 1) ^ 0x1Du)
                           : static_cast<std::uint8_t>(c << 1);
    }
    t[0][i] = c;
  }
  for (std::size_t k = 1; k < t.size(); ++k) {
    for (std::size_t i = 0; i < 256; ++i) t[k][i] = t[0][t[k - 1][i]];
  }
  return t;
}
inline constexpr std::array<Table, 8> kTables = make_tables();
}  // namespace detail

/// The bare CRC register after feeding data[0..len) into register value reg (no initial
/// value, no final XOR): MSB first, table-driven (eight bytes per step).
/// Inline, so that lengths known at compile time fold.
[[nodiscard]] inline std::uint8_t crc8_update(std::uint8_t reg, const std::uint8_t* data,
                                              std::size_t len) {
  // Eight bytes per step ("slicing by eight"). The CRC is linear, so the register after eight
  // bytes is the XOR of each byte's contribution, byte j followed by 7 - j zero bytes, with
  // the incoming register folded into byte 0. The eight lookups are independent loads, where
  // the byte-at-a-time loop is a chain of eight dependent ones.
  std::size_t i = 0;
  for (; i + 8 <= len; i += 8) {
    std::uint8_t next = detail::kTables[7][static_cast<std::uint8_t>(reg ^ data[i])];
    for (std::size_t j = 1; j < 8; ++j) next ^= detail::kTables[7 - j][data[i + j]];
    reg = next;
  }
  for (; i < len; ++i) reg = detail::kTables[0][static_cast<std::uint8_t>(reg ^ data[i])];
  return reg;
}

/// CRC-8 SAE J1850 of data[0..len). If first_call, the register starts at 0xFF and
/// start_value is ignored; otherwise the register starts at start_value ^ 0xFF.
/// The returned value has the final XOR 0xFF applied. Catalogue check: "123456789" -> 0x4B.
[[nodiscard]] std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t len,
                                          std::uint8_t start_value, bool first_call);

}  // namespace spinhold::can
