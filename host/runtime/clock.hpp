#pragma once
/// @file clock.hpp
/// The one clock of the runtime: CLOCK_MONOTONIC in nanoseconds, as every LCM
/// message carries it (t_ns, source_time_ns).
#include <cstdint>
#include <ctime>

namespace d6::rt {

inline int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace d6::rt
