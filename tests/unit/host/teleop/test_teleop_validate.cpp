// d6_teleop validation and conversions: random in-range samples pass, any
// non-finite or out-of-range component is dropped, late / future source
// times and duplicate / older seqs are dropped, and everything is counted;
// LCM -> DDS -> LCM is the identity.
#include <cmath>
#include <cstring>
#include <limits>

#include "d6_splitmix.h"
#include "teleop/convert.hpp"
#include "teleop/topics.hpp"
#include "teleop/validate.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include "cmocka.hpp"

using namespace d6::teleop;

namespace {
const int64_t kNow = 1000000000000LL;
const int64_t kTimeout = 250000000LL;

double uni(uint64_t *s, double lo, double hi) { return lo + (hi - lo) * d6_splitmix_unit(s); }

d6lcm::teleop_setpoint_t random_setpoint(uint64_t *s, int64_t seq, const Limits &l) {
  d6lcm::teleop_setpoint_t m{};
  m.seq = seq;
  m.source_time_ns = kNow - static_cast<int64_t>(uni(s, 0, 0.9) * kTimeout);
  for (int i = 0; i < 3; ++i) {
    m.dx_leader_m_rad[i] = uni(s, -l.dx_translation_m, l.dx_translation_m);
    m.dx_leader_m_rad[i + 3] = uni(s, -l.angle_rad, l.angle_rad);
  }
  m.gripper_position_ref_m = uni(s, l.gripper_min_m, l.gripper_max_m);
  return m;
}

d6lcm::teleop_feedback_t random_feedback(uint64_t *s, int64_t seq, const Limits &l) {
  d6lcm::teleop_feedback_t m{};
  m.seq = seq;
  m.source_time_ns = kNow - static_cast<int64_t>(uni(s, 0, 0.9) * kTimeout);
  for (int i = 0; i < 3; ++i) {
    m.wrench_ext_n_nm[i] = uni(s, -l.force_n, l.force_n);
    m.wrench_ext_n_nm[i + 3] = uni(s, -l.moment_nm, l.moment_nm);
    m.follower_tcp_pose_m_rad[i] = uni(s, -l.pose_translation_m, l.pose_translation_m);
    m.follower_tcp_pose_m_rad[i + 3] = uni(s, -l.angle_rad, l.angle_rad);
  }
  m.gripper_force_n = uni(s, -l.gripper_force_n, l.gripper_force_n);
  m.gripper_position_m = uni(s, l.gripper_min_m, l.gripper_max_m);
  return m;
}

const double kBad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity(), 1e6, -1e6};

void test_setpoints_in_range_accepted_bad_dropped(void **) {
  uint64_t s = 0x5e7;
  const Limits lim;
  StreamGate g(kTimeout, lim);
  int64_t seq = 0;
  for (int i = 0; i < 20000; ++i) {
    d6lcm::teleop_setpoint_t m = random_setpoint(&s, ++seq, lim);
    if (i % 2 == 0) {
      assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kAccepted));
    } else {
      // One component (of 7) made non-finite or far out of range.
      const int k = static_cast<int>(d6_splitmix64(&s) % 7);
      const double bad = kBad[d6_splitmix64(&s) % 5];
      if (k < 6)
        m.dx_leader_m_rad[k] = bad;
      else
        m.gripper_position_ref_m = bad;
      assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kInvalid));
    }
  }
  assert_int_equal(g.counters().received, 20000);
  assert_int_equal(g.counters().accepted, 10000);
  assert_int_equal(g.counters().invalid, 10000);
}

void test_feedback_in_range_accepted_bad_dropped(void **) {
  uint64_t s = 0xfeed;
  const Limits lim;
  StreamGate g(kTimeout, lim);
  for (int i = 0; i < 20000; ++i) {
    d6lcm::teleop_feedback_t m = random_feedback(&s, i + 1, lim);
    const bool corrupt = i % 3 == 0;
    if (corrupt) {
      const int k = static_cast<int>(d6_splitmix64(&s) % 14);
      const double bad = kBad[d6_splitmix64(&s) % 5];
      if (k < 6)
        m.wrench_ext_n_nm[k] = bad;
      else if (k < 12)
        m.follower_tcp_pose_m_rad[k - 6] = bad;
      else if (k == 12)
        m.gripper_force_n = bad;
      else
        m.gripper_position_m = bad;
    }
    const Verdict v = g.check(m, kNow);
    assert_int_equal(static_cast<int>(v), static_cast<int>(corrupt ? Verdict::kInvalid : Verdict::kAccepted));
  }
}

void test_age_and_order(void **) {
  uint64_t s = 7;
  const Limits lim;
  StreamGate g(kTimeout, lim);
  d6lcm::teleop_setpoint_t m = random_setpoint(&s, 10, lim);
  m.source_time_ns = kNow;
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kAccepted));
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kStaleSeq));  // duplicate
  m.seq = 9;
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kStaleSeq));  // older
  m.seq = 11;
  m.source_time_ns = kNow - kTimeout - 1;
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kLate));
  m.source_time_ns = kNow + kTimeout + 1;  // from the future: a broken clock
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kLate));
  m.source_time_ns = kNow - kTimeout;  // exactly the timeout: still fresh
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kAccepted));
  m.seq = 0;
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kInvalid));
  m.seq = -5;
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kInvalid));
  // A late or invalid sample never advances the seq.
  assert_int_equal(g.last_seq(), 11);
  const StreamCounters &c = g.counters();
  assert_int_equal(c.received, 8);
  assert_int_equal(c.accepted, 2);
  assert_int_equal(c.stale_seq, 2);
  assert_int_equal(c.late, 2);
  assert_int_equal(c.invalid, 2);
  assert_int_equal(c.dropped(), 6);
  g.reset_seq();
  m.seq = 1;
  m.source_time_ns = kNow;
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kAccepted));
}

// A sample of another session (TeleopEndpoint::poll_stream refuses it before
// the gate): counted invalid, and the gate is as it was: its seq, however
// high, neither holds back the own stream nor counts as accepted.
void test_refused_sample_leaves_the_gate(void **) {
  uint64_t s = 11;
  const Limits lim;
  StreamGate g(kTimeout, lim);
  d6lcm::teleop_setpoint_t m = random_setpoint(&s, 5, lim);
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kAccepted));
  assert_int_equal(static_cast<int>(g.refuse()), static_cast<int>(Verdict::kInvalid));  // "seq 1000" elsewhere
  assert_int_equal(g.last_seq(), 5);
  m.seq = 6;
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kAccepted));
  const StreamCounters &c = g.counters();
  assert_int_equal(c.received, 3);
  assert_int_equal(c.accepted, 2);
  assert_int_equal(c.invalid, 1);
  assert_int_equal(c.accepted + c.dropped(), c.received);
}

void test_restarted_sender(void **) {
  // Quiet for longer than the timeout, then seq 1 with a newer source time: a
  // restarted sender, accepted; a lower seq within the timeout stays stale.
  uint64_t s = 11;
  const Limits lim;
  StreamGate g(kTimeout, lim);
  d6lcm::teleop_setpoint_t m = random_setpoint(&s, 500, lim);
  m.source_time_ns = kNow;
  assert_int_equal(static_cast<int>(g.check(m, kNow)), static_cast<int>(Verdict::kAccepted));
  m.seq = 1;
  m.source_time_ns = kNow + kTimeout / 2;
  assert_int_equal(static_cast<int>(g.check(m, kNow + kTimeout / 2)), static_cast<int>(Verdict::kStaleSeq));
  const int64_t later = kNow + 2 * kTimeout;
  m.source_time_ns = later;
  assert_int_equal(static_cast<int>(g.check(m, later)), static_cast<int>(Verdict::kAccepted));
  assert_int_equal(g.last_seq(), 1);
  m.seq = 2;
  m.source_time_ns = later + 1;
  assert_int_equal(static_cast<int>(g.check(m, later + 1)), static_cast<int>(Verdict::kAccepted));
  m.seq = 1;  // the restarted sender's duplicate
  assert_int_equal(static_cast<int>(g.check(m, later + 2)), static_cast<int>(Verdict::kStaleSeq));
}

void test_random_order_never_goes_back(void **) {
  // Shuffled seqs: the accepted ones are strictly increasing, every other one is counted.
  uint64_t s = 99;
  const Limits lim;
  StreamGate g(kTimeout, lim);
  int64_t last = 0;
  for (int i = 0; i < 5000; ++i) {
    const int64_t seq = 1 + static_cast<int64_t>(d6_splitmix64(&s) % 3000);
    d6lcm::teleop_setpoint_t m = random_setpoint(&s, seq, lim);
    if (g.check(m, kNow) == Verdict::kAccepted) {
      assert_true(seq > last);
      last = seq;
    } else {
      assert_true(seq <= last);
    }
  }
  assert_int_equal(g.counters().accepted + g.counters().stale_seq, 5000);
}

void test_convert_round_trip(void **) {
  uint64_t s = 42;
  const Limits lim;
  for (int i = 0; i < 1000; ++i) {
    const d6lcm::teleop_setpoint_t a = random_setpoint(&s, i + 1, lim);
    const d6dds_TeleopSetpoint d = to_dds(a, "s1");
    assert_string_equal(d.session, "s1");
    const d6lcm::teleop_setpoint_t b = to_lcm(d);
    assert_int_equal(a.seq, b.seq);
    assert_int_equal(a.source_time_ns, b.source_time_ns);
    assert_memory_equal(a.dx_leader_m_rad, b.dx_leader_m_rad, sizeof a.dx_leader_m_rad);
    assert_true(a.gripper_position_ref_m == b.gripper_position_ref_m);
    const d6lcm::teleop_feedback_t f = random_feedback(&s, i + 1, lim);
    const d6lcm::teleop_feedback_t g = to_lcm(to_dds(f, "session_name_0123456789"));
    assert_memory_equal(f.wrench_ext_n_nm, g.wrench_ext_n_nm, sizeof f.wrench_ext_n_nm);
    assert_memory_equal(f.follower_tcp_pose_m_rad, g.follower_tcp_pose_m_rad, sizeof f.follower_tcp_pose_m_rad);
    assert_true(f.gripper_force_n == g.gripper_force_n && f.gripper_position_m == g.gripper_position_m);
    assert_int_equal(f.seq, g.seq);
  }
  // A session name longer than the IDL bound is cut, never overflows.
  const std::string longname(100, 'x');
  const d6dds_TeleopSetpoint d = to_dds(d6lcm::teleop_setpoint_t{}, longname);
  assert_int_equal(std::strlen(d.session), 32);  // string<32>
}

void test_session_names(void **) {
  assert_true(valid_session_name("s1"));
  assert_true(valid_session_name("Lab_2"));
  assert_true(valid_session_name(std::string(31, 'a').c_str()));
  assert_false(valid_session_name(std::string(32, 'a').c_str()));
  assert_false(valid_session_name(""));
  assert_false(valid_session_name(nullptr));
  assert_false(valid_session_name("a*"));
  assert_false(valid_session_name("../x"));
  assert_false(valid_session_name("a b"));
}
}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_setpoints_in_range_accepted_bad_dropped),
      cmocka_unit_test(test_feedback_in_range_accepted_bad_dropped),
      cmocka_unit_test(test_age_and_order),
      cmocka_unit_test(test_refused_sample_leaves_the_gate),
      cmocka_unit_test(test_restarted_sender),
      cmocka_unit_test(test_random_order_never_goes_back),
      cmocka_unit_test(test_convert_round_trip),
      cmocka_unit_test(test_session_names),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
