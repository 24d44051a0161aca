// The Franka Hand (host/arm/fr3/hand.hpp) and the fr3 driver's gripper
// channel: codec round trips over random values (fixed seed), malformed and
// truncated hand messages, the client against an in-test hand (version
// refused naming both versions), and the driver: homing after connect, a
// position target as Move, closing with a force bound as Grasp (the force
// reported while grasped), one command at a time (the newest target sent
// when the previous is answered), a failed command and a malformed state as
// gripper faults, e-stop sends Stop and nothing else until reset.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include "arm/fr3/hand.hpp"
#include "arm/fr3_driver.hpp"
#include "d6_splitmix.h"
extern "C" {
#include <cmocka.h>
}
#include "fci_peer.hpp"   // uses cmocka asserts
#include "hand_peer.hpp"  // uses cmocka asserts

using namespace d6::fr3;
using d6::arm::ArmReading;
using d6::arm::Fr3Driver;
using d6::arm::Fr3DriverParams;
using d6::arm::GripperTarget;

namespace {
int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void test_codec_round_trips(void **) {
  uint64_t seed = 0x4a7d;
  for (int i = 0; i < 2000; ++i) {
    HandState s;
    s.message_id = static_cast<uint32_t>(d6_splitmix64(&seed));
    s.max_width_m = 0.01 + 0.19 * d6_splitmix_unit(&seed);
    s.width_m = s.max_width_m * d6_splitmix_unit(&seed);
    s.is_grasped = d6_splitmix64(&seed) & 1;
    s.temperature_c = static_cast<uint16_t>(d6_splitmix64(&seed));
    uint8_t b[kHandStateBytes];
    encode_hand_state(s, b);
    HandState t;
    assert_true(decode_hand_state(b, sizeof b, t).ok);
    assert_int_equal(t.message_id, s.message_id);
    assert_true(t.width_m == s.width_m && t.max_width_m == s.max_width_m);
    assert_int_equal(t.is_grasped, s.is_grasped);
    assert_int_equal(t.temperature_c, s.temperature_c);

    HandGrasp g{d6_splitmix_unit(&seed) * 0.08, 0.01, 0.02, 0.1, 70 * d6_splitmix_unit(&seed)};
    const uint32_t id = static_cast<uint32_t>(d6_splitmix64(&seed));
    auto m = encode_hand_grasp(id, g);
    assert_int_equal(m.size(), kHandHeaderBytes + 40);
    HandHeader h;
    assert_true(decode_hand_header(m.data(), m.size(), h).ok);
    assert_int_equal(h.command, 2);
    assert_int_equal(h.command_id, id);
    assert_int_equal(h.size, m.size());
    HandGrasp g2;
    assert_true(decode_hand_grasp(m.data() + kHandHeaderBytes, 40, g2).ok);
    assert_true(g2.width_m == g.width_m && g2.force_n == g.force_n && g2.epsilon_outer_m == g.epsilon_outer_m);
    auto mv = encode_hand_move(id, g.width_m, 0.05);
    double w, sp;
    assert_true(decode_hand_move(mv.data() + kHandHeaderBytes, 16, w, sp).ok);
    assert_true(w == g.width_m && sp == 0.05);
  }
  // The connect request as libfranka lays it out: u16 0, u32 id, u32 14, u16 3, u16 port.
  auto c = encode_hand_connect(7, 3, 0x1234);
  const uint8_t want[14] = {0, 0, 7, 0, 0, 0, 14, 0, 0, 0, 3, 0, 0x34, 0x12};
  assert_int_equal(c.size(), 14);
  assert_memory_equal(c.data(), want, 14);
}

void test_codec_malformed(void **) {
  HandState s;
  s.width_m = 0.04;
  s.max_width_m = 0.08;
  uint8_t b[kHandStateBytes + 1];
  encode_hand_state(s, b);
  HandState t;
  for (size_t n = 0; n <= kHandStateBytes + 1; ++n)
    if (n != kHandStateBytes) assert_false(decode_hand_state(b, n, t).ok);
  uint8_t x[kHandStateBytes];
  auto bad = [&](auto mutate, const char *what) {
    std::memcpy(x, b, sizeof x);
    mutate();
    Status st = decode_hand_state(x, sizeof x, t);
    assert_false(st.ok);
    assert_non_null(std::strstr(st.error.c_str(), what));
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  bad([&] { std::memcpy(x + 4, &nan, 8); }, "width is not finite");
  bad([&] { std::memcpy(x + 12, &inf, 8); }, "max_width");
  bad([&] { const double w = 0.1; std::memcpy(x + 4, &w, 8); }, "width out of range");
  bad([&] { const double w = -0.01; std::memcpy(x + 4, &w, 8); }, "width out of range");
  bad([&] { x[20] = 2; }, "is_grasped");
  HandHeader h;
  uint8_t hb[kHandHeaderBytes];
  encode_hand_header(HandHeader{9, 1, 12}, hb);
  assert_false(decode_hand_header(hb, sizeof hb, h).ok);
  encode_hand_header(HandHeader{1, 1, 4}, hb);
  assert_false(decode_hand_header(hb, sizeof hb, h).ok);
  assert_false(decode_hand_header(hb, 9, h).ok);
  double w, sp;
  uint8_t p[16] = {};
  std::memcpy(p, &nan, 8);
  assert_false(decode_hand_move(p, 16, w, sp).ok);
  assert_false(decode_hand_move(p, 15, w, sp).ok);
}

void test_client_version(void **) {
  fr3_test::HandPeer hp;
  hp.version = 4;
  hp.start();
  HandClient c;
  Status s = c.connect("127.0.0.1", hp.port, 2000);
  assert_false(s.ok);
  assert_non_null(std::strstr(s.error.c_str(), "version 4"));
  assert_non_null(std::strstr(s.error.c_str(), "version 3"));
  assert_false(c.connected());
  HandClient none;
  assert_false(none.connect("127.0.0.1", 1, 200).ok);
}

struct Rig {
  fr3_test::Peer arm;
  fr3_test::HandPeer hand;
  std::unique_ptr<Fr3Driver> d;
  ArmReading r;
  Rig() {
    arm.start();
    hand.start();
    Fr3DriverParams p;
    p.host = "127.0.0.1";
    p.port = arm.port;
    p.hand_port = hand.port;
    p.link_timeout_ms = 200;
    d = std::make_unique<Fr3Driver>(p);
    assert_true(d->connect());
  }
  /// 250 Hz cycles for ms with gripper target g (nullptr: none).
  bool run(int ms, const GripperTarget *g) {
    bool ok = true;
    for (int i = 0; i < ms / 4; ++i) {
      ok = d->cycle(now_ns(), nullptr, g, r) && ok;
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
    return ok;
  }
};

void test_driver_gripper_channel(void **) {
  Rig rig;
  assert_true(rig.run(200, nullptr));
  assert_int_equal(rig.hand.count(HandCommand::kHoming), 1);
  assert_true(rig.r.has_gripper);
  assert_int_equal(rig.r.gripper_fault, d6::arm::kHandFaultNone);
  assert_true(std::fabs(rig.r.gripper_position_m - kHandMaxWidthM) < 1e-9);
  // Position target: one Move, then nothing more while the target holds.
  GripperTarget g;
  g.mode = 1;
  g.position_m = 0.05;
  g.seq = 1;
  assert_true(rig.run(300, &g));
  assert_int_equal(rig.hand.count(HandCommand::kMove), 1);
  assert_true(std::fabs(rig.r.gripper_position_m - 0.05) < 1e-9);
  // A target that creeps by less than the deadband sends nothing.
  g.position_m = 0.0505;
  assert_true(rig.run(100, &g));
  assert_int_equal(rig.hand.count(HandCommand::kMove), 1);
  // A stream of 50 targets while a slow (150 ms) command runs: one command in
  // flight at a time (a few Moves, not one per target), then the newest target.
  rig.hand.command_ms = 150;
  for (int i = 0; i < 50; ++i) {
    g.position_m = 0.04 - 0.0004 * i;  // ends at 0.0204
    assert_true(rig.run(4, &g));
  }
  assert_true(rig.run(600, &g));
  const size_t moves = rig.hand.count(HandCommand::kMove);
  assert_in_range(moves, 2, 8);
  assert_true(std::fabs(rig.r.gripper_position_m - 0.0204) < 1e-9);
  rig.hand.command_ms = 30;
  // Closing with a force bound: a Grasp with that force, held on the object.
  g.position_m = 0.0;
  g.force_limit_n = 25.0;
  assert_true(rig.run(300, &g));
  assert_int_equal(rig.hand.count(HandCommand::kGrasp), 1);
  {
    std::lock_guard<std::mutex> l(rig.hand.mu);
    assert_true(rig.hand.got.back().force == 25.0);
  }
  assert_true(std::fabs(rig.r.gripper_position_m - 0.02) < 1e-9);
  assert_true(rig.r.gripper_force_n == 25.0);
  // A force above the hand's 70 N is bounded.
  g.mode = 2;
  g.force_n = 500.0;
  assert_true(rig.run(300, &g));
  {
    std::lock_guard<std::mutex> l(rig.hand.mu);
    assert_true(rig.hand.got.back().command == 2 && rig.hand.got.back().force == kHandMaxForceN);
  }
  // A command the hand fails: a gripper fault, the arm unaffected; the next
  // success clears it.
  rig.hand.fail_next = kHandFail;
  g.mode = 1;
  g.force_limit_n = 0;
  g.position_m = 0.06;
  assert_true(rig.run(300, &g));
  assert_int_equal(rig.r.gripper_fault, d6::arm::kHandFaultCommand);
  assert_non_null(std::strstr(rig.d->hand_fault_text().c_str(), "move fail"));
  assert_true(rig.d->status().ok());
  g.position_m = 0.07;
  assert_true(rig.run(300, &g));
  assert_int_equal(rig.r.gripper_fault, d6::arm::kHandFaultNone);
  assert_true(std::fabs(rig.r.gripper_position_m - 0.07) < 1e-9);
  // E-stop: a Stop, then no hand command until reset.
  const size_t before = rig.hand.total();
  rig.d->estop();
  g.position_m = 0.01;
  rig.run(300, &g);
  assert_int_equal(rig.hand.count(HandCommand::kStop), 1);
  assert_int_equal(rig.hand.total(), before + 1);
  assert_true(std::fabs(rig.hand.width() - 0.07) < 1e-9);
  assert_true(rig.d->reset());
  assert_true(rig.run(300, &g));
  assert_true(std::fabs(rig.r.gripper_position_m - 0.01) < 1e-9);
}

void test_driver_hand_malformed_state(void **) {
  Rig rig;
  assert_true(rig.run(200, nullptr));
  assert_int_equal(rig.r.gripper_fault, d6::arm::kHandFaultNone);
  rig.hand.bad_state = true;
  assert_true(rig.run(100, nullptr));  // the arm goes on
  assert_int_equal(rig.r.gripper_fault, d6::arm::kHandFaultProtocol);
  assert_non_null(std::strstr(rig.d->hand_fault_text().c_str(), "not finite"));
  // No hand command on a hand whose state cannot be read.
  GripperTarget g;
  g.position_m = 0.03;
  g.seq = 1;
  const size_t n = rig.hand.total();
  rig.run(100, &g);
  assert_int_equal(rig.hand.total(), n);
}

void test_driver_without_hand(void **) {
  fr3_test::Peer arm;
  arm.start();
  Fr3DriverParams p;
  p.host = "127.0.0.1";
  p.port = arm.port;
  p.hand_port = 1;  // nothing there
  p.link_timeout_ms = 200;
  Fr3Driver d(p);
  assert_true(d.connect());  // the arm runs without its hand
  ArmReading r;
  GripperTarget g;
  g.position_m = 0.03;
  for (int i = 0; i < 50; ++i) {
    assert_true(d.cycle(now_ns(), nullptr, &g, r));
    std::this_thread::sleep_for(std::chrono::milliseconds(4));
  }
  assert_true(r.has_gripper);
  assert_int_equal(r.gripper_fault, d6::arm::kHandFaultLink);
}
}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_codec_round_trips),     cmocka_unit_test(test_codec_malformed),
      cmocka_unit_test(test_client_version),        cmocka_unit_test(test_driver_gripper_channel),
      cmocka_unit_test(test_driver_hand_malformed_state), cmocka_unit_test(test_driver_without_hand),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
