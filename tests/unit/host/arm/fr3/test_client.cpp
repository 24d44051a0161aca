// The FCI client and the 1 kHz Cartesian loop (host/arm/fr3/client.hpp)
// against an in-test robot on 127.0.0.1 (ephemeral TCP port; the state
// stream goes to the UDP port the client announces): the version handshake
// (an incompatible version refused naming both), a Move tracked with
// commands the peer differentiates within the limits, an error bit in the
// state surfaced by name and no further command, a NaN state -> clear error
// and no further command, automatic error recovery then a new motion.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "arm/fr3/client.hpp"
#include "cmocka.hpp"
#include "fci_peer.hpp"  // uses cmocka asserts

using namespace d6::fr3;
using fr3_test::Peer;

namespace {

ClientParams params(const Peer &p) {
  ClientParams c;
  c.port = p.port;
  c.timeout_ms = 2000;
  return c;
}

void run_cycles(Fr3Motion &m, int n) {
  for (int i = 0; i < n && m.cycle(20000) >= 0; ++i) {
  }
}

void test_version_refused(void **) {
  Peer p;
  p.version = 9;
  p.start();
  FciClient c;
  Status s = c.connect(params(p));
  assert_false(s.ok);
  assert_non_null(std::strstr(s.error.c_str(), "version 9"));
  assert_non_null(std::strstr(s.error.c_str(), "version 10"));
  assert_false(c.connected());
}

void test_refused_connection(void **) {
  FciClient c;
  ClientParams cp;
  cp.port = 1;  // nothing listens on tcpmux on loopback
  cp.timeout_ms = 500;
  assert_false(c.connect(cp).ok);
  cp.host = "not-an-address";
  Status s = c.connect(cp);
  assert_false(s.ok);
  assert_non_null(std::strstr(s.error.c_str(), "IPv4"));
}

void test_move_tracked_within_limits(void **) {
  Peer p;
  p.start();
  FciClient c;
  Status s = c.connect(params(p));
  assert_true(s.ok);
  assert_int_equal(c.robot_version(), 10);
  MotionLimits lim = scaled(fr3_cartesian_limits(), 0.5);
  Fr3Motion m(c, lim);
  s = m.begin(2000);
  if (!s.ok) fail_msg("begin: %s", s.error.c_str());
  Eigen::Isometry3d start = pose_from_column_major(m.state().O_T_EE_c);
  Eigen::Isometry3d target = start;
  target.translation() += Eigen::Vector3d(0.05, 0, 0);  // a 5 cm step
  assert_true(m.set_target(target));
  run_cycles(m, 1500);
  assert_false(m.faulted());
  s = m.finish(3000);
  if (!s.ok) fail_msg("finish: %s", s.error.c_str());
  std::lock_guard<std::mutex> g(p.mu);
  assert_true(p.commands.size() > 500);
  // The peer differentiates what it received, as the robot does.
  // (Only over runs of consecutive message ids: a state the client never
  // answered in time has no command to differentiate.)
  double v_prev = 0, peak_v = 0, peak_a = 0;
  bool have_v = false;
  for (size_t i = 1; i < p.commands.size(); ++i) {
    if (p.commands[i].message_id != p.commands[i - 1].message_id + 1) {
      have_v = false;
      continue;
    }
    double v = (p.commands[i].O_T_EE_c[12] - p.commands[i - 1].O_T_EE_c[12]) / 0.001;
    peak_v = std::max(peak_v, std::fabs(v));
    if (have_v) peak_a = std::max(peak_a, std::fabs(v - v_prev) / 0.001);
    v_prev = v;
    have_v = true;
  }
  assert_true(peak_v <= lim.trans.v);
  assert_true(peak_a <= lim.trans.a * 1.001);
  assert_true(std::fabs(p.commands.back().O_T_EE_c[12] - 0.35) < 1e-6);
  assert_true(p.commands.back().motion_generation_finished);
}

void test_error_bit_named_then_recovered(void **) {
  Peer p;
  p.start();
  FciClient c;
  assert_true(c.connect(params(p)).ok);
  Fr3Motion m(c, scaled(fr3_cartesian_limits(), 0.5));
  assert_true(m.begin(2000).ok);
  run_cycles(m, 50);
  p.set_error_bit = 25;
  int r = 0;
  for (int i = 0; i < 200 && (r = m.cycle(20000)) >= 0; ++i) {
  }
  assert_int_equal(r, -1);
  assert_true(m.faulted());
  assert_non_null(std::strstr(m.fault().c_str(), "communication_constraints_violation"));
  assert_true(m.fault_errors()[25]);
  size_t n_then;
  {
    std::lock_guard<std::mutex> g(p.mu);
    n_then = p.commands.size();
  }
  for (int i = 0; i < 50; ++i) assert_int_equal(m.cycle(2000), -1);
  {
    std::lock_guard<std::mutex> g(p.mu);
    assert_int_equal(p.commands.size(), n_then);  // no further command
  }
  assert_false(m.begin(100).ok);  // refused until recovered
  Status s = m.recover(2000);
  if (!s.ok) fail_msg("recover: %s", s.error.c_str());
  assert_int_equal(p.recoveries.load(), 1);
  assert_true(m.begin(2000).ok);
  run_cycles(m, 50);
  assert_false(m.faulted());
}

void test_nan_state_stops(void **) {
  Peer p;
  p.start();
  FciClient c;
  assert_true(c.connect(params(p)).ok);
  Fr3Motion m(c, scaled(fr3_cartesian_limits(), 0.5));
  assert_true(m.begin(2000).ok);
  run_cycles(m, 50);
  p.send_nan = true;
  int r = 0;
  for (int i = 0; i < 200 && (r = m.cycle(20000)) >= 0; ++i) {
  }
  assert_int_equal(r, -1);
  assert_non_null(std::strstr(m.fault().c_str(), "non-finite value in robot state field O_T_EE[12]"));
  for (int i = 0; i < 30; ++i) m.cycle(2000);
  std::lock_guard<std::mutex> g(p.mu);
  for (const RobotCommand &cmd : p.commands) assert_true(cmd.message_id < p.nan_id.load());
}
}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_version_refused),
      cmocka_unit_test(test_refused_connection),
      cmocka_unit_test(test_move_tracked_within_limits),
      cmocka_unit_test(test_error_bit_named_then_recovered),
      cmocka_unit_test(test_nan_state_stops),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
