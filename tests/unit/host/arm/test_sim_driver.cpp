// The sim driver (host/arm/sim_driver.hpp) against an in-test UDP peer that
// speaks the sim arm link (sim_arm_request_t -> sim_arm_reply_t): state
// decoded, targets and gripper forwarded, no reply -> not connected / link
// timeout, reconnect, garbage and stale replies dropped, the arm's own fault,
// e-stop sends no targets until reset, loopback-only host.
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
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "arm/sim_driver.hpp"
#include "sim_arm_peer.hpp"
#include "d6lcm/sim_arm_reply_t.hpp"
#include "d6lcm/sim_arm_request_t.hpp"
#include "runtime/clock.hpp"
#include "cmocka.hpp"

using namespace d6::arm;

namespace {

using Peer = d6test::SimArmPeer;

SimDriverParams params(int port) {
  SimDriverParams p;
  p.port = port;
  p.reply_wait_ms = 20;
  p.link_timeout_ms = 40;
  return p;
}

void sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }
}  // namespace

static void reads_state_and_forwards_targets(void **) {
  Peer peer;
  SimDriver d(params(peer.port()));
  assert_true(d.connect());
  ArmReading r;
  assert_true(d.cycle(d6::rt::now_ns(), nullptr, nullptr, r));
  assert_true(d.status().ok());
  assert_true(r.flange_pose[1] == 0.2);
  assert_true(r.has_gripper);
  assert_true(r.gripper_force_n == 1.5);
  ArmTarget t;
  t.flange_pose << 0.11, 0.21, 0.31, 0.01, 0.02, 0.03;
  t.seq = 42;
  GripperTarget g;
  g.mode = 1;
  g.position_m = 0.03;
  g.seq = 7;
  assert_true(d.cycle(d6::rt::now_ns(), &t, &g, r));
  assert_true(r.flange_pose[0] == 0.11);
  assert_int_equal(r.command_seq_applied, 42);
  assert_true(r.gripper_position_m == 0.03);
  const auto q = peer.requests();
  assert_int_equal(q.size(), 2);
  assert_false(q[0].has_target);
  assert_true(q[1].has_target);
  assert_int_equal(q[1].arm.seq, 42);
  assert_true(q[1].has_gripper);
  assert_int_equal(q[1].gripper.seq, 7);
  assert_true(q[1].request_seq > q[0].request_seq);
}

static void timeout_then_reconnect(void **) {
  Peer peer;
  peer.mute = true;
  SimDriver d(params(peer.port()));
  ArmReading r;
  assert_false(d.cycle(d6::rt::now_ns(), nullptr, nullptr, r));
  assert_int_equal(d.status().fault_code, kFaultNotConnected);
  peer.mute = false;
  assert_true(d.cycle(d6::rt::now_ns(), nullptr, nullptr, r));
  peer.mute = true;
  bool timed_out = false;
  for (int i = 0; i < 20 && !timed_out; ++i) timed_out = !d.cycle(d6::rt::now_ns(), nullptr, nullptr, r);
  assert_true(timed_out);
  assert_int_equal(d.status().fault_code, kFaultLinkTimeout);
  assert_false(d.status().connected);
  assert_non_null(strstr(d.status().fault_text.c_str(), "no reply from the sim world"));
  peer.mute = false;
  assert_true(d.cycle(d6::rt::now_ns(), nullptr, nullptr, r));
  assert_true(d.status().ok());
}

static void garbage_and_stale_replies_dropped(void **) {
  Peer peer;
  peer.garbage = true;
  peer.replay_old = true;
  SimDriver d(params(peer.port()));
  ArmReading r;
  for (int i = 0; i < 10; ++i) {
    assert_true(d.cycle(d6::rt::now_ns(), nullptr, nullptr, r));
    sleep_ms(2);
  }
  assert_true(r.flange_pose[0] == 0.1);  // never the replayed 99
  assert_true(d.bad_replies() >= 9);
  assert_true(d.stale_replies() >= 1);
}

static void arm_fault_reported(void **) {
  Peer peer;
  peer.fault = true;
  SimDriver d(params(peer.port()));
  ArmReading r;
  assert_false(d.cycle(d6::rt::now_ns(), nullptr, nullptr, r));
  assert_int_equal(d.status().fault_code, kFaultArm);
  assert_non_null(strstr(d.status().fault_text.c_str(), "31"));
  peer.fault = false;
  assert_true(d.cycle(d6::rt::now_ns(), nullptr, nullptr, r));
}

static void estop_sends_no_target_until_reset(void **) {
  Peer peer;
  SimDriver d(params(peer.port()));
  ArmReading r;
  ArmTarget t;
  t.flange_pose << 0.1, 0.2, 0.3, 0, 0.1, 0.2;
  t.seq = 1;
  d.estop();
  for (int i = 0; i < 5; ++i) d.cycle(d6::rt::now_ns(), &t, nullptr, r);
  for (const auto &q : peer.requests()) assert_false(q.has_target);
  assert_true(d.reset());
  d.cycle(d6::rt::now_ns(), &t, nullptr, r);
  assert_true(peer.requests().back().has_target);
}

static void loopback_only(void **) {
  SimDriverParams p;
  p.host = "192.168.1.2";
  bool threw = false;
  try {
    SimDriver d(p);
  } catch (const std::invalid_argument &) {
    threw = true;
  }
  assert_true(threw);
  p.host = "not-an-address";
  threw = false;
  try {
    SimDriver d(p);
  } catch (const std::invalid_argument &) {
    threw = true;
  }
  assert_true(threw);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(reads_state_and_forwards_targets),
      cmocka_unit_test(timeout_then_reconnect),
      cmocka_unit_test(garbage_and_stale_replies_dropped),
      cmocka_unit_test(arm_fault_reported),
      cmocka_unit_test(estop_sends_no_target_until_reset),
      cmocka_unit_test(loopback_only),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
