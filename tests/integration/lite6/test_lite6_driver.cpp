// armd's Lite6 driver (host/arm/lite6/lite6_driver.hpp) against lite6-emu on
// free loopback ports: project-frame targets move the emulated arm, readings
// come back in the project frame with a twist, a controller error is reported
// as kFaultArm with its code and stops commanding until reset(), an e-stop
// sends nothing, and a gripper position target drives the tool outputs.
#include "lite6/lite6_driver.hpp"
#include "lite6_emu_process.hpp"
#include "runtime/config.hpp"

#include <sstream>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include "cmocka.hpp"  // last: its fail() macro clashes with <ios>

using namespace d6::arm;

static std::string emu_path() {
  const char *b = getenv("D6_BIN_DIR");
  return std::string(b ? b : "build/bin") + "/lite6-emu";
}

static int64_t mono_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Runs `cycles` f_c cycles (250 Hz) with the target and gripper given; returns cycles that returned true.
static int run(Lite6Driver &d, const ArmTarget *t, const GripperTarget *g, int cycles, ArmReading &r) {
  int ok = 0;
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < cycles; ++i) {
    ok += d.cycle(mono_ns(), t, g, r);
    next += std::chrono::microseconds(4000);
    std::this_thread::sleep_until(next);
  }
  return ok;
}

static Lite6DriverParams params(const Lite6EmuProcess &e) {
  Lite6DriverParams p;
  p.client.cmd_port = static_cast<uint16_t>(e.port("cmd"));
  p.client.report_port = static_cast<uint16_t>(e.port("real"));
  p.client.cmd_timeout_ms = 1000;
  p.client.report_timeout_ms = 1000;
  return p;
}

static void test_driver(void **) {
  Lite6EmuProcess emu(emu_path(), {"--inject-error", "31", "--inject-after", "150"});
  if (!emu.ok()) fail_msg("lite6-emu: %s", emu.why().c_str());
  Lite6Driver d(params(emu));
  assert_true(d.connect());
  assert_true(d.status().ok());
  ArmReading r;
  run(d, nullptr, nullptr, 10, r);
  // The emulator starts at 250, 0, 200 mm, tool down (roll π).
  assert_true(std::fabs(r.flange_pose[0] - 0.25) < 1e-6 && std::fabs(r.flange_pose[2] - 0.2) < 1e-6);
  assert_true(std::fabs(std::fabs(r.flange_pose[3]) - M_PI) < 1e-6);
  ArmTarget t;
  t.flange_pose = r.flange_pose;
  t.flange_pose[1] += 0.03;  // 30 mm in y, approached in clamped steps
  t.seq = 1;
  GripperTarget g;
  g.mode = 1;
  g.position_m = 0.02;
  assert_int_equal(run(d, &t, &g, 100, r), 100);
  assert_true(r.flange_twist[1] > 0.01);  // moving in +y
  assert_true(std::isfinite(r.flange_twist[3]) && std::fabs(r.flange_twist[3]) < 1e-3);
  run(d, &t, &g, 60, r);  // the 150th target raises error 31
  assert_false(d.cycle(mono_ns(), &t, &g, r));
  assert_int_equal(d.status().fault_code, kFaultArm);
  assert_non_null(strstr(d.status().fault_text.c_str(), "arm error 31"));
  assert_true(d.reset());
  assert_true(d.status().ok());
  assert_true(run(d, &t, &g, 150, r) == 150);
  assert_true(std::fabs(r.flange_pose[1] - t.flange_pose[1]) < 1e-3);  // arrived
  d.estop();
  const int before = static_cast<int>(d.client().report_packets());
  assert_true(run(d, &t, &g, 25, r) == 25);  // readings go on, no targets
  assert_true(static_cast<int>(d.client().report_packets()) > before);
  assert_int_equal(emu.stop(), 0);
  assert_true(emu.summary_num("tool_do") == 1);  // open
  assert_true(emu.summary_num("state") == 4);    // e-stopped
  assert_true(emu.summary_num("max_target_offset_mm") <= 8.0 + 1e-3);
}

/// The registry entry: its defaults build a driver; out-of-range keys are named.
static void test_driver_info(void **) {
  const DriverInfo info = lite6_driver_info();
  assert_string_equal(info.name.c_str(), "lite6");
  std::string yaml = "driver:\n  lite6:\n";
  std::istringstream in(info.defaults_yaml);
  for (std::string line; std::getline(in, line);) yaml += "    " + line + "\n";
  d6::rt::Config cfg(yaml);
  assert_non_null(info.make(cfg).get());
  cfg.set("driver.lite6.max_step_mm=12");
  try {
    info.make(cfg);
    fail_msg("max_step_mm 12 accepted");
  } catch (const d6::rt::ConfigError &e) {
    assert_non_null(strstr(e.what(), "driver.lite6.max_step_mm"));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_driver), cmocka_unit_test(test_driver_info)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
