// The teleop pipeline in one process: leader increments ΔX^L at f_tele through
// the network model (each Table I profile) into the follower's latest-sample
// hold and watchdog, then the coupling and the follower controller on a
// perfect arm in free space. Checks: no spurious timeouts, reordered samples
// rejected, the follower tracks the leader's motion, and when the link is cut
// the watchdog fires and the follower holds its pose target.
#include "netem/netem.hpp"
#include "test_util.hpp"

using namespace d6::control;
namespace netem = d6::netem;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kTickNs = 6666667;  // f_impd = 150 Hz
constexpr int kTelePerTicks = 3;           // f_tele = 50 Hz

struct Msg {
  std::uint64_t seq;
  std::int64_t stamp_ns;
  Vec6 dx;
};

// Leader TCP motion relative to X^L_0 (what the leader client measures).
Vec6 leader_motion(double t) {
  const double s = std::sin(2 * kPi * 0.5 * t);
  return vec6(0.01 * s, -0.005 * s, 0.02 * s, 0.0, 0.03 * s, 0.1 * s);
}

struct Result {
  std::uint64_t timeouts = 0, rejected = 0, lost = 0;
  double rms_z_err = 0, max_z_err = 0;
  int held_ticks = 0;
  Vec6 final_tcp_rel = Vec6::Zero(), last_fresh_target_rel = Vec6::Zero();
};

// cut_at_s < 0: never cut the link.
Result run(const netem::Profile &prof, double duration_s, double cut_at_s) {
  d6_params_t m;
  d6_params_default(&m);
  Vec6 neutral;
  assert_int_equal(d6_neutral_pose(&m, neutral.data()), D6_OK);

  const Vec6 xl0 = vec6(0.25, 0.1, 0.3, kPi, 0.0, 0.0);
  const Vec6 flange0 = vec6(0.5, -0.1, 0.4, kPi, 0.0, 0.5);
  FollowerController fol;
  assert_true(fol.configure(FollowerParams{}).ok());
  assert_true(fol.activate(FrameState::at(flange0), FrameState::at(neutral)));
  netem::DelayLine<Msg> link(prof.link(77));
  LatestSampleHold<Vec6> hold(WatchdogParams{0.25});
  Vec6 flange = flange0;
  Result r;
  std::uint64_t seq = 0;
  double sum2 = 0;
  int n = 0;
  const int ticks = static_cast<int>(duration_s * 150);
  for (int k = 0; k < ticks; ++k) {
    const std::int64_t now = k * kTickNs;
    const double t = now * 1e-9;
    // Leader client at 50 Hz: ΔX^L from its measured TCP pose.
    if (k % kTelePerTicks == 0 && (cut_at_s < 0 || t < cut_at_s)) {
      const Vec6 xl = pose_compose(xl0, leader_motion(t));
      link.send(Msg{++seq, now, leader_increment(xl0, xl)}, now);
    }
    // Follower client: drain arrivals into the hold, poll the watchdog.
    Msg msg;
    std::int64_t at = 0;
    while (link.receive(now, msg, &at)) hold.offer(msg.dx, msg.seq, msg.stamp_ns, at);
    const WatchdogStatus ws = hold.poll(now);
    FollowerInput in;
    in.flange = FrameState::at(flange);
    in.delta6 = FrameState::at(neutral);
    in.tcp_target = follower_target(fol.tcp_pose_0(), hold.value());
    in.target_fresh = ws.fresh && hold.has_sample();
    const FollowerCommand &cmd = fol.step(in, kTickNs * 1e-9);
    assert_true(cmd.ok());
    flange = cmd.flange.pose;
    if (cmd.target_held && hold.has_sample()) ++r.held_ticks;  // not the wait for the first sample
    if (!cmd.target_held) r.last_fresh_target_rel = pose_between(fol.tcp_pose_0(), cmd.tcp_target);
    // Tracking: follower motion vs the leader's, delayed by the mean delay
    // and half a teleop period (the hold's average age).
    const Vec6 rel = pose_between(fol.tcp_pose_0(), pose_compose(flange, neutral));
    if (t > 2.0 && (cut_at_s < 0 || t < cut_at_s)) {
      const double ref = leader_motion(t - prof.delay_mean_s - 0.01)[2];
      const double e = rel[2] - ref;
      sum2 += e * e;
      ++n;
      r.max_z_err = std::max(r.max_z_err, std::fabs(e));
    }
    r.final_tcp_rel = rel;
  }
  r.timeouts = hold.timeouts();
  r.rejected = hold.rejected();
  r.lost = link.link().lost();
  r.rms_z_err = n ? std::sqrt(sum2 / n) : 0.0;
  return r;
}
}  // namespace

static void follower_tracks_leader_under_every_profile(void **) {
  for (const netem::Profile &p : netem::profiles()) {
    const Result r = run(p, 20.0, -1.0);
    print_message(
        "%-5s: lost %llu, rejected (reordered) %llu, timeouts %llu, z error rms %.2f mm max %.2f "
        "mm\n",
        p.name, static_cast<unsigned long long>(r.lost),
        static_cast<unsigned long long>(r.rejected), static_cast<unsigned long long>(r.timeouts),
        r.rms_z_err * 1e3, r.max_z_err * 1e3);
    assert_int_equal(r.timeouts, 0);
    assert_int_equal(r.held_ticks, 0);
    // 20 mm amplitude at 0.5 Hz: the impedance lag and jitter stay small.
    assert_true(r.rms_z_err < 0.004);
    if (p.delay_std_s > 0.015) assert_true(r.rejected > 0);  // fair/poor reorder at 50 Hz
  }
}

static void cut_link_holds_pose_target(void **) {
  const Result r = run(netem::kPoor, 8.0, 4.0);
  assert_int_equal(r.timeouts, 1);
  // Stale from ≈ 4.0 s + last delay + 0.25 s on: about 3.6 s of held ticks.
  assert_true(r.held_ticks > 150 * 3.3 && r.held_ticks < 150 * 3.8);
  // The follower settles at the held target (free space, perfect arm).
  for (int i = 0; i < 3; ++i) NEAR(r.final_tcp_rel[i], r.last_fresh_target_rel[i], 5e-4);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(follower_tracks_leader_under_every_profile),
      cmocka_unit_test(cut_link_holds_pose_target),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
