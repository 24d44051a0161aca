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
  /// For a caller that waits by itself (e.g. ppoll() on its buses until
  /// next_ns()): the scheduled time of the next tick.
  int64_t next_ns() const { return next_ns_; }
  /// Accounts the tick the caller woke for at woke_ns (>= next_ns()), with the
  /// same jitter and deadline-miss rules as wait_next(); returns its scheduled time.
  int64_t tick(int64_t woke_ns);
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
