#include "fsw/can/e2e_p01.hpp"

#include <cstddef>

#include "fsw/can/crc8.hpp"

namespace spinhold::can {
namespace {

constexpr std::uint8_t kCounterModulo = kE2eP01MaxCounter + 1;

std::uint8_t read_nibble(const std::uint8_t* data, std::uint16_t offset_bits) {
  const std::uint8_t byte = data[offset_bits / 8];
  return (offset_bits % 8) == 0 ? static_cast<std::uint8_t>(byte & 0x0Fu)
                                : static_cast<std::uint8_t>((byte >> 4) & 0x0Fu);
}

void write_nibble(std::uint8_t* data, std::uint16_t offset_bits, std::uint8_t value) {
  std::uint8_t& byte = data[offset_bits / 8];
  if ((offset_bits % 8) == 0) {
    byte = static_cast<std::uint8_t>((byte & 0xF0u) | (value & 0x0Fu));
  } else {
    byte = static_cast<std::uint8_t>((byte & 0x0Fu) | ((value & 0x0Fu) << 4));
  }
}

bool check_state_valid(const E2eP01CheckState& s) {
  return s.last_valid_counter <= kE2eP01MaxCounter && s.max_delta_counter <= kE2eP01MaxCounter;
}

void count_no_new_or_repeated(E2eP01CheckState& s) {
  if (s.no_new_or_repeated_data_counter < kE2eP01MaxCounter) {
    ++s.no_new_or_repeated_data_counter;
  }
}

// Valid data with 1 <= delta <= MaxDeltaCounter: OK, OK-SOME-LOST or, while the receiver
// re-synchronises (after a wrong sequence, or too long without new data), SYNC.
E2eStatus accept_in_sequence(const E2eP01Config& cfg, E2eP01CheckState& s, std::uint8_t counter,
                             std::uint8_t delta) {
  s.max_delta_counter = cfg.max_delta_counter_init;
  s.last_valid_counter = counter;
  s.lost_data = static_cast<std::uint8_t>(delta - 1);
  if (s.no_new_or_repeated_data_counter > cfg.max_no_new_or_repeated_data) {
    s.sync_counter = cfg.sync_counter_init;
  }
  s.no_new_or_repeated_data_counter = 0;
  if (s.sync_counter > 0) {
    --s.sync_counter;
    return E2eStatus::kSync;
  }
  return delta == 1 ? E2eStatus::kOk : E2eStatus::kOkSomeLost;
}

}  // namespace

std::uint8_t e2e_p01_crc(const E2eP01Config& cfg, std::uint8_t counter, const std::uint8_t* data) {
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

bool e2e_p01_protect(const E2eP01Config& cfg, E2eP01ProtectState& state, std::uint8_t* data) {
  if (data == nullptr || !e2e_p01_config_valid(cfg) || state.counter > kE2eP01MaxCounter) {
    return false;
  }
  write_nibble(data, cfg.counter_offset_bits, state.counter);
  if (cfg.data_id_mode == E2eDataIdMode::kNibble) {
    write_nibble(data, cfg.data_id_nibble_offset_bits,
                 static_cast<std::uint8_t>((cfg.data_id >> 8) & 0x0Fu));
  }
  data[cfg.crc_offset_bits / 8] = e2e_p01_crc(cfg, state.counter, data);
  state.counter = static_cast<std::uint8_t>((state.counter + 1u) % kCounterModulo);
  return true;
}

E2eStatus e2e_p01_check(const E2eP01Config& cfg, E2eP01CheckState& state,
                        const std::uint8_t* data, bool new_data) {
  if (!e2e_p01_config_valid(cfg) || !check_state_valid(state) || (new_data && data == nullptr)) {
    return E2eStatus::kBadArgument;
  }
  E2eP01CheckState& s = state;
  // The tolerance grows by one for every cycle since the last valid data.
  if (s.max_delta_counter < kE2eP01MaxCounter) {
    ++s.max_delta_counter;
  }
  if (!new_data) {
    count_no_new_or_repeated(s);
    s.status = E2eStatus::kNoNewData;
    return s.status;
  }
  const std::uint8_t rx_counter = read_nibble(data, cfg.counter_offset_bits);
  const bool crc_ok = data[cfg.crc_offset_bits / 8] == e2e_p01_crc(cfg, rx_counter, data);
  const bool nibble_ok =
      cfg.data_id_mode != E2eDataIdMode::kNibble ||
      read_nibble(data, cfg.data_id_nibble_offset_bits) == ((cfg.data_id >> 8) & 0x0Fu);
  // A sender never emits counter 15 (the error value): treat it like corrupted data.
  if (!crc_ok || !nibble_ok || rx_counter > kE2eP01MaxCounter) {
    s.status = E2eStatus::kWrongCrc;
    return s.status;
  }
  if (s.wait_for_first_data) {
    s.wait_for_first_data = false;
    s.max_delta_counter = cfg.max_delta_counter_init;
    s.last_valid_counter = rx_counter;
    s.status = E2eStatus::kInitial;
    return s.status;
  }
  const auto delta = static_cast<std::uint8_t>(
      (rx_counter + kCounterModulo - s.last_valid_counter) % kCounterModulo);
  if (delta == 0) {
    count_no_new_or_repeated(s);
    s.status = E2eStatus::kRepeated;
  } else if (delta <= s.max_delta_counter) {
    s.status = accept_in_sequence(cfg, s, rx_counter, delta);
  } else {
    s.no_new_or_repeated_data_counter = 0;
    s.sync_counter = cfg.sync_counter_init;
    if (s.sync_counter > 0) {
      // Lock in on the new counter so that the following data can re-synchronise.
      s.max_delta_counter = cfg.max_delta_counter_init;
      s.last_valid_counter = rx_counter;
    }
    s.status = E2eStatus::kWrongSequence;
  }
  return s.status;
}

std::uint8_t e2e_p01_read_counter(const E2eP01Config& cfg, const std::uint8_t* data) {
  return read_nibble(data, cfg.counter_offset_bits);
}

const char* to_string(E2eStatus s) {
  switch (s) {
    case E2eStatus::kOk: return "OK";
    case E2eStatus::kNoNewData: return "NONEWDATA";
    case E2eStatus::kWrongCrc: return "WRONGCRC";
    case E2eStatus::kSync: return "SYNC";
    case E2eStatus::kInitial: return "INITIAL";
    case E2eStatus::kRepeated: return "REPEATED";
    case E2eStatus::kOkSomeLost: return "OKSOMELOST";
    case E2eStatus::kWrongSequence: return "WRONGSEQUENCE";
    case E2eStatus::kBadArgument: return "BADARGUMENT";
  }
  return "?";
}

}  // namespace spinhold::can
