#include "runtime/bus.hpp"

#include <poll.h>

#include "runtime/clock.hpp"

namespace d6::rt {

int64_t Bus::rx_now_ns() { return now_ns(); }

Bus::Bus(const std::string &url) : url_(url), lcm_(url) {
  if (!lcm_.good()) {
    std::string why = "cannot open the LCM bus '" + url + "'";
    if (url.rfind("udpm://", 0) == 0 || url.empty())
      why += ": udpm needs a multicast route on loopback (as root: ip route add 239.0.0.0/8 dev lo src 127.0.0.1; "
             "scripts/setup adds it)";
    throw BusError(why);
  }
}

int Bus::handle(int timeout_ms) {
  dispatched_ = 0;
  pollfd p{};
  p.fd = lcm_.getFileno();
  p.events = POLLIN;
  int wait = timeout_ms;
  for (;;) {
    const int r = ::poll(&p, 1, wait);
    if (r < 0) return errno == EINTR ? dispatched_ : -1;
    if (r == 0) return dispatched_;
    if (lcm_.handle() != 0) return -1;
    wait = 0;  // drain what is queued, then return
  }
}

uint64_t Bus::malformed_total() const {
  uint64_t n = 0;
  for (const auto &kv : stats_) n += kv.second.malformed;
  return n;
}
uint64_t Bus::received_total() const {
  uint64_t n = 0;
  for (const auto &kv : stats_) n += kv.second.received;
  return n;
}

}  // namespace d6::rt
