#include "bsp/file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace spinhold::bsp {
namespace {

void write_all(int fd, const char* text) {
  std::size_t n = std::strlen(text);
  while (n > 0) {
    const ssize_t w = ::write(fd, text, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    text += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Writes everything to fd and closes it.
FileResult write_fd(const int fd, const char* path, const char* data, std::size_t length) {
  FileResult r;
  while (length > 0) {
    const ssize_t w = ::write(fd, data, length);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      r.err = w < 0 ? errno : 0;
      std::snprintf(r.message, sizeof r.message, "cannot write %s: %s", path,
                    w < 0 ? std::strerror(r.err) : "no progress");
      ::close(fd);
      return r;
    }
    data += w;
    length -= static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0) {
    r.err = errno;
    std::snprintf(r.message, sizeof r.message, "cannot write %s: %s", path, std::strerror(r.err));
    return r;
  }
  r.ok = true;
  return r;
}

// Opens path with flags (creating it 0644 if asked) and writes data to it; `verb` names the
// open in the error ("create", "open").
FileResult open_and_write(const char* path, const int flags, const char* verb, const char* data,
                          const std::size_t length) {
  const int fd = ::open(path, flags | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) {
    FileResult r;
    r.err = errno;
    std::snprintf(r.message, sizeof r.message, "cannot %s %s: %s", verb, path, std::strerror(r.err));
    return r;
  }
  return write_fd(fd, path, data, length);
}

}  // namespace

FileResult write_file(const char* path, const char* data, std::size_t length) {
  return open_and_write(path, O_CREAT | O_TRUNC, "create", data, length);
}

FileResult append_file(const char* path, const char* data, std::size_t length) {
  return open_and_write(path, O_APPEND, "open", data, length);
}

FileResult read_file(const char* path, char* buf, std::size_t cap, std::size_t& length) {
  FileResult r;
  length = 0;
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    r.err = errno;
    std::snprintf(r.message, sizeof r.message, "cannot open %s: %s", path, std::strerror(r.err));
    return r;
  }
  for (;;) {
    if (length == cap) {  // full: one more byte would mean the file is too large
      char extra = 0;
      const ssize_t n = ::read(fd, &extra, 1);
      if (n > 0) {
        std::snprintf(r.message, sizeof r.message, "%s is larger than %zu bytes", path, cap);
        ::close(fd);
        return r;
      }
      break;
    }
    const ssize_t n = ::read(fd, buf + length, cap - length);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      r.err = errno;
      std::snprintf(r.message, sizeof r.message, "cannot read %s: %s", path, std::strerror(r.err));
      ::close(fd);
      return r;
    }
    if (n == 0) break;
    length += static_cast<std::size_t>(n);
  }
  ::close(fd);
  r.ok = true;
  return r;
}

void write_stderr(const char* text) { write_all(STDERR_FILENO, text); }
void write_stdout(const char* text) { write_all(STDOUT_FILENO, text); }

}  // namespace spinhold::bsp
