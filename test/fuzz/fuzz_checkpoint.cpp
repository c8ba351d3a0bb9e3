// libFuzzer: the checkpoint decoder (CKP-04) on arbitrary bytes, as stored and re-sealed with a
// correct CRC (so the checks behind the CRC are reached): never a crash or undefined
// behaviour, and a record it accepts encodes back to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "fsw/checkpoint/checkpoint.hpp"

using namespace spinhold;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const std::uint32_t fingerprint = static_cast<std::uint32_t>(data[0]) |
                                    (static_cast<std::uint32_t>(data[1]) << 8);
  const int zones = data[2] % 20;
  checkpoint::Record r;
  (void)checkpoint::decode(data + 3, size - 3, fingerprint, zones, r);
  // The same bytes, padded or cut to a record's length, with a correct CRC.
  checkpoint::Bytes b{};
  std::memcpy(b.data(), data + 3, std::min(size - 3, b.size()));
  const std::uint32_t crc = checkpoint::crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
  if (checkpoint::decode(b.data(), b.size(), fingerprint, zones, r) == checkpoint::Status::kPending) {
    checkpoint::Bytes again{};
    checkpoint::encode(r, again);
    if (again != b) std::abort();
  }
  return 0;
}
