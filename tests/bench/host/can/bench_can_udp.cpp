// Round trip of one CAN frame over the udp loopback bus (two ports, an echo
// thread): median and 99th percentile of 2000 round trips after 100 warm-up.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "can/port.hpp"
#include "d6_bench.h"

int main() {
  const std::string uri =
      "udp:239.255.6.250:" + std::to_string(30000 + static_cast<int>(getpid() % 20000));
  std::unique_ptr<d6::can::Port> a, b;
  try {
    a = d6::can::open_port(uri);
    b = d6::can::open_port(uri);
  } catch (const d6::can::PortError &e) {
    std::printf("can_udp_round_trip_us: skipped (%s)\n", e.what());
    return 0;
  }
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    d6::can::TimedFrame tf;
    while (!stop.load()) {
      if (b->receive(tf, 50) == d6::can::IoResult::Ok) {
        tf.frame.id = 0x020;
        b->send(tf.frame);
      }
    }
  });
  const int warmup = 100, n = 2000;
  std::vector<double> rtt;
  rtt.reserve(n);
  int lost = 0;
  for (int i = 0; i < warmup + n; ++i) {
    d6_can_frame_t f{};
    f.id = 0x010;
    f.len = 8;
    f.data[0] = static_cast<uint8_t>(i);
    const int64_t t0 = d6::can::monotonic_ns();
    a->send(f);
    d6::can::TimedFrame tf;
    if (a->receive(tf, 100) != d6::can::IoResult::Ok) {
      ++lost;
      continue;
    }
    if (i >= warmup) rtt.push_back(static_cast<double>(tf.t_ns - t0) * 1e-3);
  }
  stop = true;
  echo.join();
  std::vector<double> sorted = rtt;
  std::sort(sorted.begin(), sorted.end());
  const double p99 = sorted.empty() ? 0.0 : sorted[sorted.size() * 99 / 100];
  std::printf(
      "can_udp_round_trip_us: %.1f us (median of %zu round trips, 8-byte frame, loopback)\n",
      d6_bench_median(rtt.data(), static_cast<int>(rtt.size())), rtt.size());
  std::printf("can_udp_round_trip_p99_us: %.1f us (of %zu round trips; %d lost)\n", p99, rtt.size(),
              lost);
  return 0;
}
