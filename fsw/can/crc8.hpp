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
}  // namespace detail

/// The bare CRC register after feeding data[0..len) into register value reg (no initial
/// value, no final XOR). Inline so that a known length unrolls.
[[nodiscard, gnu::always_inline]] constexpr std::uint8_t crc8_update(
    std::uint8_t reg, const std::uint8_t* data, std::size_t len) {
  const auto& t = detail::kCrc8Table;
  std::size_t i = 0;
  for (; i + 4 <= len; i += 4) {  // four bytes per turn: fewer loop tests
    reg = t[static_cast<std::uint8_t>(reg ^ data[i])];
    reg = t[static_cast<std::uint8_t>(reg ^ data[i + 1])];
    reg = t[static_cast<std::uint8_t>(reg ^ data[i + 2])];
    reg = t[static_cast<std::uint8_t>(reg ^ data[i + 3])];
  }
  for (; i < len; ++i) reg = t[static_cast<std::uint8_t>(reg ^ data[i])];
  return reg;
}

/// CRC-8 SAE J1850 of data[0..len). If first_call, the register starts at 0xFF and
/// start_value is ignored; otherwise the register starts at start_value ^ 0xFF.
/// The returned value has the final XOR 0xFF applied. Catalogue check: "123456789" -> 0x4B.
[[nodiscard]] std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t len,
                                          std::uint8_t start_value, bool first_call);

}  // namespace spinhold::can
