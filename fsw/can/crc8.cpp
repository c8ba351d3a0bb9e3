#include "fsw/can/crc8.hpp"

#include <array>

namespace spinhold::can {
namespace {

// kTable[x]: the register after shifting byte x through the polynomial division (8 steps).
constexpr std::array<std::uint8_t, 256> make_table() {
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
constexpr std::array<std::uint8_t, 256> kTable = make_table();

}  // namespace

std::uint8_t crc8_update(std::uint8_t reg, const std::uint8_t* data, std::size_t len) {
  for (std::size_t i = 0; i < len; ++i) reg = kTable[static_cast<std::uint8_t>(reg ^ data[i])];
  return reg;
}

std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t len, std::uint8_t start_value,
                            bool first_call) {
  const std::uint8_t reg =
      first_call ? std::uint8_t{0xFF} : static_cast<std::uint8_t>(start_value ^ 0xFFu);
  return static_cast<std::uint8_t>(crc8_update(reg, data, len) ^ 0xFFu);
}

}  // namespace spinhold::can
