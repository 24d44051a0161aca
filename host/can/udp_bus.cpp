#include "can/udp_bus.hpp"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/eventfd.h>
#include <sys/random.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

#include "can/port_io.hpp"

namespace d6::can {
namespace {

using detail::errno_text;

constexpr uint8_t kVersion = 1;
constexpr uint8_t kFlagFd = 0x01;
constexpr uint8_t kFlagBrs = 0x02;
constexpr int kSendTimeoutMs = 10;

void put32(uint8_t *p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
  p[2] = static_cast<uint8_t>(v >> 16);
  p[3] = static_cast<uint8_t>(v >> 24);
}
uint32_t get32(const uint8_t *p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

bool len_valid(uint8_t len, bool fd) {
  if (len <= 8) return true;
  if (!fd) return false;
  return len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 || len == 64;
}

uint32_t random_sender_id() {
  uint32_t v = 0;
  if (getrandom(&v, sizeof v, 0) != static_cast<ssize_t>(sizeof v)) {
    v = static_cast<uint32_t>(getpid()) * 2654435761U ^ static_cast<uint32_t>(monotonic_ns());
  }
  return v == 0 ? 1U : v;
}

}  // namespace

UdpBusPort::Address UdpBusPort::parse_address(const std::string &text) {
  Address a;
  std::string group = text, port;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    group = text.substr(0, colon);
    port = text.substr(colon + 1);
  } else if (!text.empty() && text.find('.') == std::string::npos) {
    group.clear();
    port = text;
  }
  if (!group.empty()) {
    in_addr ia{};
    if (inet_pton(AF_INET, group.c_str(), &ia) != 1 || (ntohl(ia.s_addr) >> 28) != 0xE) {
      throw PortError("bad udp bus group '" + group + "': expected an IPv4 multicast address", 0);
    }
    a.group = group;
  }
  if (!port.empty()) {
    char *end = nullptr;
    const long p = std::strtol(port.c_str(), &end, 10);
    if (*end != '\0' || p < 1 || p > 65535) throw PortError("bad udp bus port '" + port + "'", 0);
    a.port = static_cast<uint16_t>(p);
  }
  return a;
}

struct UdpBusPort::RxBatch {
  static constexpr unsigned kSlots = 16;
  uint8_t buf[kSlots][256];
  detail::RxControl ctrl[kSlots];
  iovec iov[kSlots];
  mmsghdr msgs[kSlots];
  unsigned n = 0, next = 0;  // read, returned
  int64_t mono_after = 0;    // monotonic_ns() after the recvmmsg
  int64_t real_after = 0;    // and CLOCK_REALTIME with it (the stamps' clock)
  bool drained = false;      // the last read emptied the socket: wait before reading again
  RxBatch() {
    for (unsigned i = 0; i < kSlots; ++i) {
      iov[i] = iovec{buf[i], sizeof buf[i]};
      std::memset(&msgs[i], 0, sizeof msgs[i]);
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
      msgs[i].msg_hdr.msg_control = ctrl[i].buf;
    }
  }
};

UdpBusPort::UdpBusPort(const Address &addr) : addr_(addr), sender_id_(random_sender_id()) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw PortError(errno_text("udp bus: socket", errno), errno);
  auto fail = [this](const char *what) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (wake_fd_ >= 0) ::close(wake_fd_);
    throw PortError(errno_text(what, err), err);
  };
  const int one = 1;
  if (setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) < 0)
    fail("udp bus: SO_REUSEADDR");
  if (setsockopt(fd_, SOL_SOCKET, SO_REUSEPORT, &one, sizeof one) < 0)
    fail("udp bus: SO_REUSEPORT");
  sockaddr_in group{};
  group.sin_family = AF_INET;
  group.sin_port = htons(addr_.port);
  inet_pton(AF_INET, addr_.group.c_str(), &group.sin_addr);
  // Bind to the group address so that only this bus's datagrams arrive.
  if (bind(fd_, reinterpret_cast<sockaddr *>(&group), sizeof group) < 0) fail("udp bus: bind");
  ip_mreq mreq{};
  mreq.imr_multiaddr = group.sin_addr;
  mreq.imr_interface.s_addr = htonl(INADDR_LOOPBACK);
  if (setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) < 0) {
    fail("udp bus: IP_ADD_MEMBERSHIP on lo (needs: ip route add 239.0.0.0/8 dev lo)");
  }
  in_addr lo{};
  lo.s_addr = htonl(INADDR_LOOPBACK);
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &lo, sizeof lo) < 0)
    fail("udp bus: IP_MULTICAST_IF");
  const unsigned char loop = 1, ttl = 0;
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) < 0) {
    fail("udp bus: IP_MULTICAST_LOOP");
  }
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) < 0)
    fail("udp bus: IP_MULTICAST_TTL");
  if (!detail::enable_rx_meta(fd_)) fail("udp bus: SO_TIMESTAMPNS / SO_RXQ_OVFL");
  const int rcvbuf = 1 << 20;  // 1 MiB: a 1 kHz stream tolerates a long stall of the reader
  setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) fail("udp bus: eventfd");
  dest_.resize(sizeof group);
  std::memcpy(dest_.data(), &group, sizeof group);
}

UdpBusPort::~UdpBusPort() {
  close();
  if (fd_ >= 0) ::close(fd_);
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

void UdpBusPort::close() {
  if (closed_.exchange(true)) return;
  if (wake_fd_ >= 0) {
    const uint64_t one = 1;
    if (::write(wake_fd_, &one, sizeof one) < 0) {
      // The counter cannot overflow with one write; nothing else to do.
    }
  }
}

std::string UdpBusPort::uri() const {
  return "udp:" + addr_.group + ":" + std::to_string(addr_.port);
}

size_t UdpBusPort::encode(const d6_can_frame_t &f, uint32_t sender, uint32_t seq, uint8_t *buf,
                          size_t cap) {
  if (f.id > D6_CAN_ID_MAX || !len_valid(f.len, f.fd) || (f.brs && !f.fd) ||
      cap < kHeaderBytes + f.len) {
    return 0;
  }
  buf[0] = 'D';
  buf[1] = '6';
  buf[2] = 'C';
  buf[3] = 'B';
  buf[4] = kVersion;
  buf[5] = static_cast<uint8_t>((f.fd ? kFlagFd : 0) | (f.brs ? kFlagBrs : 0));
  buf[6] = f.len;
  buf[7] = 0;
  put32(buf + 8, sender);
  put32(buf + 12, seq);
  put32(buf + 16, f.id);
  std::memcpy(buf + kHeaderBytes, f.data, f.len);
  return kHeaderBytes + f.len;
}

bool UdpBusPort::decode(const uint8_t *buf, size_t n, d6_can_frame_t &f, uint32_t &sender,
                        uint32_t &seq) {
  if (n < kHeaderBytes || std::memcmp(buf, "D6CB", 4) != 0 || buf[4] != kVersion || buf[7] != 0 ||
      (buf[5] & ~(kFlagFd | kFlagBrs)) != 0) {
    return false;
  }
  const bool fd = (buf[5] & kFlagFd) != 0, brs = (buf[5] & kFlagBrs) != 0;
  const uint8_t len = buf[6];
  const uint32_t id = get32(buf + 16);
  if ((brs && !fd) || !len_valid(len, fd) || n != kHeaderBytes + len || id > D6_CAN_ID_MAX) {
    return false;
  }
  f = d6_can_frame_t{};
  f.id = id;
  f.len = len;
  f.fd = fd;
  f.brs = brs;
  std::memcpy(f.data, buf + kHeaderBytes, len);
  sender = get32(buf + 8);
  seq = get32(buf + 12);
  return true;
}

IoResult UdpBusPort::send(const d6_can_frame_t &frame) {
  if (closed_.load()) return IoResult::Closed;
  uint8_t buf[kHeaderBytes + 64];
  const size_t n = encode(frame, sender_id_, tx_seq_, buf, sizeof buf);
  if (n == 0) {
    last_error_ = "udp bus: invalid frame (id > 0x7FF, bad length or BRS without FD)";
    ++stats_.tx_dropped;
    return IoResult::Error;
  }
  const int64_t deadline = monotonic_ns() + kSendTimeoutMs * 1000000LL;
  for (;;) {
    const ssize_t r = ::sendto(fd_, buf, n, 0, reinterpret_cast<const sockaddr *>(dest_.data()),
                               static_cast<socklen_t>(dest_.size()));
    if (r == static_cast<ssize_t>(n)) break;
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && detail::send_would_block(errno)) {
      if (detail::wait_writable(fd_, deadline)) continue;
      ++stats_.tx_dropped;
      return IoResult::WouldBlock;
    }
    last_error_ = r < 0 ? errno_text("udp bus: sendto", errno) : "udp bus: short send";
    if (r < 0 && errno == ENETUNREACH) last_error_ += " (needs: ip route add 239.0.0.0/8 dev lo)";
    ++stats_.tx_dropped;
    return IoResult::Error;
  }
  ++tx_seq_;
  ++stats_.tx_frames;
  return IoResult::Ok;
}

void UdpBusPort::track_sender(uint32_t sender, uint32_t seq) {
  ++rx_clock_;
  auto it = rx_seq_.find(sender);
  if (it != rx_seq_.end()) {
    const uint32_t gap = seq - it->second.next;
    if (gap != 0 && gap < 0x80000000U) stats_.rx_gaps += gap;
    it->second = SenderState{seq + 1, rx_clock_};
    return;
  }
  if (rx_seq_.size() >= kMaxSenders) {
    // Forget the sender heard from least recently (a port that left the bus).
    auto oldest = rx_seq_.begin();
    for (auto i = rx_seq_.begin(); i != rx_seq_.end(); ++i) {
      if (i->second.last_heard < oldest->second.last_heard) oldest = i;
    }
    rx_seq_.erase(oldest);
  }
  rx_seq_.emplace(sender, SenderState{seq + 1, rx_clock_});
}

IoResult UdpBusPort::receive(TimedFrame &out, int timeout_ms) {
  const int64_t deadline = timeout_ms < 0 ? -1 : monotonic_ns() + timeout_ms * 1000000LL;
  if (!rx_) rx_ = std::make_unique<RxBatch>();
  RxBatch &b = *rx_;
  for (;;) {
    if (closed_.load()) return IoResult::Closed;
    if (b.next >= b.n) {
      if (b.drained) {  // nothing was left: wait first (saves a read that would find nothing)
        b.drained = false;
        const IoResult w = detail::wait_readable(EAGAIN, "udp bus: recvmmsg", fd_, wake_fd_, deadline, last_error_);
        if (w != IoResult::Ok) return w;
        continue;
      }
      // Everything waiting (up to kSlots datagrams) in one call; the kernel
      // shrinks each control length to what it wrote, so it is reset.
      for (unsigned i = 0; i < RxBatch::kSlots; ++i) b.msgs[i].msg_hdr.msg_controllen = sizeof b.ctrl[i].buf;
      const int got = ::recvmmsg(fd_, b.msgs, RxBatch::kSlots, MSG_TRUNC, nullptr);
      if (got <= 0) {
        const int err = got == 0 ? EAGAIN : errno;
        const IoResult w = detail::wait_readable(err, "udp bus: recvmmsg", fd_, wake_fd_, deadline, last_error_);
        if (w != IoResult::Ok) return w;
        continue;
      }
      b.n = static_cast<unsigned>(got);
      b.next = 0;
      b.drained = b.n < RxBatch::kSlots;
      b.mono_after = monotonic_ns();
      b.real_after = detail::realtime_ns();
    }
    {
      const unsigned i = b.next++;
      const size_t n = b.msgs[i].msg_len;
      const uint8_t *buf = b.buf[i];
      const detail::RxMeta meta = detail::rx_meta(b.msgs[i].msg_hdr, b.mono_after, b.real_after);
      if (meta.have_drops) stats_.rx_overflow = meta.drops;
      d6_can_frame_t f;
      uint32_t sender = 0, seq = 0;
      if (n > sizeof b.buf[i] || (b.msgs[i].msg_hdr.msg_flags & MSG_TRUNC) || !decode(buf, n, f, sender, seq)) {
        ++stats_.rx_malformed;
        continue;
      }
      if (sender == sender_id_) {
        ++stats_.rx_own;
        continue;
      }
      track_sender(sender, seq);
      if (!filters_accept(filters_, f.id)) {
        ++stats_.rx_filtered;
        continue;
      }
      out.frame = f;
      out.t_ns = meta.t_ns;
      out.source = sender;
      ++stats_.rx_frames;
      return IoResult::Ok;
    }
  }
}

}  // namespace d6::can
