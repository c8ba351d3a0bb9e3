#pragma once
// CRC-8 SAE J1850 (polynomial 0x1D, initial value 0xFF, final XOR 0xFF), with the chaining
// semantics of AUTOSAR Crc_CalculateCRC8: a call that is not the first one takes the result
// of the previous call as start value (the library undoes the final XOR internally).
#include <cstddef>
#include <cstdint>

namespace spinhold::can {

/// The bare CRC register after feeding data[0..len) into register value reg (no initial
/// value, no final XOR): MSB first, table-driven (eight bytes per step).
[[nodiscard]] std::uint8_t crc8_update(std::uint8_t reg, const std::uint8_t* data, std::size_t len);

/// CRC-8 SAE J1850 of data[0..len). If first_call, the register starts at 0xFF and
/// start_value is ignored; otherwise the register starts at start_value ^ 0xFF.
/// The returned value has the final XOR 0xFF applied. Catalogue check: "123456789" -> 0x4B.
[[nodiscard]] std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t len,
                                          std::uint8_t start_value, bool first_call);

}  // namespace spinhold::can
