// REL-03 (docs/reliability.md): the flight configuration parser (fsw/task/config_parser.hpp)
// on arbitrary text. Asserts: no crash or undefined behaviour; a rejection names a reason and
// a NUL-terminated key; an accepted configuration is one the flight task's init either takes or
// refuses with a status (never a crash), and its values are finite where the parser says so.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "fsw/hinf/generated/reference_controller.hpp"
#include "fsw/task/config_parser.hpp"
#include "fsw/task/task.hpp"

using namespace spinhold;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  task::FswConfig cfg;
  task::ConfigError err;
  const char* text = reinterpret_cast<const char*>(data);
  if (!task::parse_config(text, size, cfg, err)) {
    if (err.reason[0] == '\0' || std::memchr(err.key, '\0', sizeof err.key) == nullptr ||
        std::memchr(err.reason, '\0', sizeof err.reason) == nullptr || err.line < 0)
      std::abort();
    return 0;
  }
  if (!(cfg.sample_time_s > 0.0 && std::isfinite(cfg.sample_time_s)) ||
      !cfg.limits.torque_limit_Nm.allFinite())
    std::abort();
  static const auto state = std::make_unique<task::State>();
  (void)task::init(*state, cfg, hinf::generated::kReference);
  return 0;
}
