#include "fsw/can/crc8.hpp"

namespace spinhold::can {

std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t len, std::uint8_t start_value,
                            bool first_call) {
  const std::uint8_t reg =
      first_call ? std::uint8_t{0xFF} : static_cast<std::uint8_t>(start_value ^ 0xFFu);
  return static_cast<std::uint8_t>(crc8_update(reg, data, len) ^ 0xFFu);
}

}  // namespace spinhold::can
