#pragma once
// Whole-file reading and console output for the flight binary's start-up (configuration file,
// usage and error messages). No allocation: the caller owns the buffer.
#include <cstddef>

namespace spinhold::bsp {

struct FileResult {
  bool ok{false};
  int err{0};            ///< errno of the failure, 0 if none (or "too large")
  char message[192]{};   ///< what failed and why, NUL-terminated
};

/// Reads the whole file at `path` into buf (at most cap bytes; a larger file is an error).
/// On success `length` holds the byte count.
FileResult read_file(const char* path, char* buf, std::size_t cap, std::size_t& length);

/// Writes text (NUL-terminated) to standard error / standard output, unbuffered.
void write_stderr(const char* text);
void write_stdout(const char* text);

}  // namespace spinhold::bsp
