#pragma once
// AUTOSAR E2E Profile 1 (P01): CRC-8 SAE J1850 over the implicit 16-bit data ID and the
// protected bytes, a 4-bit alive counter 0..14, and the receiver's status machine with
// MaxDeltaCounter, repetition/no-new-data counting and counter re-synchronisation.
// Design note and requirements: docs/sdd/e2e.md (E2E-xx).
#include <cstddef>
#include <cstdint>

#include "fsw/can/crc8.hpp"

namespace spinhold::can {

enum class E2eDataIdMode : std::uint8_t {
  kBoth = 0,    ///< both ID bytes in the CRC (variant 1A), low byte first
  kAlt = 1,     ///< low byte for even counters, high byte for odd ones (variant 1B)
  kLow = 2,     ///< low byte only (8-bit IDs)
  kNibble = 3,  ///< low byte implicit, low nibble of the high byte sent in the data (1C)
};

inline constexpr std::uint8_t kE2eP01MaxCounter = 14;      // 15 is the invalid value
inline constexpr std::uint16_t kE2eP01MaxDataLenBits = 240;

struct E2eP01Config {
  std::uint16_t data_id{0};
  E2eDataIdMode data_id_mode{E2eDataIdMode::kBoth};
  std::uint16_t data_length_bits{64};       ///< protected length, multiple of 8, <= 240
  std::uint16_t crc_offset_bits{0};         ///< multiple of 8
  std::uint16_t counter_offset_bits{8};     ///< multiple of 4; low nibble if %8 == 0
  std::uint16_t data_id_nibble_offset_bits{12};  ///< used in kNibble mode only
  std::uint8_t max_delta_counter_init{1};   ///< <= 14
  std::uint8_t max_no_new_or_repeated_data{2};
  std::uint8_t sync_counter_init{0};
};

/// True if the configuration satisfies the P01 constraints (lengths and offsets aligned,
/// CRC, counter and nibble inside the data and not overlapping, data length <= 240 bits).
[[nodiscard]] constexpr bool e2e_p01_config_valid(const E2eP01Config& cfg) {
  const unsigned len = cfg.data_length_bits;
  if (len == 0 || len % 8 != 0 || len > kE2eP01MaxDataLenBits) return false;
  if (cfg.crc_offset_bits % 8 != 0 || cfg.crc_offset_bits + 8u > len) return false;
  if (cfg.counter_offset_bits % 4 != 0 || cfg.counter_offset_bits + 4u > len) return false;
  if (cfg.counter_offset_bits / 8 == cfg.crc_offset_bits / 8) return false;
  if (cfg.max_delta_counter_init > kE2eP01MaxCounter) return false;
  if (cfg.data_id_mode == E2eDataIdMode::kNibble) {
    const unsigned nib = cfg.data_id_nibble_offset_bits;
    if (nib % 4 != 0 || nib + 4u > len) return false;
    if (nib / 8 == cfg.crc_offset_bits / 8 || nib == cfg.counter_offset_bits) return false;
  }
  return cfg.data_id_mode <= E2eDataIdMode::kNibble;
}

struct E2eP01ProtectState {
  std::uint8_t counter{0};  ///< counter for the next protected data, 0..14
};

enum class E2eStatus : std::uint8_t {
  kOk = 0x00,            ///< counter +1, CRC correct
  kNoNewData = 0x01,     ///< check called without new data
  kWrongCrc = 0x02,      ///< CRC (or data ID nibble, or invalid counter 15) wrong
  kSync = 0x03,          ///< valid data while re-synchronising after an unexpected counter
  kInitial = 0x04,       ///< first valid data after init: counter not yet verifiable
  kRepeated = 0x08,      ///< same counter as the last valid data
  kOkSomeLost = 0x20,    ///< 1 < delta <= MaxDeltaCounter
  kWrongSequence = 0x40, ///< delta > MaxDeltaCounter
  kBadArgument = 0xFF,   ///< invalid configuration or state: nothing checked
};

[[nodiscard]] const char* to_string(E2eStatus s);

/// True for the statuses whose data may be used (OK, OK-SOME-LOST).
[[nodiscard]] constexpr bool e2e_data_usable(E2eStatus s) {
  return s == E2eStatus::kOk || s == E2eStatus::kOkSomeLost;
}

struct E2eP01CheckState {
  std::uint8_t last_valid_counter{0};
  std::uint8_t max_delta_counter{0};
  bool wait_for_first_data{true};
  std::uint8_t lost_data{0};
  E2eStatus status{E2eStatus::kNoNewData};
  std::uint8_t sync_counter{0};
  std::uint8_t no_new_or_repeated_data_counter{0};
};

/// CRC of data as P01 defines it for the given counter (the counter selects the ID byte
/// in kAlt mode). data must hold cfg.data_length_bits / 8 bytes.
[[nodiscard]] std::uint8_t e2e_p01_crc(const E2eP01Config& cfg, std::uint8_t counter,
                                       const std::uint8_t* data);

/// Writes the counter (and in kNibble mode the ID nibble) and the CRC into data, then
/// advances the counter modulo 15. Returns false (data untouched) if cfg or state is invalid.
[[nodiscard]] bool e2e_p01_protect(const E2eP01Config& cfg, E2eP01ProtectState& state,
                                   std::uint8_t* data);

/// One receive cycle of the receiver's status machine (docs/sdd/e2e.md). new_data false
/// means nothing arrived this cycle (data may be null). Updates state and returns
/// state.status; kBadArgument leaves state untouched.
E2eStatus e2e_p01_check(const E2eP01Config& cfg, E2eP01CheckState& state,
                        const std::uint8_t* data, bool new_data);

/// Reads the alive counter nibble of a protected buffer.
[[nodiscard]] std::uint8_t e2e_p01_read_counter(const E2eP01Config& cfg, const std::uint8_t* data);

// ---- Definitions: inline, so that a configuration known at compile time (the frame
// dictionary's) folds its checks and lengths into constants.
namespace detail {
inline constexpr std::uint8_t kCounterModulo = kE2eP01MaxCounter + 1;

inline std::uint8_t read_nibble(const std::uint8_t* data, std::uint16_t offset_bits) {
  const std::uint8_t byte = data[offset_bits / 8];
  return (offset_bits % 8) == 0 ? static_cast<std::uint8_t>(byte & 0x0Fu)
                                : static_cast<std::uint8_t>((byte >> 4) & 0x0Fu);
}

inline void write_nibble(std::uint8_t* data, std::uint16_t offset_bits, std::uint8_t value) {
  std::uint8_t& byte = data[offset_bits / 8];
  if ((offset_bits % 8) == 0) {
    byte = static_cast<std::uint8_t>((byte & 0xF0u) | (value & 0x0Fu));
  } else {
    byte = static_cast<std::uint8_t>((byte & 0x0Fu) | ((value & 0x0Fu) << 4));
  }
}

inline bool check_state_valid(const E2eP01CheckState& s) {
  return s.last_valid_counter <= kE2eP01MaxCounter && s.max_delta_counter <= kE2eP01MaxCounter;
}

// The receiver's status machine after one cycle's data was examined: new_data false for
// nothing received; data_ok false for a wrong CRC, data ID nibble or counter value.
E2eStatus e2e_p01_advance(const E2eP01Config& cfg, E2eP01CheckState& s, bool new_data,
                          bool data_ok, std::uint8_t rx_counter);
}  // namespace detail

inline std::uint8_t e2e_p01_crc(const E2eP01Config& cfg, std::uint8_t counter,
                                const std::uint8_t* data) {
  // The CRC runs over [data ID byte(s), data without the CRC byte] from a zero register
  // with no final XOR (Crc_CalculateCRC8 with start value 0xFF, not first call, chained).
  std::uint8_t id[2] = {static_cast<std::uint8_t>(cfg.data_id & 0xFFu),
                        static_cast<std::uint8_t>(cfg.data_id >> 8)};
  std::size_t id_len = 2;
  switch (cfg.data_id_mode) {
    case E2eDataIdMode::kBoth: break;
    case E2eDataIdMode::kAlt:
      if (counter % 2 != 0) id[0] = id[1];
      id_len = 1;
      break;
    case E2eDataIdMode::kLow: id_len = 1; break;
    case E2eDataIdMode::kNibble: id[1] = 0; break;  // the high byte is sent in the data instead
  }
  const std::size_t crc_byte = cfg.crc_offset_bits / 8u;
  const std::size_t len_bytes = cfg.data_length_bits / 8u;
  std::uint8_t reg = crc8_update(0, id, id_len);
  reg = crc8_update(reg, data, crc_byte);
  return crc8_update(reg, data + crc_byte + 1, len_bytes - crc_byte - 1);
}

inline bool e2e_p01_protect(const E2eP01Config& cfg, E2eP01ProtectState& state,
                            std::uint8_t* data) {
  if (data == nullptr || !e2e_p01_config_valid(cfg) || state.counter > kE2eP01MaxCounter) {
    return false;
  }
  detail::write_nibble(data, cfg.counter_offset_bits, state.counter);
  if (cfg.data_id_mode == E2eDataIdMode::kNibble) {
    detail::write_nibble(data, cfg.data_id_nibble_offset_bits,
                         static_cast<std::uint8_t>((cfg.data_id >> 8) & 0x0Fu));
  }
  data[cfg.crc_offset_bits / 8] = e2e_p01_crc(cfg, state.counter, data);
  state.counter = static_cast<std::uint8_t>((state.counter + 1u) % detail::kCounterModulo);
  return true;
}

inline E2eStatus e2e_p01_check(const E2eP01Config& cfg, E2eP01CheckState& state,
                               const std::uint8_t* data, bool new_data) {
  if (!e2e_p01_config_valid(cfg) || !detail::check_state_valid(state) ||
      (new_data && data == nullptr)) {
    return E2eStatus::kBadArgument;
  }
  if (!new_data) return detail::e2e_p01_advance(cfg, state, false, false, 0);
  const std::uint8_t rx_counter = detail::read_nibble(data, cfg.counter_offset_bits);
  const bool crc_ok = data[cfg.crc_offset_bits / 8] == e2e_p01_crc(cfg, rx_counter, data);
  const bool nibble_ok =
      cfg.data_id_mode != E2eDataIdMode::kNibble ||
      detail::read_nibble(data, cfg.data_id_nibble_offset_bits) == ((cfg.data_id >> 8) & 0x0Fu);
  // A sender never emits counter 15 (the error value): treat it like corrupted data.
  const bool data_ok = crc_ok && nibble_ok && rx_counter <= kE2eP01MaxCounter;
  return detail::e2e_p01_advance(cfg, state, true, data_ok, rx_counter);
}

inline std::uint8_t e2e_p01_read_counter(const E2eP01Config& cfg, const std::uint8_t* data) {
  return detail::read_nibble(data, cfg.counter_offset_bits);
}

}  // namespace spinhold::can
