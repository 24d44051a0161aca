// d6-follower as a process on a private LCM URL, fed synthetic messages: the
// test plays delta6d (DELTA6_SAMPLE at 1 kHz), an ideal armd (ARM_STATE at
// 250 Hz reporting the last command it received) and the leader
// (TELEOP_SETPOINT at 50 Hz), and checks what the node publishes:
//   - no arm state → no command; then commands with increasing seq;
//   - a setpoint moves the commanded pose; the feedback comes back;
//   - a stale sensor holds the pose exactly and stops the feedback;
//   - garbage, truncated, wrongly typed, non-finite and duplicate messages are
//     dropped and counted in HEALTH (invalid / late), the pose does not move;
//   - the teleop watchdog (no setpoints) is reported in HEALTH;
//   - SIGTERM → exit 0.
// Usage: test_follower_process PATH/d6-follower
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "d6lcm/arm_command_t.hpp"
#include "d6lcm/arm_state_t.hpp"
#include "d6lcm/delta6_sample_t.hpp"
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
  int64_t sensor_seq = 0, arm_seq = 0, sp_seq = 0;
  bool sensor_on = true, arm_on = true, setpoints_on = false, sensor_nan = false;
  double dz = 0.0;
  double pose[6] = {0.3, 0.0, 0.3, M_PI, 0.0, 0.0};  // the ideal arm's flange
  int64_t applied = 0;
  // What the node published.
  int commands = 0, feedbacks = 0;
  int64_t last_cmd_seq = 0;
  bool seq_increasing = true, finite = true;
  double cmd[6] = {0};
  d6lcm::node_health_t health{};
  int healths = 0;
  int64_t last_sensor_pub = 0, last_arm_pub = 0, last_sp_pub = 0;

  explicit World(d6::rt::Bus &b) : bus(b) {
    bus.subscribe<d6lcm::arm_command_t>("F.ARM_COMMAND", [this](const d6lcm::arm_command_t &m, const d6::rt::RxMeta &) {
      ++commands;
      if (m.seq <= last_cmd_seq) seq_increasing = false;
      last_cmd_seq = m.seq;
      for (int i = 0; i < 6; ++i) {
        if (!std::isfinite(m.flange_pose_target_m_rad[i])) finite = false;
        cmd[i] = pose[i] = m.flange_pose_target_m_rad[i];
      }
      applied = m.seq;
    });
    bus.subscribe<d6lcm::teleop_feedback_t>("TELEOP_FEEDBACK",
                                            [this](const d6lcm::teleop_feedback_t &, const d6::rt::RxMeta &) { ++feedbacks; });
    bus.subscribe<d6lcm::node_health_t>("F.HEALTH", [this](const d6lcm::node_health_t &m, const d6::rt::RxMeta &) {
      health = m;
      ++healths;
    });
  }

  void publish(int64_t now) {
    if (sensor_on && now - last_sensor_pub >= 1000000) {
      last_sensor_pub = now;
      d6lcm::delta6_sample_t s{};
      s.t_ns = now;
      s.sensor_t_ns = now;
      s.sensor_seq = ++sensor_seq;
      s.valid = true;
      s.pose_tcp_m_rad[2] = 0.167;
      if (sensor_nan) s.wrench_tcp_n_nm[2] = std::numeric_limits<double>::quiet_NaN();
      bus.publish("F.DELTA6_SAMPLE", s);
    }
    if (arm_on && now - last_arm_pub >= 4000000) {
      last_arm_pub = now;
      d6lcm::arm_state_t a{};
      a.t_ns = now;
      a.seq = ++arm_seq;
      for (int i = 0; i < 6; ++i) a.flange_pose_m_rad[i] = pose[i];
      a.command_seq_applied = applied;
      a.mode = d6lcm::arm_state_t::MODE_POSITION;
      bus.publish("F.ARM_STATE", a);
    }
    if (setpoints_on && now - last_sp_pub >= 20000000) {
      last_sp_pub = now;
      d6lcm::teleop_setpoint_t m{};
      m.seq = ++sp_seq;
      m.source_time_ns = now;
      m.dx_leader_m_rad[2] = dz;
      bus.publish("TELEOP_SETPOINT", m);
    }
  }
  void run(int ms) {
    nodetest::pump(bus, ms, 250, [this](int64_t now) { publish(now); });
  }
  /// Waits (bounded) for the next HEALTH message.
  bool next_health(int max_ms) {
    const int h0 = healths;
    for (int t = 0; t < max_ms && healths == h0; t += 50) run(50);
    return healths > h0;
  }
};

double dist(const double *a, const double *b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

}  // namespace

static void test_follower_process(void **state) {
  (void)state;
  const std::string url = nodetest::private_url(1);
  d6::rt::Bus bus(url);
  World w(bus);
  const std::string log = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/test_follower_process." +
                          std::to_string(getpid()) + ".log";
  nodetest::Proc p;
  assert_true(p.start({g_bin, "--lcm-url", url, "--no-realtime", "--set", "lcm.prefix=F.", "--log-level", "debug"}, log));

  // 1. Sensor samples but no arm state: no command.
  w.arm_on = false;
  w.run(600);
  assert_int_equal(w.commands, 0);
  assert_false(p.wait_exit(0));

  // 2. Arm state too: commands at ~150 Hz, seq increasing, at the arm's pose.
  w.arm_on = true;
  w.run(600);
  printf("  commands in 0.6 s: %d\n", w.commands);
  assert_true(w.commands > 40);
  assert_true(w.seq_increasing && w.finite);
  const double start[6] = {0.3, 0.0, 0.3, M_PI, 0.0, 0.0};
  assert_true(dist(w.cmd, start) < 1e-3);
  assert_int_equal(w.feedbacks > 10, 1);

  // 3. Setpoints with dX^L z = +10 mm (tool z points down): the flange goes down.
  w.setpoints_on = true;
  w.dz = 0.010;
  w.run(1500);
  printf("  flange z after the setpoint: %.4f m (from 0.3)\n", w.cmd[2]);
  assert_true(w.cmd[2] < 0.3 - 0.005);

  // 4. Stale sensor (delta6d gone): hold exactly, no feedback.
  w.sensor_on = false;
  w.run(100);
  const int c0 = w.commands, f0 = w.feedbacks;
  double held[6];
  std::memcpy(held, w.cmd, sizeof held);
  w.run(500);
  assert_true(w.commands > c0 + 30);  // still commanding: the hold pose
  assert_true(std::memcmp(held, w.cmd, sizeof held) == 0);
  assert_int_equal(w.feedbacks, f0);
  // The sensor comes back (delta6d restarted, seq counting from 1 again): resumes.
  w.sensor_seq = 0;
  w.sensor_on = true;
  w.run(300);
  assert_true(w.feedbacks > f0);

  // 5. Garbage on every channel, wrong types, non-finite, duplicates: counted, no motion.
  assert_true(w.next_health(1500));
  const int64_t inv0 = w.health.invalid, late0 = w.health.late;
  std::memcpy(held, w.cmd, sizeof held);
  const unsigned char junk[7] = {1, 2, 3, 4, 5, 6, 7};
  for (const char *ch : {"F.DELTA6_SAMPLE", "F.ARM_STATE", "F.GRIPPER_STATE", "TELEOP_SETPOINT"})
    for (int k = 0; k < 5; ++k) bus.publish_raw(ch, junk, sizeof junk);
  d6lcm::arm_state_t wrong{};
  for (int k = 0; k < 5; ++k) bus.publish("F.DELTA6_SAMPLE", wrong);  // wrongly typed
  d6lcm::teleop_setpoint_t dup{};
  dup.seq = w.sp_seq;  // a duplicate of the last one, with a far target
  dup.source_time_ns = d6::rt::now_ns();
  dup.dx_leader_m_rad[2] = -0.2;
  for (int k = 0; k < 5; ++k) bus.publish("TELEOP_SETPOINT", dup);
  d6lcm::teleop_setpoint_t bad = dup;
  bad.seq = w.sp_seq + 1000;
  bad.dx_leader_m_rad[0] = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 5; ++k) bus.publish("TELEOP_SETPOINT", bad);
  w.sensor_nan = true;  // valid = true but NaN: an invalid sample, which moves nothing
  w.setpoints_on = false;
  w.run(300);
  printf("  flange moved during garbage: %.3g m\n", dist(held, w.cmd));
  assert_true(dist(held, w.cmd) < 1e-4);
  w.sensor_nan = false;
  // 6. No setpoints for longer than the watchdog: HEALTH says teleop=stale.
  w.run(400);
  assert_true(w.next_health(1500));
  printf("  health: invalid %lld -> %lld, late %lld -> %lld, detail \"%s\"\n", (long long)inv0,
         (long long)w.health.invalid, (long long)late0, (long long)w.health.late, w.health.detail.c_str());
  assert_true(w.health.invalid >= inv0 + 30);  // 20 garbage + 5 wrong type + 5 non-finite setpoints + NaN samples
  assert_true(w.health.late >= late0 + 5);     // the duplicates
  assert_true(w.health.detail.find("teleop=stale") != std::string::npos);
  assert_true(w.seq_increasing && w.finite);

  // 7. SIGTERM: clean stop, exit 0, and the log says so.
  assert_int_equal(p.stop(), 0);
  const std::string text = nodetest::slurp(log);
  assert_true(text.find("event=stop") != std::string::npos);
  assert_true(text.find("event=hold") != std::string::npos);
  std::remove(log.c_str());
}

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PATH/d6-follower\n", argv[0]);
    return 2;
  }
  g_bin = argv[1];
  try {
    d6::rt::Bus probe(nodetest::private_url(99));
  } catch (const d6::rt::BusError &e) {
    std::printf("SKIP: %s\n", e.what());
    return 77;
  }
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_follower_process)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
