// The native client's run of the peer test's call sequence (check_sdk.py runs
// the same calls through the official SDK): version, clean error, clean warn,
// motion enable, servo mode, ready state, get position, N servo-Cartesian
// targets stepping +x from a fixed start pose, get position. Prints how many
// targets a limit acted on and "final x y z roll pitch yaw".
#include "lite6/client.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

namespace l6 = d6::lite6;

int main(int argc, char **argv) {
  l6::Options o;
  int steps = 100;
  double step_mm = 0.25, rate_hz = 100.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--host") o.host = v;
    else if (k == "--cmd-port") o.cmd_port = static_cast<uint16_t>(std::atoi(v.c_str()));
    else if (k == "--report-port") o.report_port = static_cast<uint16_t>(std::atoi(v.c_str()));
    else if (k == "--steps") steps = std::atoi(v.c_str());
    else if (k == "--step-mm") step_mm = std::atof(v.c_str());
    else if (k == "--rate-hz") rate_hz = std::atof(v.c_str());
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  o.limits.f_c_hz = rate_hz;
  o.cmd_timeout_ms = 1000;  // a loaded test machine; the SDK waits longer still
  o.report_timeout_ms = 1000;
  l6::Client c(o);
  auto fail = [&](const char *what) {
    std::fprintf(stderr, "lite6_native_seq: %s failed: %s: %s\n", what, l6::fault_name(c.fault()), c.fault_text().c_str());
    return 1;
  };
  if (!c.connect()) return fail("connect");
  std::printf("version %s\n", c.version().raw.c_str());
  if (!c.clean_error()) return fail("clean_error");
  if (!c.clean_warn()) return fail("clean_warn");
  if (!c.motion_enable(true)) return fail("motion_enable");
  if (!c.set_mode(l6::kModeServo)) return fail("set_mode");
  if (!c.set_state(0)) return fail("set_state");
  for (int i = 0; i < 100 && !(c.has_report() && c.report().mode == 1 && c.report().state == 2); ++i) c.poll(10);
  std::array<float, 6> p0{};
  if (!c.get_position(&p0)) return fail("get_position");
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    c.poll(0);
    std::array<double, 6> t{};
    // The peer test's start pose (check_sdk.py START), stepped in x.
    const std::array<double, 6> start{250.0, 0.0, 200.0, M_PI, 0.0, 0.0};
    for (size_t k = 0; k < 6; ++k) t[k] = start[k];
    t[0] += step_mm * (i + 1);
    if (!c.servo_cartesian(t)) return fail("servo_cartesian");
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  std::array<float, 6> p1{};
  if (!c.get_position(&p1)) return fail("get_position");
  std::printf("clamped %llu\n", static_cast<unsigned long long>(c.clamped_steps()));
  std::printf("final %.3f %.3f %.3f %.6f %.6f %.6f\n", p1[0], p1[1], p1[2], p1[3], p1[4], p1[5]);
  return 0;
}
