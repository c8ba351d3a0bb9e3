#pragma once
// candump log lines (can-utils `candump -l` / canplayer format), without heap or OS:
//   (1700000000.123456) vcan0 110#00112233          classic CAN
//   (1700000000.123456) vcan0 110##5001122...       CAN FD: '##', one flags nibble, data
// The flags nibble is CANFD_BRS 0x1 | CANFD_ESI 0x2 | CANFD_FDF 0x4, as candump writes it
// (FDF always set on FD frames); the parser ignores FDF and unknown bits.
// Identifiers: 3 hex digits (11-bit) or 8 (29-bit). Timestamps: seconds.microseconds.
// Requirements: docs/sdd/can.md (CAN-2x).
#include <cstddef>
#include <cstdint>

#include "bsp/can_frame.hpp"

namespace spinhold::can {

inline constexpr std::size_t kMaxIfaceLen = 15;  // IFNAMSIZ - 1
/// Longest line written: "(" 10+1+6 digits ") " iface " " 8 "##" 1 128 hex, no newline.
inline constexpr std::size_t kMaxCandumpLine = 1 + 20 + 1 + 6 + 2 + kMaxIfaceLen + 1 + 8 + 3 + 128;

/// Writes one line (no newline, NUL-terminated) for frame at time_ns (>= 0, truncated to
/// microseconds). Returns the length written, or 0 if buf is too small, iface is empty or too
/// long, or the frame is malformed (length not valid for its format, id beyond its mask).
std::size_t format_candump_line(const CanFrame& frame, std::int64_t time_ns, const char* iface,
                                char* buf, std::size_t cap);

enum class CandumpError : std::uint8_t {
  kNone = 0,
  kTimestamp,    ///< missing or malformed "(sec.usec)"
  kInterface,    ///< missing, empty or longer than 15 characters
  kIdentifier,   ///< not 3 or 8 hex digits, or 29-bit value too large
  kSeparator,    ///< neither '#' nor '##<flags>'
  kData,         ///< odd number of hex digits, non-hex character, or too long
  kLength,       ///< data length not valid for the frame format
  kUnsupported,  ///< remote-request or error frames: not carried by this project
  kTrailing,     ///< unexpected characters after the data (other than " R" / " T")
};

[[nodiscard]] const char* to_string(CandumpError e);

/// The optional token after the data that `candump -x` writes in log format (" R" / " T").
enum class CandumpDirection : std::uint8_t {
  kUnknown = 0,  ///< no token (candump without -x, this project's writer)
  kReceived,     ///< "R"
  kTransmitted,  ///< "T": sent by the logging host itself
};

struct CandumpRecord {
  CanFrame frame{};           ///< frame.time_ns holds the log time
  char iface[kMaxIfaceLen + 1]{};
  CandumpDirection direction{CandumpDirection::kUnknown};
};

struct CandumpParse {
  CandumpError error{CandumpError::kNone};
  std::size_t column{0};  ///< 0-based position of the offending character
  [[nodiscard]] bool ok() const { return error == CandumpError::kNone; }
};

/// Parses one line: the writer's format, optionally followed by one space and candump -x's
/// direction token R or T; trailing '\r' / '\n' / spaces allowed, no other trailing text.
/// On error, out is unspecified and the result says what and where.
CandumpParse parse_candump_line(const char* line, std::size_t len, CandumpRecord& out);

}  // namespace spinhold::can
