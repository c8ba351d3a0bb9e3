#include "bsp/socketcan.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "bsp/clock.hpp"

namespace spinhold::bsp {
namespace {

constexpr int kMaxErrorFramesPerReceive = 64;

OpenResult fail(OpenStatus s, int err, const char* what, const char* iface) {
  OpenResult r;
  r.status = s;
  r.err = err;
  std::snprintf(r.message, sizeof r.message, "%s on CAN interface '%s': %s", what, iface,
                err != 0 ? std::strerror(err) : "invalid configuration");
  return r;
}

std::int64_t ns_of(const timespec& t) {
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

// The kernel stamps arrivals on CLOCK_REALTIME; moved onto CLOCK_MONOTONIC by the two clocks'
// offset. The real-time read is bracketed by two monotonic reads and the offset taken at their
// midpoint, from the narrowest of a few tries: a preemption between the reads (a loaded
// one-CPU VM) would otherwise shift the arrival by the time the task was off the CPU. Both
// clocks advance at the same rate unless the real-time clock is stepped in between. Never
// later than mono_now_ns, when the frame was dequeued.
std::int64_t monotonic_from_realtime(const timespec& stamp, const std::int64_t mono_now_ns) {
  constexpr int kTries = 3;
  std::int64_t best_width = -1;
  std::int64_t offset_ns = 0;  // realtime - monotonic
  for (int i = 0; i < kTries; ++i) {
    timespec real_now{};
    const std::int64_t before = monotonic_ns();
    if (::clock_gettime(CLOCK_REALTIME, &real_now) != 0) return mono_now_ns;
    const std::int64_t after = monotonic_ns();
    const std::int64_t width = after - before;
    if (best_width < 0 || width < best_width) {
      best_width = width;
      offset_ns = ns_of(real_now) - (before + width / 2);
    }
  }
  const std::int64_t arrived_ns = ns_of(stamp) - offset_ns;
  return arrived_ns <= mono_now_ns ? arrived_ns : mono_now_ns;
}

}  // namespace

SocketCanPort::~SocketCanPort() { close(); }

void SocketCanPort::close() {
  if (fd_ >= 0) {
    ::close(fd_);  // nothing useful to do on failure: the descriptor is gone either way
    fd_ = -1;
  }
}

OpenResult SocketCanPort::open(const SocketCanConfig& cfg) {
  close();
  counters_ = PortCounters{};
  bus_ = BusState{};
  last_ovfl_ = 0;
  arrival_time_ = false;
  const char* name = cfg.iface != nullptr ? cfg.iface : "";
  if (name[0] == '\0' || std::strlen(name) >= IFNAMSIZ || cfg.id_count > kMaxFilterIds ||
      (cfg.id_count > 0 && cfg.ids == nullptr)) {
    return fail(OpenStatus::kBadConfig, 0, "bad port configuration", name);
  }
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) {
    return fail(OpenStatus::kNoCanSupport, errno, "socket(PF_CAN, SOCK_RAW, CAN_RAW)", name);
  }
  fd_ = s;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, name, IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) {
    const int e = errno;
    close();
    return fail(OpenStatus::kNoInterface, e, "no such interface", name);
  }
  const int ifindex = ifr.ifr_ifindex;

  if (cfg.fd) {
    if (::ioctl(fd_, SIOCGIFMTU, &ifr) != 0 || ifr.ifr_mtu != static_cast<int>(CANFD_MTU)) {
      close();
      return fail(OpenStatus::kNoFd, 0, "interface MTU is not CANFD_MTU (72)", name);
    }
    const int on = 1;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
      const int e = errno;
      close();
      return fail(OpenStatus::kNoFd, e, "setsockopt(CAN_RAW_FD_FRAMES)", name);
    }
  }
  fd_frames_ = cfg.fd;

  // Exact match on each 11-bit data frame identifier (no RTR, no 29-bit).
  can_filter filters[kMaxFilterIds];
  for (std::size_t i = 0; i < cfg.id_count; ++i) {
    filters[i].can_id = cfg.ids[i] & CAN_SFF_MASK;
    filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  const auto flen = static_cast<socklen_t>(sizeof(can_filter) * cfg.id_count);
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, cfg.id_count ? filters : nullptr, flen) != 0) {
    const int e = errno;
    close();
    return fail(OpenStatus::kError, e, "setsockopt(CAN_RAW_FILTER)", name);
  }
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    const int e = errno;
    close();
    return fail(OpenStatus::kError, e, "setsockopt(CAN_RAW_ERR_FILTER)", name);
  }
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0) {
    const int e = errno;
    close();
    return fail(OpenStatus::kError, e, "setsockopt(SO_RXQ_OVFL)", name);
  }
  if (cfg.arrival_time && ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    const int e = errno;
    close();
    return fail(OpenStatus::kError, e, "setsockopt(SO_TIMESTAMPNS)", name);
  }
  arrival_time_ = cfg.arrival_time;
  if (cfg.rcvbuf_bytes > 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &cfg.rcvbuf_bytes, sizeof cfg.rcvbuf_bytes) != 0) {
    const int e = errno;
    close();
    return fail(OpenStatus::kError, e, "setsockopt(SO_RCVBUF)", name);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    close();
    return fail(OpenStatus::kError, e, "bind", name);
  }
  return OpenResult{};
}

TxStatus SocketCanPort::send(const can::CanFrame& frame) {
  if (fd_ < 0) {
    ++counters_.tx_errors;
    return TxStatus::kError;
  }
  const bool ext = frame.is_extended();
  if ((frame.id & ~(ext ? can::kEffMask : can::kSffMask)) != 0) return TxStatus::kInvalid;
  canfd_frame out{};
  out.can_id = frame.id | (ext ? CAN_EFF_FLAG : 0u);
  std::size_t size = 0;
  if (frame.is_fd()) {
    if (!fd_frames_ || !can::is_valid_fd_len(frame.len)) return TxStatus::kInvalid;
    out.len = frame.len;
    out.flags = static_cast<__u8>(((frame.flags & can::kFlagBrs) ? CANFD_BRS : 0) |
                                  ((frame.flags & can::kFlagEsi) ? CANFD_ESI : 0));
    size = CANFD_MTU;
  } else {
    if (frame.len > can::kMaxClassicLen) return TxStatus::kInvalid;
    out.len = frame.len;  // can_frame.can_dlc shares the offset of canfd_frame.len
    size = CAN_MTU;
  }
  std::memcpy(out.data, frame.data.data(), frame.len);
  const ssize_t n = ::write(fd_, &out, size);
  if (n == static_cast<ssize_t>(size)) {
    ++counters_.tx_frames;
    return TxStatus::kOk;
  }
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
    ++counters_.tx_would_block;
    return TxStatus::kWouldBlock;
  }
  if (n < 0 && errno == ENOBUFS) {
    ++counters_.tx_no_buffer;
    return TxStatus::kNoBuffer;
  }
  ++counters_.tx_errors;
  return TxStatus::kError;
}

void SocketCanPort::on_error_frame(std::uint32_t can_id, const std::uint8_t* data,
                                   std::uint8_t len) {
  ++counters_.error_frames;
  if ((can_id & CAN_ERR_BUSOFF) != 0) {
    if (!bus_.bus_off) ++counters_.bus_off_events;
    bus_.bus_off = true;
  }
  if ((can_id & CAN_ERR_RESTARTED) != 0) {
    bus_ = BusState{};
  }
  if ((can_id & CAN_ERR_CRTL) != 0 && len > 1) {
    const std::uint8_t c = data[1];
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) bus_.error_passive = true;
    if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) bus_.error_warning = true;
    if ((c & CAN_ERR_CRTL_ACTIVE) != 0) {
      bus_.error_passive = false;
      bus_.error_warning = false;
    }
  }
}

RxStatus SocketCanPort::receive(can::CanFrame& out) {
  if (fd_ < 0) {
    ++counters_.rx_errors;
    return RxStatus::kError;
  }
  for (int i = 0; i < kMaxErrorFramesPerReceive; ++i) {
    canfd_frame in{};
    iovec iov{&in, sizeof in};
    alignas(cmsghdr) char ctrl[CMSG_SPACE(sizeof(std::uint32_t)) + CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl;
    msg.msg_controllen = sizeof ctrl;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return RxStatus::kEmpty;
      ++counters_.rx_errors;
      return RxStatus::kError;
    }
    const std::int64_t t = monotonic_ns();
    std::int64_t arrived_ns = t;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t total = 0;
        std::memcpy(&total, CMSG_DATA(c), sizeof total);
        // The kernel reports the socket's cumulative drop count (wrapping at 2^32).
        counters_.rx_dropped += static_cast<std::uint32_t>(total - last_ovfl_);
        last_ovfl_ = total;
      } else if (arrival_time_ && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec stamp{};
        std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
        arrived_ns = monotonic_from_realtime(stamp, t);
      }
    }
    if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
      ++counters_.rx_errors;
      return RxStatus::kError;
    }
    if ((in.can_id & CAN_ERR_FLAG) != 0) {
      on_error_frame(in.can_id & CAN_ERR_MASK, in.data, in.len);
      continue;
    }
    const bool fd = n == static_cast<ssize_t>(CANFD_MTU);
    if (in.len > (fd ? can::kMaxFdLen : can::kMaxClassicLen)) {
      ++counters_.rx_errors;  // the kernel never does this; refuse rather than truncate
      return RxStatus::kError;
    }
    out = can::CanFrame{};
    out.len = in.len;
    const bool ext = (in.can_id & CAN_EFF_FLAG) != 0;
    out.id = in.can_id & (ext ? CAN_EFF_MASK : CAN_SFF_MASK);
    out.flags = static_cast<std::uint8_t>((fd ? can::kFlagFd : 0) | (ext ? can::kFlagExtended : 0) |
                                          ((fd && (in.flags & CANFD_BRS)) ? can::kFlagBrs : 0) |
                                          ((fd && (in.flags & CANFD_ESI)) ? can::kFlagEsi : 0));
    std::memcpy(out.data.data(), in.data, out.len);
    out.time_ns = arrived_ns;
    ++counters_.rx_frames;
    return RxStatus::kFrame;
  }
  return RxStatus::kEmpty;
}

WaitStatus SocketCanPort::wait_readable(std::int64_t timeout_ns) {
  if (fd_ < 0) return WaitStatus::kError;
  pollfd p{fd_, POLLIN, 0};
  const std::int64_t t = timeout_ns > 0 ? timeout_ns : 0;
  timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
  for (;;) {
    const int rc = ::ppoll(&p, 1, &ts, nullptr);
    if (rc > 0) return (p.revents & POLLIN) != 0 ? WaitStatus::kReadable : WaitStatus::kError;
    if (rc == 0) return WaitStatus::kTimeout;
    if (errno != EINTR) return WaitStatus::kError;
  }
}

}  // namespace spinhold::bsp
