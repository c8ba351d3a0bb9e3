#pragma once
// A CAN or CAN FD frame as the board support hands it over: no OS types (the ports convert
// to and from struct can_frame / canfd_frame). Owned by bsp/, the layer that moves frames;
// the flight code's codec (fsw/can) and the ground tools build on it. Pure: it obeys the
// flight-code rules (test/unit/fsw/rules checks it with fsw/).
#include <array>
#include <cstddef>
#include <cstdint>

namespace spinhold::can {

inline constexpr std::uint8_t kMaxFdLen = 64;       // CAN FD payload limit, bytes
inline constexpr std::uint8_t kMaxClassicLen = 8;   // classic CAN payload limit, bytes
inline constexpr std::uint32_t kSffMask = 0x7FFu;   // 11-bit identifier
inline constexpr std::uint32_t kEffMask = 0x1FFFFFFFu;  // 29-bit identifier

/// Frame flags, bit values (independent of linux/can.h, mapped by the bsp).
enum FrameFlag : std::uint8_t {
  kFlagFd = 0x01,        ///< CAN FD frame (FDF)
  kFlagBrs = 0x02,       ///< FD bit-rate switch
  kFlagEsi = 0x04,       ///< FD error-state indicator
  kFlagExtended = 0x08,  ///< 29-bit identifier
};

struct CanFrame {
  std::uint32_t id{0};     ///< identifier without flag bits
  std::uint8_t len{0};     ///< payload bytes (0..8 classic; 0..8,12,16,20,24,32,48,64 FD)
  std::uint8_t flags{0};   ///< FrameFlag bits
  std::array<std::uint8_t, kMaxFdLen> data{};
  /// Receive time on the monotonic clock (ns) as stamped by the bsp, or the log time for
  /// frames read from a candump log. 0 for frames built to be sent.
  std::int64_t time_ns{0};

  [[nodiscard]] bool is_fd() const { return (flags & kFlagFd) != 0; }
  [[nodiscard]] bool is_extended() const { return (flags & kFlagExtended) != 0; }
};

/// True if len is a length a CAN FD frame can carry (DLC 0..15 mapping).
[[nodiscard]] constexpr bool is_valid_fd_len(std::uint8_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 ||
         len == 48 || len == 64;
}

/// Frames equal in identifier, flags, length and payload (time ignored).
[[nodiscard]] constexpr bool same_content(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.len != b.len || a.flags != b.flags || a.len > kMaxFdLen) return false;
  for (std::size_t i = 0; i < a.len; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

}  // namespace spinhold::can
