// HIL: the project's candump lines (sim/can/candump.hpp) against can-utils itself on vcan0:
// canplayer must play a log the project wrote, and the project must parse what candump -L
// writes. Requirements: docs/sdd/can.md CAN-23, CAN-24.
#include <gtest/gtest.h>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "bsp/socketcan.hpp"
#include "sim/can/candump.hpp"
#include "fsw/can/dictionary.hpp"
#include "test/hil/can_echo_rtt/echo.hpp"

namespace {

using namespace spinhold;
using namespace spinhold::bsp;
using can::CanFrame;

#define REQUIRE_CAN_AND(tool)                                                               \
  do {                                                                                      \
    const std::string why = hil::can_unavailable_reason(hil::can_iface());                  \
    if (!why.empty()) {                                                                     \
      if (hil::can_required()) FAIL() << "SPINHOLD_HIL_REQUIRE_CAN=1 but " << why;          \
      GTEST_SKIP() << why;                                                                  \
    }                                                                                       \
    if (std::system("command -v " tool " >/dev/null 2>&1") != 0) {                          \
      if (hil::can_required()) FAIL() << tool " (can-utils) is not installed";              \
      GTEST_SKIP() << tool " (can-utils) is not installed";                                 \
    }                                                                                       \
  } while (false)

constexpr std::uint32_t kId = 0x6B0;

std::vector<CanFrame> sample_frames() {
  std::vector<CanFrame> v;
  can::E2eP01ProtectState ps;
  can::TorqueCommand t;
  t.cycle = 4711;
  t.torque_Nm = Vec3(-999.999, 0.001, 123.456);
  CanFrame f;
  EXPECT_TRUE(can::encode_protected(t, ps, f).ok());
  f.id = kId;  // same payload, on a test identifier
  v.push_back(f);
  for (const std::uint8_t len : {std::uint8_t{0}, std::uint8_t{3}, std::uint8_t{8}}) {
    CanFrame c;
    c.id = kId;
    c.len = len;
    for (std::size_t i = 0; i < len; ++i) c.data[i] = static_cast<std::uint8_t>(0xF0 + i);
    v.push_back(c);
  }
  for (const std::uint8_t len : {std::uint8_t{12}, std::uint8_t{64}}) {
    CanFrame d;
    d.id = kId;
    d.len = len;
    d.flags = can::kFlagFd | can::kFlagBrs;
    for (std::size_t i = 0; i < len; ++i) d.data[i] = static_cast<std::uint8_t>(i * 5);
    v.push_back(d);
  }
  return v;
}

TEST(CandumpTools, CanplayerPlaysTheProjectsLog) {  // CAN-23
  REQUIRE_CAN_AND("canplayer");
  const std::string iface = hil::can_iface();
  const auto frames = sample_frames();
  const std::string path = std::string(SPINHOLD_HIL_OUT_DIR) + "/canplayer_input.log";
  {
    std::ofstream log(path);
    std::int64_t t = 1'700'000'000'000'000'000;
    for (const CanFrame& f : frames) {
      char line[can::kMaxCandumpLine + 1];
      ASSERT_GT(can::format_candump_line(f, t, iface.c_str(), line, sizeof line), 0u);
      log << line << "\n";
      t += 1'000'000;
    }
  }
  SocketCanPort rx;
  SocketCanConfig c;
  c.iface = iface.c_str();
  const std::uint32_t ids[] = {kId};
  c.ids = ids;
  c.id_count = 1;
  ASSERT_TRUE(rx.open(c).ok());
  const std::string cmd = "timeout 20 canplayer -t -I " + path;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::vector<CanFrame> got;
  while (rx.wait_readable(500'000'000) == WaitStatus::kReadable) {
    CanFrame f;
    while (rx.receive(f) == RxStatus::kFrame) got.push_back(f);
  }
  ASSERT_EQ(got.size(), frames.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(can::same_content(got[i], frames[i])) << i;
}

TEST(CandumpTools, ProjectParsesWhatCandumpWrites) {  // CAN-24
  REQUIRE_CAN_AND("candump");
  const std::string iface = hil::can_iface();
  int pipefd[2];
  ASSERT_EQ(pipe(pipefd), 0);
  const std::string filter = iface + ",6B0:7FF";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(pipefd[1], STDOUT_FILENO);
    close(pipefd[0]);
    close(pipefd[1]);
    execlp("timeout", "timeout", "30", "candump", "-L", filter.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(pipefd[1]);
  SocketCanPort tx;
  SocketCanConfig c;
  c.iface = iface.c_str();
  ASSERT_TRUE(tx.open(c).ok());
  std::string buf;
  auto read_some = [&](int timeout_ms) {
    pollfd p{pipefd[0], POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return false;
    char tmp[4096];
    const ssize_t n = read(pipefd[0], tmp, sizeof tmp);
    if (n <= 0) return false;
    buf.append(tmp, static_cast<std::size_t>(n));
    return true;
  };
  // candump needs a moment to open its socket: send a marker until it shows up.
  CanFrame marker;
  marker.id = kId;
  marker.len = 1;
  marker.data[0] = 0xEE;
  bool ready = false;
  for (int i = 0; i < 200 && !ready; ++i) {
    ASSERT_EQ(tx.send(marker), TxStatus::kOk);
    ready = read_some(100);
  }
  ASSERT_TRUE(ready) << "candump printed nothing";
  buf.clear();
  while (read_some(200)) buf.clear();  // markers still in flight
  const auto frames = sample_frames();
  for (const CanFrame& f : frames) ASSERT_EQ(tx.send(f), TxStatus::kOk);
  std::vector<std::string> lines;
  for (int i = 0; i < 100 && lines.size() < frames.size(); ++i) {
    read_some(100);
    std::size_t nl;
    while ((nl = buf.find('\n')) != std::string::npos) {
      lines.push_back(buf.substr(0, nl));
      buf.erase(0, nl + 1);
    }
  }
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  close(pipefd[0]);
  ASSERT_EQ(lines.size(), frames.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    can::CandumpRecord r;
    const can::CandumpParse p = can::parse_candump_line(lines[i].data(), lines[i].size(), r);
    ASSERT_TRUE(p.ok()) << lines[i] << ": " << can::to_string(p.error) << " at " << p.column;
    EXPECT_TRUE(can::same_content(r.frame, frames[i])) << lines[i];
    EXPECT_EQ(std::string(r.iface), iface);
    // And the project writes the same line back (apart from the timestamp).
    char again[can::kMaxCandumpLine + 1];
    ASSERT_GT(can::format_candump_line(r.frame, r.frame.time_ns, r.iface, again, sizeof again), 0u);
    EXPECT_EQ(std::string(again), lines[i]);
  }
}

}  // namespace
