// Follower impedance controller: free-space tracking, steady-state contact
// stiffness (F = K·z_err), target hold, faults, parameter validation.
#include "control/follower.hpp"
#include "test_util.hpp"

using namespace d6::control;

namespace {
const double kDt = 1.0 / 150.0;
const Vec6 kNeutral = vec6(0, 0, 0.167301, 0, 0, 0);

d6_params_t model() {
  d6_params_t p;
  d6_params_default(&p);
  return p;
}

Vec6 neutral_pose() {
  const d6_params_t m = model();
  Vec6 n;
  assert_int_equal(d6_neutral_pose(&m, n.data()), D6_OK);
  return n;
}

// A perfect arm in free space: the flange reaches the command, the unloaded
// Delta6 stays at neutral, the measured wrench is zero.
struct FreeSpace {
  Vec6 flange;
  Vec6 d6 = neutral_pose();
  FollowerInput input(const Vec6 &target) const {
    FollowerInput in;
    in.flange = FrameState::at(flange);
    in.delta6 = FrameState::at(d6);
    in.tcp_target = target;
    return in;
  }
};

// A rigid frictionless plate normal to G's z axis at z = plate_z, the tool
// pointing along +z (flange rotation identity): when the free TCP would pass
// the plate, the TCP stops at it and the Delta6 is compressed; the measured
// wrench is the model's wrench at that deflection.
struct Plate {
  double plate_z;
  Vec6 flange = Vec6::Zero();
  Vec6 d6 = neutral_pose();
  Vec6 wrench = Vec6::Zero();
  void measure() {
    const d6_params_t m = model();
    d6 = neutral_pose();
    if (flange[2] + d6[2] > plate_z) {
      d6[2] = plate_z - flange[2];
      double th[6];
      assert_int_equal(d6_ik(&m, d6.data(), th), D6_OK);
      assert_int_equal(d6_wrench(&m, th, wrench.data(), nullptr), D6_OK);
    } else {
      wrench.setZero();
    }
  }
};

FollowerController active(const Vec6 &flange, const FollowerParams &p = {}) {
  FollowerController c;
  assert_true(c.configure(p).ok());
  assert_true(c.activate(FrameState::at(flange), FrameState::at(neutral_pose())));
  return c;
}
}  // namespace

static void defaults_are_table_ii(void **) {
  FollowerParams p;
  NEAR6(p.stiffness, vec6(300, 300, 500, 2.4, 2.4, 1.2), 0);
  NEAR6(p.damping, vec6(2, 2, 3, 0.2, 0.2, 0.1), 0);
  NEAR(p.tau_v_s, 0.03, 0);
  NEAR6(p.kp, vec6(0.1, 0.1, 0.25, 20, 20, 40), 0);
  NEAR6(p.ki, vec6(0.01, 0.01, 0.02, 5, 5, 10), 0);
  FollowerController c;
  assert_true(c.configure(p).ok());
  // mm/N → m/N, mrad/(N·m) → rad/(N·m)
  NEAR6(c.pid_params_si().kp, vec6(1e-4, 1e-4, 2.5e-4, 0.02, 0.02, 0.04), 1e-18);
  NEAR6(c.pid_params_si().ki, vec6(1e-5, 1e-5, 2e-5, 5e-3, 5e-3, 1e-2), 1e-18);
}

static void at_rest_commands_measured_flange(void **) {
  const Vec6 flange = vec6(0.4, 0.1, 0.3, 3.1, 0.1, -1.0);
  FollowerController c = active(flange);
  FreeSpace arm{flange};
  for (int k = 0; k < 10; ++k) {
    const FollowerCommand &cmd = c.step(arm.input(c.tcp_pose_0()), kDt);
    assert_true(cmd.ok());
    NEAR6(cmd.flange.pose, flange, 1e-12);
    NEAR6(cmd.increment, Vec6::Zero(), 1e-15);
  }
}

// Free space: the TCP converges to a target offset in translation and rotation,
// and each step's first move is −kp·K·e_p (flange advanced by Δ in the TCP frame).
static void free_space_tracks_target(void **) {
  std::mt19937_64 g(51);
  for (int trial = 0; trial < 4; ++trial) {
    const Vec6 flange0 = t::rand6(g, vec6(0.3, 0.3, 0.3, 0.5, 0.5, 0.5));
    FollowerController c = active(flange0);
    FreeSpace arm{flange0};
    const Vec6 offset = t::rand6(g, vec6(0.01, 0.01, 0.01, 0.05, 0.05, 0.05));
    const Vec6 target = pose_compose(c.tcp_pose_0(), offset);
    const FollowerCommand &first = c.step(arm.input(target), kDt);
    const Vec6 kp_si = FollowerParams{}.kp * kFollowerGainToSi;
    const Vec6 e_p = -pose_between(c.tcp_pose_0(), target);
    NEAR6(first.pose_error, e_p, 1e-15);
    // P only: out of contact the integral does not run (follower.hpp).
    NEAR6(first.increment, -(kp_si.cwiseProduct(FollowerParams{}.stiffness.cwiseProduct(e_p))),
          1e-12);
    assert_false(first.in_contact);
    arm.flange = first.flange.pose;
    for (int k = 0; k < 150 * 30; ++k) arm.flange = c.step(arm.input(target), kDt).flange.pose;
    const Vec6 err = pose_between(pose_compose(arm.flange, arm.d6), target);
    for (int i = 0; i < 3; ++i) NEAR(err[i], 0.0, 5e-5);
    for (int i = 3; i < 6; ++i) NEAR(err[i], 0.0, 2e-4);
  }
}

// −3 dB bandwidth of the z axis with a perfect arm and Table II gains; the
// response is bounded at every frequency. With the damping on the TCP velocity
// (eq. 5) the free TCP obeys (dt/kp + B)·Ż + K·(Z − Z_d) = 0: a first-order
// lag at K/(dt/kp + B) = 16.8 rad/s (2.68 Hz continuous; 2.75 Hz discrete).
// With the damping on the error rate B·Ż_d feeds forward (a zero at K/B) and
// the bandwidth is above 3 Hz. (In the ODE sim the Delta6's lightly damped
// TCP resonance near 9 Hz lifts the Local figure above 3 Hz, sim/README.md.)
static void free_space_z_bandwidth(void **) {
  for (int mode = 0; mode < 3; ++mode) {
    const bool per_step = mode == 1, on_error = mode == 2;
    const double amp = 0.01;
    double bw = 0.0;
    FollowerParams p;
    p.ki_per_step = per_step;
    if (on_error) p.damping_on = DampingOn::VelocityError;
    for (double f = 1.0; f <= 6.0; f += 0.25) {
      FollowerController c = active(Vec6::Zero(), p);
      FreeSpace arm{Vec6::Zero()};
      double ss = 0, sc = 0, n2 = 0;
      for (int k = 0; k < 150 * 12; ++k) {
        const double ph = 2 * 3.14159265358979 * f * k * kDt;
        Vec6 target = c.tcp_pose_0();
        target[2] += amp * std::sin(ph);
        arm.flange = c.step(arm.input(target), kDt).flange.pose;
        const double z = arm.flange[2] + arm.d6[2] - c.tcp_pose_0()[2];
        if (k >= 150 * 4) {
          ss += z * std::sin(ph);
          sc += z * std::cos(ph);
          n2 += std::sin(ph) * std::sin(ph);
        }
      }
      const double gain_db = 20 * std::log10(std::hypot(ss / n2, sc / n2) / amp);
      assert_true(gain_db < 3.0);
      if (gain_db > -3.0) bw = f;
    }
    print_message("z-axis -3 dB bandwidth (perfect arm, 150 Hz, ki %s, damping on %s): %.2f Hz\n",
                  per_step ? "per step" : "on integral", damping_on_name(p.damping_on), bw);
    const double dt_kp = kDt / (p.kp[2] * kFollowerGainToSi);
    const double f_pole = p.stiffness[2] / (dt_kp + p.damping[2]) / (2 * 3.14159265358979);
    assert_true(bw >= f_pole);
    if (on_error) assert_true(bw >= 3.0);
  }
}

// Steady free descent (perfect arm, target ramp at v): the impedance reference
// is W_d = K·e_p + B·ĕ_v with ĕ_v = Ż = v (eq. 5's B·Ẋ), so along the descent
// F = −W_d,z = K·z_err − B·v, and the lag is z_err = (dt/kp + B)·v/K (eq. 5 with
// the loop's own damping dt/kp). With damping on the error rate the B term
// vanishes (F = K·z_err).
static void steady_descent_damping_relation(void **) {
  for (DampingOn d : {DampingOn::Velocity, DampingOn::VelocityError}) {
    for (double v : {0.05, 0.2}) {
      FollowerParams p;
      p.damping_on = d;
      FollowerController c = active(Vec6::Zero(), p);
      FreeSpace arm{Vec6::Zero()};
      FollowerCommand cmd;
      for (int k = 0; k < 150 * 2; ++k) {
        Vec6 target = c.tcp_pose_0();
        target[2] += v * k * kDt;
        cmd = c.step(arm.input(target), kDt);
        arm.flange = cmd.flange.pose;
      }
      const double K = p.stiffness[2], B = p.damping[2];
      const double z_err = -cmd.pose_error[2], F = -cmd.wrench_reference[2];
      const bool vel = d == DampingOn::Velocity;
      NEAR(cmd.velocity_error[2], vel ? v : 0.0, 1e-6 * v);
      NEAR(F, K * z_err - (vel ? B * v : 0.0), 1e-6);
      const double dt_kp = kDt / (p.kp[2] * kFollowerGainToSi);
      NEAR(z_err, (dt_kp + (vel ? B : 0.0)) * v / K, 1e-6 * v);
      print_message("damping on %s, v = %.2f m/s: F = %.3f N, K z_err = %.3f N, B v = %.3f N\n",
                    damping_on_name(d), v, F, K * z_err, B * v);
    }
  }
}

// The arm's state (its commanded pose, at f_c = 250 Hz, one sample behind) updates
// at a rate incommensurate with the 150 Hz loop, so some ticks see a state that
// predates the last command. With the command's sequence number echoed in the
// state the controller adds the outstanding increments: every increment it sent
// is in the next command (Σ Δ = net motion, exactly as with an always-fresh
// state). Without it (seq 0) the increments of those ticks are lost.
static void stale_state_loses_no_increment(void **) {
  for (bool echo : {true, false}) {
    FollowerParams p;
    p.ki.setZero();
    FollowerController c = active(Vec6::Zero(), p);
    const Vec6 d6 = neutral_pose();
    Vec6 target = c.tcp_pose_0();
    Vec6 latest = Vec6::Zero(), sampled = Vec6::Zero(), reported = Vec6::Zero();
    std::uint64_t latest_seq = 0, sampled_seq = 0, reported_seq = 0;
    double sum_dz = 0.0;
    int stale = 0, rebased = 0;
    const std::int64_t loop_us = 6667, io_us = 4000;  // 150 Hz loop, 250 Hz arm I/O
    std::int64_t next_loop = 0;
    for (std::int64_t t = 0; t < 400000; t += 1000) {  // 1 ms clock, 0.4 s
      if (t % io_us == 0) {  // the arm publishes what it sampled last time, then samples
        reported = sampled, reported_seq = sampled_seq;
        sampled = latest, sampled_seq = latest_seq;
      }
      if (t < next_loop) continue;
      next_loop += loop_us;
      // The step starts once the state holds a command (the first report, from
      // before activation, carries no sequence number: 0, unknown).
      target[2] = c.tcp_pose_0()[2] + (t >= 20000 ? 0.01 : 0.0);
      FollowerInput in;
      in.flange = FrameState::at(reported);
      in.delta6 = FrameState::at(d6);
      in.tcp_target = target;
      in.flange_command_seq = echo ? reported_seq : 0;
      stale += reported_seq != 0 && reported_seq < latest_seq;
      const FollowerCommand &cmd = c.step(in, kDt);
      assert_true(cmd.ok());
      rebased += cmd.flange_rebased;
      sum_dz += cmd.increment[2];
      latest = cmd.flange.pose, latest_seq = cmd.seq;
    }
    print_message("state echo %d: %d of 60 ticks saw a stale state, net %.4f mm of %.4f mm sent\n",
                  echo, stale, 1e3 * latest[2], 1e3 * sum_dz);
    assert_true(stale > 5);
    if (echo) {
      assert_int_equal(rebased, stale);
      NEAR(latest[2], sum_dz, 1e-12);
    } else {
      assert_int_equal(rebased, 0);
      assert_true(latest[2] < 0.9 * sum_dz);
    }
  }
  // A sequence number the controller no longer remembers: the report as it is.
  FollowerController c = active(Vec6::Zero());
  FreeSpace arm{Vec6::Zero()};
  Vec6 target = c.tcp_pose_0();
  target[2] += 0.01;
  std::uint64_t first = 0;
  for (int k = 0; k < 40; ++k) {
    FollowerInput in = arm.input(target);
    in.flange_command_seq = first;
    const FollowerCommand &cmd = c.step(in, kDt);
    if (k == 0) first = cmd.seq;
    assert_int_equal(cmd.flange_rebased, k >= 2 && k <= 32);  // 32 remembered
  }
}

// The integral runs only in contact: zero during a free approach, active
// against the plate, cleared when the contact is lost.
static void integral_only_in_contact(void **) {
  Plate plate{0.167301 + 0.010};
  FollowerController c = active(Vec6::Zero());
  Vec6 target = c.tcp_pose_0();
  bool touched = false;
  for (int k = 0; k < 150 * 4; ++k) {
    // Ramp 15 mm down at 0.05 m/s (contact after 10 mm), hold, then lift off at 3 s.
    target[2] = c.tcp_pose_0()[2] + (k < 450 ? std::min(0.015, 0.05 * k * kDt) : -0.01);
    plate.measure();
    FollowerInput in;
    in.flange = FrameState::at(plate.flange);
    in.delta6 = FrameState::at(plate.d6);
    in.wrench = plate.wrench;
    in.tcp_target = target;
    const FollowerCommand &cmd = c.step(in, kDt);
    plate.flange = cmd.flange.pose;
    const bool contact = std::fabs(plate.wrench[2]) >= 0.5;
    if (!cmd.in_contact) NEAR(c.pid_integral()[2], 0.0, 0.0);
    if (contact) assert_true(cmd.in_contact);
    touched = touched || (cmd.in_contact && c.pid_integral()[2] != 0.0);
  }
  assert_true(touched);
  assert_false(c.last().in_contact);
}

// Contact: target 8 mm beyond a rigid plate. At steady state the measured
// normal force equals K_z·(z − z_d) (the paper's F/z_err = K = 500 N/m), the
// impact does not overshoot, and the wrench error vanishes. With ki = 0 the
// relation is exact after 10 s; with Table II's ki the integral's slow trim
// (time constant ≈ 12 s, README.md) leaves < 0.2 % after 10 s.
static void contact_steady_state_stiffness(void **) {
  for (int mode = 0; mode < 3; ++mode) {  // ki = 0, Table II ki on ∫dt, Table II ki per step
    const bool with_ki = mode > 0;
    for (double K : {500.0, 300.0, 800.0}) {
      FollowerParams p;
      p.stiffness[2] = K;
      if (!with_ki) p.ki.setZero();
      p.ki_per_step = mode == 2;
      Plate plate{0.167301 + 0.020};
      FollowerController c = active(Vec6::Zero(), p);
      Vec6 target = c.tcp_pose_0();
      target[2] = plate.plate_z + 0.008;
      const double z_err = plate.plate_z - target[2];  // X − X_d = −8 mm
      FollowerCommand cmd;
      double peak = 0.0;
      for (int k = 0; k < 150 * 10; ++k) {
        plate.measure();
        peak = std::max(peak, -plate.wrench[2]);
        FollowerInput in;
        in.flange = FrameState::at(plate.flange);
        in.delta6 = FrameState::at(plate.d6);
        in.wrench = plate.wrench;
        in.tcp_target = target;
        cmd = c.step(in, kDt);
        assert_true(cmd.ok());
        plate.flange = cmd.flange.pose;
      }
      plate.measure();
      // The approach is free (20 mm), so with the integral in contact only
      // nothing winds up before impact: within 0.2 % even with ki.
      const double tol = mode == 1 ? 2e-3 : 1e-4;
      NEAR(plate.wrench[2], K * z_err, tol * K * 0.008);
      NEAR(cmd.wrench_error[2], 0.0, tol * K * 0.008);
      NEAR(plate.wrench[2] / z_err, K, tol * K);
      static const char *names[] = {"0", "Table II on integral", "Table II per step"};
      print_message(
          "ki %s, K = %.0f N/m: F_z = %.4f N at z_err = %.4f m (ratio %.2f N/m, peak %.3f N)\n",
          names[mode], K, plate.wrench[2], z_err, plate.wrench[2] / z_err, peak);
      // No overshoot at impact (beyond the slow trim) in the default reading;
      // the per-step reading overshoots (README.md, "Units of kp and ki").
      if (mode < 2) assert_true(peak <= 1.03 * K * 0.008);
    }
  }
}

// 6-D contact: the TCP clamped in a vise (pose fixed in G), the target offset
// in all six axes. At steady state the measured Delta6 wrench is W = K ⊙ e_p
// with e_p = −vec(T(X)⁻¹·T(X_d)) — the impedance relation in every axis,
// translation and rotation.
static void clamped_steady_state_is_k_times_error(void **) {
  std::mt19937_64 g(52);
  const d6_params_t m = model();
  for (int mode = 0; mode < 2; ++mode) {
    for (int trial = 0; trial < 3; ++trial) {
      FollowerParams p;
      if (mode == 0) p.ki.setZero();
      const Vec6 flange0 = t::rand6(g, vec6(0.3, 0.3, 0.3, 0.5, 0.5, 0.5));
      FollowerController c = active(flange0, p);
      const Vec6 tcp = c.tcp_pose_0();
      const Vec6 target =
          pose_compose(tcp, t::rand6(g, vec6(0.005, 0.005, 0.005, 0.05, 0.05, 0.05)));
      const Vec6 e_p = -pose_between(tcp, target);
      const Vec6 w_expect = p.stiffness.cwiseProduct(e_p);
      Vec6 flange = flange0, w = Vec6::Zero(), d6 = neutral_pose();
      for (int k = 0; k < 150 * 15; ++k) {
        d6 = pose_between(flange, tcp);
        double th[6];
        assert_int_equal(d6_ik(&m, d6.data(), th), D6_OK);
        assert_int_equal(d6_wrench(&m, th, w.data(), nullptr), D6_OK);
        FollowerInput in;
        in.flange = FrameState::at(flange);
        in.delta6 = FrameState::at(d6);
        in.wrench = w;
        in.tcp_target = target;
        const FollowerCommand &cmd = c.step(in, kDt);
        assert_true(cmd.ok());
        NEAR6(cmd.pose_error, e_p, 1e-9);  // the TCP does not move
        flange = cmd.flange.pose;
      }
      for (int i = 0; i < 6; ++i) {
        const double tol = (mode == 0 ? 1e-6 : 0.01) * std::fabs(w_expect[i]) + 1e-9;
        NEAR(w[i], w_expect[i], tol);
      }
    }
  }
}

static void stale_target_is_held(void **) {
  FollowerController c = active(Vec6::Zero());
  FreeSpace arm{Vec6::Zero()};
  Vec6 target = c.tcp_pose_0();
  target[0] += 0.005;
  c.step(arm.input(target), kDt);
  FollowerInput in = arm.input(target + vec6(0.5, 0, 0, 0, 0, 0));
  in.target_fresh = false;
  in.tcp_target[1] = NAN;  // ignored while stale
  const FollowerCommand &cmd = c.step(in, kDt);
  assert_true(cmd.ok());
  assert_true(cmd.target_held);
  NEAR6(cmd.tcp_target, target, 0);
  in.target_fresh = true;
  in.tcp_target = target;
  assert_false(c.step(in, kDt).target_held);
}

static void faults_hold_last_command(void **) {
  FollowerController c = active(Vec6::Zero());
  FreeSpace arm{Vec6::Zero()};
  Vec6 target = c.tcp_pose_0();
  target[2] += 0.01;
  for (int k = 0; k < 5; ++k) arm.flange = c.step(arm.input(target), kDt).flange.pose;
  const FollowerCommand before = c.last();
  FollowerInput bad = arm.input(target);
  bad.wrench[3] = NAN;
  const FollowerCommand &f = c.step(bad, kDt);
  assert_int_equal(static_cast<int>(f.fault), static_cast<int>(Fault::NonFiniteInput));
  NEAR6(f.flange.pose, before.flange.pose, 0);
  NEAR6(f.flange.twist, Vec6::Zero(), 0);
  assert_int_equal(static_cast<int>(c.step(arm.input(target), kDt).fault),
                   static_cast<int>(Fault::NonFiniteInput));
  NEAR6(c.last().flange.pose, before.flange.pose, 0);

  struct Case {
    FollowerInput in;
    double dt;
    Fault f;
  };
  FollowerInput nan_flange = arm.input(target), nan_d6 = arm.input(target),
                nan_target = arm.input(target), big = arm.input(target), far = arm.input(target),
                good = arm.input(target);
  nan_flange.flange.twist[0] = NAN;
  nan_d6.delta6.pose[4] = INFINITY;
  nan_target.tcp_target[0] = NAN;
  big.wrench[2] = -100.0;
  far.tcp_target[0] += 2.0;
  const Case cases[] = {
      {nan_flange, kDt, Fault::NonFiniteInput}, {nan_d6, kDt, Fault::NonFiniteInput},
      {nan_target, kDt, Fault::NonFiniteInput}, {big, kDt, Fault::InputOutOfRange},
      {far, kDt, Fault::InputOutOfRange},       {good, -1.0, Fault::BadTimeStep},
      {good, 0.5, Fault::BadTimeStep}};
  for (const Case &cs : cases) {
    FollowerController d = active(Vec6::Zero());
    d.step(good, kDt);
    const FollowerCommand held = d.last();
    const FollowerCommand &r = d.step(cs.in, cs.dt);
    assert_int_equal(static_cast<int>(r.fault), static_cast<int>(cs.f));
    NEAR6(r.flange.pose, held.flange.pose, 0);
    const FollowerCommand &off = d.deactivate();
    NEAR6(off.flange.pose, held.flange.pose, 0);
    assert_int_equal(static_cast<int>(d.step(good, kDt).fault), static_cast<int>(Fault::NotActive));
    assert_true(d.activate(FrameState::at(Vec6::Zero()), FrameState::at(neutral_pose())));
    assert_true(d.step(good, kDt).ok());
  }
}

static void configure_rejects_bad_params(void **) {
  FollowerController c;
  FollowerParams p;
  p.stiffness[0] = -1.0;
  EXPECT_PARAM(c.configure(p), "stiffness[0]");
  p = FollowerParams{};
  p.damping[4] = NAN;
  EXPECT_PARAM(c.configure(p), "damping[4]");
  p = FollowerParams{};
  p.tau_v_s = -0.01;
  EXPECT_PARAM(c.configure(p), "tau_v_s");
  p = FollowerParams{};
  p.kp[5] = -20.0;
  EXPECT_PARAM(c.configure(p), "kp[5]");
  p = FollowerParams{};
  p.ki[1] = INFINITY;
  EXPECT_PARAM(c.configure(p), "ki[1]");
  p = FollowerParams{};
  p.max_step[2] = 0.0;
  EXPECT_PARAM(c.configure(p), "max_step[2]");
  p = FollowerParams{};
  p.max_target_distance_m = 0.0;
  EXPECT_PARAM(c.configure(p), "max_target_distance_m");
  p = FollowerParams{};
  p.contact_wrench[3] = -0.1;
  EXPECT_PARAM(c.configure(p), "contact_wrench[3]");
  p = FollowerParams{};
  p.damping_on = static_cast<DampingOn>(7);
  EXPECT_PARAM(c.configure(p), "damping_on");
  p = FollowerParams{};
  p.dt_max_s = NAN;
  EXPECT_PARAM(c.configure(p), "dt_max_s");
  assert_int_equal(static_cast<int>(c.state()), static_cast<int>(Lifecycle::Unconfigured));
  assert_false(c.activate(FrameState{}, FrameState::at(kNeutral)));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(defaults_are_table_ii),
      cmocka_unit_test(at_rest_commands_measured_flange),
      cmocka_unit_test(free_space_tracks_target),
      cmocka_unit_test(free_space_z_bandwidth),
      cmocka_unit_test(steady_descent_damping_relation),
      cmocka_unit_test(stale_state_loses_no_increment),
      cmocka_unit_test(integral_only_in_contact),
      cmocka_unit_test(contact_steady_state_stiffness),
      cmocka_unit_test(clamped_steady_state_is_k_times_error),
      cmocka_unit_test(stale_target_is_held),
      cmocka_unit_test(faults_hold_last_command),
      cmocka_unit_test(configure_rejects_bad_params),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
