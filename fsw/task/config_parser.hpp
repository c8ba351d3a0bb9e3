#pragma once
// Strict parser of the flight task's configuration file: `key = value` lines, `#` starts a
// comment, values are decimal numbers separated by blanks (vectors 3, matrices 9 row-major).
// Unknown, duplicate or missing required keys, malformed numbers, wrong value counts and
// out-of-range values are errors that name the line and the key. Pure and bounded: no heap,
// no OS, at most kMaxConfigBytes bytes and kMaxConfigLineLength characters per line.
#include <cstddef>

#include "fsw/task/config.hpp"

namespace spinhold::task {

inline constexpr std::size_t kMaxConfigBytes = 65536;
inline constexpr std::size_t kMaxConfigLineLength = 512;

struct ConfigError {
  int line{0};           ///< 1-based line of the offending entry, 0 if not tied to a line
  char key[64]{};        ///< the key concerned (may be empty), NUL-terminated
  char reason[160]{};    ///< what is wrong, NUL-terminated
};

/// Parses `text` (`length` bytes, not necessarily NUL-terminated) into `out`, starting from
/// the defaults of FswConfig. Returns true on success; on failure `err` says where and why
/// and `out` must not be used.
bool parse_config(const char* text, std::size_t length, FswConfig& out, ConfigError& err);

}  // namespace spinhold::task
