// armd's fr3 driver (host/arm/fr3_driver.hpp) against the in-test FCI peer:
// connect and read the state, guarded targets at 250 Hz followed, a reflex
// reported as kFaultArm by name with no further command, reset() recovers
// (AutomaticErrorRecovery) and drives again, e-stop holds, no robot ->
// not connected, and the registry entry (`--driver fr3 --host`).
#include <string>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "arm/fr3_driver.hpp"
#include "cmocka.hpp"
#include "fci_peer.hpp"  // uses cmocka asserts

using namespace d6::arm;
using fr3_test::Peer;

namespace {
int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

Fr3DriverParams params(const Peer &p) {
  Fr3DriverParams d;
  d.host = "127.0.0.1";
  d.port = p.port;
  d.link_timeout_ms = 200;
  return d;
}

/// Runs armd-like 250 Hz cycles for `ms`, sending `target` (nullptr: none).
bool run(Fr3Driver &d, int ms, const ArmTarget *target, ArmReading &out) {
  bool ok = true;
  for (int i = 0; i < ms / 4; ++i) {
    ok = d.cycle(now_ns(), target, nullptr, out);
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  return ok;
}

void test_follows_targets_reflex_reset(void **) {
  Peer p;
  p.start();
  Fr3Driver d(params(p));
  assert_true(d.connect());
  ArmReading r;
  assert_true(run(d, 100, nullptr, r));
  assert_true(d.status().ok());
  // The peer's pose: x 0.3, z 0.5, flange pointing down (roll pi).
  assert_true(std::fabs(r.flange_pose[0] - 0.3) < 1e-6 && std::fabs(r.flange_pose[2] - 0.5) < 1e-6);
  ArmTarget t;
  t.flange_pose = r.flange_pose;
  t.flange_pose[1] += 0.02;
  t.seq = 7;
  assert_true(run(d, 800, &t, r));
  assert_true(std::fabs(r.flange_pose[1] - 0.02) < 1e-4);
  assert_int_equal(r.command_seq_applied, 7);
  // A reflex in the robot state: the arm's fault, by name; no more commands.
  p.set_error_bit = 19;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  assert_false(run(d, 40, &t, r));
  DriverStatus s = d.status();
  assert_int_equal(s.fault_code, kFaultArm);
  assert_non_null(std::strstr(s.fault_text.c_str(), "cartesian_motion_generator_velocity_discontinuity"));
  size_t n;
  {
    std::lock_guard<std::mutex> g(p.mu);
    n = p.commands.size();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  {
    std::lock_guard<std::mutex> g(p.mu);
    assert_int_equal(p.commands.size(), n);
  }
  if (!d.reset()) fail_msg("reset: %s", d.status().fault_text.c_str());
  assert_int_equal(p.recoveries.load(), 1);
  assert_true(run(d, 100, nullptr, r));
  assert_true(d.status().ok());
  // E-stop: targets ignored, the arm holds.
  d.estop();
  ArmTarget far = t;
  far.flange_pose[1] += 0.05;
  run(d, 300, &far, r);
  assert_true(std::fabs(r.flange_pose[1] - 0.02) < 1e-3);
  assert_true(d.reset());
}

void test_no_robot(void **) {
  Fr3DriverParams pr;
  pr.host = "127.0.0.1";
  pr.port = 1;
  pr.timeout_ms = 200;
  Fr3Driver d(pr);
  assert_false(d.connect());
  assert_int_equal(d.status().fault_code, kFaultNotConnected);
  ArmReading r;
  assert_false(d.cycle(now_ns(), nullptr, nullptr, r));
}

void test_registry_entry(void **) {
  const DriverInfo *i = find_driver("fr3");
  assert_non_null(i);
  // armd's generic --host sets driver.<name>.host: the entry must have that key.
  assert_true(std::string(i->defaults_yaml).find("host:") != std::string::npos);
}
}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_follows_targets_reflex_reset),
      cmocka_unit_test(test_no_robot),
      cmocka_unit_test(test_registry_entry),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
