#include "test/hil/can_echo_rtt/echo.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

namespace spinhold::hil {
namespace {

constexpr canid_t kRequestId = 0x7A0;
constexpr canid_t kReplyId = 0x7A1;
constexpr canid_t kStopId = 0x7A2;
// Kernels since 6.0 mark received FD frames with CANFD_FDF; older ones leave it clear.
#ifdef CANFD_FDF
constexpr unsigned kFdfFlag = CANFD_FDF;
#else
constexpr unsigned kFdfFlag = 0x04;
#endif
// Valid CAN FD payload lengths above the classic 8 bytes.
constexpr std::array<std::uint8_t, 7> kFdLengths{12, 16, 20, 24, 32, 48, 64};

std::string errno_text(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

// A CAN_RAW socket bound to one interface, receiving only the given ids.
class RawSocket {
 public:
  RawSocket() = default;
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;
  ~RawSocket() {
    if (fd_ >= 0) close(fd_);
  }

  std::string open(const std::string& iface, bool fd_frames, const std::vector<canid_t>& ids) {
    fd_ = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd_ < 0) return errno_text("socket(PF_CAN, SOCK_RAW, CAN_RAW)");
    std::vector<can_filter> filters;
    for (const canid_t id : ids) filters.push_back(can_filter{id, CAN_SFF_MASK | CAN_EFF_FLAG});
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
      return errno_text("setsockopt(CAN_RAW_FILTER)");
    }
    const int on = fd_frames ? 1 : 0;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
      return errno_text("setsockopt(CAN_RAW_FD_FRAMES)");
    }
    const unsigned index = if_nametoindex(iface.c_str());
    if (index == 0) return errno_text(("if_nametoindex(" + iface + ")").c_str());
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(index);
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      return errno_text(("bind(" + iface + ")").c_str());
    }
    return {};
  }

  // Sends a classic frame (len <= 8, fd false) or an FD frame; false on error.
  bool send(const canfd_frame& frame, bool fd) const {
    const std::size_t size = fd ? CANFD_MTU : CAN_MTU;
    return write(fd_, &frame, size) == static_cast<ssize_t>(size);
  }

  // 1: a frame arrived (is_fd tells its kind); 0: nothing within timeout_ms; -1: error.
  int receive(canfd_frame& frame, bool& is_fd, int timeout_ms) const {
    pollfd p{fd_, POLLIN, 0};
    const int ready = poll(&p, 1, timeout_ms);
    if (ready <= 0) return ready;
    const ssize_t n = read(fd_, &frame, sizeof frame);
    if (n == static_cast<ssize_t>(CANFD_MTU)) {
      is_fd = true;
      return 1;
    }
    if (n == static_cast<ssize_t>(CAN_MTU)) {
      is_fd = false;
      return 1;
    }
    return -1;
  }

 private:
  int fd_ = -1;
};

// Request number `seq`: sequence number in the first 4 bytes, a seq-dependent pattern after.
canfd_frame make_request(std::uint32_t seq, bool fd) {
  canfd_frame f{};
  f.can_id = kRequestId;
  f.len = fd ? kFdLengths[seq % kFdLengths.size()] : static_cast<std::uint8_t>(4 + seq % 5);
  f.flags = fd ? static_cast<std::uint8_t>(CANFD_BRS) : 0;
  std::memcpy(f.data, &seq, sizeof seq);
  for (std::size_t i = sizeof seq; i < f.len; ++i) {
    f.data[i] = static_cast<std::uint8_t>(seq * 31U + i * 7U);
  }
  return f;
}

double microseconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::micro>(d).count();
}

}  // namespace

std::string can_iface() {
  const char* env = std::getenv("SPINHOLD_CAN_IFACE");
  return env != nullptr && *env != '\0' ? env : "vcan0";
}

bool can_required() {
  const char* env = std::getenv("SPINHOLD_HIL_REQUIRE_CAN");
  return env != nullptr && std::string(env) == "1";
}

std::string can_unavailable_reason(const std::string& iface) {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    return errno_text("this kernel cannot open CAN_RAW sockets, socket(PF_CAN)") +
           "; run the hil tests through test/hil/vm/run-in-vm.sh (docs/hil.md)";
  }
  close(s);
  if (if_nametoindex(iface.c_str()) == 0) {
    return "no CAN interface " + iface + " (create it: ip link add dev " + iface +
           " type vcan; ip link set " + iface + " mtu 72 up)";
  }
  std::ifstream state("/sys/class/net/" + iface + "/flags");
  unsigned long flags = 0;
  if (state >> std::hex >> flags && (flags & IFF_UP) == 0) return "CAN interface " + iface + " is down";
  return {};
}

LatencyStats summarize(std::vector<double> samples_us) {
  LatencyStats s;
  s.count = samples_us.size();
  if (samples_us.empty()) return s;
  std::sort(samples_us.begin(), samples_us.end());
  const auto rank = [&](double q) {
    const auto r = static_cast<std::size_t>(std::ceil(q * static_cast<double>(s.count)));
    return samples_us[std::clamp<std::size_t>(r, 1, s.count) - 1];
  };
  s.p50_us = rank(0.50);
  s.p99_us = rank(0.99);
  s.max_us = samples_us.back();
  return s;
}

EchoRun run_echo(const std::string& iface, const EchoOptions& options) {
  EchoRun run;
  RawSocket requester;
  RawSocket echoer;
  if (run.error = requester.open(iface, options.fd, {kReplyId}); !run.error.empty()) return run;
  if (run.error = echoer.open(iface, options.fd, {kRequestId, kStopId}); !run.error.empty()) {
    return run;
  }

  // The echo side: returns every request with the reply id until the stop frame. The
  // sockets are open before a child is forked, so no request can be missed.
  const auto echo_loop = [&echoer] {
    for (;;) {
      canfd_frame f{};
      bool is_fd = false;
      const int got = echoer.receive(f, is_fd, 100);
      if (got < 0) return 1;
      if (got == 0) continue;
      if (f.can_id == kStopId) return 0;
      f.can_id = kReplyId;
      if (!echoer.send(f, is_fd)) return 1;
    }
  };
  std::thread echo;
  pid_t child = -1;
  if (options.echo_in_child_process) {
    child = fork();
    if (child < 0) {
      run.error = errno_text("fork");
      return run;
    }
    if (child == 0) _exit(echo_loop());
  } else {
    echo = std::thread(echo_loop);
  }

  const std::size_t window = std::max<std::size_t>(options.window, 1);
  std::vector<std::chrono::steady_clock::time_point> sent_at(options.frames);
  std::uint32_t next_expected = 0;
  while (run.received + run.lost < options.frames && run.lost == 0 && run.error.empty()) {
    while (run.sent < options.frames && run.sent - run.received < window) {
      const auto seq = static_cast<std::uint32_t>(run.sent);
      sent_at[seq] = std::chrono::steady_clock::now();
      if (!requester.send(make_request(seq, options.fd), options.fd)) {
        run.error = errno_text("write(request)");
        break;
      }
      ++run.sent;
    }
    canfd_frame reply{};
    bool is_fd = false;
    const int got = requester.receive(reply, is_fd, options.timeout_ms);
    const auto now = std::chrono::steady_clock::now();
    if (got < 0) {
      run.error = errno_text("read(reply)");
    } else if (got == 0) {
      run.lost = run.sent - run.received;
    } else {
      std::uint32_t seq = 0;
      std::memcpy(&seq, reply.data, sizeof seq);
      if (seq != next_expected) ++run.out_of_order;
      canfd_frame expected = make_request(next_expected, options.fd);
      expected.can_id = kReplyId;
      const bool intact = is_fd == options.fd && reply.can_id == expected.can_id &&
                          reply.len == expected.len &&
                          (reply.flags & ~kFdfFlag) == (expected.flags & ~kFdfFlag) &&
                          std::memcmp(reply.data, expected.data, expected.len) == 0;
      if (intact) {
        run.rtt_us.push_back(microseconds(now - sent_at[next_expected]));
      } else {
        ++run.corrupted;
      }
      ++run.received;
      ++next_expected;
    }
  }

  canfd_frame stop{};
  stop.can_id = kStopId;
  if (!requester.send(stop, false)) run.error += (run.error.empty() ? "" : "; ") + errno_text("write(stop)");
  if (echo.joinable()) echo.join();
  if (child > 0) {
    int status = 0;
    if (waitpid(child, &status, 0) != child || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
      run.error += (run.error.empty() ? "" : "; ") + std::string("the echo process failed");
  }
  return run;
}

bool write_stats_json(const std::string& path, const std::string& what, const std::string& iface,
                      const LatencyStats& stats) {
  utsname u{};
  const std::string kernel = uname(&u) == 0 ? u.release : "unknown";
  const char* in_vm = std::getenv("SPINHOLD_HIL_VM");
  std::ofstream out(path);
  out << "{\n  \"what\": \"" << what << "\",\n  \"iface\": \"" << iface
      << "\",\n  \"kernel\": \"" << kernel << "\",\n  \"in_vm\": "
      << (in_vm != nullptr && std::string(in_vm) == "1" ? "true" : "false")
      << ",\n  \"cpus\": " << std::thread::hardware_concurrency()
      << ",\n  \"frames\": " << stats.count << ",\n  \"p50_us\": " << stats.p50_us
      << ",\n  \"p99_us\": " << stats.p99_us << ",\n  \"max_us\": " << stats.max_us << "\n}\n";
  return static_cast<bool>(out);
}

}  // namespace spinhold::hil
