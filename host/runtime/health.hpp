#pragma once
/// @file health.hpp
/// The counters every process reports, and their 1 Hz node_health_t message.
#include <unistd.h>

#include <cstdint>
#include <string>

#include "d6lcm/node_health_t.hpp"
#include "runtime/bus.hpp"

namespace d6::rt {

struct HealthCounters {
  uint64_t received = 0;
  uint64_t lost = 0;
  uint64_t invalid = 0;
  uint64_t late = 0;
  uint64_t deadline_misses = 0;
  double period_jitter_p99_us = 0.0;
};

class HealthPublisher {
 public:
  HealthPublisher(Bus &bus, std::string node, std::string channel = "HEALTH", int64_t period_ns = 1000000000LL)
      : bus_(bus), node_(std::move(node)), channel_(std::move(channel)), period_ns_(period_ns) {}
  /// Publishes when a period has passed since the last one (or force). Returns true when sent.
  bool maybe_publish(int64_t now_ns, const HealthCounters &c, int8_t state, const std::string &detail,
                     bool force = false) {
    if (!force && last_ns_ != 0 && now_ns - last_ns_ < period_ns_) return false;
    last_ns_ = now_ns;
    d6lcm::node_health_t m;
    m.t_ns = now_ns;
    m.node = node_;
    m.pid = static_cast<int32_t>(getpid());
    m.state = state;
    m.received = static_cast<int64_t>(c.received);
    m.lost = static_cast<int64_t>(c.lost);
    m.invalid = static_cast<int64_t>(c.invalid);
    m.late = static_cast<int64_t>(c.late);
    m.deadline_misses = static_cast<int64_t>(c.deadline_misses);
    m.period_jitter_p99_us = c.period_jitter_p99_us;
    m.detail = detail;
    bus_.publish(channel_, m);
    return true;
  }

 private:
  Bus &bus_;
  std::string node_;
  std::string channel_;
  int64_t period_ns_;
  int64_t last_ns_ = 0;
};

}  // namespace d6::rt
