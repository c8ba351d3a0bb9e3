#pragma once
// Whole-file reading and writing and console output for the flight binary (configuration
// file, timing log, usage and error messages). No allocation: the caller owns the buffer.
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

/// Creates or truncates the file at `path` and writes data[0..length) to it.
FileResult write_file(const char* path, const char* data, std::size_t length);
/// Appends data[0..length) to the existing file at `path`.
FileResult append_file(const char* path, const char* data, std::size_t length);

/// Writes text (NUL-terminated) to standard error / standard output, unbuffered.
void write_stderr(const char* text);
void write_stdout(const char* text);

}  // namespace spinhold::bsp
