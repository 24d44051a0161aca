// Latest-sample hold and watchdog; controller fallbacks driven by it.
#include "control/follower.hpp"
#include "control/leader.hpp"
#include "control/watchdog.hpp"
#include <cstring>
#include <new>

#include "test_util.hpp"

using namespace d6::control;

namespace {
const std::int64_t kMs = 1000000;
}

static void holds_latest_and_times_out(void **) {
  LatestSampleHold<Vec6> h(WatchdogParams{0.1});
  WatchdogStatus s = h.poll(0);
  assert_false(s.fresh);
  assert_false(s.timed_out);
  assert_false(h.has_sample());
  assert_true(h.offer(vec6(1, 0, 0, 0, 0, 0), 1, -5 * kMs, 0));
  s = h.poll(50 * kMs);
  assert_true(s.fresh);
  NEAR(s.age_s, 0.05, 1e-12);
  NEAR(h.value()[0], 1.0, 0);
  assert_int_equal(h.sender_stamp_ns(), -5 * kMs);
  // Held between updates, stale after the timeout (edge reported once).
  s = h.poll(100 * kMs);
  assert_true(s.fresh);
  s = h.poll(101 * kMs);
  assert_false(s.fresh);
  assert_true(s.timed_out);
  s = h.poll(200 * kMs);
  assert_false(s.timed_out);
  assert_int_equal(h.timeouts(), 1);
  NEAR(h.value()[0], 1.0, 0);  // still the latest sample
  // Recovery edge.
  assert_true(h.offer(vec6(2, 0, 0, 0, 0, 0), 2, 190 * kMs, 205 * kMs));
  s = h.poll(210 * kMs);
  assert_true(s.fresh);
  assert_true(s.recovered);
  assert_false(h.poll(220 * kMs).recovered);
}

// Before the first sample (and after reset()) the held value is zero, also for
// Eigen vectors, whose default constructor leaves them uninitialised: built
// over memory filled with NaN bytes, value() must still read as zero.
static void value_is_zero_before_the_first_sample(void **) {
  using Hold = LatestSampleHold<Vec6>;
  alignas(Hold) unsigned char buf[sizeof(Hold)];
  std::memset(buf, 0xff, sizeof buf);  // 0xff…ff is a NaN double
  Hold *h = new (buf) Hold(WatchdogParams{0.1});
  assert_false(h->has_sample());
  NEAR6(h->value(), Vec6::Zero(), 0);
  assert_true(h->offer(vec6(1, 2, 3, 4, 5, 6), 1, 0, 0));
  h->reset();
  NEAR6(h->value(), Vec6::Zero(), 0);
  h->~Hold();
  LatestSampleHold<int> i;
  assert_int_equal(i.value(), 0);
}

static void rejects_old_and_duplicate_sequence_numbers(void **) {
  LatestSampleHold<int> h;
  assert_true(h.offer(10, 5, 0, 0));
  assert_false(h.offer(9, 4, 0, kMs));   // reordered, older
  assert_false(h.offer(11, 5, 0, kMs));  // duplicate
  assert_int_equal(h.value(), 10);
  assert_true(h.offer(12, 7, 0, 2 * kMs));
  assert_int_equal(h.value(), 12);
  assert_int_equal(h.accepted(), 2);
  assert_int_equal(h.rejected(), 2);
  // A rejected late sample does not refresh the watchdog.
  WatchdogParams p;
  p.timeout_s = 0.01;
  LatestSampleHold<int> w(p);
  w.offer(1, 2, 0, 0);
  w.offer(0, 1, 0, 9 * kMs);
  assert_false(w.poll(15 * kMs).fresh);
  w.reset();
  assert_false(w.has_sample());
  assert_int_equal(w.accepted(), 0);
  assert_true(WatchdogParams{}.valid());
  assert_false(WatchdogParams{0.0}.valid());
}

// Follower: teleop targets through the watchdog; when they stop, the pose
// target is held (and reported) even though the stream's last value is stale.
static void follower_holds_pose_target_on_timeout(void **) {
  d6_params_t m;
  d6_params_default(&m);
  Vec6 neutral;
  assert_int_equal(d6_neutral_pose(&m, neutral.data()), D6_OK);
  FollowerController c;
  assert_true(c.configure(FollowerParams{}).ok());
  assert_true(c.activate(FrameState::at(Vec6::Zero()), FrameState::at(neutral)));
  LatestSampleHold<Vec6> link(WatchdogParams{0.25});
  Vec6 flange = Vec6::Zero();
  const std::int64_t step_ns = 6666667;
  int held_steps = 0;
  Vec6 last_target = c.tcp_pose_0();
  for (int k = 0; k < 300; ++k) {
    const std::int64_t now = k * step_ns;
    if (k % 3 == 0 && k < 150) {  // 50 Hz for 1 s, then nothing
      Vec6 tgt = c.tcp_pose_0();
      tgt[0] += 0.0001 * k;
      link.offer(tgt, static_cast<std::uint64_t>(k + 1), now, now);
      last_target = tgt;
    }
    const WatchdogStatus s = link.poll(now);
    FollowerInput in;
    in.flange = FrameState::at(flange);
    in.delta6 = FrameState::at(neutral);
    in.tcp_target = link.value();
    in.target_fresh = s.fresh;
    const FollowerCommand &cmd = c.step(in, step_ns * 1e-9);
    assert_true(cmd.ok());
    if (cmd.target_held) {
      ++held_steps;
      NEAR6(cmd.tcp_target, last_target, 0);
    }
    flange = cmd.flange.pose;
  }
  assert_int_equal(link.timeouts(), 1);
  // 1 s of data (last at k = 147), stale after 0.25 s: held from k = 185 on.
  assert_true(held_steps >= 110 && held_steps <= 116);
}

// Leader: haptic stream stops → reference zeroed and reported.
static void leader_zeroes_reference_on_timeout(void **) {
  d6_params_t m;
  d6_params_default(&m);
  Vec6 neutral;
  assert_int_equal(d6_neutral_pose(&m, neutral.data()), D6_OK);
  LeaderController c;
  assert_true(c.configure(LeaderParams{}).ok());
  assert_true(c.activate(FrameState::at(Vec6::Zero()), FrameState::at(neutral)));
  LatestSampleHold<Vec6> link(WatchdogParams{0.25});
  link.offer(vec6(0, 0, 3.0, 0, 0, 0), 1, 0, 0);
  int zeroed = 0;
  LeaderCommand cmd;
  for (int k = 0; k < 150; ++k) {
    const std::int64_t now = k * 6666667LL;
    const WatchdogStatus s = link.poll(now);
    LeaderInput in;
    in.wrench_reference = link.value();
    in.reference_fresh = s.fresh;
    cmd = c.step(in, 1.0 / 150.0);
    assert_true(cmd.ok());
    if (cmd.reference_zeroed) ++zeroed;
  }
  assert_true(zeroed >= 110 && zeroed <= 113);
  NEAR(cmd.reference_filtered[2], 0.0, 0.2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(holds_latest_and_times_out),
      cmocka_unit_test(value_is_zero_before_the_first_sample),
      cmocka_unit_test(rejects_old_and_duplicate_sequence_numbers),
      cmocka_unit_test(follower_holds_pose_target_on_timeout),
      cmocka_unit_test(leader_zeroes_reference_on_timeout),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
