// The toml++ parser, compiled once with the project's configuration (toml.hpp).
#define TOML_IMPLEMENTATION
#include "sim/toml/toml.hpp"

#include <string>

namespace spinhold::toml_support {

void check_failed(const char* expression) {
  const std::string what =
      "toml++ 3.3.0 stopped at an internal check on malformed input (" + std::string(expression) + ")";
  throw toml::parse_error(what.c_str(), toml::source_position{});
}

}  // namespace spinhold::toml_support
