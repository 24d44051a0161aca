#include "can/port.hpp"

#include <errno.h>
#include <poll.h>
#include <time.h>

#include <cstring>

#include "can/port_io.hpp"

#include "can/socketcan.hpp"
#include "can/udp_bus.hpp"

namespace d6::can {

int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

const char *to_string(IoResult r) {
  switch (r) {
    case IoResult::Ok:
      return "ok";
    case IoResult::Timeout:
      return "timeout";
    case IoResult::WouldBlock:
      return "would block";
    case IoResult::Closed:
      return "closed";
    case IoResult::Error:
      return "error";
  }
  return "unknown";
}

bool filters_accept(const std::vector<Filter> &filters, uint32_t id) {
  if (filters.empty()) return true;
  for (const Filter &f : filters) {
    if ((id & f.mask) == (f.id & f.mask)) return true;
  }
  return false;
}

namespace {
/// The URI split and checked (syntax only): scheme "socketcan" or "udp".
struct ParsedUri {
  std::string scheme;
  std::string ifname;
  UdpBusPort::Address udp;
};

ParsedUri parse_uri(const std::string &uri) {
  const auto colon = uri.find(':');
  ParsedUri p;
  p.scheme = uri.substr(0, colon);
  const std::string rest = colon == std::string::npos ? std::string() : uri.substr(colon + 1);
  if (p.scheme == "socketcan" && colon != std::string::npos) {
    // An interface name: 1..15 bytes (IFNAMSIZ - 1), no '/', ':' or white space.
    if (rest.empty() || rest.size() > 15 ||
        rest.find_first_of("/: \t\n") != std::string::npos) {
      throw PortError("bad CAN URI '" + uri + "': expected socketcan:IFNAME", 0, true);
    }
    p.ifname = rest;
    return p;
  }
  if (p.scheme == "udp") {
    try {
      p.udp = UdpBusPort::parse_address(rest);
    } catch (const PortError &e) {
      throw PortError("bad CAN URI '" + uri + "': " + e.what(), 0, true);
    }
    return p;
  }
  throw PortError("bad CAN URI '" + uri + "': expected socketcan:IFNAME or udp:[GROUP][:PORT]", 0,
                  true);
}
}  // namespace

void check_uri(const std::string &uri) {
  (void)parse_uri(uri);
}

std::unique_ptr<Port> open_port(const std::string &uri) {
  const ParsedUri p = parse_uri(uri);
  if (p.scheme == "socketcan") return std::make_unique<SocketCanPort>(p.ifname);
  return std::make_unique<UdpBusPort>(p.udp);
}

}  // namespace d6::can

namespace d6::can::detail {

std::string errno_text(const std::string &what, int err) {
  return what + ": " + std::strerror(err);
}

bool send_would_block(int err) {
  return err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS;
}

bool wait_writable(int fd, int64_t deadline_ns) {
  const int64_t left_ms = (deadline_ns - monotonic_ns()) / 1000000LL;
  if (left_ms <= 0) return false;
  pollfd p{fd, POLLOUT, 0};
  ::poll(&p, 1, static_cast<int>(left_ms));  // errors and EINTR: the caller retries the send
  return true;
}

bool enable_rx_meta(int fd) {
  const int one = 1;
  return setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) == 0 &&
         setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) == 0;
}

int64_t realtime_ns() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<int64_t>(now.tv_sec) * 1000000000LL + now.tv_nsec;
}

RxMeta rx_meta(msghdr &msg, int64_t mono_now) { return rx_meta(msg, mono_now, realtime_ns()); }

RxMeta rx_meta(msghdr &msg, int64_t mono_now, int64_t real_now) {
  RxMeta m;
  m.t_ns = mono_now;
  for (cmsghdr *c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      // The kernel stamps with CLOCK_REALTIME: take the age and subtract it
      // from the monotonic now (a realtime step is at most one wrong age).
      const int64_t age = real_now - (static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec);
      if (age >= 0 && age < 100000000000LL) m.t_ns = mono_now - age;
    } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(uint32_t))) {
      std::memcpy(&m.drops, CMSG_DATA(c), sizeof m.drops);
      m.have_drops = true;
    }
  }
  return m;
}

IoResult wait_readable(int err, const char *call, int fd, int wake_fd, int64_t deadline_ns,
                       std::string &error) {
  if (err == EINTR) return IoResult::Ok;
  if (err != EAGAIN && err != EWOULDBLOCK) {
    error = errno_text(call, err);
    return IoResult::Error;
  }
  int wait_ms = -1;
  if (deadline_ns >= 0) {
    const int64_t left = deadline_ns - monotonic_ns();
    if (left <= 0) return IoResult::Timeout;
    wait_ms = static_cast<int>((left + 999999) / 1000000);
  }
  pollfd p[2] = {{fd, POLLIN, 0}, {wake_fd, POLLIN, 0}};
  if (::poll(p, 2, wait_ms) < 0) {
    if (errno == EINTR) return IoResult::Timeout;
    error = errno_text(std::string(call) + " (poll)", errno);
    return IoResult::Error;
  }
  return IoResult::Ok;
}

}  // namespace d6::can::detail
