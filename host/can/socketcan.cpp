#include "can/socketcan.hpp"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cstring>

#include "can/port_io.hpp"

namespace d6::can {
namespace {

using detail::errno_text;

constexpr int kSendTimeoutMs = 10;

}  // namespace

SocketCanPort::SocketCanPort(const std::string &ifname) : ifname_(ifname) {
  if (ifname.empty() || ifname.size() >= IFNAMSIZ) {
    throw PortError("socketcan: bad interface name '" + ifname + "'", EINVAL);
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT)
      throw PortError("socketcan: no AF_CAN in this kernel: EAFNOSUPPORT", err);
    throw PortError(errno_text("socketcan: socket", err), err);
  }
  auto fail = [this](const std::string &what) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (wake_fd_ >= 0) ::close(wake_fd_);
    throw PortError(errno_text("socketcan: " + what, err), err);
  };
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) fail("no interface " + ifname);
  const int ifindex = ifr.ifr_ifindex;
  if (ioctl(fd_, SIOCGIFMTU, &ifr) < 0) fail("SIOCGIFMTU " + ifname);
  if (ifr.ifr_mtu == static_cast<int>(CANFD_MTU)) {
    const int one = 1;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one) < 0) {
      fail("CAN_RAW_FD_FRAMES");
    }
    fd_capable_ = true;
  }
  if (!detail::enable_rx_meta(fd_)) fail("SO_TIMESTAMPNS / SO_RXQ_OVFL");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (bind(fd_, reinterpret_cast<sockaddr *>(&addr), sizeof addr) < 0) fail("bind " + ifname);
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) fail("eventfd");
  set_filters({});
}

SocketCanPort::~SocketCanPort() {
  close();
  if (fd_ >= 0) ::close(fd_);
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

void SocketCanPort::close() {
  if (closed_.exchange(true)) return;
  const uint64_t one = 1;
  if (wake_fd_ >= 0 && ::write(wake_fd_, &one, sizeof one) < 0) {
    // Nothing to do: receive() also checks closed_ after every wake-up.
  }
}

void SocketCanPort::set_filters(const std::vector<Filter> &filters) {
  // Standard data frames only: EFF and RTR must be clear.
  std::vector<can_filter> k;
  if (filters.empty()) {
    k.push_back({0, CAN_EFF_FLAG | CAN_RTR_FLAG});
  } else {
    for (const Filter &f : filters) {
      k.push_back({f.id & CAN_SFF_MASK, (f.mask & CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
  }
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, k.data(),
                 static_cast<socklen_t>(k.size() * sizeof(can_filter))) < 0) {
    last_error_ = errno_text("socketcan: CAN_RAW_FILTER", errno);
  }
}

IoResult SocketCanPort::send(const d6_can_frame_t &f) {
  if (closed_.load()) return IoResult::Closed;
  const bool len_ok = f.fd ? (f.len <= 8 || f.len == 12 || f.len == 16 || f.len == 20 ||
                              f.len == 24 || f.len == 32 || f.len == 48 || f.len == 64)
                           : f.len <= 8;
  if (f.id > CAN_SFF_MASK || !len_ok || (f.brs && !f.fd) || (f.fd && !fd_capable_)) {
    last_error_ = f.fd && !fd_capable_ ? "socketcan: " + ifname_ + " is not CAN FD (MTU 16)"
                                       : "socketcan: invalid frame";
    ++stats_.tx_dropped;
    return IoResult::Error;
  }
  canfd_frame cf{};
  cf.can_id = f.id;
  cf.len = f.len;
  cf.flags = f.brs ? CANFD_BRS : 0;
  std::memcpy(cf.data, f.data, f.len);
  const size_t n = f.fd ? CANFD_MTU : CAN_MTU;
  const int64_t deadline = monotonic_ns() + kSendTimeoutMs * 1000000LL;
  for (;;) {
    const ssize_t r = ::write(fd_, &cf, n);
    if (r == static_cast<ssize_t>(n)) break;
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && detail::send_would_block(errno)) {
      if (detail::wait_writable(fd_, deadline)) continue;
      ++stats_.tx_dropped;
      return IoResult::WouldBlock;
    }
    last_error_ = r < 0 ? errno_text("socketcan: write", errno) : "socketcan: short write";
    ++stats_.tx_dropped;
    return IoResult::Error;
  }
  ++stats_.tx_frames;
  return IoResult::Ok;
}

IoResult SocketCanPort::receive(TimedFrame &out, int timeout_ms) {
  const int64_t deadline = timeout_ms < 0 ? -1 : monotonic_ns() + timeout_ms * 1000000LL;
  for (;;) {
    if (closed_.load()) return IoResult::Closed;
    canfd_frame cf{};
    iovec iov{&cf, sizeof cf};
    detail::RxControl ctrl;
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl.buf;
    msg.msg_controllen = sizeof ctrl.buf;
    const ssize_t n = ::recvmsg(fd_, &msg, 0);
    if (n >= 0) {
      const detail::RxMeta meta = detail::rx_meta(msg, monotonic_ns());
      const int64_t t = meta.t_ns;
      if (meta.have_drops) stats_.rx_overflow = meta.drops;
      const bool is_fd = n == static_cast<ssize_t>(CANFD_MTU);
      if (!is_fd && n != static_cast<ssize_t>(CAN_MTU)) {
        ++stats_.rx_malformed;
        continue;
      }
      if ((cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0 ||
          cf.len > (is_fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN)) {
        ++stats_.rx_filtered;
        continue;
      }
      out.frame = d6_can_frame_t{};
      out.frame.id = cf.can_id & CAN_SFF_MASK;
      out.frame.len = cf.len;
      out.frame.fd = is_fd;
      out.frame.brs = is_fd && (cf.flags & CANFD_BRS) != 0;
      std::memcpy(out.frame.data, cf.data, cf.len);
      out.t_ns = t;
      ++stats_.rx_frames;
      return IoResult::Ok;
    }
    const int err = errno;
    if (err == ENETDOWN || err == ENODEV) {
      // The kernel reports a link that went down once per event, as the
      // socket's pending error. The socket stays bound: after `ip link set IF
      // up` frames arrive again on the same port. ENODEV: the interface was
      // deleted and the socket unbound; only a new port sees a new one.
      last_error_ = "socketcan: " + ifname_ +
                    (err == ENETDOWN ? " is down (ENETDOWN)" : " is gone (ENODEV)");
      return IoResult::Error;
    }
    const IoResult w =
        detail::wait_readable(err, "socketcan: recvmsg", fd_, wake_fd_, deadline, last_error_);
    if (w != IoResult::Ok) return w;
  }
}

}  // namespace d6::can
