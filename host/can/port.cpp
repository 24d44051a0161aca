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

std::unique_ptr<Port> open_port(const std::string &uri) {
  const auto colon = uri.find(':');
  const std::string scheme = uri.substr(0, colon);
  const std::string rest = colon == std::string::npos ? std::string() : uri.substr(colon + 1);
  if (scheme == "socketcan") {
    if (rest.empty()) throw PortError("bad CAN URI '" + uri + "': expected socketcan:IFNAME", 0);
    return std::make_unique<SocketCanPort>(rest);
  }
  if (scheme == "udp") return std::make_unique<UdpBusPort>(UdpBusPort::parse_address(rest));
  throw PortError("bad CAN URI '" + uri + "': expected socketcan:IFNAME or udp:[GROUP][:PORT]", 0);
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
