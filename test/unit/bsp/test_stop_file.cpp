// bsp stop requests and whole-file writing (requirements BSP-05, BSP-06 in docs/sdd/bsp.md).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "bsp/clock.hpp"
#include "bsp/file.hpp"
#include "bsp/stop.hpp"

namespace {

using namespace spinhold;

// BSP-05: after install_stop_handler, SIGTERM (and SIGINT) no longer kill the process: they
// set the flag, and an absolute sleep in progress still ends at its deadline. In a child, so
// that the test process keeps its default signal dispositions.
TEST(Stop, SigtermAndSigintSetTheFlagInsteadOfKilling) {
  for (const int sig : {SIGTERM, SIGINT}) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      if (bsp::stop_requested() || !bsp::install_stop_handler()) _exit(3);
      if (bsp::stop_requested()) _exit(4);
      if (::kill(::getpid(), sig) != 0) _exit(5);
      bsp::MonotonicClock clock;
      if (!clock.sleep_until_ns(bsp::monotonic_ns() + 1'000'000)) _exit(6);
      _exit(bsp::stop_requested() ? 0 : 7);
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status)) << "signal " << sig << " killed the child";
    EXPECT_EQ(WEXITSTATUS(status), 0) << "signal " << sig;
  }
}

// BSP-06: write_file creates or truncates and writes every byte, append_file adds to the end;
// a path that cannot be created (or, to append, opened) is an error naming it and why.
TEST(File, WriteCreatesTruncatesAndReadsBack) {
  const std::string path = ::testing::TempDir() + "spinhold_write_file.txt";
  const std::string big(100000, 'x');
  ASSERT_TRUE(bsp::write_file(path.c_str(), big.data(), big.size()).ok);
  const char text[] = "short\n";
  const bsp::FileResult w = bsp::write_file(path.c_str(), text, sizeof text - 1);
  ASSERT_TRUE(w.ok) << w.message;
  char buf[64];
  std::size_t len = 0;
  ASSERT_TRUE(bsp::read_file(path.c_str(), buf, sizeof buf, len).ok);
  EXPECT_EQ(std::string(buf, len), "short\n");
  ASSERT_TRUE(bsp::append_file(path.c_str(), "more", 4).ok);
  ASSERT_TRUE(bsp::read_file(path.c_str(), buf, sizeof buf, len).ok);
  EXPECT_EQ(std::string(buf, len), "short\nmore");
  const bsp::FileResult missing = bsp::append_file("/nonexistent-dir/y.txt", text, 1);
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(std::strstr(missing.message, "cannot open /nonexistent-dir/y.txt"), nullptr) << missing.message;
  const bsp::FileResult bad = bsp::write_file("/nonexistent-dir/x.txt", text, 1);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.err, 0);
  EXPECT_NE(std::strstr(bad.message, "cannot create /nonexistent-dir/x.txt"), nullptr) << bad.message;
  ::unlink(path.c_str());
}

}  // namespace
