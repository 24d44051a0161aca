// Leader admittance controller: lifecycle, rendering, fallback, faults.
#include "control/leader.hpp"
#include "test_util.hpp"

using namespace d6::control;

namespace {
const double kDt = 1.0 / 150.0;

d6_params_t model() {
  d6_params_t p;
  d6_params_default(&p);
  return p;
}

// Measured Delta6 state when the TCP is clamped at tcp_G and the flange is at flange_G.
bool clamp_measure(const Vec6 &flange_G, const Vec6 &tcp_G, Vec6 &wrench, Vec6 &d6pose) {
  const d6_params_t p = model();
  d6pose = pose_between(flange_G, tcp_G);
  double th[6];
  if (d6_ik(&p, d6pose.data(), th) != D6_OK) return false;
  return d6_wrench(&p, th, wrench.data(), nullptr) == D6_OK;
}

LeaderController active_leader(const Vec6 &flange_pose, LeaderParams p = {}) {
  LeaderController c;
  assert_true(c.configure(p).ok());
  const d6_params_t m = model();
  Vec6 neutral;
  assert_int_equal(d6_neutral_pose(&m, neutral.data()), D6_OK);
  assert_true(c.activate(FrameState::at(flange_pose), FrameState::at(neutral)));
  return c;
}
}  // namespace

static void activation_captures_x0(void **) {
  const Vec6 flange = vec6(0.3, -0.1, 0.4, 3.0, 0.2, -0.5);
  LeaderController c;
  assert_int_equal(static_cast<int>(c.state()), static_cast<int>(Lifecycle::Unconfigured));
  assert_false(c.activate(FrameState::at(flange), FrameState{}));
  assert_true(c.configure(LeaderParams{}).ok());
  const Vec6 d6 = vec6(0.001, -0.002, 0.165, 0.01, -0.02, 0.03);
  assert_true(c.activate(FrameState::at(flange), FrameState::at(d6)));
  assert_int_equal(static_cast<int>(c.state()), static_cast<int>(Lifecycle::Active));
  NEAR6(c.tcp_pose_0(), pose_compose(flange, d6), 1e-15);
  // Initial command renders zero: flange = X_0 ⊖ FK(0).
  const LeaderCommand &cmd = c.last();
  const Vec6 expect = pose_difference(c.tcp_pose_0(), vec6(0, 0, 0.167301, 0, 0, 0));
  NEAR6(cmd.flange.pose, expect, 1e-6);
  assert_true(cmd.ok());
  // configure() is refused while active.
  EXPECT_PARAM(c.configure(LeaderParams{}), "lifecycle");
}

// No reference: the desired TCP moves with the hand at W/B; the Delta6 target
// stays neutral, the flange follows X_d ⊖ FK(0).
static void free_motion_follows_hand(void **) {
  const Vec6 flange = vec6(0.2, 0.0, 0.3, 0.0, 0.0, 0.0);
  LeaderController c = active_leader(flange);
  LeaderInput in;
  in.wrench_hand = vec6(3.0, 0, -2.0, 0, 0, 0);
  const int n = 150;
  for (int k = 0; k < n; ++k) c.step(in, kDt);
  const LeaderCommand &cmd = c.last();
  assert_true(cmd.ok());
  const Vec6 x0 = c.tcp_pose_0();
  NEAR(cmd.tcp_desired.pose[0], x0[0] + 3.0 / 60.0 * n * kDt, 1e-9);
  NEAR(cmd.tcp_desired.pose[2], x0[2] - 2.0 / 100.0 * n * kDt, 1e-9);
  NEAR(cmd.tcp_desired.pose[5], x0[5], 1e-15);
  NEAR6(cmd.delta6_target, c.tcp_pose_0() - pose_compose(flange, Vec6::Zero()), 1e-9);
  NEAR6(cmd.flange.pose, pose_difference(cmd.tcp_desired.pose, cmd.delta6_target), 1e-12);
}

// The end-to-end rendering property: TCP clamped at X_0, the arm follows the
// flange command exactly; with a constant reference the measured Delta6 wrench
// converges to the reference (the inverse mapping renders it, the admittance
// comes to rest).
static void clamped_tcp_renders_reference(void **) {
  std::mt19937_64 g(31);
  for (int trial = 0; trial < 5; ++trial) {
    const Vec6 flange0 = t::rand6(g, vec6(0.3, 0.3, 0.3, 0.5, 0.5, 0.5));
    LeaderController c = active_leader(flange0);
    const Vec6 tcp = c.tcp_pose_0();
    const Vec6 ref = t::rand6(g, vec6(4, 4, 6, 0.1, 0.1, 0.1));
    LeaderInput in;
    in.wrench_reference = ref;
    Vec6 flange = c.last().flange.pose, w, d6;
    for (int k = 0; k < 1500; ++k) {
      assert_true(clamp_measure(flange, tcp, w, d6));
      in.wrench_hand = w;
      const LeaderCommand &cmd = c.step(in, kDt);
      assert_true(cmd.ok());
      flange = cmd.flange.pose;
    }
    assert_true(clamp_measure(flange, tcp, w, d6));
    NEAR6(w, ref, 1e-5);
    NEAR6(c.last().tcp_desired.pose, tcp, 1e-6);
    assert_false(c.last().render_held);
  }
}

// A stale reference (watchdog) is zeroed and reported.
static void stale_reference_falls_back_to_zero(void **) {
  LeaderController c = active_leader(Vec6::Zero());
  LeaderInput in;
  in.wrench_reference = vec6(0, 0, 5.0, 0, 0, 0);
  const LeaderCommand &a = c.step(in, kDt);
  assert_false(a.reference_zeroed);
  NEAR(a.reference_filtered[2], 5.0, 1e-12);
  in.reference_fresh = false;
  in.wrench_reference[2] = NAN;  // ignored while stale
  LeaderCommand b;
  for (int k = 0; k < 3000; ++k) b = c.step(in, kDt);
  assert_true(b.ok());
  assert_true(b.reference_zeroed);
  NEAR6(b.reference_filtered, Vec6::Zero(), 1e-9);
  NEAR6(b.delta6_target, vec6(0, 0, 0.167301, 0, 0, 0), 1e-6);
}

static void render_saturation_is_reported(void **) {
  LeaderController c = active_leader(Vec6::Zero());
  LeaderInput in;
  in.wrench_reference = vec6(0, 0, 30.0, 0, 0, 0);
  in.wrench_hand = in.wrench_reference;
  const LeaderCommand &cmd = c.step(in, kDt);
  assert_true(cmd.ok());
  assert_true(cmd.render_saturated);
  NEAR(cmd.wrench_rendered[2], 10.0, 0);
  // The admittance still balances the hand against the full reference.
  NEAR6(cmd.tcp_desired.pose, c.tcp_pose_0(), 1e-15);
}

static void faults_hold_last_command(void **) {
  struct Case {
    LeaderInput in;
    double dt;
    Fault f;
  };
  LeaderInput nan_hand, nan_ref, big, ok;
  nan_hand.wrench_hand[1] = NAN;
  nan_ref.wrench_reference[4] = INFINITY;
  big.wrench_hand[0] = 100.0;
  ok.wrench_hand = vec6(1, 1, 1, 0, 0, 0);
  const Case cases[] = {
      {nan_hand, kDt, Fault::NonFiniteInput}, {nan_ref, kDt, Fault::NonFiniteInput},
      {big, kDt, Fault::InputOutOfRange},     {ok, 0.0, Fault::BadTimeStep},
      {ok, NAN, Fault::BadTimeStep},          {ok, 1.0, Fault::BadTimeStep}};
  for (const Case &cs : cases) {
    LeaderController c = active_leader(vec6(0.1, 0.2, 0.3, 0, 0, 0));
    for (int k = 0; k < 10; ++k) c.step(ok, kDt);
    const LeaderCommand before = c.last();
    const LeaderCommand &f = c.step(cs.in, cs.dt);
    assert_int_equal(static_cast<int>(f.fault), static_cast<int>(cs.f));
    assert_false(f.ok());
    NEAR6(f.flange.pose, before.flange.pose, 0);
    NEAR6(f.flange.twist, Vec6::Zero(), 0);
    // Latched: good input keeps the held command.
    const LeaderCommand &g2 = c.step(ok, kDt);
    assert_int_equal(static_cast<int>(g2.fault), static_cast<int>(cs.f));
    NEAR6(g2.flange.pose, before.flange.pose, 0);
    assert_string_equal(fault_name(cs.f), fault_name(g2.fault));
    // Deactivate → safe hold; activate clears.
    const LeaderCommand &d = c.deactivate();
    NEAR6(d.flange.pose, before.flange.pose, 0);
    assert_int_equal(static_cast<int>(c.step(ok, kDt).fault), static_cast<int>(Fault::NotActive));
    assert_true(
        c.activate(FrameState::at(Vec6::Zero()), FrameState::at(vec6(0, 0, 0.167301, 0, 0, 0))));
    assert_true(c.step(ok, kDt).ok());
  }
}

static void configure_rejects_bad_params(void **) {
  LeaderController c;
  LeaderParams p;
  p.admittance.damping[2] = 0.0;
  EXPECT_PARAM(c.configure(p), "admittance.damping[2]");
  p = LeaderParams{};
  p.notch.lambda[0] = 2.0;
  EXPECT_PARAM(c.configure(p), "notch.lambda[0]");
  p = LeaderParams{};
  p.render.max_render_wrench[3] = -1.0;
  EXPECT_PARAM(c.configure(p), "render.max_render_wrench[3]");
  p = LeaderParams{};
  p.max_input_wrench[1] = NAN;
  EXPECT_PARAM(c.configure(p), "max_input_wrench[1]");
  p = LeaderParams{};
  p.dt_max_s = 0.0;
  EXPECT_PARAM(c.configure(p), "dt_max_s");
  assert_int_equal(static_cast<int>(c.state()), static_cast<int>(Lifecycle::Unconfigured));
  assert_true(c.configure(LeaderParams{}).ok());
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(activation_captures_x0),
      cmocka_unit_test(free_motion_follows_hand),
      cmocka_unit_test(clamped_tcp_renders_reference),
      cmocka_unit_test(stale_reference_falls_back_to_zero),
      cmocka_unit_test(render_saturation_is_reported),
      cmocka_unit_test(faults_hold_last_command),
      cmocka_unit_test(configure_rejects_bad_params),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
