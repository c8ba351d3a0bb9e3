// Prints the C++ frame tables one field per column, and frames the C++ codec encoded, for
// check_dbc_canmatrix.py, which compares them with the DBC as canmatrix, an independent DBC
// reader and decoder, sees it (CAN-01, CAN-12).
#include <cstdio>
#include <random>

#include "fsw/can/dictionary.hpp"

namespace {

using namespace spinhold::can;

// Encodes values, decodes the frame again and prints both with the frame's bytes:
//   F <id> <hex bytes>, then one  V <signal> <value given> <value decoded>  per data signal.
bool print_frame(const MessageDef& m, const SignalValues& in) {
  CanFrame f;
  SignalValues out{};
  if (!encode_values(m, in, f).ok() || !decode_values(m, f, out).ok()) {
    std::fprintf(stderr, "dump_dictionary: %s does not round-trip\n", m.name);
    return false;
  }
  std::printf("F\t%u\t", static_cast<unsigned>(m.id));
  for (std::size_t i = 0; i < f.len; ++i) std::printf("%02x", static_cast<unsigned>(f.data[i]));
  std::printf("\n");
  std::size_t k = 0;
  for (std::uint8_t i = 0; i < m.signal_count; ++i) {
    if (m.signals[i].role != SignalRole::kData) continue;
    std::printf("V\t%s\t%.17g\t%.17g\n", m.signals[i].name, in[k], out[k]);
    ++k;
  }
  return true;
}

// Each message at all its minima, all its maxima, and at random values in range.
bool print_frames(const MessageDef& m, std::mt19937_64& rng) {
  bool ok = true;
  for (int n = 0; n < 12; ++n) {
    SignalValues v{};
    std::size_t k = 0;
    for (std::uint8_t i = 0; i < m.signal_count; ++i) {
      const SignalDef& s = m.signals[i];
      if (s.role != SignalRole::kData) continue;
      if (n == 0) {
        v[k] = s.min;
      } else if (n == 1) {
        v[k] = s.max;
      } else if (s.factor == 1.0) {  // integers (counts, enumerations, flags)
        v[k] = static_cast<double>(
            std::uniform_int_distribution<std::int64_t>(s.raw_lo, s.raw_hi)(rng));
      } else {
        v[k] = std::uniform_real_distribution<double>(s.min, s.max)(rng);
      }
      ++k;
    }
    ok = print_frame(m, v) && ok;
  }
  return ok;
}

}  // namespace

int main() {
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
  std::mt19937_64 rng(29);
  bool ok = true;
  for (const MessageDef& m : messages()) ok = print_frames(m, rng) && ok;
  return ok ? 0 : 1;
}
