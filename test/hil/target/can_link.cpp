// HIL-13: joins two CAN buses through a byte stream. Forwards every frame of the spinhold frame
// dictionary between a CAN interface (bsp's SocketCanPort, as the flight task opens it) and a
// character device (in the HIL VMs, a virtio-serial port that QEMU joins to the other VM's
// through a Unix socket), so that a simulator on one VM's vcan0 and a flight task on another
// VM's vcan0 share one bus. Ground/test tooling: it is not flight code.
//
// Stream records (little endian): 0xA5, kind, then for kind 'F' (frame) id u32, flags u8,
// len u8, len data bytes; 'H' (hello) and 'B' (bye) carry nothing. Each side sends hellos until
// it has heard one, answers the first it hears with one more, and forwards frames only then: a
// stream that is not yet connected on the QEMU side drops what is written into it. The side
// told to stop says bye and keeps forwarding until the peer answers bye, so that a session
// leaves nothing unread in the stream for the next one on the same ports. A record that is not
// well formed ends the program with an error (the link is a reliable stream: a bad byte is a
// defect, never resynchronised over).
//
// Usage: can_link IFACE DEVICE [READY_FILE]
//   READY_FILE is created once the peer has answered (scripts wait for it).
// Exit: 0 the peer said bye (answered), the stream ended, or SIGTERM/SIGINT and the peer
//       answered the bye within 10 s;
//       1 a failure (CAN, device, malformed record, a frame the bus refused); 2 bad usage.
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "bsp/can_frame.hpp"
#include "bsp/socketcan.hpp"
#include "bsp/stop.hpp"
#include "fsw/can/dictionary.hpp"

namespace {

constexpr std::uint8_t kSync = 0xA5;
constexpr std::uint8_t kKindFrame = 'F';
constexpr std::uint8_t kKindHello = 'H';
constexpr std::uint8_t kKindBye = 'B';
constexpr std::size_t kHeaderLen = 8;  // sync, kind, id (4), flags, len
constexpr std::uint8_t kKnownFlags = spinhold::can::kFlagFd | spinhold::can::kFlagBrs |
                                     spinhold::can::kFlagEsi | spinhold::can::kFlagExtended;

struct Counts {
  unsigned long long to_link{0};
  unsigned long long to_can{0};
};

bool write_all(int fd, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool send_marker(int fd, std::uint8_t kind) {
  const std::uint8_t rec[2] = {kSync, kind};
  return write_all(fd, rec, sizeof rec);
}

bool send_frame(int fd, const spinhold::can::CanFrame& f) {
  std::uint8_t rec[kHeaderLen + spinhold::can::kMaxFdLen];
  rec[0] = kSync;
  rec[1] = kKindFrame;
  for (int i = 0; i < 4; ++i) rec[2 + i] = static_cast<std::uint8_t>(f.id >> (8 * i));
  rec[6] = f.flags;
  rec[7] = f.len;
  std::memcpy(rec + kHeaderLen, f.data.data(), f.len);
  return write_all(fd, rec, kHeaderLen + f.len);
}

enum class Parse { kNeedMore, kFrame, kHello, kBye, kBad };

// Decodes the record at the start of buf[0..n). used = bytes it took (kFrame/kHello/kBye).
Parse parse(const std::uint8_t* buf, std::size_t n, std::size_t& used, spinhold::can::CanFrame& f,
            char* why, std::size_t why_len) {
  if (n < 2) return Parse::kNeedMore;
  if (buf[0] != kSync) {
    std::snprintf(why, why_len, "byte 0x%02X where a record starts (expected 0x%02X)", buf[0], kSync);
    return Parse::kBad;
  }
  if (buf[1] == kKindHello || buf[1] == kKindBye) {
    used = 2;
    return buf[1] == kKindHello ? Parse::kHello : Parse::kBye;
  }
  if (buf[1] != kKindFrame) {
    std::snprintf(why, why_len, "record kind 0x%02X (expected 'F', 'H' or 'B')", buf[1]);
    return Parse::kBad;
  }
  if (n < kHeaderLen) return Parse::kNeedMore;
  f = spinhold::can::CanFrame{};
  for (int i = 0; i < 4; ++i) f.id |= static_cast<std::uint32_t>(buf[2 + i]) << (8 * i);
  f.flags = buf[6];
  f.len = buf[7];
  if ((f.flags & ~kKnownFlags) != 0 || !spinhold::can::is_valid_fd_len(f.len) ||
      (!f.is_fd() && f.len > spinhold::can::kMaxClassicLen) ||
      f.id > (f.is_extended() ? spinhold::can::kEffMask : spinhold::can::kSffMask)) {
    std::snprintf(why, why_len, "frame record id 0x%X flags 0x%02X len %u is not a CAN frame", f.id,
                  f.flags, f.len);
    return Parse::kBad;
  }
  if (n < kHeaderLen + f.len) return Parse::kNeedMore;
  std::memcpy(f.data.data(), buf + kHeaderLen, f.len);
  used = kHeaderLen + f.len;
  return Parse::kFrame;
}

int fail(const char* what, const Counts& c) {
  std::fprintf(stderr, "can_link: FAILED: %s (forwarded %llu to the link, %llu to CAN)\n", what,
               c.to_link, c.to_can);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: can_link IFACE DEVICE [READY_FILE]\n");
    return 2;
  }
  const char* iface = argv[1];
  const char* device = argv[2];
  const char* ready_file = argc == 4 ? argv[3] : nullptr;
  Counts counts;
  char msg[256];

  namespace can = spinhold::can;
  static const std::uint32_t kIds[] = {can::kIdLockstepTick, can::kIdRateTelemetry,
                                       can::kIdDrillTelemetry, can::kIdTorqueCommand,
                                       can::kIdFswStatus,      can::kIdMassPropsA,
                                       can::kIdMassPropsB,     can::kIdGroundCommand};
  spinhold::bsp::SocketCanConfig cc;
  cc.iface = iface;
  cc.ids = kIds;
  cc.id_count = sizeof kIds / sizeof kIds[0];
  cc.rcvbuf_bytes = 1 << 20;
  spinhold::bsp::SocketCanPort port;
  const spinhold::bsp::OpenResult o = port.open(cc);
  if (!o.ok()) {
    return fail(o.message, counts);  // names the call and the interface
  }
  const int link = ::open(device, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (link < 0) {
    std::snprintf(msg, sizeof msg, "cannot open the link device '%s': %s", device, std::strerror(errno));
    return fail(msg, counts);
  }
  if (!spinhold::bsp::install_stop_handler()) return fail("cannot install the SIGTERM handler", counts);

  bool linked = false;
  bool answered = false;
  std::uint8_t buf[4096];
  std::size_t have = 0;
  pollfd fds[2] = {{port.native_handle(), POLLIN, 0}, {link, POLLIN, 0}};
  bool closing = false;
  timespec bye_at{};
  for (;;) {
    if (!closing && spinhold::bsp::stop_requested()) {
      if (!send_marker(link, kKindBye)) return fail("cannot write bye to the link", counts);
      closing = true;
      if (::clock_gettime(CLOCK_MONOTONIC, &bye_at) != 0) return fail("clock_gettime failed", counts);
    }
    if (closing) {
      timespec now{};
      if (::clock_gettime(CLOCK_MONOTONIC, &now) != 0) return fail("clock_gettime failed", counts);
      if (now.tv_sec - bye_at.tv_sec > 10) return fail("the peer did not answer bye within 10 s", counts);
    }
    if (!linked && !send_marker(link, kKindHello)) return fail("cannot write a hello to the link", counts);
    const int pr = ::poll(fds, 2, linked || closing ? 100 : 200);
    if (pr < 0 && errno != EINTR) return fail("poll failed", counts);
    if (pr <= 0) continue;
    if ((fds[0].revents & POLLIN) != 0) {
      can::CanFrame f;
      for (;;) {
        const spinhold::bsp::RxStatus rs = port.receive(f);
        if (rs == spinhold::bsp::RxStatus::kEmpty) break;
        if (rs == spinhold::bsp::RxStatus::kError) return fail("CAN receive failed", counts);
        // Frames before the peer answered would be dropped by an unconnected stream; after our
        // bye the peer no longer reads.
        if (!linked || closing) continue;
        if (!send_frame(link, f)) return fail("cannot write a frame to the link", counts);
        ++counts.to_link;
      }
    }
    if ((fds[1].revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
      const ssize_t r = ::read(link, buf + have, sizeof buf - have);
      if (r < 0 && errno != EINTR && errno != EAGAIN) return fail("cannot read the link", counts);
      if (r == 0) {
        std::printf("can_link: the link ended; forwarded %llu frames to the link, %llu to CAN\n",
                    counts.to_link, counts.to_can);
        return 0;
      }
      if (r > 0) have += static_cast<std::size_t>(r);
      std::size_t at = 0;
      for (;;) {
        std::size_t used = 0;
        can::CanFrame f;
        char why[128];
        const Parse p = parse(buf + at, have - at, used, f, why, sizeof why);
        if (p == Parse::kNeedMore) break;
        if (p == Parse::kBad) {
          std::snprintf(msg, sizeof msg, "malformed link record at stream offset +%zu: %s", at, why);
          return fail(msg, counts);
        }
        at += used;
        if (p == Parse::kHello) {
          if (!answered && !send_marker(link, kKindHello)) return fail("cannot answer the hello", counts);
          answered = true;
          if (!linked) {
            linked = true;
            std::printf("can_link: %s linked through %s\n", iface, device);
            std::fflush(stdout);
            if (ready_file != nullptr) {
              std::FILE* rf = std::fopen(ready_file, "w");
              if (rf == nullptr || std::fclose(rf) != 0) return fail("cannot create the ready file", counts);
            }
          }
        } else if (p == Parse::kBye) {
          if (!closing && !send_marker(link, kKindBye)) return fail("cannot answer bye", counts);
          std::printf("can_link: %s; forwarded %llu frames to the link, %llu to CAN\n",
                      closing ? "stopped, the peer answered bye" : "the peer said bye", counts.to_link,
                      counts.to_can);
          return 0;
        } else {
          if (port.send(f) != spinhold::bsp::TxStatus::kOk) {
            std::snprintf(msg, sizeof msg, "CAN send of frame 0x%X refused", f.id);
            return fail(msg, counts);
          }
          ++counts.to_can;
        }
      }
      std::memmove(buf, buf + at, have - at);
      have -= at;
    }
  }
}
