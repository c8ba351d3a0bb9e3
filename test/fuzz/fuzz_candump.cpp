// REL-03 (docs/reliability.md): the candump log reader (sim/can/candump.hpp) on arbitrary
// lines. Asserts: no crash or undefined behaviour; an error's column lies inside the line; an
// accepted frame has a length the frame can hold and a NUL-terminated interface name.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "sim/can/candump.hpp"

using namespace spinhold;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  can::CandumpRecord r;
  const can::CandumpParse p =
      can::parse_candump_line(reinterpret_cast<const char*>(data), size, r);
  if (!p.ok()) {
    if (p.column > size) std::abort();
    return 0;
  }
  if (r.frame.len > r.frame.data.size() ||
      std::memchr(r.iface, '\0', sizeof r.iface) == nullptr)
    std::abort();
  return 0;
}
