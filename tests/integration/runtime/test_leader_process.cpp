// d6-leader as a process on a private LCM URL, fed synthetic messages: the
// test plays delta6d (the operator pushes +2 N along the tool z), an ideal
// armd and the leader's handle (GRIPPER_STATE), and the follower
// (TELEOP_FEEDBACK), and checks what the node publishes:
//   - no arm state → no command; then commands, and the admittance moves;
//   - TELEOP_SETPOINT at ~50 Hz with the handle's opening δ;
//   - GRIPPER_COMMAND renders the follower's grip force ς (MODE_FORCE) while
//     the feedback is fresh and zero when it goes stale (watchdog);
//   - an invalid sensor sample (flagged) holds the pose exactly, no setpoint;
//   - garbage and wrongly typed feedback is counted in HEALTH;
//   - SIGINT → exit 0.
// Usage: test_leader_process PATH/d6-leader
#include <cmath>
#include <cstring>
#include <string>

#include "d6lcm/arm_command_t.hpp"
#include "d6lcm/arm_state_t.hpp"
#include "d6lcm/delta6_sample_t.hpp"
#include "d6lcm/gripper_command_t.hpp"
#include "d6lcm/gripper_state_t.hpp"
#include "d6lcm/node_health_t.hpp"
#include "d6lcm/teleop_feedback_t.hpp"
#include "d6lcm/teleop_setpoint_t.hpp"
#include "node_proc.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

static const char *g_bin = nullptr;

namespace {

struct World {
  d6::rt::Bus &bus;
  int64_t sensor_seq = 0, arm_seq = 0, grip_seq = 0, fb_seq = 0;
  bool arm_on = false, feedback_on = false, sensor_valid = true;
  double pose[6] = {0.2, 0.1, 0.25, M_PI, 0.0, 0.0};
  int commands = 0, setpoints = 0, grips = 0;
  double cmd[6] = {0};
  d6lcm::teleop_setpoint_t last_sp{};
  d6lcm::gripper_command_t last_grip{};
  d6lcm::node_health_t health{};
  int healths = 0;
  int64_t t_sensor = 0, t_arm = 0, t_fb = 0, t_grip = 0;

  explicit World(d6::rt::Bus &b) : bus(b) {
    bus.subscribe<d6lcm::arm_command_t>("ARM_COMMAND", [this](const d6lcm::arm_command_t &m, const d6::rt::RxMeta &) {
      ++commands;
      for (int i = 0; i < 6; ++i) cmd[i] = pose[i] = m.flange_pose_target_m_rad[i];
    });
    bus.subscribe<d6lcm::teleop_setpoint_t>("TELEOP_SETPOINT",
                                            [this](const d6lcm::teleop_setpoint_t &m, const d6::rt::RxMeta &) {
                                              ++setpoints;
                                              last_sp = m;
                                            });
    bus.subscribe<d6lcm::gripper_command_t>("GRIPPER_COMMAND",
                                            [this](const d6lcm::gripper_command_t &m, const d6::rt::RxMeta &) {
                                              ++grips;
                                              last_grip = m;
                                            });
    bus.subscribe<d6lcm::node_health_t>("HEALTH", [this](const d6lcm::node_health_t &m, const d6::rt::RxMeta &) {
      health = m;
      ++healths;
    });
  }
  void publish(int64_t now) {
    if (now - t_sensor >= 1000000) {
      t_sensor = now;
      d6lcm::delta6_sample_t s{};
      s.t_ns = now;
      s.sensor_seq = ++sensor_seq;
      s.valid = sensor_valid;
      s.pose_tcp_m_rad[2] = 0.167;
      s.wrench_tcp_n_nm[2] = 2.0;
      bus.publish("DELTA6_SAMPLE", s);
    }
    if (arm_on && now - t_arm >= 4000000) {
      t_arm = now;
      d6lcm::arm_state_t a{};
      a.t_ns = now;
      a.seq = ++arm_seq;
      for (int i = 0; i < 6; ++i) a.flange_pose_m_rad[i] = pose[i];
      a.mode = d6lcm::arm_state_t::MODE_POSITION;
      bus.publish("ARM_STATE", a);
      d6lcm::gripper_state_t g{};
      g.t_ns = now;
      g.seq = ++grip_seq;
      g.position_m = 0.042;
      bus.publish("GRIPPER_STATE", g);
    }
    if (feedback_on && now - t_fb >= 20000000) {
      t_fb = now;
      d6lcm::teleop_feedback_t f{};
      f.seq = ++fb_seq;
      f.source_time_ns = now;
      f.gripper_force_n = 3.5;
      bus.publish("TELEOP_FEEDBACK", f);
    }
  }
  void run(int ms) {
    nodetest::pump(bus, ms, 250, [this](int64_t now) { publish(now); });
  }
  bool next_health(int max_ms) {
    const int h0 = healths;
    for (int t = 0; t < max_ms && healths == h0; t += 50) run(50);
    return healths > h0;
  }
};

}  // namespace

static void test_leader_process(void **state) {
  (void)state;
  const std::string url = nodetest::private_url(2);
  d6::rt::Bus bus(url);
  World w(bus);
  const std::string log = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/test_leader_process." +
                          std::to_string(getpid()) + ".log";
  nodetest::Proc p;
  assert_true(p.start({g_bin, "--lcm-url", url, "--no-realtime"}, log));

  w.run(500);
  assert_int_equal(w.commands, 0);  // no arm state: no command
  assert_int_equal(w.setpoints, 0);

  w.arm_on = true;
  w.feedback_on = true;
  w.run(1000);
  printf("  commands %d, setpoints %d, gripper commands %d in 1 s\n", w.commands, w.setpoints, w.grips);
  assert_true(w.commands > 80);
  assert_true(w.setpoints > 30 && w.setpoints < 70);
  // +2 N along the tool z (pointing down) for ~1 s through B_z = 100 N*s/m: ~2 cm/s down.
  printf("  flange z %.4f (from 0.25), setpoint dz %.4f\n", w.cmd[2], w.last_sp.dx_leader_m_rad[2]);
  assert_true(w.cmd[2] < 0.25 - 0.003);
  assert_true(w.last_sp.dx_leader_m_rad[2] > 0.003);
  assert_true(w.last_sp.gripper_valid && w.last_sp.gripper_position_ref_m == 0.042);
  assert_true(w.grips > 50 && w.last_grip.mode == d6lcm::gripper_command_t::MODE_FORCE);
  assert_true(w.last_grip.force_target_n == 3.5);

  // Feedback stops: after the watchdog the handle's force reference is zero.
  w.feedback_on = false;
  w.run(500);
  assert_true(w.last_grip.force_target_n == 0.0);

  // An invalid (flagged) sensor: hold exactly, no setpoints.
  w.sensor_valid = false;
  w.run(100);
  double held[6];
  std::memcpy(held, w.cmd, sizeof held);
  const int s0 = w.setpoints, c0 = w.commands;
  w.run(400);
  assert_true(w.commands > c0 + 30);
  assert_true(std::memcmp(held, w.cmd, sizeof held) == 0);
  assert_int_equal(w.setpoints, s0);
  w.sensor_valid = true;

  // Garbage and wrongly typed feedback: counted as invalid.
  assert_true(w.next_health(1500));
  const int64_t inv0 = w.health.invalid;
  const unsigned char junk[3] = {9, 9, 9};
  for (int k = 0; k < 10; ++k) bus.publish_raw("TELEOP_FEEDBACK", junk, sizeof junk);
  d6lcm::teleop_setpoint_t wrong{};
  for (int k = 0; k < 10; ++k) bus.publish("TELEOP_FEEDBACK", wrong);
  d6lcm::teleop_feedback_t zero_seq{};
  for (int k = 0; k < 5; ++k) bus.publish("TELEOP_FEEDBACK", zero_seq);
  assert_true(w.next_health(1500));
  printf("  health invalid %lld -> %lld, state %d, detail \"%s\"\n", (long long)inv0, (long long)w.health.invalid,
         w.health.state, w.health.detail.c_str());
  assert_true(w.health.invalid >= inv0 + 25);
  assert_string_equal(w.health.node.c_str(), "d6-leader");

  kill(p.pid, SIGINT);
  assert_true(p.wait_exit(3000));
  assert_true(WIFEXITED(p.status) && WEXITSTATUS(p.status) == 0);
  std::remove(log.c_str());
}

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PATH/d6-leader\n", argv[0]);
    return 2;
  }
  g_bin = argv[1];
  try {
    d6::rt::Bus probe(nodetest::private_url(98));
  } catch (const d6::rt::BusError &e) {
    std::printf("SKIP: %s\n", e.what());
    return 77;
  }
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_leader_process)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
