// Command round trip of the native Lite6 client against lite6-emu (free
// loopback ports): get_state (register 13) and a servo-Cartesian target
// (register 30) at the reported pose. Prints p50 / p99 in µs, each the median
// over RUNS runs of N requests.
#include "lite6/client.hpp"
#include "lite6_emu_process.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace l6 = d6::lite6;
using Clock = std::chrono::steady_clock;

static double pct(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}
static double median(std::vector<double> v) { return pct(std::move(v), 0.5); }

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: lite6-rtt PATH/lite6-emu\n");
    return 2;
  }
  Lite6EmuProcess emu(argv[1], {});
  if (!emu.ok()) {
    std::fprintf(stderr, "lite6-rtt: %s\n", emu.why().c_str());
    return 1;
  }
  l6::Options o;
  o.cmd_port = static_cast<uint16_t>(emu.port("cmd"));
  o.report_port = static_cast<uint16_t>(emu.port("real"));
  o.cmd_timeout_ms = 1000;
  o.report_timeout_ms = 1000;
  l6::Client c(o);
  if (!c.connect() || !c.start_servo()) {
    std::fprintf(stderr, "lite6-rtt: %s: %s\n", l6::fault_name(c.fault()), c.fault_text().c_str());
    return 1;
  }
  constexpr int kRuns = 5, kN = 2000;
  std::vector<double> p50[2], p99[2];
  for (int run = 0; run < kRuns; ++run) {
    for (int kind = 0; kind < 2; ++kind) {
      std::vector<double> us;
      us.reserve(kN);
      for (int i = 0; i < kN; ++i) {
        c.poll(0);
        std::array<double, 6> here{};
        for (size_t k = 0; k < 6; ++k) here[k] = c.report().pose_mm_rad[k];
        const auto t0 = Clock::now();
        uint8_t s = 0;
        const bool ok = kind == 0 ? c.get_state(&s) : c.servo_cartesian(here);
        const auto t1 = Clock::now();
        if (!ok) {
          std::fprintf(stderr, "lite6-rtt: %s: %s\n", l6::fault_name(c.fault()), c.fault_text().c_str());
          return 1;
        }
        us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
      p50[kind].push_back(pct(us, 0.50));
      p99[kind].push_back(pct(us, 0.99));
    }
  }
  c.close();
  emu.stop();
  const char *names[2] = {"lite6_cmd_round_trip", "lite6_servo_round_trip"};
  const char *what[2] = {"get_state", "servo-Cartesian"};
  for (int k = 0; k < 2; ++k) {
    std::printf("%s_p50_us: %.1f us (median of %d runs of %d %s requests, native client vs lite6-emu on loopback)\n",
                names[k], median(p50[k]), kRuns, kN, what[k]);
    std::printf("%s_p99_us: %.1f us (median of %d runs of %d %s requests)\n", names[k], median(p99[k]), kRuns, kN,
                what[k]);
  }
  return 0;
}
