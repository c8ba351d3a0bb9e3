#pragma once
// AUTOSAR E2E Profile 1 (P01): CRC-8 SAE J1850 over the implicit 16-bit data ID and the
// protected bytes, a 4-bit alive counter 0..14, and the receiver's status machine with
// MaxDeltaCounter, repetition/no-new-data counting and counter re-synchronisation.
// Design note and requirements: docs/sdd/e2e.md (E2E-xx).
#include <cstdint>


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

}  // namespace spinhold::can
