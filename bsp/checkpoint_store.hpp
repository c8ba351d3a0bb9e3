#pragma once
// Where the flight task's checkpoint lives between runs (docs/sdd/checkpoint.md, CKP-2x): one
// record of bytes, replaced as a unit. The task only makes and takes the bytes
// (task::save_checkpoint, task::offer_checkpoint); this is the door to the medium: a file
// (spinhold-fsw --checkpoint) or memory (host tests, the simulator's in-process restart).
#include <array>
#include <cstddef>
#include <cstdint>

#include "bsp/file.hpp"

namespace spinhold::bsp {

enum class StoreRead : std::uint8_t {
  kRecord = 0,  ///< buf[0..length) holds the stored bytes (not yet checked: the task does)
  kAbsent,      ///< nothing stored yet
  kError,       ///< the medium failed (message says what, where, why)
};

class CheckpointStore {
 public:
  virtual ~CheckpointStore() = default;
  /// Replaces the stored record by data[0..length): a reader sees the old record or the new
  /// one, whole, never a mix (CKP-20). length <= kMaxCheckpointBytes.
  virtual FileResult write(const std::uint8_t* data, std::size_t length) = 0;
  /// The stored record into buf (at most cap bytes; a longer one is an error).
  virtual StoreRead read(std::uint8_t* buf, std::size_t cap, std::size_t& length,
                         FileResult& result) = 0;
};

inline constexpr std::size_t kMaxCheckpointBytes = 4096;
inline constexpr std::size_t kMaxCheckpointPath = 240;

/// A file, replaced atomically: the record goes to PATH.tmp, is fsync'ed, renamed over PATH,
/// and the directory is fsync'ed (CKP-20). Reading takes PATH as it is; a torn or partial
/// file (a medium that lost the rename's guarantee, a copy cut short) is the task's to
/// reject by its length and CRC.
class FileCheckpointStore final : public CheckpointStore {
 public:
  /// Checks the path (CKP-21): at most kMaxCheckpointPath bytes, its directory exists and is
  /// a directory, and PATH is a regular file if it exists. On failure result.message says
  /// what, where and why, and the store must not be used.
  FileResult open(const char* path);
  FileResult write(const std::uint8_t* data, std::size_t length) override;
  StoreRead read(std::uint8_t* buf, std::size_t cap, std::size_t& length,
                 FileResult& result) override;

 private:
  char path_[kMaxCheckpointPath + 1]{};
  char tmp_[kMaxCheckpointPath + 8]{};
  char dir_[kMaxCheckpointPath + 1]{};
};

/// In memory: survives a task re-initialisation within the process (host tests, simulator).
class MemoryCheckpointStore final : public CheckpointStore {
 public:
  FileResult write(const std::uint8_t* data, std::size_t length) override;
  StoreRead read(std::uint8_t* buf, std::size_t cap, std::size_t& length,
                 FileResult& result) override;
  /// The stored bytes, to damage them in a test (nullptr-safe: length 0 when absent).
  std::uint8_t* data() { return bytes_.data(); }
  std::size_t length() const { return length_; }
  void clear() { length_ = 0; }

 private:
  std::array<std::uint8_t, kMaxCheckpointBytes> bytes_{};
  std::size_t length_{0};
};

}  // namespace spinhold::bsp
