// Prints the C++ frame tables one field per column, for check_dbc_canmatrix.py (CAN-01),
// which compares them with the DBC as canmatrix, an independent DBC reader, sees it.
#include <cstdio>

#include "fsw/can/dictionary.hpp"

int main() {
  using namespace spinhold::can;
  for (const MessageDef& m : messages()) {
    std::printf("M\t%u\t%s\t%u\t%d\t%s\t%s\t%u\t%u\t%u\n", static_cast<unsigned>(m.id), m.name,
                static_cast<unsigned>(m.len), m.fd ? 1 : 0, m.sender, m.receivers,
                static_cast<unsigned>(m.period_ms), static_cast<unsigned>(m.e2e.data_id),
                static_cast<unsigned>(m.e2e.data_length_bits));
    for (std::uint8_t i = 0; i < m.signal_count; ++i) {
      const SignalDef& s = m.signals[i];
      std::printf("S\t%s\t%u\t%u\t%d\t%.17g\t%.17g\t%.17g\t%.17g\t%s\n", s.name,
                  static_cast<unsigned>(s.start_bit), static_cast<unsigned>(s.length),
                  s.is_signed ? 1 : 0, s.factor, s.offset, s.min, s.max, s.unit);
    }
  }
  return 0;
}
