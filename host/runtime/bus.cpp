#include "runtime/bus.hpp"

#include <sys/epoll.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "runtime/clock.hpp"

namespace d6::rt {

int64_t Bus::arrival_ns(int64_t recv_utime) {
  const int64_t mono = now_ns();
  if (recv_utime <= 0 || recv_utime > INT64_MAX / 1000) return mono;
  timespec rt{};
  ::clock_gettime(CLOCK_REALTIME, &rt);
  const int64_t real = static_cast<int64_t>(rt.tv_sec) * 1000000000LL + rt.tv_nsec;
  const int64_t age = real - recv_utime * 1000;  // how long ago it arrived
  if (age < 0 || age > 1000000000LL) return mono;
  return mono - age;
}

int lane_of(std::string_view channel) {
  const size_t dot = channel.rfind('.');
  const std::string_view base = dot == std::string_view::npos ? channel : channel.substr(dot + 1);
  const std::string_view prefix = dot == std::string_view::npos ? std::string_view() : channel.substr(0, dot + 1);
  int slot = 0;
  if (base == "DELTA6_SAMPLE")
    slot = 1;
  else if (base == "SIM_TRUTH")
    slot = 2;
  else if (base == "ARM_STATE" || base == "GRIPPER_STATE")
    slot = 3;
  else if (base == "ARM_COMMAND" || base == "GRIPPER_COMMAND")
    slot = 4;
  if (slot == 0) return 0;
  return (!prefix.empty() && prefix[0] == 'F') ? slot + 4 : slot;
}

namespace {

constexpr std::string_view kUdpm = "udpm://";

// url without its lanes= option; *value gets the option's value ("" if none).
std::string strip_lanes(const std::string &url, std::string *value) {
  value->clear();
  const size_t q = url.find('?');
  if (q == std::string::npos) return url;
  std::string kept;
  size_t at = q + 1;
  while (at <= url.size()) {
    size_t amp = url.find('&', at);
    if (amp == std::string::npos) amp = url.size();
    const std::string opt = url.substr(at, amp - at);
    if (opt.compare(0, 6, "lanes=") == 0)
      *value = opt.substr(6);
    else if (!opt.empty())
      kept += (kept.empty() ? "" : "&") + opt;
    at = amp + 1;
  }
  return url.substr(0, q) + (kept.empty() ? "" : "?" + kept);
}

}  // namespace

bool lanes_enabled(const std::string &url) {
  std::string v;
  strip_lanes(url, &v);
  if (!v.empty() && v != "on" && v != "off")
    throw BusError("the LCM URL '" + url + "': lanes=" + v + " (expected on or off)");
  return url.compare(0, kUdpm.size(), kUdpm) == 0 && v != "off";
}

std::string lane_url(const std::string &url, int lane) {
  if (lane < 0 || lane >= kLanes) throw BusError("lane " + std::to_string(lane) + " out of range");
  std::string v;
  const std::string base = strip_lanes(url, &v);
  if (!lanes_enabled(url)) return base;
  const size_t q = base.find('?', kUdpm.size());
  const std::string addr = base.substr(kUdpm.size(), q == std::string::npos ? std::string::npos : q - kUdpm.size());
  const std::string opts = q == std::string::npos ? std::string() : base.substr(q);
  const size_t colon = addr.rfind(':');
  std::string host = addr;
  long port = 7667;  // LCM's default
  if (colon != std::string::npos) {
    host = addr.substr(0, colon);
    const std::string p = addr.substr(colon + 1);
    char *end = nullptr;
    errno = 0;
    port = std::strtol(p.c_str(), &end, 10);
    if (p.empty() || *end != '\0' || errno != 0 || port < 1 || port > 65535)
      throw BusError("the LCM URL '" + url + "' has no valid port");
  }
  if (host.empty()) host = "239.255.76.67";
  if (port + lane > 65535)
    throw BusError("the LCM URL '" + url + "': port + " + std::to_string(kLanes - 1) + " (its lanes) exceeds 65535");
  return std::string(kUdpm) + host + ":" + std::to_string(port + lane) + opts;
}

Bus::Bus(const std::string &url) : url_(url), udpm_(lanes_enabled(url)) {
  lane_url(url_, kLanes - 1);  // every lane's port is valid
  epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  if (epoll_fd_ < 0) throw BusError(std::string("epoll_create1: ") + std::strerror(errno));
  try {
    lane("");
  } catch (...) {
    ::close(epoll_fd_);
    throw;
  }
}

Bus::~Bus() {
  if (epoll_fd_ >= 0) ::close(epoll_fd_);
}

lcm::LCM &Bus::lane(const std::string &channel) {
  const int k = udpm_ ? lane_of(channel) : 0;
  if (!lanes_[k]) {
    const std::string u = lane_url(url_, k);
    auto l = std::make_unique<lcm::LCM>(u);
    if (!l->good()) {
      std::string why = "cannot open the LCM bus '" + u + "'";
      if (u.compare(0, kUdpm.size(), kUdpm) == 0 || url_.empty())
        why += ": udpm needs a multicast route on loopback (as root: ip route add 239.0.0.0/8 dev lo src 127.0.0.1; "
               "scripts/setup adds it)";
      throw BusError(why);
    }
    lanes_[k] = std::move(l);
  }
  return *lanes_[k];
}

void Bus::watch(lcm::LCM &l) {
  for (int k = 0; k < kLanes; ++k) {
    if (lanes_[k].get() != &l || watched_[k]) continue;
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.u32 = static_cast<uint32_t>(k);
    if (::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, l.getFileno(), &ev) != 0)
      throw BusError(std::string("epoll_ctl: ") + std::strerror(errno));
    watched_[k] = true;
  }
}

int Bus::handle(int timeout_ms) {
  dispatched_ = 0;
  epoll_event ev[kLanes];
  int wait = timeout_ms;
  for (;;) {
    const int n = ::epoll_wait(epoll_fd_, ev, kLanes, wait);
    if (n < 0) return errno == EINTR ? dispatched_ : -1;
    if (n == 0) return dispatched_;
    for (int i = 0; i < n; ++i)
      if (lanes_[ev[i].data.u32]->handle() != 0) return -1;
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
