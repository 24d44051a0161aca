#include "runtime/loop.hpp"

#include <cerrno>
#include <ctime>
#include <stdexcept>

#include "runtime/clock.hpp"

namespace d6::rt {

PeriodicLoop::PeriodicLoop(int64_t period_ns) : period_ns_(period_ns), next_ns_(now_ns() + period_ns) {
  if (period_ns <= 0) throw std::invalid_argument("PeriodicLoop: period must be > 0");
}

int64_t PeriodicLoop::wait_next() {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(next_ns_ / 1000000000LL);
  ts.tv_nsec = static_cast<long>(next_ns_ % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  const int64_t woke = now_ns();
  const int64_t scheduled = next_ns_;
  const int64_t late = woke - scheduled;
  jitter_.add(late);
  ++ticks_;
  next_ns_ += period_ns_;
  if (late > period_ns_) {
    const int64_t skipped = late / period_ns_;
    misses_ += static_cast<uint64_t>(skipped);
    next_ns_ += skipped * period_ns_;
  }
  return scheduled;
}

}  // namespace d6::rt
