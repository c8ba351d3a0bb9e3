#pragma once
// The candump log format of can-utils (`candump -l`, read by `canplayer`):
//   (0000000012.300000) vcan0 123#11223344            classic CAN, 11-bit id (3 hex digits)
//   (0000000012.300000) vcan0 12345678#11             classic CAN, 29-bit id (8 hex digits)
//   (0000000012.300000) vcan0 123##311223344          CAN FD: '##', one flags nibble, data
// Seconds and microseconds as can-utils' parser expects them (microseconds always 6 digits,
// because canplayer reads them as an integer). Ground code (SIM-12).
#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace spinhold::simulator {

struct LogFrame {
  std::int64_t time_us{0};    ///< timestamp, microseconds
  std::string iface{"vcan0"};
  std::uint32_t id{0};        ///< identifier without flags
  bool extended{false};       ///< 29-bit identifier
  bool fd{false};             ///< CAN FD frame
  std::uint8_t fd_flags{0};   ///< CANFD_BRS = 1, CANFD_ESI = 2 (FD only)
  std::uint8_t len{0};        ///< payload bytes
  std::array<std::uint8_t, 64> data{};
};

/// One log line without the newline.
std::string format_candump(const LogFrame& f);

/// Parses one log line. Throws std::invalid_argument naming what is wrong.
LogFrame parse_candump(const std::string& line);

/// Reads a whole log; blank lines are skipped. Errors name the file and line.
std::vector<LogFrame> read_candump(const std::string& path);

class CandumpWriter {
 public:
  explicit CandumpWriter(std::ostream& out) : out_(out) {}
  void write(const LogFrame& f);

 private:
  std::ostream& out_;
};

}  // namespace spinhold::simulator
