#include "sim/can/candump.hpp"

namespace spinhold::can {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr std::uint8_t kLogBrs = 0x1;  // flags nibble as can-utils writes it (CANFD_BRS)
constexpr std::uint8_t kLogEsi = 0x2;  // CANFD_ESI
constexpr std::uint8_t kLogFdf = 0x4;  // CANFD_FDF: set by the kernel on every FD frame
constexpr std::uint32_t kErrFlag = 0x20000000u;  // CAN_ERR_FLAG in a logged identifier
constexpr std::uint64_t kMaxSeconds = 9'223'372'035u;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Bounded writer: keeps count, refuses to run past cap - 1 (room for the NUL).
struct Out {
  char* buf;
  std::size_t cap;
  std::size_t n{0};
  bool ok{true};
  void put(char c) {
    if (n + 1 >= cap) {
      ok = false;
      return;
    }
    buf[n++] = c;
  }
  void put_unsigned(std::uint64_t v, int min_digits) {
    char tmp[20];
    int k = 0;
    do {
      tmp[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0 && k < 20);
    for (int i = k; i < min_digits; ++i) put('0');
    while (k > 0) put(tmp[--k]);
  }
  void put_hex(std::uint32_t v, int digits) {
    for (int i = digits - 1; i >= 0; --i) put(kHex[(v >> (4 * i)) & 0xFu]);
  }
};

}  // namespace

const char* to_string(CandumpError e) {
  switch (e) {
    case CandumpError::kNone: return "none";
    case CandumpError::kTimestamp: return "malformed timestamp, expected (seconds.microseconds)";
    case CandumpError::kInterface: return "missing or overlong interface name";
    case CandumpError::kIdentifier: return "identifier must be 3 or 8 hex digits";
    case CandumpError::kSeparator: return "expected '#' or '##<flags>' after the identifier";
    case CandumpError::kData: return "data must be pairs of hex digits";
    case CandumpError::kLength: return "data length not valid for the frame format";
    case CandumpError::kUnsupported: return "remote-request and error frames are not supported";
    case CandumpError::kTrailing: return "unexpected text after the data";
  }
  return "?";
}

std::size_t format_candump_line(const CanFrame& frame, std::int64_t time_ns, const char* iface,
                                char* buf, std::size_t cap) {
  if (buf == nullptr || cap == 0 || iface == nullptr || iface[0] == '\0' || time_ns < 0) return 0;
  const bool fd = frame.is_fd();
  if (fd ? !is_valid_fd_len(frame.len) : frame.len > kMaxClassicLen) return 0;
  const std::uint32_t mask = frame.is_extended() ? kEffMask : kSffMask;
  if ((frame.id & ~mask) != 0) return 0;

  Out o{buf, cap};
  const auto t_us = static_cast<std::uint64_t>(time_ns / 1000);
  o.put('(');
  o.put_unsigned(t_us / 1000000u, 10);
  o.put('.');
  o.put_unsigned(t_us % 1000000u, 6);
  o.put(')');
  o.put(' ');
  std::size_t k = 0;
  for (; iface[k] != '\0' && k <= kMaxIfaceLen; ++k) o.put(iface[k]);
  if (k > kMaxIfaceLen) return 0;
  o.put(' ');
  o.put_hex(frame.id, frame.is_extended() ? 8 : 3);
  o.put('#');
  if (fd) {
    std::uint32_t nib = kLogFdf;  // what candump itself writes for an FD frame
    if ((frame.flags & kFlagBrs) != 0) nib |= kLogBrs;
    if ((frame.flags & kFlagEsi) != 0) nib |= kLogEsi;
    o.put('#');
    o.put_hex(nib, 1);
  }
  for (std::size_t i = 0; i < frame.len; ++i) o.put_hex(frame.data[i], 2);
  if (!o.ok) return 0;
  buf[o.n] = '\0';
  return o.n;
}

CandumpParse parse_candump_line(const char* line, std::size_t len, CandumpRecord& out) {
  out = CandumpRecord{};
  std::size_t p = 0;
  auto fail = [&](CandumpError e) { return CandumpParse{e, p}; };
  // Trim the line end.
  while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r' || line[len - 1] == ' ')) {
    --len;
  }
  // (seconds.microseconds)
  if (p >= len || line[p] != '(') return fail(CandumpError::kTimestamp);
  ++p;
  std::uint64_t sec = 0;
  std::size_t digits = 0;
  while (p < len && is_digit(line[p]) && digits < 10) {
    sec = sec * 10 + static_cast<std::uint64_t>(line[p] - '0');
    ++p;
    ++digits;
  }
  // Seconds must fit int64 nanoseconds (up to the year 2262).
  if (digits == 0 || sec > kMaxSeconds || p >= len || line[p] != '.') {
    return fail(CandumpError::kTimestamp);
  }
  ++p;
  std::uint64_t usec = 0;
  digits = 0;
  while (p < len && is_digit(line[p]) && digits < 6) {
    usec = usec * 10 + static_cast<std::uint64_t>(line[p] - '0');
    ++p;
    ++digits;
  }
  if (digits != 6 || p >= len || line[p] != ')') return fail(CandumpError::kTimestamp);
  ++p;
  out.frame.time_ns = static_cast<std::int64_t>(sec * 1000000000u + usec * 1000u);
  // interface
  if (p >= len || line[p] != ' ') return fail(CandumpError::kInterface);
  ++p;
  std::size_t k = 0;
  while (p < len && line[p] != ' ') {
    if (k >= kMaxIfaceLen) return fail(CandumpError::kInterface);
    out.iface[k++] = line[p++];
  }
  out.iface[k] = '\0';
  if (k == 0 || p >= len) return fail(CandumpError::kInterface);
  ++p;
  // identifier
  const std::size_t id_start = p;
  std::uint32_t id = 0;
  while (p < len && hex_value(line[p]) >= 0 && p - id_start < 8) {
    id = (id << 4) | static_cast<std::uint32_t>(hex_value(line[p]));
    ++p;
  }
  const std::size_t id_digits = p - id_start;
  if (id_digits != 3 && id_digits != 8) {
    p = id_start;
    return fail(CandumpError::kIdentifier);
  }
  if (id_digits == 8) {
    if ((id & kErrFlag) != 0) return fail(CandumpError::kUnsupported);
    if ((id & ~kEffMask) != 0) return fail(CandumpError::kIdentifier);
    out.frame.flags |= kFlagExtended;
  }
  out.frame.id = id;
  // separator
  if (p >= len || line[p] != '#') return fail(CandumpError::kSeparator);
  ++p;
  bool fd = false;
  if (p < len && line[p] == '#') {
    ++p;
    const int nib = p < len ? hex_value(line[p]) : -1;
    if (nib < 0) return fail(CandumpError::kSeparator);
    fd = true;
    out.frame.flags |= kFlagFd;
    if ((nib & kLogBrs) != 0) out.frame.flags |= kFlagBrs;
    if ((nib & kLogEsi) != 0) out.frame.flags |= kFlagEsi;
    ++p;
  } else if (p < len && (line[p] == 'R' || line[p] == 'r')) {
    return fail(CandumpError::kUnsupported);
  }
  // data
  std::size_t n = 0;
  while (p < len && line[p] != ' ') {
    const int hi = hex_value(line[p]);
    const int lo = p + 1 < len ? hex_value(line[p + 1]) : -1;
    if (hi < 0 || lo < 0 || n >= kMaxFdLen) return fail(CandumpError::kData);
    out.frame.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    p += 2;
  }
  if (p + 2 == len && (line[p + 1] == 'R' || line[p + 1] == 'T')) {  // candump -x
    out.direction = line[p + 1] == 'R' ? CandumpDirection::kReceived : CandumpDirection::kTransmitted;
    p = len;
  }
  if (p < len) return fail(CandumpError::kTrailing);
  out.frame.len = static_cast<std::uint8_t>(n);
  if (fd ? !is_valid_fd_len(out.frame.len) : out.frame.len > kMaxClassicLen) {
    return fail(CandumpError::kLength);
  }
  return {};
}

}  // namespace spinhold::can
