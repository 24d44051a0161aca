// Arm servo model: bandwidth (gain at f_n is 1/(2ζ), ~1 well below), transport
// delay (no motion before delay + one f_c period), velocity and acceleration
// limits, latest-sample hold, rejection of non-finite commands.
#include <cmath>
#include <complex>
#include <vector>

#include "world/arm_model.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using d6sim::ArmProfile;
using d6sim::ArmServo;
using d6sim::Vec6;

static ArmProfile profile() {
  ArmProfile p;
  p.name = "test";
  p.f_c_hz = 250;
  p.delay_s = 0.03;
  p.bandwidth_hz = 5.0;
  p.damping_ratio = 0.8;
  p.v_max_mps = 10;
  p.a_max_mps2 = 1000;
  p.w_max_radps = 10;
  p.alpha_max_radps2 = 1000;
  return p;
}

// Gain and phase of z following a small sine command at f (commands at 150 Hz).
static std::complex<double> response(const ArmProfile &p, double f) {
  ArmServo arm(p, Vec6::Zero());
  const double dt = 1e-3, amp = 1e-3;
  int64_t t_ns = 0;
  std::complex<double> acc_y(0, 0), acc_u(0, 0);
  const double T = 1.0 / f, t0 = 2.0, t1 = t0 + 4 * T;
  double next_cmd = 0;
  for (int k = 0; t_ns * 1e-9 < t1; ++k) {
    const double t = t_ns * 1e-9;
    if (t >= next_cmd) {
      Vec6 c = Vec6::Zero();
      c[2] = amp * std::sin(2 * M_PI * f * t);
      arm.command(c);
      next_cmd += 1.0 / 150.0;
    }
    arm.step(t_ns, dt);
    t_ns += 1000000;
    const double tt = t_ns * 1e-9;
    if (tt > t0) {
      const auto e = std::exp(std::complex<double>(0, -2 * M_PI * f * tt));
      acc_y += arm.pose()[2] * e;
      acc_u += amp * std::sin(2 * M_PI * f * tt) * e;
    }
  }
  return acc_y / acc_u;
}

static void test_bandwidth_and_delay_phase(void **state) {
  (void)state;
  const ArmProfile p = profile();
  // Well below the bandwidth: unity gain, phase ≈ −ω·(delay + hold) − 2ζ·ω/ωn.
  const double f = 0.5;
  const auto h = response(p, f);
  assert_true(std::fabs(std::abs(h) - 1.0) < 0.02);
  const double w = 2 * M_PI * f, wn = 2 * M_PI * p.bandwidth_hz;
  const double expect =
      -w * (p.delay_s + 0.5 / 150 + 0.5 / 250 + 0.5e-3) - std::atan2(2 * p.damping_ratio * w * wn, wn * wn - w * w);
  assert_true(std::fabs(std::arg(h) - expect) < 0.02);
  // At the natural frequency of the second-order servo: |H| = 1/(2ζ).
  const auto hn = response(p, p.bandwidth_hz);
  assert_true(std::fabs(std::abs(hn) - 1.0 / (2 * p.damping_ratio)) < 0.05);
}

static void test_transport_delay(void **state) {
  (void)state;
  ArmProfile p = profile();
  ArmServo arm(p, Vec6::Zero());
  Vec6 c = Vec6::Zero();
  c[0] = 0.01;
  int64_t t_ns = 0;
  arm.step(t_ns, 1e-3);  // samples the initial command at t = 0
  t_ns += 1000000;
  assert_true(arm.command(c));
  double first_motion = -1;
  for (int k = 0; k < 200; ++k) {
    arm.step(t_ns, 1e-3);
    t_ns += 1000000;
    if (first_motion < 0 && std::fabs(arm.pose()[0]) > 0) first_motion = t_ns * 1e-9;
  }
  // The command is sampled at the next f_c tick (4 ms) and released delay_s later.
  assert_true(first_motion >= p.delay_s + 0.004 - 1e-9);
  assert_true(first_motion <= p.delay_s + 0.004 + 0.0021);
}

static void test_limits(void **state) {
  (void)state;
  ArmProfile p = profile();
  p.v_max_mps = 0.2;
  p.a_max_mps2 = 2.0;
  p.w_max_radps = 0.5;
  p.alpha_max_radps2 = 3.0;
  ArmServo arm(p, Vec6::Zero());
  Vec6 c;
  c << 0.3, -0.2, 0.1, 0.5, -0.4, 0.3;
  arm.command(c);
  Vec6 prev_v = Vec6::Zero();
  int64_t t_ns = 0;
  double vmax_seen = 0;
  for (int k = 0; k < 4000; ++k) {
    arm.step(t_ns, 1e-3);
    t_ns += 1000000;
    const Vec6 v = arm.rate();
    for (int i = 0; i < 6; ++i) {
      const double vm = i < 3 ? p.v_max_mps : p.w_max_radps;
      const double am = i < 3 ? p.a_max_mps2 : p.alpha_max_radps2;
      assert_true(std::fabs(v[i]) <= vm + 1e-12);
      assert_true(std::fabs(v[i] - prev_v[i]) <= am * 1e-3 + 1e-12);
    }
    vmax_seen = std::max(vmax_seen, std::fabs(v[0]));
    prev_v = v;
  }
  assert_true(vmax_seen > 0.99 * p.v_max_mps);  // the limit was reached, not just respected
  for (int i = 0; i < 6; ++i) assert_true(std::fabs(arm.pose()[i] - c[i]) < 1e-3);
}

static void test_rejects_nonfinite_and_bad_profile(void **state) {
  (void)state;
  ArmServo arm(profile(), Vec6::Zero());
  Vec6 c = Vec6::Zero();
  c[1] = NAN;
  assert_false(arm.command(c));
  int64_t t_ns = 0;
  for (int k = 0; k < 300; ++k, t_ns += 1000000) arm.step(t_ns, 1e-3);
  assert_true(arm.pose().allFinite());
  assert_true(arm.pose().isZero());
  ArmProfile bad = profile();
  bad.bandwidth_hz = -1;
  bool threw = false;
  try {
    ArmServo a2(bad, Vec6::Zero());
  } catch (const std::invalid_argument &e) {
    threw = std::string(e.what()).find("bandwidth_hz") != std::string::npos;
  }
  assert_true(threw);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bandwidth_and_delay_phase),
      cmocka_unit_test(test_transport_delay),
      cmocka_unit_test(test_limits),
      cmocka_unit_test(test_rejects_nonfinite_and_bad_profile),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
