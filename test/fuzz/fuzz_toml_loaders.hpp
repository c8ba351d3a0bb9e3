#pragma once
// Shared by the scenario, design and campaign harnesses (REL-03, docs/reliability.md): the
// loader's own error type is the only way out; anything else (another exception, a crash,
// undefined behaviour) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace spinhold::fuzz {

template <typename Error, typename Load>
int load_or_error(const std::uint8_t* data, std::size_t size, Load load) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    load(text);
  } catch (const Error& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
  return 0;
}

}  // namespace spinhold::fuzz
