#include "bsp/options.hpp"

#include <getopt.h>

#include <cstring>

namespace spinhold::bsp {
namespace {
option g_table[kMaxLongOptions + 1];
}  // namespace

OptionParser::OptionParser(int argc, char** argv, const LongOption* options, std::size_t count)
    : argc_(argc), argv_(argv), options_(options), count_(count < kMaxLongOptions ? count : kMaxLongOptions) {
  for (std::size_t i = 0; i < count_; ++i) {
    g_table[i] = {options_[i].name, options_[i].has_value ? required_argument : no_argument, nullptr,
                  options_[i].id};
  }
  g_table[count_] = {nullptr, 0, nullptr, 0};
  optind = 1;
  opterr = 0;  // the caller's messages, not getopt's
}

int OptionParser::next(const char*& value, const char*& arg) {
  const int previous = optind;
  // "+": stop at the first operand; -h is --help.
  const int c = getopt_long(argc_, argv_, "+h", g_table, nullptr);
  value = optarg;
  arg = previous < argc_ ? argv_[previous] : "";
  if (c == -1) return kOptionsEnd;
  if (c == 'h') {
    for (std::size_t i = 0; i < count_; ++i) {
      if (std::strcmp(options_[i].name, "help") == 0) {
        return options_[i].id;
      }
    }
    return kOptionBad;
  }
  return c > 0 && c != '?' && c != ':' ? c : kOptionBad;
}

int OptionParser::first_operand() const { return optind; }

}  // namespace spinhold::bsp
