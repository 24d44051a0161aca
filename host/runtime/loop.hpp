#pragma once
/// @file loop.hpp
/// A periodic loop on CLOCK_MONOTONIC with absolute wake-ups
/// (clock_nanosleep TIMER_ABSTIME), so periods don't drift. Measures the wake
/// jitter (actual − scheduled) and counts deadline misses: a tick that wakes
/// more than one period late is a miss, and the missed ticks are skipped
/// (never run in a burst).
#include <cstdint>

#include "runtime/stats.hpp"

namespace d6::rt {

class PeriodicLoop {
 public:
  explicit PeriodicLoop(int64_t period_ns);
  /// Sleeps until the next tick; returns the tick's scheduled time (ns).
  int64_t wait_next();
  int64_t period_ns() const { return period_ns_; }
  const Histogram &jitter() const { return jitter_; }
  uint64_t deadline_misses() const { return misses_; }
  uint64_t ticks() const { return ticks_; }

 private:
  int64_t period_ns_;
  int64_t next_ns_;
  Histogram jitter_;
  uint64_t misses_ = 0;
  uint64_t ticks_ = 0;
};

}  // namespace d6::rt
