#pragma once
// Runs the real `spinhold` binary and captures its exit status, stdout and stderr.
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

#include <gtest/gtest.h>

namespace spinhold::test {

struct RunResult {
  int status{-1};  // exit status, or -1 if it did not exit normally (crash, signal)
  std::string out;
  std::string err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `args` is appended to the binary's path as shell words (the tests quote what needs it);
// `cwd`, if given, is the working directory it runs in.
inline RunResult run_spinhold(const std::string& args, const std::string& cwd = "") {
  const std::string dir = ::testing::TempDir();
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  const std::string out = dir + "/spinhold_" + name + ".out";
  const std::string err = dir + "/spinhold_" + name + ".err";
  const std::string cmd = (cwd.empty() ? std::string() : "cd '" + cwd + "' && ") +
                          std::string(SPINHOLD_BIN) + " " + args + " >" + out + " 2>" + err;
  const int w = std::system(cmd.c_str());
  RunResult r;
  r.status = (w != -1 && WIFEXITED(w)) ? WEXITSTATUS(w) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace spinhold::test
