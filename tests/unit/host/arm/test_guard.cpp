// The arm command guard (host/arm/guard.hpp): properties over random targets
// with a fixed seed. Never a setpoint step larger than the limit, never
// outside the box, non-finite refused, watchdog holds, the e-stop latches until
// a reset, the first setpoint after a hold/reconnect/reset starts from the
// current pose, stale/duplicate commands dropped.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmath>
#include <limits>

#include "arm/guard.hpp"
#include "d6_splitmix.h"
#include "cmocka.hpp"

using namespace d6::arm;

namespace {
const int64_t kMs = 1000000;
const double kDt = 0.004;  // 250 Hz

double uni(uint64_t *s, double lo, double hi) { return lo + (hi - lo) * d6_splitmix_unit(s); }

Vec6 random_pose(uint64_t *s, double pos, double ang) {
  Vec6 v;
  for (int i = 0; i < 3; ++i) v[i] = uni(s, -pos, pos);
  for (int i = 3; i < 6; ++i) v[i] = uni(s, -ang, ang);
  return v;
}

Command cmd(int64_t seq, int64_t t_ns, const Vec6 &target, int8_t request = 0) {
  Command c;
  c.seq = seq;
  c.t_ns = t_ns;
  c.target = target;
  c.request = request;
  return c;
}

GuardParams params() {
  GuardParams p;
  p.max_jump_m = 10.0;  // the jump refusal has its own test
  p.max_jump_rad = 10.0;
  return p;
}

bool inside(const GuardParams &p, const Vec6 &v) {
  for (int i = 0; i < 3; ++i)
    if (v[i] < p.box_min[i] - 1e-12 || v[i] > p.box_max[i] + 1e-12) return false;
  return true;
}
}  // namespace

/// Random targets (some far outside the box, some far away): every setpoint
/// is inside the box and within the step limits of the previous one.
static void never_steps_past_the_limits_nor_leaves_the_box(void **) {
  uint64_t seed = 0xA11CE5EEDULL;
  const GuardParams p = params();
  Guard g(p);
  Vec6 current = Vec6::Zero();
  Vec6 prev = current;
  bool have_prev = false;
  int64_t t = 1000 * kMs;
  int64_t seq = 0;
  int clamped = 0, steps = 0;
  for (int i = 0; i < 20000; ++i) {
    t += 4 * kMs;
    if (i % 3 == 0) assert_int_equal(static_cast<int>(g.offer(cmd(++seq, t, random_pose(&seed, 0.9, 2.5)), t)), static_cast<int>(Offer::Accepted));
    const GuardOutput o = g.step(t, kDt, true, current);
    assert_true(o.send);
    assert_int_equal(o.mode, kModePosition);
    const Vec6 &sp = o.target.flange_pose;
    assert_true(sp.allFinite());
    assert_true(inside(p, sp));
    const Vec6 &from = have_prev ? prev : current;
    const double dm = (sp.head<3>() - from.head<3>()).norm();
    const double dr = rotation_angle(from, sp);
    assert_true(dm <= std::min(p.max_step_m, p.max_speed_mps * kDt) + 1e-12);
    assert_true(dr <= std::min(p.max_step_rad, p.max_speed_radps * kDt) + 1e-9);
    if (o.flags & kGuardClampedStep) ++clamped;
    ++steps;
    prev = sp;
    have_prev = true;
    current = sp;  // an ideal arm
  }
  assert_true(clamped > steps / 2);  // the random targets are mostly far: the limit acted
  assert_true(g.counters().clamped_workspace > 0);
}

/// A long period (e.g. a late tick) never lets the step exceed max_step.
static void max_step_bounds_a_long_period(void **) {
  GuardParams p = params();
  p.max_speed_mps = 10.0;
  p.max_speed_radps = 50.0;
  Guard g(p);
  int64_t t = kMs;
  g.offer(cmd(1, t, (Vec6() << 0.3, 0, 0, 0.3, 0, 0).finished()), t);
  const GuardOutput o = g.step(t, 1.0, true, Vec6::Zero());
  assert_true(std::fabs(o.target.flange_pose[0] - p.max_step_m) < 1e-12);
  assert_true(std::fabs(rotation_angle(Vec6::Zero(), o.target.flange_pose) - p.max_step_rad) < 1e-9);
  assert_true(o.flags & kGuardClampedStep);
}

/// A reachable target is reached exactly, and then the setpoint stays on it.
static void reaches_a_near_target_exactly(void **) {
  Guard g(params());
  const Vec6 tgt = (Vec6() << 0.0005, -0.0003, 0.0002, 0.001, -0.002, 0.003).finished();
  int64_t t = kMs;
  g.offer(cmd(1, t, tgt), t);
  const GuardOutput o = g.step(t, kDt, true, Vec6::Zero());
  assert_int_equal(o.flags, kGuardNone);
  for (int i = 0; i < 6; ++i) assert_true(o.target.flange_pose[i] == tgt[i]);
  assert_int_equal(o.target.seq, 1);
}

/// Non-finite targets are dropped (reported as refused), never sent.
static void non_finite_is_refused(void **) {
  uint64_t seed = 7;
  Guard g(params());
  int64_t t = kMs;
  const Vec6 good = random_pose(&seed, 0.001, 0.001);
  g.offer(cmd(1, t, good), t);
  GuardOutput o = g.step(t, kDt, true, Vec6::Zero());
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (int i = 0; i < 60; ++i) {
    t += 4 * kMs;
    Vec6 v = random_pose(&seed, 0.1, 0.1);
    v[i % 6] = bad[i % 3];
    assert_int_equal(static_cast<int>(g.offer(cmd(2 + i, t, v), t)), static_cast<int>(Offer::Invalid));
    o = g.step(t, kDt, true, good);
    assert_true(o.flags & kGuardRefused);
    assert_true(o.target.flange_pose.allFinite());
    for (int k = 0; k < 6; ++k) assert_true(o.target.flange_pose[k] == good[k]);
  }
  assert_int_equal(g.counters().invalid, 60);
}

/// Workspace: clamp puts the target on the box; refuse holds the setpoint.
static void workspace_clamp_or_refuse(void **) {
  uint64_t seed = 99;
  for (int pass = 0; pass < 2; ++pass) {
    GuardParams p = params();
    p.workspace_action = pass == 0 ? Action::Clamp : Action::Refuse;
    p.max_step_m = 1.0;
    p.max_speed_mps = 1000.0;
    Guard g(p);
    int64_t t = kMs;
    for (int i = 0; i < 200; ++i) {
      t += 4 * kMs;
      Vec6 v = random_pose(&seed, 0.4, 0.0);
      v[i % 3] = (i % 2 ? 1 : -1) * uni(&seed, 0.51, 3.0);  // outside on one axis
      g.offer(cmd(i + 1, t, v), t);
      const GuardOutput o = g.step(t, kDt, true, Vec6::Zero());
      assert_true(inside(p, o.target.flange_pose));
      if (pass == 0) {
        assert_true(o.flags & kGuardClampedWorkspace);
        assert_int_equal(o.mode, kModePosition);
      } else {
        assert_true(o.flags & kGuardRefused);
        assert_int_equal(o.mode, kModeHold);
        for (int k = 0; k < 6; ++k) assert_true(o.target.flange_pose[k] == 0.0);
      }
    }
  }
}

/// step_action refuse: a target that needs a larger step holds the setpoint.
static void step_refuse_holds(void **) {
  GuardParams p = params();
  p.step_action = Action::Refuse;
  Guard g(p);
  int64_t t = kMs;
  g.offer(cmd(1, t, (Vec6() << 0.01, 0, 0, 0, 0, 0).finished()), t);
  GuardOutput o = g.step(t, kDt, true, Vec6::Zero());
  assert_int_equal(o.mode, kModeHold);
  assert_true(o.flags & kGuardRefused);
  assert_true(o.target.flange_pose.isZero());
  t += 4 * kMs;
  g.offer(cmd(2, t, (Vec6() << 0.0005, 0, 0, 0, 0, 0).finished()), t);
  o = g.step(t, kDt, true, Vec6::Zero());
  assert_int_equal(o.mode, kModePosition);
  assert_true(o.target.flange_pose[0] == 0.0005);
}

/// A target farther than max_jump from the setpoint is refused.
static void far_target_is_refused(void **) {
  GuardParams p;
  Guard g(p);
  int64_t t = kMs;
  g.offer(cmd(1, t, (Vec6() << 0.2, 0, 0, 0, 0, 0).finished()), t);
  GuardOutput o = g.step(t, kDt, true, Vec6::Zero());
  assert_true(o.flags & kGuardRefused);
  assert_int_equal(o.mode, kModeHold);
  t += 4 * kMs;
  g.offer(cmd(2, t, (Vec6() << 0, 0, 0, 0, 0, 1.0).finished()), t);
  o = g.step(t, kDt, true, Vec6::Zero());
  assert_true(o.flags & kGuardRefused);
  assert_int_equal(g.counters().refused, 2);
}

/// No fresh command within the timeout: hold the setpoint (watchdog flag);
/// a new command continues from the held setpoint, within the step limit.
static void watchdog_holds_then_resumes_from_the_setpoint(void **) {
  const GuardParams p = params();
  Guard g(p);
  int64_t t = kMs;
  const Vec6 far = (Vec6() << 0.04, 0, 0, 0, 0, 0).finished();
  g.offer(cmd(1, t, far), t);
  GuardOutput o;
  for (int i = 0; i < 10; ++i) {
    o = g.step(t, kDt, true, Vec6::Zero());
    t += 4 * kMs;
  }
  const Vec6 held = o.target.flange_pose;
  t += static_cast<int64_t>(p.command_timeout_s * 1e9);
  for (int i = 0; i < 50; ++i) {
    o = g.step(t, kDt, true, 0.5 * held);  // the arm lags: the hold keeps the setpoint
    assert_int_equal(o.mode, kModeHold);
    assert_true(o.flags & kGuardWatchdog);
    assert_true(o.send);
    assert_true(o.target.flange_pose == held);
    t += 4 * kMs;
  }
  assert_int_equal(g.counters().watchdog_holds, 1);
  // A restarted sender (seq from 1 again) is heard after the stream went stale.
  assert_int_equal(static_cast<int>(g.offer(cmd(1, t, far), t)), static_cast<int>(Offer::Accepted));
  o = g.step(t, kDt, true, 0.5 * held);
  assert_int_equal(o.mode, kModePosition);
  assert_true((o.target.flange_pose - held).head<3>().norm() <= std::min(p.max_step_m, p.max_speed_mps * kDt) + 1e-12);
}

/// Seq order and source age: duplicates, older seqs and old stamps are late;
/// seq <= 0 and future stamps invalid; gaps counted as lost.
static void stale_and_duplicate_commands_dropped(void **) {
  Guard g(params());
  const int64_t t = 10000 * kMs;
  const Vec6 v = Vec6::Zero();
  assert_int_equal(static_cast<int>(g.offer(cmd(5, t, v), t)), static_cast<int>(Offer::Accepted));
  assert_int_equal(static_cast<int>(g.offer(cmd(5, t, v), t + kMs)), static_cast<int>(Offer::Late));
  assert_int_equal(static_cast<int>(g.offer(cmd(4, t, v), t + kMs)), static_cast<int>(Offer::Late));
  assert_int_equal(static_cast<int>(g.offer(cmd(6, t - 200 * kMs, v), t + kMs)), static_cast<int>(Offer::Late));
  assert_int_equal(static_cast<int>(g.offer(cmd(0, t, v), t + kMs)), static_cast<int>(Offer::Invalid));
  assert_int_equal(static_cast<int>(g.offer(cmd(7, t + 500 * kMs, v), t + kMs)), static_cast<int>(Offer::Invalid));
  assert_int_equal(static_cast<int>(g.offer(cmd(7, t, v, 9), t + kMs)), static_cast<int>(Offer::Invalid));
  assert_int_equal(static_cast<int>(g.offer(cmd(9, t, v), t + 2 * kMs)), static_cast<int>(Offer::Accepted));
  assert_int_equal(g.counters().late, 3);
  assert_int_equal(g.counters().invalid, 3);
  assert_int_equal(g.counters().lost, 3);
}

/// E-stop latches (nothing sent, later commands ignored) until a reset; after
/// the reset the setpoint starts from the arm's current pose.
static void estop_latches_until_reset(void **) {
  uint64_t seed = 3;
  const GuardParams p = params();
  Guard g(p);
  int64_t t = kMs;
  g.offer(cmd(1, t, random_pose(&seed, 0.3, 0.3)), t);
  g.step(t, kDt, true, Vec6::Zero());
  // An e-stop from any well-formed message, even a NaN target and an old seq.
  Vec6 nan = Vec6::Constant(std::numeric_limits<double>::quiet_NaN());
  assert_int_equal(static_cast<int>(g.offer(cmd(0, 0, nan, 1), t)), static_cast<int>(Offer::EStop));
  for (int i = 0; i < 100; ++i) {
    t += 4 * kMs;
    g.offer(cmd(2 + i, t, random_pose(&seed, 0.3, 0.3)), t);
    const GuardOutput o = g.step(t, kDt, true, Vec6::Zero());
    assert_false(o.send);
    assert_int_equal(o.mode, kModeEstop);
    assert_true(g.estop_latched());
  }
  assert_int_equal(static_cast<int>(g.offer(cmd(500, t, Vec6::Zero(), 2), t)), static_cast<int>(Offer::Reset));
  assert_false(g.estop_latched());
  // After the reset: idle until a new command, then from the current pose.
  GuardOutput o = g.step(t, kDt, true, Vec6::Zero());
  assert_false(o.send);
  assert_int_equal(o.mode, kModeIdle);
  const Vec6 current = random_pose(&seed, 0.1, 0.1);
  t += 4 * kMs;
  g.offer(cmd(1, t, random_pose(&seed, 0.3, 0.3)), t);
  o = g.step(t, kDt, true, current);
  assert_true(o.send);
  assert_true((o.target.flange_pose - current).head<3>().norm() <= p.max_speed_mps * kDt + 1e-12);
  assert_true(rotation_angle(current, o.target.flange_pose) <= p.max_speed_radps * kDt + 1e-9);
}

/// A driver fault sends nothing; after the reconnect the setpoint starts from
/// the arm's current pose (never a jump back to the old setpoint).
static void fault_then_reconnect_starts_from_current_pose(void **) {
  uint64_t seed = 11;
  const GuardParams p = params();
  for (int trial = 0; trial < 200; ++trial) {
    Guard g(p);
    int64_t t = kMs;
    Vec6 current = Vec6::Zero();
    const Vec6 tgt = random_pose(&seed, 0.3, 0.5);
    int64_t seq = 0;
    for (int i = 0; i < 20; ++i, t += 4 * kMs) {
      g.offer(cmd(++seq, t, tgt), t);
      current = g.step(t, kDt, true, current).target.flange_pose;
    }
    for (int i = 0; i < 10; ++i, t += 4 * kMs) {
      g.offer(cmd(++seq, t, tgt), t);
      const GuardOutput o = g.step(t, kDt, false, current);
      assert_false(o.send);
      assert_int_equal(o.mode, kModeFault);
    }
    const Vec6 moved = random_pose(&seed, 0.3, 0.5);  // where the arm is after the outage
    g.offer(cmd(++seq, t, tgt), t);
    const GuardOutput o = g.step(t, kDt, true, moved);
    assert_true(o.send);
    assert_true((o.target.flange_pose - moved).head<3>().norm() <= p.max_speed_mps * kDt + 1e-12);
    assert_true(rotation_angle(moved, o.target.flange_pose) <= p.max_speed_radps * kDt + 1e-9);
  }
}

/// Before any command: idle, nothing sent.
static void idle_before_the_first_command(void **) {
  Guard g(params());
  const GuardOutput o = g.step(kMs, kDt, true, Vec6::Zero());
  assert_false(o.send);
  assert_int_equal(o.mode, kModeIdle);
}

/// rotate_towards moves by exactly the limit along the geodesic.
static void rotation_helpers(void **) {
  uint64_t seed = 5;
  for (int i = 0; i < 1000; ++i) {
    const Vec6 a = random_pose(&seed, 0, 1.2), b = random_pose(&seed, 0, 1.2);
    const double ang = rotation_angle(a, b);
    const double lim = uni(&seed, 0, ang);
    Vec6 c = a;
    c.tail<3>() = rotate_towards(a, b, lim);
    assert_true(std::fabs(rotation_angle(a, c) - lim) < 1e-7);
    assert_true(std::fabs(rotation_angle(c, b) - (ang - lim)) < 1e-7);
  }
}

static void params_checked(void **) {
  GuardParams p;
  assert_true(p.check().empty());
  p.max_step_m = 0;
  assert_false(p.check().empty());
  p = GuardParams{};
  p.box_min[1] = p.box_max[1];
  assert_false(p.check().empty());
  p = GuardParams{};
  p.command_timeout_s = std::numeric_limits<double>::quiet_NaN();
  assert_false(p.check().empty());
}

/// Gripper: ranges, order, staleness (force renders zero, position holds).
static void gripper_guard(void **) {
  GripperGuardParams p;
  GripperGuard g(p);
  GripperTarget x;
  const int64_t t = 1000 * kMs;
  assert_false(g.target(t, x));
  GripperTarget f;
  f.mode = 2;
  f.force_n = 3.0;
  f.seq = 1;
  assert_int_equal(static_cast<int>(g.offer(f, t, t)), static_cast<int>(Offer::Accepted));
  f.seq = 1;
  assert_int_equal(static_cast<int>(g.offer(f, t, t)), static_cast<int>(Offer::Late));
  f.seq = 2;
  f.force_n = 1e6;
  assert_int_equal(static_cast<int>(g.offer(f, t, t)), static_cast<int>(Offer::Invalid));
  f.force_n = std::numeric_limits<double>::quiet_NaN();
  assert_int_equal(static_cast<int>(g.offer(f, t, t)), static_cast<int>(Offer::Invalid));
  f.force_n = 3;
  f.mode = 7;
  assert_int_equal(static_cast<int>(g.offer(f, t, t)), static_cast<int>(Offer::Invalid));
  f.mode = 1;
  f.position_m = -0.01;
  assert_int_equal(static_cast<int>(g.offer(f, t, t)), static_cast<int>(Offer::Invalid));
  assert_true(g.target(t + kMs, x));
  assert_true(x.force_n == 3.0);
  assert_true(g.target(t + 300 * kMs, x));
  assert_true(x.force_n == 0.0);  // stale force reference renders nothing
  f.mode = 1;
  f.position_m = 0.04;
  f.seq = 3;
  const int64_t t2 = t + 400 * kMs;
  assert_int_equal(static_cast<int>(g.offer(f, t2, t2)), static_cast<int>(Offer::Accepted));
  assert_true(g.target(t2 + 300 * kMs, x));
  assert_true(x.position_m == 0.04);  // stale position is held
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(never_steps_past_the_limits_nor_leaves_the_box),
      cmocka_unit_test(max_step_bounds_a_long_period),
      cmocka_unit_test(reaches_a_near_target_exactly),
      cmocka_unit_test(non_finite_is_refused),
      cmocka_unit_test(workspace_clamp_or_refuse),
      cmocka_unit_test(step_refuse_holds),
      cmocka_unit_test(far_target_is_refused),
      cmocka_unit_test(watchdog_holds_then_resumes_from_the_setpoint),
      cmocka_unit_test(stale_and_duplicate_commands_dropped),
      cmocka_unit_test(estop_latches_until_reset),
      cmocka_unit_test(fault_then_reconnect_starts_from_current_pose),
      cmocka_unit_test(idle_before_the_first_command),
      cmocka_unit_test(rotation_helpers),
      cmocka_unit_test(params_checked),
      cmocka_unit_test(gripper_guard),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
