#pragma once
// Command-line options of the flight binary through the C library's getopt_long (the OS's
// parser; bsp is the flight code's only door to it): `--name value` and `--name=value`;
// `-h` stands for the option named "help".
#include <cstddef>

namespace spinhold::bsp {

struct LongOption {
  const char* name;  ///< without the leading "--"
  bool has_value;
  int id;            ///< returned by OptionParser::next, > 0
};

inline constexpr int kOptionsEnd = -1;    ///< no more options
inline constexpr int kOptionBad = 0;      ///< unknown option, or its value missing
inline constexpr std::size_t kMaxLongOptions = 16;

class OptionParser {
 public:
  /// At most kMaxLongOptions options (more are ignored). Parsing stops at the first operand.
  OptionParser(int argc, char** argv, const LongOption* options, std::size_t count);
  /// The next option's id, kOptionsEnd or kOptionBad. value: the option's value (or nullptr);
  /// arg: the command-line word it came from (for messages).
  int next(const char*& value, const char*& arg);
  /// Index of the first word that is not an option (== argc if none).
  [[nodiscard]] int first_operand() const;

 private:
  int argc_;
  char** argv_;
  const LongOption* options_;
  std::size_t count_;
};

}  // namespace spinhold::bsp
