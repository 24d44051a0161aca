// host/nodes: the leader and follower nodes' input rules, teleop validation,
// watchdog fallbacks, gripper channel and command numbering.
#include <cmath>
#include <limits>

#include "d6_splitmix.h"
#include "nodes/follower.hpp"
#include "nodes/leader.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using namespace d6::nodes;
using d6::geometry::vec6;

static const double kNaN = std::numeric_limits<double>::quiet_NaN();
static const int64_t kMs = 1000000;

/// Inputs at rest: the flange 0.3 m up, the Delta6 at a plausible neutral pose.
static ArmState arm_at(int64_t t_ns) {
  ArmState a;
  a.present = true;
  a.t_ns = t_ns;
  a.flange = d6::control::FrameState::at(vec6(0.3, 0.0, 0.3, M_PI, 0.0, 0.0));
  return a;
}
static SensorSample sensor_at(int64_t t_ns, double fz = 0.0) {
  SensorSample s;
  s.present = true;
  s.t_ns = t_ns;
  s.valid = true;
  s.pose_tcp = vec6(0, 0, 0.167, 0, 0, 0);
  s.wrench_tcp = vec6(0, 0, fz, 0, 0, 0);
  return s;
}

static LeaderNode make_leader() {
  LeaderNode n;
  LeaderNodeParams p;
  assert_true(n.configure(p).ok());
  return n;
}
static FollowerNode make_follower() {
  FollowerNode n;
  FollowerNodeParams p;
  assert_true(n.configure(p).ok());
  return n;
}

static void test_leader_no_arm_state_no_command(void **state) {
  (void)state;
  LeaderNode n = make_leader();
  LeaderNodeInputs in;
  in.sensor = sensor_at(0);
  const LeaderNodeOutput &o = n.step(in, 0);
  assert_false(o.arm.send);
  assert_int_equal(o.hold, Hold::NoArmState);
  // Arm state but no sensor: not active, still nothing.
  in = LeaderNodeInputs{};
  in.arm = arm_at(0);
  assert_false(n.step(in, 1 * kMs).arm.send);
  assert_int_equal(n.last().hold, Hold::NotActive);
  assert_false(n.setpoint(in, 1 * kMs).has_value());
  // A stale sensor sample does not activate.
  in.sensor = sensor_at(0);
  assert_false(n.step(in, 100 * kMs).arm.send);
  assert_false(n.active());
}

static void test_leader_holds_on_bad_inputs(void **state) {
  (void)state;
  LeaderNode n = make_leader();
  LeaderNodeInputs in;
  in.arm = arm_at(0);
  in.sensor = sensor_at(0, 2.0);  // the operator pushes +2 N along z
  int64_t t = 0;
  const LeaderNodeOutput &o = n.step(in, t);
  assert_true(o.active && o.arm.send);
  uint64_t seq = o.arm.seq;
  for (int i = 0; i < 30; ++i) {
    t += 7 * kMs;
    in.arm.t_ns = in.sensor.t_ns = t;
    n.step(in, t);
    assert_true(n.last().arm.seq == ++seq);
    assert_int_equal(n.last().hold, Hold::None);
  }
  const d6::geometry::Vec6 moved = n.last().arm.flange_pose;
  // Invalid, non-finite, stale sensor; stale and faulted arm: hold, no motion.
  for (int c = 0; c < 5; ++c) {
    LeaderNodeInputs bad = in;
    t += 7 * kMs;
    bad.arm.t_ns = bad.sensor.t_ns = t;
    Hold expect = Hold::SensorInvalid;
    if (c == 0) bad.sensor.valid = false;
    if (c == 1) bad.sensor.wrench_tcp[2] = kNaN;
    if (c == 2) {
      bad.sensor.t_ns = t - 30 * kMs;
      expect = Hold::SensorStale;
    }
    if (c == 3) {
      bad.arm.t_ns = t - 60 * kMs;
      expect = Hold::ArmStale;
    }
    if (c == 4) {
      bad.arm.ok = false;
      expect = Hold::ArmFault;
    }
    for (int k = 0; k < 10; ++k) {
      n.step(bad, t);
      assert_true(n.last().arm.send);
      assert_true(n.last().arm.seq == ++seq);
      assert_int_equal(n.last().hold, expect);
      assert_true((n.last().arm.flange_pose - moved).cwiseAbs().maxCoeff() == 0.0);
      assert_false(n.setpoint(bad, t).has_value());
    }
  }
  assert_true(n.counters().sensor_invalid == 20 && n.counters().sensor_stale == 10 && n.counters().arm_stale == 20);
  assert_true(n.counters().holds == 50 && n.counters().controller_faults == 0);
  // Good inputs again: the admittance resumes from where it held (no jump).
  t += 7 * kMs;
  in.arm.t_ns = in.sensor.t_ns = t;
  n.step(in, t);
  assert_int_equal(n.last().hold, Hold::None);
  const double step_m = (n.last().arm.flange_pose - moved).head<3>().norm();
  assert_true(step_m > 0.0 && step_m < 1e-3);
  assert_true(n.setpoint(in, t).has_value());
}

static TeleopFeedback feedback(uint64_t seq, int64_t t, double fz) {
  TeleopFeedback m;
  m.seq = seq;
  m.source_time_ns = t;
  m.wrench_ext = vec6(0, 0, fz, 0, 0, 0);
  m.gripper_force_n = 4.0;
  return m;
}

static void test_leader_feedback_validation_and_watchdog(void **state) {
  (void)state;
  LeaderNode n = make_leader();
  int64_t t = 0;
  assert_int_equal(n.offer_feedback(feedback(1, t, -3.0), t), Offer::Accepted);
  assert_true(n.feedback_wrench_held()[2] == -3.0);
  assert_int_equal(n.offer_feedback(feedback(1, t, -2.0), t), Offer::Late);  // duplicate
  assert_int_equal(n.offer_feedback(feedback(3, t, -2.0), t), Offer::Accepted);
  assert_int_equal(n.offer_feedback(feedback(2, t, -1.0), t), Offer::Late);  // older
  assert_int_equal(n.offer_feedback(feedback(0, t, -1.0), t), Offer::Invalid);
  assert_int_equal(n.offer_feedback(feedback(4, t, kNaN), t), Offer::Invalid);
  assert_int_equal(n.offer_feedback(feedback(5, t, 1e3), t), Offer::Invalid);  // beyond 60 N
  TeleopFeedback g = feedback(6, t, -1.0);
  g.gripper_force_n = std::numeric_limits<double>::infinity();
  assert_int_equal(n.offer_feedback(g, t), Offer::Invalid);
  // Sent 300 ms before its arrival: older than the 0.25 s max age.
  assert_int_equal(n.offer_feedback(feedback(7, t, -1.0), t + 300 * kMs), Offer::Late);
  assert_true(n.feedback_wrench_held()[2] == -2.0);
  assert_true(n.counters().teleop_received == 2 && n.counters().teleop_invalid == 4 && n.counters().teleop_late == 3);

  // The reference is fresh within the hold timeout, then zeroed (fallback), gripper force too.
  LeaderNodeInputs in;
  in.arm = arm_at(t);
  in.sensor = sensor_at(t);
  in.gripper.present = true;
  in.gripper.t_ns = t;
  in.gripper.position_m = 0.03;
  n.step(in, t);
  assert_true(n.last().reference_fresh);
  assert_true(n.last().gripper.send && n.last().gripper.mode == GripperCommandOut::Mode::Force);
  assert_true(n.last().gripper.force_target_n == 4.0);
  const auto sp = n.setpoint(in, t);
  assert_true(sp && sp->gripper_valid && sp->gripper_position_ref_m == 0.03);
  t += 300 * kMs;
  in.arm.t_ns = in.sensor.t_ns = in.gripper.t_ns = t;
  n.step(in, t);
  assert_false(n.last().reference_fresh);
  assert_true(n.last().gripper.force_target_n == 0.0);
  assert_true(n.counters().teleop_timeouts == 1);
  assert_true(n.controller().last().reference_zeroed);
}

// A restarted leader/follower counts from 1 again: heard once its old stream
// has been quiet for longer than the hold timeout; a reordered old message is not.
static void test_restarted_sender(void **state) {
  (void)state;
  LeaderNode n = make_leader();
  assert_int_equal(n.offer_feedback(feedback(100, 0, -1.0), 0), Offer::Accepted);
  assert_int_equal(n.offer_feedback(feedback(1, 100 * kMs, -2.0), 100 * kMs), Offer::Late);  // not quiet yet
  assert_int_equal(n.offer_feedback(feedback(50, -10 * kMs, -2.0), 400 * kMs), Offer::Late);  // old, reordered
  assert_int_equal(n.offer_feedback(feedback(1, 400 * kMs, -3.0), 400 * kMs), Offer::Accepted);
  assert_true(n.feedback_wrench_held()[2] == -3.0);
  assert_int_equal(n.offer_feedback(feedback(2, 420 * kMs, -4.0), 420 * kMs), Offer::Accepted);
  assert_int_equal(n.offer_feedback(feedback(2, 430 * kMs, -4.0), 430 * kMs), Offer::Late);
}

static TeleopSetpoint setpoint(uint64_t seq, int64_t t, double dz) {
  TeleopSetpoint m;
  m.seq = seq;
  m.source_time_ns = t;
  m.dx_leader = vec6(0, 0, dz, 0, 0, 0);
  m.gripper_valid = true;
  m.gripper_position_ref_m = 0.05;
  return m;
}

static void test_follower_setpoints_and_gripper(void **state) {
  (void)state;
  FollowerNode n = make_follower();
  int64_t t = 0;
  assert_int_equal(n.offer_setpoint(setpoint(1, t, 0.01), t), Offer::Accepted);
  assert_int_equal(n.offer_setpoint(setpoint(1, t, 0.02), t), Offer::Late);
  assert_int_equal(n.offer_setpoint(setpoint(2, t, 5.0), t), Offer::Invalid);  // 5 m increment
  assert_int_equal(n.offer_setpoint(setpoint(3, t, kNaN), t), Offer::Invalid);
  TeleopSetpoint g = setpoint(4, t, 0.0);
  g.gripper_position_ref_m = kNaN;
  assert_int_equal(n.offer_setpoint(g, t), Offer::Invalid);
  g.gripper_valid = false;  // the opening is not used then
  assert_int_equal(n.offer_setpoint(g, t), Offer::Accepted);
  assert_true(n.increment_held()[2] == 0.0);
  TeleopSetpoint wide = setpoint(5, t, 0.01);
  wide.gripper_position_ref_m = 0.5;  // beyond the 0.08 m opening (but < 10×): clamped
  assert_int_equal(n.offer_setpoint(wide, t), Offer::Accepted);

  FollowerNodeInputs in;
  in.arm = arm_at(t);
  in.sensor = sensor_at(t);
  assert_false(n.feedback(in, t).has_value());  // not active yet
  n.step(in, t);
  assert_true(n.active() && n.last().arm.send && n.last().target_fresh);
  assert_false(n.last().gripper.send);  // no gripper state
  in.gripper.present = true;
  in.gripper.t_ns = t;
  in.gripper.force_n = 6.5;
  n.step(in, t);
  assert_true(n.last().gripper.send && n.last().gripper.mode == GripperCommandOut::Mode::Position);
  assert_true(n.last().gripper.position_target_m == 0.08 && n.last().gripper.force_limit_n == 20.0);
  const auto fb = n.feedback(in, t);
  assert_true(fb && fb->seq == 1 && fb->gripper_force_n == 6.5);
  // The stream goes stale: the target is held (no fault), the count says so.
  t += 300 * kMs;
  in.arm.t_ns = in.sensor.t_ns = in.gripper.t_ns = t;
  n.step(in, t);
  assert_false(n.last().target_fresh);
  assert_true(n.controller().last().target_held);
  assert_true(n.counters().teleop_timeouts == 1 && n.counters().controller_faults == 0);
  // Stale sensor: hold, and no feedback (the leader's watchdog zeroes its reference).
  SensorSample old = in.sensor;
  in.sensor.t_ns = t - 100 * kMs;
  const d6::geometry::Vec6 before = n.last().arm.flange_pose;
  n.step(in, t);
  assert_int_equal(n.last().hold, Hold::SensorStale);
  assert_true((n.last().arm.flange_pose - before).cwiseAbs().maxCoeff() == 0.0);
  assert_false(n.feedback(in, t).has_value());
  in.sensor = old;
}

// Command numbers: the node counts every command (held ones too), and maps the
// arm's report back to the controller's own numbers for eq. 6.
static void test_follower_command_numbers(void **state) {
  (void)state;
  FollowerNode n = make_follower();
  FollowerNodeInputs in;
  int64_t t = 0;
  in.arm = arm_at(t);
  in.sensor = sensor_at(t);
  in.local_target = vec6(0.3, 0.0, 0.3 - 0.167 - 0.01, M_PI, 0.0, 0.0);
  uint64_t last_seq = 0;
  for (int i = 0; i < 400; ++i) {
    t += 7 * kMs;
    in.sensor.t_ns = t;
    in.arm.t_ns = (i % 10 == 9) ? t - 100 * kMs : t;  // every 10th step: stale arm → hold
    n.step(in, t);
    assert_true(n.last().arm.send && n.last().arm.seq == last_seq + 1);
    last_seq = n.last().arm.seq;
    assert_int_equal(n.last().hold, (i % 10 == 9) ? Hold::ArmStale : Hold::None);
    in.arm.command_seq_applied = last_seq;  // an arm that applies each command at once
    in.arm.flange.pose = n.last().arm.flange_pose;
  }
  assert_true(n.counters().commands == 400 && n.counters().holds == 40);
  assert_true(n.controller().last().seq == 360);
  assert_true(n.counters().controller_faults == 0);
}

// Random garbage in every input never yields a non-finite command or message.
static void test_random_garbage_never_moves_wildly(void **state) {
  (void)state;
  uint64_t s = 99;
  LeaderNode l = make_leader();
  FollowerNode f = make_follower();
  LeaderNodeInputs li;
  FollowerNodeInputs fi;
  li.arm = fi.arm = arm_at(0);
  li.sensor = fi.sensor = sensor_at(0);
  int64_t t = 0;
  auto junk = [&](double scale) {
    const double u = d6_splitmix_unit(&s);
    if (u < 0.05) return kNaN;
    if (u < 0.1) return std::numeric_limits<double>::infinity();
    return scale * (2 * d6_splitmix_unit(&s) - 1);
  };
  for (int i = 0; i < 5000; ++i) {
    t += 7 * kMs;
    LeaderNodeInputs a = li;
    FollowerNodeInputs b = fi;
    a.arm.t_ns = b.arm.t_ns = a.sensor.t_ns = b.sensor.t_ns = t;
    if (d6_splitmix_unit(&s) < 0.3) {
      a.sensor.wrench_tcp[static_cast<int>(d6_splitmix64(&s) % 6)] = junk(100);
      b.sensor.wrench_tcp[static_cast<int>(d6_splitmix64(&s) % 6)] = junk(100);
      a.sensor.valid = b.sensor.valid = d6_splitmix_unit(&s) < 0.5;
    }
    TeleopFeedback fm = feedback(d6_splitmix64(&s) % 8000, t, junk(80));
    fm.follower_tcp_pose[0] = junk(1);
    l.offer_feedback(fm, t);
    TeleopSetpoint sm = setpoint(d6_splitmix64(&s) % 8000, t, junk(0.02));
    sm.dx_leader[3] = junk(0.01);
    f.offer_setpoint(sm, t);
    const auto &lo = l.step(a, t);
    const auto &fo = f.step(b, t);
    assert_true(d6::geometry::all_finite(lo.arm.flange_pose) && d6::geometry::all_finite(fo.arm.flange_pose));
    if (auto m = l.setpoint(a, t)) assert_true(d6::geometry::all_finite(m->dx_leader));
    if (auto m = f.feedback(b, t)) assert_true(d6::geometry::all_finite(m->wrench_ext));
  }
  assert_true(l.counters().teleop_invalid > 0 && l.counters().teleop_late > 0 && l.counters().sensor_invalid > 0);
  assert_true(f.counters().teleop_invalid > 0 && f.counters().teleop_late > 0 && f.counters().sensor_invalid > 0);
}

static void test_params_name_the_field(void **state) {
  (void)state;
  LeaderNodeParams lp;
  lp.timing.sensor_timeout_s = -1;
  LeaderNode l;
  assert_string_equal(l.configure(lp).parameter.c_str(), "timing.sensor_timeout_s");
  lp = LeaderNodeParams{};
  lp.controller.admittance.damping[2] = -1;
  assert_string_equal(l.configure(lp).parameter.c_str(), "controller.admittance.damping[2]");
  FollowerNodeParams fp;
  fp.gripper_force_limit_n = 0;
  FollowerNode f;
  assert_string_equal(f.configure(fp).parameter.c_str(), "gripper_force_limit_n");
  fp = FollowerNodeParams{};
  fp.timing.teleop.timeout_s = 0;
  assert_string_equal(f.configure(fp).parameter.c_str(), "timing.teleop.timeout_s");
  assert_string_equal(hold_name(Hold::SensorStale), "sensor-stale");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_leader_no_arm_state_no_command),
      cmocka_unit_test(test_leader_holds_on_bad_inputs),
      cmocka_unit_test(test_leader_feedback_validation_and_watchdog),
      cmocka_unit_test(test_restarted_sender),
      cmocka_unit_test(test_follower_setpoints_and_gripper),
      cmocka_unit_test(test_follower_command_numbers),
      cmocka_unit_test(test_random_garbage_never_moves_wildly),
      cmocka_unit_test(test_params_name_the_field),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
