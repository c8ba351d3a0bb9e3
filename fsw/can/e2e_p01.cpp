#include "fsw/can/e2e_p01.hpp"

namespace spinhold::can {
namespace detail {
namespace {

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

E2eStatus e2e_p01_advance(const E2eP01Config& cfg, E2eP01CheckState& s, bool new_data,
                          bool data_ok, std::uint8_t rx_counter) {
  // The tolerance grows by one for every cycle since the last valid data.
  if (s.max_delta_counter < kE2eP01MaxCounter) {
    ++s.max_delta_counter;
  }
  if (!new_data) {
    count_no_new_or_repeated(s);
    s.status = E2eStatus::kNoNewData;
    return s.status;
  }
  if (!data_ok) {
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

}  // namespace detail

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
