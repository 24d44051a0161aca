// 6-D PID: gains, integral, derivative, output limits, anti-windup; low-pass.
#include "control/pid.hpp"
#include "test_util.hpp"

using namespace d6::control;

static PidParams gains(double kp, double ki, double kd) {
  PidParams p;
  p.kp = Vec6::Constant(kp);
  p.ki = Vec6::Constant(ki);
  p.kd = Vec6::Constant(kd);
  p.output_limit = Vec6::Constant(100.0);
  p.integral_limit = Vec6::Constant(100.0);
  return p;
}

static void proportional_integral_derivative(void **) {
  std::mt19937_64 g(41);
  Pid6 pid;
  assert_true(pid.configure(gains(2.0, 0.0, 0.0)).ok());
  for (int k = 0; k < 100; ++k) {
    const Vec6 e = t::rand6(g, Vec6::Constant(5.0));
    NEAR6(pid.step(e, 0.01), 2.0 * e, 1e-15);
  }
  // Integral: I = ∫e dt for a constant error.
  assert_true(pid.configure(gains(0.0, 3.0, 0.0)).ok());
  const Vec6 e = vec6(1, -2, 0.5, 0, 4, -1);
  for (int k = 0; k < 50; ++k) pid.step(e, 0.01);
  NEAR6(pid.integral(), e * 0.5, 1e-12);
  NEAR6(pid.output(), 3.0 * e * 0.5, 1e-12);
  pid.reset();
  NEAR6(pid.integral(), Vec6::Zero(), 0);
  // Derivative of a ramp e = r·t (no filter): kd·r after the first step.
  assert_true(pid.configure(gains(0.0, 0.0, 0.5)).ok());
  const Vec6 r = vec6(1, 2, 3, -1, -2, -3);
  NEAR6(pid.step(Vec6::Zero(), 0.01), Vec6::Zero(), 0);
  for (int k = 1; k < 20; ++k) NEAR6(pid.step(r * (k * 0.01), 0.01), 0.5 * r, 1e-9);
}

static void output_limits_and_mask(void **) {
  PidParams p = gains(1.0, 0.0, 0.0);
  p.output_limit = vec6(1, 2, 3, 4, 5, 6);
  Pid6 pid;
  assert_true(pid.configure(p).ok());
  unsigned mask = 0;
  const Vec6 &u = pid.step(vec6(10, -10, 2, -2, 5.5, -7), 0.01, &mask);
  NEAR6(u, vec6(1, -2, 2, -2, 5, -6), 0);
  assert_int_equal(mask, (1u << 0) | (1u << 1) | (1u << 4) | (1u << 5));
}

static void integral_limit_clamps(void **) {
  PidParams p = gains(0.0, 2.0, 0.0);
  p.integral_limit = Vec6::Constant(0.5);
  Pid6 pid;
  assert_true(pid.configure(p).ok());
  for (int k = 0; k < 1000; ++k) pid.step(vec6(1, -1, 1, -1, 1, -1), 0.01);
  NEAR6(pid.output(), vec6(0.5, -0.5, 0.5, -0.5, 0.5, -0.5), 1e-12);
}

// While the output is saturated the integrator does not wind up, so when the
// error reverses the output leaves saturation at once, and the integral is
// what it was when saturation began.
static void anti_windup(void **) {
  PidParams p = gains(0.1, 1.0, 0.0);
  p.output_limit = Vec6::Constant(1.0);
  Pid6 pid;
  assert_true(pid.configure(p).ok());
  // Error 5 → P = 0.5; the integral term reaches 0.5 after 0.1 s, then the
  // output (1.0) saturates.
  for (int k = 0; k < 1000; ++k) pid.step(Vec6::Constant(5.0), 0.001);
  NEAR(pid.output()[0], 1.0, 1e-12);
  NEAR(pid.integral()[0], 0.5, 5e-3 + 1e-12);
  // Without anti-windup I would be 5.0 now. Reverse the error: out of saturation at once.
  unsigned mask = 0;
  pid.step(Vec6::Constant(-1.0), 0.001, &mask);
  assert_int_equal(mask, 0u);
  assert_true(pid.output()[0] < 1.0 && pid.output()[0] > 0.0);
  // The integral unwinds with reversed error.
  const double i0 = pid.integral()[0];
  pid.step(Vec6::Constant(-1.0), 0.001);
  assert_true(pid.integral()[0] < i0);
}

static void lowpass_step_response(void **) {
  LowPass6 lp(0.03);
  const double dt = 1.0 / 150.0, a = dt / (0.03 + dt);
  NEAR6(lp.step(Vec6::Zero(), dt), Vec6::Zero(), 0);  // primes at the first sample
  double y = 0.0;
  for (int k = 0; k < 30; ++k) {
    y += a * (1.0 - y);
    NEAR(lp.step(Vec6::Constant(1.0), dt)[3], y, 1e-15);
  }
  NEAR(y, 1.0 - std::pow(1.0 - a, 30), 1e-12);
  LowPass6 pass(0.0);
  NEAR6(pass.step(vec6(1, 2, 3, 4, 5, 6), dt), vec6(1, 2, 3, 4, 5, 6), 0);
  NEAR6(pass.step(vec6(6, 5, 4, 3, 2, 1), dt), vec6(6, 5, 4, 3, 2, 1), 0);
}

static void configure_rejects_bad_params(void **) {
  Pid6 pid;
  PidParams p;
  p.kp[1] = -1.0;
  EXPECT_PARAM(pid.configure(p), "kp[1]");
  p = PidParams{};
  p.ki[4] = NAN;
  EXPECT_PARAM(pid.configure(p), "ki[4]");
  p = PidParams{};
  p.output_limit[0] = 0.0;
  EXPECT_PARAM(pid.configure(p), "output_limit[0]");
  p = PidParams{};
  p.integral_limit[5] = -0.1;
  EXPECT_PARAM(pid.configure(p), "integral_limit[5]");
  p = PidParams{};
  p.derivative_tau_s = -1.0;
  EXPECT_PARAM(pid.configure(p), "derivative_tau_s");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(proportional_integral_derivative),
      cmocka_unit_test(output_limits_and_mask),
      cmocka_unit_test(integral_limit_clamps),
      cmocka_unit_test(anti_windup),
      cmocka_unit_test(lowpass_step_response),
      cmocka_unit_test(configure_rejects_bad_params),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
