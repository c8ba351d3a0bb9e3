#include "bsp/checkpoint_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace spinhold::bsp {
namespace {

FileResult failure(int err, const char* what, const char* path) {
  FileResult r;
  r.err = err;
  // A long path is cut short in the message (the return value is the untruncated length).
  if (std::snprintf(r.message, sizeof r.message, "checkpoint %s: %s: %s", path, what,
                    err != 0 ? std::strerror(err) : "") < 0)
    r.message[0] = '\0';
  return r;
}

// fsync and close fd; the first failure wins.
int sync_close(int fd) {
  int err = 0;
  while (::fsync(fd) != 0) {
    if (errno == EINTR) continue;
    err = errno;
    break;
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  return err;
}

}  // namespace

FileResult FileCheckpointStore::open(const char* path) {
  path_[0] = '\0';
  if (path == nullptr || path[0] == '\0') return failure(EINVAL, "empty path", "\"\"");
  const std::size_t n = std::strlen(path);
  if (n > kMaxCheckpointPath) return failure(ENAMETOOLONG, "path longer than 240 bytes", "(path)");
  std::memcpy(dir_, path, n + 1);
  char* slash = std::strrchr(dir_, '/');
  if (slash == nullptr) {
    std::memcpy(dir_, ".", 2);
  } else if (slash == dir_) {
    dir_[1] = '\0';
  } else {
    *slash = '\0';
  }
  if (slash != nullptr && slash[1] == '\0' && slash != dir_)
    return failure(EISDIR, "names a directory, not a file", path);
  struct stat st {};
  if (::stat(dir_, &st) != 0) return failure(errno, "its directory cannot be used", path);
  if (!S_ISDIR(st.st_mode)) return failure(ENOTDIR, "its directory is not a directory", path);
  if (::access(dir_, W_OK) != 0) return failure(errno, "its directory is not writable", path);
  if (::stat(path, &st) == 0 && !S_ISREG(st.st_mode))
    return failure(EISDIR, "exists and is not a regular file", path);
  std::memcpy(path_, path, n + 1);
  std::snprintf(tmp_, sizeof tmp_, "%s.tmp", path);
  FileResult ok;
  ok.ok = true;
  return ok;
}

FileResult FileCheckpointStore::write(const std::uint8_t* data, std::size_t length) {
  if (path_[0] == '\0') return failure(EINVAL, "store not opened", "(none)");
  if (length > kMaxCheckpointBytes) return failure(EFBIG, "record too large", path_);
  const int fd = ::open(tmp_, O_CREAT | O_TRUNC | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) return failure(errno, "cannot create the temporary file", tmp_);
  const auto* p = data;
  std::size_t left = length;
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int err = w < 0 ? errno : EIO;
      ::close(fd);
      ::unlink(tmp_);
      return failure(err, "cannot write the temporary file", tmp_);
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  if (const int err = sync_close(fd); err != 0) {
    ::unlink(tmp_);
    return failure(err, "cannot sync the temporary file", tmp_);
  }
  if (::rename(tmp_, path_) != 0) {
    const int err = errno;
    ::unlink(tmp_);
    return failure(err, "cannot rename the temporary file over it", path_);
  }
  // The rename itself is durable once the directory is synced.
  const int dfd = ::open(dir_, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return failure(errno, "cannot open its directory to sync it", dir_);
  if (const int err = sync_close(dfd); err != 0)
    return failure(err, "cannot sync its directory", dir_);
  FileResult ok;
  ok.ok = true;
  return ok;
}

StoreRead FileCheckpointStore::read(std::uint8_t* buf, std::size_t cap, std::size_t& length,
                                    FileResult& result) {
  length = 0;
  if (path_[0] == '\0') {
    result = failure(EINVAL, "store not opened", "(none)");
    return StoreRead::kError;
  }
  struct stat st {};
  if (::stat(path_, &st) != 0 && errno == ENOENT) {
    result = FileResult{};
    result.ok = true;
    return StoreRead::kAbsent;
  }
  result = read_file(path_, reinterpret_cast<char*>(buf), cap, length);
  return result.ok ? StoreRead::kRecord : StoreRead::kError;
}

FileResult MemoryCheckpointStore::write(const std::uint8_t* data, std::size_t length) {
  if (length > bytes_.size() || (data == nullptr && length > 0))
    return failure(EFBIG, "record too large", "(memory)");
  if (length > 0) std::memcpy(bytes_.data(), data, length);
  length_ = length;
  FileResult ok;
  ok.ok = true;
  return ok;
}

StoreRead MemoryCheckpointStore::read(std::uint8_t* buf, std::size_t cap, std::size_t& length,
                                      FileResult& result) {
  result = FileResult{};
  length = 0;
  if (length_ == 0) {
    result.ok = true;
    return StoreRead::kAbsent;
  }
  if (length_ > cap || buf == nullptr) {
    result = failure(EFBIG, "record larger than the buffer", "(memory)");
    return StoreRead::kError;
  }
  std::memcpy(buf, bytes_.data(), length_);
  length = length_;
  result.ok = true;
  return StoreRead::kRecord;
}

}  // namespace spinhold::bsp
