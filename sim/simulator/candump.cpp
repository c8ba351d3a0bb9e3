#include "sim/simulator/candump.hpp"

#include <cstdio>
#include <fstream>
#include <ostream>
#include <stdexcept>

namespace spinhold::simulator {
namespace {

bool valid_fd_len(unsigned len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 ||
         len == 48 || len == 64;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

[[noreturn]] void bad(const std::string& line, const std::string& why) {
  throw std::invalid_argument("candump line '" + line + "': " + why);
}

}  // namespace

std::string format_candump(const LogFrame& f) {
  if (f.time_us < 0) throw std::invalid_argument("candump: negative timestamp");
  if (f.fd ? !valid_fd_len(f.len) : f.len > 8)
    throw std::invalid_argument("candump: invalid payload length " + std::to_string(f.len));
  char head[64];
  std::snprintf(head, sizeof head, "(%010lld.%06lld) ",
                static_cast<long long>(f.time_us / 1000000),
                static_cast<long long>(f.time_us % 1000000));
  std::string s = head;
  s += f.iface;
  char id[16];
  if (f.extended)
    std::snprintf(id, sizeof id, " %08X#", static_cast<unsigned>(f.id & 0x1FFFFFFFu));
  else
    std::snprintf(id, sizeof id, " %03X#", static_cast<unsigned>(f.id & 0x7FFu));
  s += id;
  if (f.fd) {
    s += '#';
    s += "0123456789ABCDEF"[f.fd_flags & 0xF];
  }
  static const char* digits = "0123456789ABCDEF";
  for (unsigned i = 0; i < f.len; ++i) {
    s += digits[f.data[i] >> 4];
    s += digits[f.data[i] & 0xF];
  }
  return s;
}

LogFrame parse_candump(const std::string& line) {
  LogFrame f;
  unsigned long long sec = 0, usec = 0;
  char iface[64] = {0};
  char frame[512] = {0};
  int n_sec_end = 0;
  if (line.size() > 400 ||
      std::sscanf(line.c_str(), "(%llu.%n%llu) %63s %511s", &sec, &n_sec_end, &usec, iface,
                  frame) != 4)
    bad(line, "expected '(sec.usec) IFACE ID#DATA'");
  const std::size_t close = line.find(')');
  if (close == std::string::npos || close - static_cast<std::size_t>(n_sec_end) != 6)
    bad(line, "microseconds must have exactly 6 digits");
  if (usec > 999999) bad(line, "microseconds out of range");
  f.time_us = static_cast<std::int64_t>(sec * 1000000ull + usec);
  f.iface = iface;
  const std::string fr = frame;
  const std::size_t hash = fr.find('#');
  if (hash != 3 && hash != 8) bad(line, "identifier must have 3 (11-bit) or 8 (29-bit) hex digits");
  f.extended = hash == 8;
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = hex_value(fr[i]);
    if (v < 0) bad(line, "identifier is not hexadecimal");
    id = id << 4 | static_cast<std::uint32_t>(v);
  }
  if (!f.extended && id > 0x7FF) bad(line, "11-bit identifier above 0x7FF");
  if (f.extended && id > 0x1FFFFFFF) bad(line, "29-bit identifier above 0x1FFFFFFF");
  f.id = id;
  std::size_t p = hash + 1;
  if (p < fr.size() && fr[p] == '#') {
    f.fd = true;
    if (p + 1 >= fr.size() || hex_value(fr[p + 1]) < 0) bad(line, "CAN FD flags nibble missing");
    f.fd_flags = static_cast<std::uint8_t>(hex_value(fr[p + 1]));
    p += 2;
  } else if (p < fr.size() && (fr[p] == 'R' || fr[p] == 'r')) {
    bad(line, "remote frames are not part of the dictionary");
  }
  unsigned len = 0;
  while (p < fr.size()) {
    if (fr[p] == '.') { ++p; continue; }
    if (p + 1 >= fr.size()) bad(line, "odd number of data hex digits");
    const int hi = hex_value(fr[p]), lo = hex_value(fr[p + 1]);
    if (hi < 0 || lo < 0) bad(line, "data is not hexadecimal");
    if (len >= (f.fd ? 64u : 8u)) bad(line, "too many data bytes");
    f.data[len++] = static_cast<std::uint8_t>(hi << 4 | lo);
    p += 2;
  }
  if (f.fd && !valid_fd_len(len)) bad(line, "CAN FD payload length " + std::to_string(len));
  f.len = static_cast<std::uint8_t>(len);
  return f;
}

std::vector<LogFrame> read_candump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open candump log '" + path + "'");
  std::vector<LogFrame> frames;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    try {
      frames.push_back(parse_candump(line));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(path + ":" + std::to_string(n) + ": " + e.what());
    }
  }
  return frames;
}

void CandumpWriter::write(const LogFrame& f) { out_ << format_candump(f) << '\n'; }

}  // namespace spinhold::simulator
