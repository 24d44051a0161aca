// The native Lite6 client against build/bin/lite6-emu on free loopback ports:
// following with clamped steps, a controller error mid-motion (clear error,
// stopped arm, no further command, recovery without a jump), bad report
// packets (wrong size field, out-of-range state/mode, non-finite pose,
// truncation) and the report socket's reconnection, a lost controller, e-stop,
// keepalive, the gripper outputs, and a controller that is not a Lite6.
#include "lite6/client.hpp"
#include "lite6_emu_process.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include "cmocka.hpp"  // last: its fail() macro clashes with <ios>

namespace l6 = d6::lite6;
using Clock = std::chrono::steady_clock;

static std::string emu_path() {
  const char *b = getenv("D6_BIN_DIR");
  return std::string(b ? b : "build/bin") + "/lite6-emu";
}

static l6::Options options(const Lite6EmuProcess &e) {
  l6::Options o;
  o.cmd_port = static_cast<uint16_t>(e.port("cmd"));
  o.report_port = static_cast<uint16_t>(e.port("real"));
  o.limits.f_c_hz = 250.0;
  // Generous bounds: the machine running the tests may be loaded (the
  // timeouts themselves are tested in test_controller_lost).
  o.cmd_timeout_ms = 3000;
  o.report_timeout_ms = 3000;
  return o;
}

/// A client call that must succeed; on failure the client's fault says why.
#define CHECK_OK(c, call)                                                                                   \
  do {                                                                                                      \
    if (!(call)) fail_msg("%s failed: %s: %s", #call, l6::fault_name((c).fault()), (c).fault_text().c_str()); \
  } while (0)

#define START_EMU(name, ...)                                  \
  Lite6EmuProcess name(emu_path(), {__VA_ARGS__});            \
  if (!name.ok()) fail_msg("lite6-emu: %s", name.why().c_str())

static double dist3(const std::array<double, 6> &a, const std::array<float, 6> &b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

static std::array<double, 6> pose_of(const l6::Client &c) {
  std::array<double, 6> p{};
  for (size_t i = 0; i < 6; ++i) p[i] = c.report().pose_mm_rad[i];
  return p;
}

/// Streams targets toward goal at 250 Hz for `seconds` or until a send fails.
/// Returns the number of targets sent; checks each against the limits.
static int stream(l6::Client &c, const std::array<double, 6> &goal, double seconds, bool expect_ok = true) {
  const auto period = std::chrono::microseconds(4000);
  auto next = Clock::now();
  const auto end = next + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  int sent = 0;
  std::array<double, 6> prev{};
  bool have_prev = false;
  while (Clock::now() < end) {
    c.poll(0);
    const std::array<float, 6> cur = c.report().pose_mm_rad;
    l6::StepResult r;
    const bool ok = c.servo_cartesian(goal, &r);
    if (r.sent) {
      ++sent;
      // each target within max_step of the reported pose, and within v_max/f_c of the previous one
      assert_true(dist3(r.pose_mm_rad, cur) <= 8.0 + 1e-6);
      if (have_prev) {
        std::array<float, 6> pf{};
        for (size_t i = 0; i < 6; ++i) pf[i] = static_cast<float>(prev[i]);
        assert_true(dist3(r.pose_mm_rad, pf) <= 500.0 / 250.0 + 1e-3);
      }
      prev = r.pose_mm_rad;
      have_prev = true;
    }
    if (!ok) {
      if (expect_ok) fail_msg("servo_cartesian: %s: %s", l6::fault_name(c.fault()), c.fault_text().c_str());
      break;
    }
    next += period;
    std::this_thread::sleep_until(next);
  }
  return sent;
}

static void test_follow_with_clamped_steps(void **) {
  START_EMU(emu);
  l6::Client c(options(emu));
  CHECK_OK(c, c.connect());
  assert_int_equal(c.version().type, l6::kLite6Type);
  CHECK_OK(c, c.start_servo());
  const auto p0 = pose_of(c);
  auto goal = p0;
  goal[0] += 60.0;  // 60 mm away: every step is limited
  // A non-finite target is refused without a send and without a fault.
  auto bad = goal;
  bad[1] = std::nan("");
  l6::StepResult r;
  assert_false(c.servo_cartesian(bad, &r));
  assert_false(r.sent);
  assert_int_equal(static_cast<int>(c.fault()), static_cast<int>(l6::Fault::kNone));
  const int sent = stream(c, goal, 1.5);
  assert_true(sent > 100);  // 375 at 250 Hz on an idle machine
  assert_true(c.clamped_steps() > 20);
  c.poll(300);
  assert_true(std::fabs(c.report().pose_mm_rad[0] - goal[0]) < 1.0);  // arrived
  assert_int_equal(static_cast<int>(c.fault()), static_cast<int>(l6::Fault::kNone));
  c.close();
  assert_int_equal(emu.stop(), 0);
  assert_true(emu.summary_num("servo_accepted") == sent);
  assert_true(emu.summary_num("error") == 0);
  assert_true(emu.summary_num("max_target_step_mm") <= 2.0 + 1e-3);
  assert_true(emu.summary_num("max_target_offset_mm") <= 10.0 + 1e-3);
}

static void test_controller_error_mid_motion(void **) {
  START_EMU(emu, "--inject-error", "31", "--inject-after", "60");
  l6::Client c(options(emu));
  CHECK_OK(c, c.connect());
  CHECK_OK(c, c.start_servo());
  auto goal = pose_of(c);
  goal[1] += 40.0;
  const int sent = stream(c, goal, 1.0, false);
  assert_int_equal(sent, 60);  // the 60th got the error bit: nothing after it
  assert_int_equal(static_cast<int>(c.fault()), static_cast<int>(l6::Fault::kController));
  assert_int_equal(c.fault_code(), 31);
  assert_non_null(strstr(c.fault_text().c_str(), "collision"));
  // No further command while the fault is latched.
  l6::StepResult r;
  assert_false(c.servo_cartesian(goal, &r));
  assert_false(r.sent);
  // The arm stops: two reports 200 ms apart, after it settled, agree.
  c.poll(500);
  const auto a = c.report().pose_mm_rad;
  c.poll(200);
  const auto b = c.report().pose_mm_rad;
  assert_true(std::fabs(a[1] - b[1]) < 0.05);
  assert_int_equal(c.report().state, l6::kStateStopped);
  // Recovery on request, then motion resumes from the reported pose: no jump.
  CHECK_OK(c, c.recover());
  const auto here = c.report().pose_mm_rad;
  assert_true(c.servo_cartesian(goal, &r));
  assert_true(dist3(r.pose_mm_rad, here) <= 2.0 + 1e-3);
  stream(c, goal, 0.5);
  c.close();
  assert_int_equal(emu.stop(), 0);
  assert_true(emu.summary_num("error") == 0);
  assert_true(emu.summary_num("max_target_offset_mm") <= 10.0 + 1e-3);
}

static void test_servo_limit_error_60(void **) {
  // The emulated controller's limit is tighter than the client's: error 60.
  START_EMU(emu, "--max-step-mm", "1.0");
  l6::Client c(options(emu));
  CHECK_OK(c, c.connect());
  CHECK_OK(c, c.start_servo());
  auto goal = pose_of(c);
  goal[2] += 50.0;
  stream(c, goal, 1.0, false);
  assert_int_equal(static_cast<int>(c.fault()), static_cast<int>(l6::Fault::kController));
  assert_int_equal(c.fault_code(), 60);
  assert_non_null(strstr(c.fault_text().c_str(), "servo"));
  c.close();
  emu.stop();
}

static void check_report_fault(const char *kind, const char *words) {
  START_EMU(emu, "--report-fault", kind, "--report-fault-after", "40");
  l6::Client c(options(emu));
  CHECK_OK(c, c.connect());
  CHECK_OK(c, c.start_servo());
  auto goal = pose_of(c);
  goal[0] -= 30.0;
  const int sent = stream(c, goal, 1.5, false);
  assert_int_equal(static_cast<int>(c.fault()), static_cast<int>(l6::Fault::kReport));
  if (!strstr(c.fault_text().c_str(), words)) fail_msg("%s: fault text '%s' lacks '%s'", kind, c.fault_text().c_str(), words);
  l6::StepResult r;
  assert_false(c.servo_cartesian(goal, &r));
  assert_false(r.sent);
  // The report socket reconnects and brings fresh packets; recovery resumes motion.
  assert_true(c.report_reconnects() >= 1);
  bool fresh = false;
  for (int i = 0; i < 100 && !fresh; ++i) fresh = c.poll(10);
  assert_true(fresh);
  CHECK_OK(c, c.recover());
  const int more = stream(c, goal, 0.3);
  assert_true(more > 10);
  c.close();
  assert_int_equal(emu.stop(), 0);
  assert_true(emu.summary_num("servo_accepted") == sent + more);
  assert_true(emu.summary_num("max_target_offset_mm") <= 10.0 + 1e-3);
}

static void test_report_wrong_size(void **) { check_report_fault("wrong-size", "size field"); }
static void test_report_bad_state(void **) { check_report_fault("bad-state", "state 12 out of range"); }
static void test_report_bad_mode(void **) { check_report_fault("bad-mode", "mode 12 out of range"); }
static void test_report_nan(void **) { check_report_fault("nan", "not finite"); }
static void test_report_truncated(void **) { check_report_fault("truncate", "truncated"); }

static void test_controller_lost(void **) {
  START_EMU(emu);
  l6::Options o = options(emu);
  o.report_timeout_ms = 1000;
  l6::Client c(o);
  CHECK_OK(c, c.connect());
  CHECK_OK(c, c.start_servo());
  emu.stop(SIGKILL);
  for (int i = 0; i < 150; ++i) c.poll(10);  // the f_c loop keeps polling
  assert_int_equal(static_cast<int>(c.fault()), static_cast<int>(l6::Fault::kReportLost));
  assert_non_null(strstr(c.fault_text().c_str(), "no report packet within 1000 ms"));
  l6::StepResult r;
  assert_false(c.servo_cartesian(pose_of(c), &r));
  assert_false(r.sent);
  assert_false(c.recover());  // nothing to recover to
}

static void test_estop_keepalive_gripper(void **) {
  START_EMU(emu);
  l6::Options o = options(emu);
  o.keepalive_s = 0.1;
  l6::Client c(o);
  CHECK_OK(c, c.connect());
  CHECK_OK(c, c.start_servo());
  // keepalive: an idle command socket gets get_state requests
  const size_t before = emu.captured_registers().size();
  for (int i = 0; i < 40; ++i) c.poll(10);
  const auto regs = emu.captured_registers();
  int keepalives = 0;
  for (size_t i = before; i < regs.size(); ++i) keepalives += regs[i] == l6::kRegGetState;
  assert_true(keepalives >= 2);
  assert_int_equal(static_cast<int>(c.fault()), static_cast<int>(l6::Fault::kNone));
  // gripper: tool outputs DO0/DO1
  assert_true(c.gripper_open());
  assert_true(c.gripper_close());
  assert_true(c.gripper_stop());
  assert_true(c.gripper_open());
  // e-stop: state 4, latched, no motion until recovery
  assert_true(c.estop());
  assert_int_equal(static_cast<int>(c.fault()), static_cast<int>(l6::Fault::kEstop));
  c.poll(50);
  assert_int_equal(c.report().state, l6::kStateStopped);
  l6::StepResult r;
  assert_false(c.servo_cartesian(pose_of(c), &r));
  assert_false(r.sent);
  CHECK_OK(c, c.recover());
  assert_true(c.servo_cartesian(pose_of(c), &r));
  c.close();
  assert_int_equal(emu.stop(), 0);
  assert_true(emu.summary_num("tool_do") == 1);  // open: DO0 = 1, DO1 = 0
}

static void test_not_a_lite6(void **) {
  START_EMU(emu, "--version-string", "7,3,XI1303EMU0001,AC1300EMU0001,v2.5.0");
  l6::Client c(options(emu));
  assert_false(c.connect());
  assert_int_equal(static_cast<int>(c.fault()), static_cast<int>(l6::Fault::kVersion));
  assert_non_null(strstr(c.fault_text().c_str(), "axis 7 type 3"));
  assert_non_null(strstr(c.fault_text().c_str(), "expected a Lite6"));
  emu.stop();
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_follow_with_clamped_steps),
      cmocka_unit_test(test_controller_error_mid_motion),
      cmocka_unit_test(test_servo_limit_error_60),
      cmocka_unit_test(test_report_wrong_size),
      cmocka_unit_test(test_report_bad_state),
      cmocka_unit_test(test_report_bad_mode),
      cmocka_unit_test(test_report_nan),
      cmocka_unit_test(test_report_truncated),
      cmocka_unit_test(test_controller_lost),
      cmocka_unit_test(test_estop_keepalive_gripper),
      cmocka_unit_test(test_not_a_lite6),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
