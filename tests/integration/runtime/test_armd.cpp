// armd --driver sim against a stand-in for the world (tests/util/sim_arm_peer.hpp:
// a UDP peer that speaks the sim arm link; the real world is d6sim world) on a
// private LCM URL: idle until commanded; every target the arm gets is inside
// the workspace box and within the step limit of the previous one; watchdog
// hold; a far target refused; workspace clamp; garbage, wrongly typed and
// non-finite commands dropped and counted; the gripper channel; e-stop latch
// and reset; the world gone -> MODE_FAULT, no targets; back -> resumes from
// the arm's current pose; SIGTERM -> exit 0.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <array>
#include <filesystem>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "d6lcm/arm_command_t.hpp"
#include "d6lcm/arm_state_t.hpp"
#include "d6lcm/gripper_command_t.hpp"
#include "d6lcm/gripper_state_t.hpp"
#include "d6lcm/node_health_t.hpp"
#include "daemon_test_util.hpp"
#include "sim_arm_peer.hpp"
#include "cmocka.hpp"

namespace {

using Pose = std::array<double, 6>;
const double kMaxStep = 0.002;  // guard.max_step_m (default)
const double kBoxXMax = 0.14;   // set on the command line

struct Env {
  std::string dir, url, prefix = "A.";
  std::unique_ptr<d6test::SimArmPeer> peer;
  std::unique_ptr<d6::rt::Bus> bus;
  std::unique_ptr<dt::Child> armd;
  std::optional<d6lcm::arm_state_t> state;
  std::optional<d6lcm::gripper_state_t> gstate;
  std::optional<d6lcm::node_health_t> health;
  int64_t seq = 0, gseq = 0;
  int64_t last_send_ns = 0;

  void command(const Pose &p, int8_t request = 0) {
    d6lcm::arm_command_t c{};
    c.t_ns = d6::rt::now_ns();
    c.seq = ++seq;
    for (int i = 0; i < 6; ++i) c.flange_pose_target_m_rad[i] = p[static_cast<size_t>(i)];
    c.request = request;
    bus->publish(prefix + "ARM_COMMAND", c);
  }
  /// Commands `target` at ~150 Hz (when stream) while dispatching, until pred or ms.
  bool drive(int ms, const Pose *target, const std::function<bool()> &pred = [] { return false; }) {
    const int64_t end = d6::rt::now_ns() + ms * 1000000LL;
    while (d6::rt::now_ns() < end) {
      if (pred()) return true;
      const int64_t now = d6::rt::now_ns();
      if (target && now - last_send_ns >= 6666666) {
        command(*target);
        last_send_ns = now;
      }
      bus->handle(2);
    }
    return pred();
  }
  bool mode_is(int8_t m) { return state && state->mode == m; }
};

Pose peer_pose(Env *e) { return e->peer->pose(); }

Pose offset(const Pose &p, double dx, double dy = 0, double dz = 0) {
  Pose q = p;
  q[0] += dx;
  q[1] += dy;
  q[2] += dz;
  return q;
}

/// Every target the peer got: inside the box (x), each within the step limit of the previous.
void check_targets(const std::vector<d6lcm::sim_arm_request_t> &reqs) {
  bool have = false;
  double prev[6] = {0};
  for (const auto &q : reqs) {
    if (!q.has_target) continue;
    const double *t = q.arm.flange_pose_target_m_rad;
    for (int i = 0; i < 6; ++i) assert_true(std::isfinite(t[i]));
    assert_true(t[0] <= kBoxXMax + 1e-12);
    if (have) {
      const double d = std::sqrt((t[0] - prev[0]) * (t[0] - prev[0]) + (t[1] - prev[1]) * (t[1] - prev[1]) +
                                 (t[2] - prev[2]) * (t[2] - prev[2]));
      if (d > kMaxStep + 1e-9) std::fprintf(stderr, "step %.6f m > %.6f\n", d, kMaxStep);
      assert_true(d <= kMaxStep + 1e-9);
    }
    for (int i = 0; i < 6; ++i) prev[i] = t[i];
    have = true;
  }
}

int setup(void **state) {
  auto *e = new Env;
  e->dir = dt::tmpdir();
  e->url = dt::lcm_url(2);
  try {
    e->bus = std::make_unique<d6::rt::Bus>(e->url);
  } catch (const std::exception &ex) {
    std::printf("SKIP: %s\n", ex.what());
    delete e;
    std::exit(77);
  }
  e->peer = std::make_unique<d6test::SimArmPeer>();
  e->bus->subscribe<d6lcm::arm_state_t>(e->prefix + "ARM_STATE",
                                        [e](const d6lcm::arm_state_t &m, const d6::rt::RxMeta &) { e->state = m; });
  e->bus->subscribe<d6lcm::gripper_state_t>(e->prefix + "GRIPPER_STATE",
                                            [e](const d6lcm::gripper_state_t &m, const d6::rt::RxMeta &) {
                                              e->gstate = m;
                                            });
  e->bus->subscribe<d6lcm::node_health_t>(e->prefix + "HEALTH",
                                          [e](const d6lcm::node_health_t &m, const d6::rt::RxMeta &) {
                                            if (m.node == "armd") e->health = m;
                                          });
  e->armd = std::make_unique<dt::Child>(
      std::vector<std::string>{dt::bin("armd"), "--driver", "sim", "--sim-port", std::to_string(e->peer->port()),
                               "--lcm-url", e->url, "--set", "lcm.prefix=A.", "--no-realtime", "--set",
                               "guard.workspace_box_m=[-0.5, -0.5, -0.5, 0.14, 0.5, 0.5]"},
      e->dir + "/armd.log");
  *state = e;
  return 0;
}

int teardown(void **state) {
  auto *e = static_cast<Env *>(*state);
  const std::string dir = e->dir;
  delete e;  // stops armd first
  std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace

/// Connected and idle: the state is the arm's, no target sent before a command.
static void idle_until_commanded(void **state) {
  auto *e = static_cast<Env *>(*state);
  const bool up = e->drive(5000, nullptr, [&] { return e->mode_is(d6lcm::arm_state_t::MODE_IDLE); });
  if (!up) dt::dump_log(e->dir + "/armd.log");
  assert_true(up);
  assert_true(e->state->flange_pose_m_rad[0] == 0.1);
  assert_int_equal(e->state->fault_code, 0);
  e->drive(100, nullptr);
  for (const auto &q : e->peer->requests()) assert_false(q.has_target);
  assert_true(e->gstate.has_value());
}

/// A target 30 mm away: reached in clamped steps, the state says which command.
static void steps_bounded_to_the_target(void **state) {
  auto *e = static_cast<Env *>(*state);
  e->peer->clear();
  const Pose start = peer_pose(e);
  const Pose target = offset(start, 0.03, -0.01);
  bool clamped = false;
  const bool reached = e->drive(3000, &target, [&] {
    if (e->state && (e->state->guard_flags & d6lcm::arm_state_t::GUARD_CLAMPED_STEP)) clamped = true;
    const Pose p = peer_pose(e);
    return std::fabs(p[0] - target[0]) < 1e-12 && std::fabs(p[1] - target[1]) < 1e-12 &&
           e->mode_is(d6lcm::arm_state_t::MODE_POSITION);
  });
  assert_true(reached);
  assert_true(clamped);
  e->drive(50, &target);
  assert_true(e->state->command_seq_applied > 0);
  assert_true(e->state->command_seq_applied <= e->seq);
  check_targets(e->peer->requests());
}

/// No command for longer than the timeout: hold (watchdog flag), targets constant.
static void watchdog_holds(void **state) {
  auto *e = static_cast<Env *>(*state);
  assert_true(e->drive(1000, nullptr, [&] {
    return e->mode_is(d6lcm::arm_state_t::MODE_HOLD) &&
           (e->state->guard_flags & d6lcm::arm_state_t::GUARD_WATCHDOG);
  }));
  const Pose held = peer_pose(e);
  e->drive(200, nullptr);
  const Pose after = peer_pose(e);
  for (size_t i = 0; i < 6; ++i) assert_true(held[i] == after[i]);
  // Commands again: position mode, steps still bounded.
  e->peer->clear();
  const Pose target = offset(held, -0.01);
  assert_true(e->drive(2000, &target, [&] { return std::fabs(peer_pose(e)[0] - target[0]) < 1e-12; }));
  check_targets(e->peer->requests());
}

/// A target 0.2 m away is refused (hold); one outside the box is clamped onto it.
static void refused_and_clamped(void **state) {
  auto *e = static_cast<Env *>(*state);
  const Pose here = peer_pose(e);
  const Pose far = offset(here, 0.0, 0.2);
  assert_true(e->drive(1000, &far, [&] {
    return e->mode_is(d6lcm::arm_state_t::MODE_HOLD) &&
           (e->state->guard_flags & d6lcm::arm_state_t::GUARD_REFUSED);
  }));
  assert_true(std::fabs(peer_pose(e)[1] - here[1]) < 1e-12);
  e->peer->clear();
  Pose out = here;
  out[0] = kBoxXMax + 0.02;  // 0.16: outside x_max = 0.14, within the jump limit
  assert_true(e->drive(3000, &out, [&] {
    return e->state && (e->state->guard_flags & d6lcm::arm_state_t::GUARD_CLAMPED_WORKSPACE) &&
           std::fabs(peer_pose(e)[0] - kBoxXMax) < 1e-12;
  }));
  e->drive(100, &out);
  check_targets(e->peer->requests());
}

/// Garbage, a wrong type and non-finite targets: dropped, counted, never acted on.
static void garbage_dropped_and_counted(void **state) {
  auto *e = static_cast<Env *>(*state);
  const Pose here = peer_pose(e);
  e->drive(300, &here);
  e->health.reset();
  assert_true(e->drive(2500, &here, [&] { return e->health.has_value(); }));
  const int64_t invalid0 = e->health->invalid;
  const uint8_t junk[] = {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0a, 0x0b};
  e->peer->clear();
  for (int i = 0; i < 5; ++i) {
    e->bus->publish_raw(e->prefix + "ARM_COMMAND", junk, sizeof junk - static_cast<unsigned>(i));
    d6lcm::arm_state_t wrong{};
    e->bus->publish(e->prefix + "ARM_COMMAND", wrong);
    Pose nan = here;
    nan[static_cast<size_t>(i)] = std::numeric_limits<double>::quiet_NaN();
    e->command(nan);
    e->bus->publish_raw(e->prefix + "GRIPPER_COMMAND", junk, sizeof junk);
    e->drive(20, &here);
  }
  e->health.reset();
  assert_true(e->drive(2500, &here, [&] { return e->health && e->health->invalid >= invalid0 + 20; }));
  const Pose after = peer_pose(e);
  for (size_t i = 0; i < 6; ++i) assert_true(after[i] == here[i]);
  check_targets(e->peer->requests());
}

/// The gripper channel: the target reaches the arm, the state comes back.
static void gripper_channel(void **state) {
  auto *e = static_cast<Env *>(*state);
  d6lcm::gripper_command_t g{};
  g.mode = d6lcm::gripper_command_t::MODE_POSITION;
  g.position_target_m = 0.02;
  g.force_limit_n = 10.0;
  bool got = false;
  assert_true(e->drive(2000, nullptr, [&] {
    g.t_ns = d6::rt::now_ns();
    g.seq = ++e->gseq;
    e->bus->publish(e->prefix + "GRIPPER_COMMAND", g);
    for (const auto &q : e->peer->requests())
      if (q.has_gripper && q.gripper.position_target_m == 0.02) got = true;
    return got && e->gstate && e->gstate->position_m == 0.02;
  }));
}

/// E-stop latches: no targets while latched, even with commands; reset: from the current pose.
static void estop_and_reset(void **state) {
  auto *e = static_cast<Env *>(*state);
  const Pose here = peer_pose(e);
  e->command(here, d6lcm::arm_command_t::REQUEST_ESTOP);
  assert_true(e->drive(1000, nullptr, [&] { return e->mode_is(d6lcm::arm_state_t::MODE_ESTOP); }));
  e->peer->clear();
  const Pose moved = offset(here, -0.01);
  e->drive(300, &moved);
  assert_true(e->mode_is(d6lcm::arm_state_t::MODE_ESTOP));
  for (const auto &q : e->peer->requests()) assert_false(q.has_target);
  e->command(here, d6lcm::arm_command_t::REQUEST_RESET);
  assert_true(e->drive(1000, nullptr, [&] { return e->mode_is(d6lcm::arm_state_t::MODE_IDLE); }));
  e->peer->clear();
  assert_true(e->drive(2000, &moved, [&] { return std::fabs(peer_pose(e)[0] - moved[0]) < 1e-12; }));
  check_targets(e->peer->requests());
}

/// The world goes quiet: MODE_FAULT naming the link, no targets; the arm moves
/// meanwhile; the world answers again: resumes from the arm's current pose.
static void world_gone_then_back(void **state) {
  auto *e = static_cast<Env *>(*state);
  const Pose here = peer_pose(e);
  e->peer->mute = true;
  assert_true(e->drive(2000, &here, [&] { return e->mode_is(d6lcm::arm_state_t::MODE_FAULT); }));
  assert_int_equal(e->state->fault_code, 2);
  assert_non_null(strstr(e->state->fault_text.c_str(), "no reply"));
  e->peer->clear();
  e->drive(200, &here);
  for (const auto &q : e->peer->requests()) assert_false(q.has_target);
  e->health.reset();
  assert_true(e->drive(2500, &here, [&] { return e->health.has_value(); }));
  assert_int_equal(e->health->state, d6lcm::node_health_t::STATE_FAULT);
  // The arm was moved 8 mm while the link was down.
  const Pose moved = offset(here, 0.0, 0.008);
  e->peer->set_pose(moved.data());
  e->peer->clear();
  e->peer->mute = false;
  assert_true(e->drive(2000, &here, [&] { return std::fabs(peer_pose(e)[1] - here[1]) < 1e-12; }));
  const auto reqs = e->peer->requests();
  bool first = true;
  for (const auto &q : reqs) {
    if (!q.has_target) continue;
    if (first) {  // the first target after the reconnect: within a step of where the arm is
      const double dy = std::fabs(q.arm.flange_pose_target_m_rad[1] - moved[1]);
      assert_true(dy <= kMaxStep + 1e-9);
      first = false;
    }
  }
  assert_false(first);
  check_targets(reqs);
}

static void clean_stop(void **state) {
  auto *e = static_cast<Env *>(*state);
  assert_int_equal(e->armd->stop(SIGTERM, 3000), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(idle_until_commanded),  cmocka_unit_test(steps_bounded_to_the_target),
      cmocka_unit_test(watchdog_holds),        cmocka_unit_test(refused_and_clamped),
      cmocka_unit_test(garbage_dropped_and_counted), cmocka_unit_test(gripper_channel),
      cmocka_unit_test(estop_and_reset),       cmocka_unit_test(world_gone_then_back),
      cmocka_unit_test(clean_stop),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
