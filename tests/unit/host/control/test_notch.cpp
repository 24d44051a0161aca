// 6-D biquad notch: frequency response measured by simulation.
#include "control/notch.hpp"
#include "test_util.hpp"

using namespace d6::control;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Amplitude of the steady-state response of axis `axis` to a unit sine at f_hz:
// run 40 s, fit a·sin + b·cos over the last 20 s (an integer number of periods
// for the frequencies used).
double measured_gain(Notch6 &n, int axis, double f_hz) {
  const double fs = n.params().sample_rate_hz;
  n.reset();
  const int total = static_cast<int>(40.0 * fs), start = static_cast<int>(20.0 * fs);
  double ss = 0, sc = 0, s2 = 0, c2 = 0;
  for (int k = 0; k < total; ++k) {
    const double ph = 2.0 * kPi * f_hz * k / fs;
    Vec6 x = Vec6::Zero();
    x[axis] = std::sin(ph);
    const Vec6 y = n.step(x);
    if (k >= start) {
      ss += y[axis] * std::sin(ph);
      sc += y[axis] * std::cos(ph);
      s2 += std::sin(ph) * std::sin(ph);
      c2 += std::cos(ph) * std::cos(ph);
    }
  }
  const double a = ss / s2, b = sc / c2;
  return std::hypot(a, b);
}
}  // namespace

static void defaults_are_table_ii(void **) {
  NotchParams p;
  NEAR(p.sample_rate_hz, 150.0, 0);
  for (int i = 0; i < 6; ++i) {
    NEAR(p.f0_hz[i], 1.0, 0);
    NEAR(p.kappa[i], 1.2, 0);
    NEAR(p.lambda[i], 0.27, 0);
  }
}

static void rbj_coefficients(void **) {
  const BiquadCoeffs k = rbj_notch(1.0, 1.2, 150.0);
  const double w0 = 2 * kPi / 150.0, eta = std::sin(w0) / 2.4, a0 = 1 + eta;
  NEAR(k.b0, 1 / a0, 1e-15);
  NEAR(k.b1, -2 * std::cos(w0) / a0, 1e-15);
  NEAR(k.b2, 1 / a0, 1e-15);
  NEAR(k.a1, -2 * std::cos(w0) / a0, 1e-15);
  NEAR(k.a2, (1 - eta) / a0, 1e-15);
}

static void gain_at_f0_is_one_minus_lambda(void **) {
  const double lambdas[] = {0.0, 0.27, 0.5, 1.0};
  for (double lam : lambdas) {
    NotchParams p;
    p.lambda = Vec6::Constant(lam);
    Notch6 n;
    assert_true(n.configure(p).ok());
    for (int axis : {0, 2, 5}) {
      const double g = measured_gain(n, axis, 1.0);
      NEAR(g, 1.0 - lam, 2e-3);
      NEAR(n.gain(axis, 1.0), 1.0 - lam, 1e-12);
    }
  }
}

static void dc_gain_is_one(void **) {
  Notch6 n;
  assert_true(n.configure(NotchParams{}).ok());
  const Vec6 x = vec6(3.0, -2.0, 1.5, 0.2, -0.1, 0.05);
  // Primed at the first sample: a constant passes unchanged from the start.
  for (int k = 0; k < 300; ++k) NEAR6(n.step(x), x, 1e-12);
  // From a zero state the step response settles to the input.
  n.reset();
  n.step(Vec6::Zero());
  Vec6 y;
  for (int k = 0; k < 3000; ++k) y = n.step(x);
  NEAR6(y, x, 1e-9);
  for (int i = 0; i < 6; ++i) NEAR(n.gain(i, 0.0), 1.0, 1e-12);
}

static void bypass_at_lambda_zero(void **) {
  NotchParams p;
  p.lambda = Vec6::Zero();
  Notch6 n;
  assert_true(n.configure(p).ok());
  std::mt19937_64 g(7);
  for (int k = 0; k < 2000; ++k) {
    const Vec6 x = t::rand6(g, Vec6::Constant(10.0));
    const Vec6 y = n.step(x);
    for (int i = 0; i < 6; ++i) assert_true(y[i] == x[i]);
  }
}

static void response_matches_theory_off_centre(void **) {
  NotchParams p;
  p.f0_hz = vec6(1.0, 2.0, 1.5, 5.0, 1.0, 10.0);
  p.lambda = vec6(1.0, 0.5, 0.27, 1.0, 0.0, 0.8);
  Notch6 n;
  assert_true(n.configure(p).ok());
  for (int axis = 0; axis < 6; ++axis)
    for (double f : {0.25, 0.5, 1.5, 3.0, 7.5})
      NEAR(measured_gain(n, axis, f), n.gain(axis, f), 2e-3);
  // Away from f0 the notch passes: at 7.5 Hz axis 0 (f0 = 1 Hz) is within 2 %.
  assert_true(std::fabs(n.gain(0, 7.5) - 1.0) < 0.02);
  // Axes are independent: a sine on axis 2 leaves the others at zero.
  n.reset();
  for (int k = 0; k < 500; ++k) {
    Vec6 x = Vec6::Zero();
    x[2] = std::sin(0.1 * k);
    const Vec6 y = n.step(x);
    for (int i = 0; i < 6; ++i)
      if (i != 2) assert_true(y[i] == 0.0);
  }
}

static void configure_rejects_bad_params(void **) {
  Notch6 n;
  NotchParams p;
  p.lambda[0] = 1.5;
  EXPECT_PARAM(n.configure(p), "lambda[0]");
  p = NotchParams{};
  p.lambda[4] = -0.1;
  EXPECT_PARAM(n.configure(p), "lambda[4]");
  p = NotchParams{};
  p.kappa[3] = 0.0;
  EXPECT_PARAM(n.configure(p), "kappa[3]");
  p = NotchParams{};
  p.f0_hz[1] = 75.0;  // = f_s/2
  EXPECT_PARAM(n.configure(p), "f0_hz[1]");
  p = NotchParams{};
  p.f0_hz[5] = NAN;
  EXPECT_PARAM(n.configure(p), "f0_hz[5]");
  p = NotchParams{};
  p.sample_rate_hz = 0.0;
  EXPECT_PARAM(n.configure(p), "sample_rate_hz");
  assert_true(n.configure(NotchParams{}).ok());
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(defaults_are_table_ii),
      cmocka_unit_test(rbj_coefficients),
      cmocka_unit_test(gain_at_f0_is_one_minus_lambda),
      cmocka_unit_test(dc_gain_is_one),
      cmocka_unit_test(bypass_at_lambda_zero),
      cmocka_unit_test(response_matches_theory_off_centre),
      cmocka_unit_test(configure_rejects_bad_params),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
