// HIL-12 probe: does this process's kernel interface (a real kernel, or qemu-user translating
// for a target binary) serve a CAN_RAW socket with every option bsp/socketcan.cpp sets?
//
// Makes the same calls as SocketCanPort::open/send/receive, in the same order, on two sockets
// of one interface, and prints one line per call: "probe: <call>: ok" or
// "probe: <call>: FAILED (<errno name>: <text>)". Then sends a classic and a CAN FD frame from
// the first socket and checks that the second receives them through its filter with the
// arrival stamp the board support reads (SCM_TIMESTAMPNS).
//
// Usage: probe_can_raw [IFACE]   (default vcan0)
// Exit: 0 every call and the round trip worked; 1 some failed (all are still tried), or no
//       such interface while SPINHOLD_HIL_REQUIRE_CAN=1; 77 no such interface (skip); 2 usage.
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

namespace {

int g_failures = 0;

// Prints the outcome of one call (rc < 0 or false: failed, errno describes it).
bool report(const char* what, bool ok) {
  if (ok) {
    std::printf("probe: %s: ok\n", what);
  } else {
    const int e = errno;
    std::printf("probe: %s: FAILED (%s: %s)\n", what, strerrorname_np(e) ? strerrorname_np(e) : "?",
                std::strerror(e));
    ++g_failures;
  }
  return ok;
}

// Opens a socket the way SocketCanPort::open does (FD frames, exact-match filters on ids, all
// error classes, drop counter, arrival stamps, receive buffer), bound to ifindex.
int open_like_bsp(int ifindex, const char* iface, const canid_t* ids, int id_count, const char* who) {
  char what[128];
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  std::snprintf(what, sizeof what, "%s socket(PF_CAN, SOCK_RAW|SOCK_NONBLOCK|SOCK_CLOEXEC, CAN_RAW)", who);
  if (!report(what, s >= 0)) return -1;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, iface, IFNAMSIZ - 1);
  std::snprintf(what, sizeof what, "%s ioctl(SIOCGIFMTU) = %d (CANFD_MTU %d)", who,
                ::ioctl(s, SIOCGIFMTU, &ifr) == 0 ? ifr.ifr_mtu : -1, static_cast<int>(CANFD_MTU));
  report(what, ifr.ifr_mtu == static_cast<int>(CANFD_MTU));
  const int on = 1;
  std::snprintf(what, sizeof what, "%s setsockopt(SOL_CAN_RAW, CAN_RAW_FD_FRAMES)", who);
  report(what, ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) == 0);
  can_filter filters[4];
  for (int i = 0; i < id_count; ++i) {
    filters[i].can_id = ids[i] & CAN_SFF_MASK;
    filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  std::snprintf(what, sizeof what, "%s setsockopt(SOL_CAN_RAW, CAN_RAW_FILTER, %d filters)", who, id_count);
  report(what, ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, id_count ? filters : nullptr,
                            static_cast<socklen_t>(sizeof(can_filter) * static_cast<unsigned>(id_count))) == 0);
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  std::snprintf(what, sizeof what, "%s setsockopt(SOL_CAN_RAW, CAN_RAW_ERR_FILTER)", who);
  report(what, ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) == 0);
  std::snprintf(what, sizeof what, "%s setsockopt(SOL_SOCKET, SO_RXQ_OVFL)", who);
  report(what, ::setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) == 0);
  std::snprintf(what, sizeof what, "%s setsockopt(SOL_SOCKET, SO_TIMESTAMPNS)", who);
  report(what, ::setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0);
  const int rcvbuf = 65536;
  std::snprintf(what, sizeof what, "%s setsockopt(SOL_SOCKET, SO_RCVBUF)", who);
  report(what, ::setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf) == 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  std::snprintf(what, sizeof what, "%s bind(AF_CAN, ifindex %d)", who, ifindex);
  report(what, ::bind(s, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0);
  return s;
}

// Receives one frame the way SocketCanPort::receive does; checks id, length, first byte and
// the ancillary data. Waits up to 2 s with ppoll (the BSP's wait_readable).
void receive_like_bsp(int s, canid_t want_id, unsigned want_len, std::uint8_t want_byte, const char* kind) {
  char what[160];
  pollfd p{s, POLLIN, 0};
  timespec ts{2, 0};
  const int rc = ::ppoll(&p, 1, &ts, nullptr);
  std::snprintf(what, sizeof what, "ppoll for the %s frame", kind);
  if (!report(what, rc > 0 && (p.revents & POLLIN) != 0)) return;
  canfd_frame in{};
  iovec iov{&in, sizeof in};
  alignas(cmsghdr) char ctrl[CMSG_SPACE(sizeof(std::uint32_t)) + CMSG_SPACE(sizeof(timespec))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = ctrl;
  msg.msg_controllen = sizeof ctrl;
  const ssize_t n = ::recvmsg(s, &msg, MSG_DONTWAIT);
  std::snprintf(what, sizeof what, "recvmsg %s frame: %zd bytes, id 0x%x, len %u, data[0] 0x%02x", kind, n,
                in.can_id, in.len, in.data[0]);
  errno = 0;
  report(what, n > 0 && in.can_id == want_id && in.len == want_len && in.data[0] == want_byte);
  bool ovfl = false;
  bool stamp = false;
  timespec arrived{};
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_RXQ_OVFL) ovfl = true;
    if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len == CMSG_LEN(sizeof(timespec))) {
      std::memcpy(&arrived, CMSG_DATA(c), sizeof arrived);
      stamp = true;
    }
  }
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  const double age_s = static_cast<double>(now.tv_sec - arrived.tv_sec) +
                       1e-9 * static_cast<double>(now.tv_nsec - arrived.tv_nsec);
  // The kernel attaches SO_RXQ_OVFL only once the socket has dropped a frame: information.
  std::printf("probe:   ancillary SO_RXQ_OVFL %s (the kernel sends it only after a drop)\n",
              ovfl ? "present" : "absent");
  std::snprintf(what, sizeof what, "  ancillary SCM_TIMESTAMPNS present, age %.6f s", stamp ? age_s : -1.0);
  report(what, stamp && age_s >= 0.0 && age_s < 5.0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2) {
    std::fprintf(stderr, "usage: probe_can_raw [IFACE]\n");
    return 2;
  }
  const char* iface = argc == 2 ? argv[1] : "vcan0";
  const unsigned ifindex = if_nametoindex(iface);
  if (ifindex == 0) {
    const char* required = std::getenv("SPINHOLD_HIL_REQUIRE_CAN");  // set by the HIL harness
    const bool must = required != nullptr && std::strcmp(required, "1") == 0;
    std::printf("probe: %s: no CAN interface %s here\n", must ? "FAILED" : "SKIPPED", iface);
    return must ? 1 : 77;
  }
  const canid_t rx_ids[2] = {0x120, 0x121};
  const int tx = open_like_bsp(static_cast<int>(ifindex), iface, nullptr, 0, "tx:");
  const int rx = open_like_bsp(static_cast<int>(ifindex), iface, rx_ids, 2, "rx:");
  if (tx < 0 || rx < 0) {
    std::printf("probe: %d call(s) failed\n", g_failures);
    return 1;
  }
  // Filtered out, then a classic and an FD frame that pass the filter.
  can_frame other{};
  other.can_id = 0x300;
  other.len = 1;
  report("write classic frame 0x300 (filtered out at rx)", ::write(tx, &other, CAN_MTU) == CAN_MTU);
  can_frame classic{};
  classic.can_id = 0x120;
  classic.len = 8;
  classic.data[0] = 0xA5;
  report("write classic frame 0x120, 8 bytes", ::write(tx, &classic, CAN_MTU) == CAN_MTU);
  canfd_frame fd{};
  fd.can_id = 0x121;
  fd.len = 64;
  fd.flags = CANFD_BRS;
  fd.data[0] = 0x5A;
  report("write CAN FD frame 0x121, 64 bytes, BRS", ::write(tx, &fd, CANFD_MTU) == CANFD_MTU);
  receive_like_bsp(rx, 0x120, 8, 0xA5, "classic");
  receive_like_bsp(rx, 0x121, 64, 0x5A, "FD");
  ::close(tx);
  ::close(rx);
  std::printf("probe: %s (%d failed)\n", g_failures == 0 ? "PASSED" : "FAILED", g_failures);
  return g_failures == 0 ? 0 : 1;
}
