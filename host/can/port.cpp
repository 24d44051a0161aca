#include "can/port.hpp"

#include <time.h>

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
