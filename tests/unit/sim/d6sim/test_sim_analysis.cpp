// Signal analysis of the experiments (sim/d6sim/analysis): lock-in gain and
// phase of random sinusoids, the same through simulated first- and
// second-order systems against their transfer functions, phase unwrapping
// through a pure delay beyond −720°, the delay read back from the phase,
// log-frequency interpolation, the −3 dB bandwidth against the analytic one,
// and the edge cases (no samples, no points, no crossing).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <complex>
#include <functional>
#include <vector>

#include "d6_splitmix.h"
#include "d6sim/analysis.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using d6sim::BodePoint;
using cplx = std::complex<double>;

static double uniform(uint64_t *s, double a, double b) { return a + (b - a) * d6_splitmix_unit(s); }

static double wrap180(double deg) {
  while (deg > 180.0) deg -= 360.0;
  while (deg <= -180.0) deg += 360.0;
  return deg;
}

// A·cos(ωt + φ) + c over a whole number of periods: first_harmonic gives
// A·e^{jφ}; the mean and the 2nd/3rd harmonics do not leak into it.
static void test_first_harmonic_random(void **state) {
  (void)state;
  uint64_t s = 0x5eed0001;
  for (int k = 0; k < 200; ++k) {
    const double f = uniform(&s, 0.1, 20.0), A = uniform(&s, 0.01, 10.0), ph = uniform(&s, -M_PI, M_PI);
    const double c = uniform(&s, -5.0, 5.0), a2 = uniform(&s, -1.0, 1.0), a3 = uniform(&s, -1.0, 1.0);
    const int periods = 1 + static_cast<int>(uniform(&s, 0.0, 5.0)), per_period = 64;
    const double t0 = uniform(&s, 0.0, 3.0);
    std::vector<double> t, y;
    for (int i = 0; i < periods * per_period; ++i) {
      const double ti = t0 + i / (f * per_period), w = 2 * M_PI * f;
      t.push_back(ti);
      y.push_back(A * std::cos(w * ti + ph) + c + a2 * std::cos(2 * w * ti) + a3 * std::sin(3 * w * ti));
    }
    const cplx got = d6sim::first_harmonic(t, y, f);
    const cplx want = std::polar(A, ph);
    assert_true(std::abs(got - want) < 1e-9 * (1 + A));
  }
  // The sweep's H = output/reference: gain and phase of the ratio.
  std::vector<double> t, u, y;
  const double f = 1.5;
  for (int i = 0; i < 300; ++i) {
    t.push_back(i / (f * 100));
    u.push_back(std::sin(2 * M_PI * f * t.back()));
    y.push_back(0.5 * std::sin(2 * M_PI * f * t.back() - M_PI / 3));
  }
  const BodePoint b = d6sim::bode_point(f, d6sim::first_harmonic(t, y, f) / d6sim::first_harmonic(t, u, f));
  assert_true(std::fabs(b.gain_db - 20 * std::log10(0.5)) < 1e-9);
  assert_true(std::fabs(b.phase_deg + 60.0) < 1e-9);
  assert_true(b.f_hz == f);
}

static void test_first_harmonic_empty(void **state) {
  (void)state;
  assert_true(d6sim::first_harmonic({}, {}, 1.0) == cplx(0.0, 0.0));
  // Mismatched lengths: only the common prefix is used (no read past the end).
  const std::vector<double> t = {0.0, 0.25, 0.5, 0.75}, y = {1.0, 0.0, -1.0, 0.0, 7.0, 7.0};
  assert_true(std::abs(d6sim::first_harmonic(t, y, 1.0) - cplx(1.0, 0.0)) < 1e-12);
}

// A linear system x' = F(x, u(t)) integrated with RK4 from rest, driven by
// sin(2πft); after the settle time, a whole number of periods measured with
// the lock-in, as run_sweep does.
using Deriv = std::function<std::vector<double>(const std::vector<double> &x, double u)>;
static BodePoint simulate_point(const Deriv &F, size_t nx, double f, double settle_s) {
  const double period = 1.0 / f;
  const int per_period = 400 * static_cast<int>(std::ceil(period / (400 * 1e-3)));
  const double dt = period / per_period;
  const int n_settle = static_cast<int>(std::ceil(settle_s / period)) * per_period;
  const int n_meas = 3 * per_period;
  std::vector<double> x(nx, 0.0), tt, uu, yy;
  auto u_at = [&](double t) { return std::sin(2 * M_PI * f * t); };
  auto axpy = [](const std::vector<double> &a, double h, const std::vector<double> &b) {
    std::vector<double> r(a);
    for (size_t i = 0; i < r.size(); ++i) r[i] += h * b[i];
    return r;
  };
  for (int i = 0; i < n_settle + n_meas; ++i) {
    const double t = i * dt;
    if (i >= n_settle) {
      tt.push_back(t);
      uu.push_back(u_at(t));
      yy.push_back(x[0]);
    }
    const auto k1 = F(x, u_at(t));
    const auto k2 = F(axpy(x, dt / 2, k1), u_at(t + dt / 2));
    const auto k3 = F(axpy(x, dt / 2, k2), u_at(t + dt / 2));
    const auto k4 = F(axpy(x, dt, k3), u_at(t + dt));
    for (size_t j = 0; j < nx; ++j) x[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  return d6sim::bode_point(f, d6sim::first_harmonic(tt, yy, f) / d6sim::first_harmonic(tt, uu, f));
}

static std::vector<double> log_freqs(double f0, double f1, int n) {
  std::vector<double> f;
  for (int i = 0; i < n; ++i) f.push_back(f0 * std::pow(f1 / f0, i / (n - 1.0)));
  return f;
}

// Lowest f where |H(f)| falls 3 dB below |H(f_ref)|, by bisection on the analytic gain.
static double analytic_bw(const std::function<cplx(double)> &H, double f_ref, double lo, double hi) {
  const double g = 20 * std::log10(std::abs(H(f_ref))) - 3.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (20 * std::log10(std::abs(H(mid))) < g ? hi : lo) = mid;
  }
  return std::sqrt(lo * hi);
}

static void check_against(const std::vector<BodePoint> &bode, const std::function<cplx(double)> &H) {
  for (const BodePoint &b : bode) {
    const cplx h = H(b.f_hz);
    assert_true(std::fabs(b.gain_db - 20 * std::log10(std::abs(h))) < 0.01);
    assert_true(std::fabs(b.phase_deg - std::arg(h) * 180 / M_PI) < 0.1);
  }
}

// First order, τ = 50 ms: H = 1/(1 + jωτ), −3 dB at ≈ 1/(2πτ) = 3.18 Hz.
static void test_first_order_system(void **state) {
  (void)state;
  const double tau = 0.05;
  const Deriv F = [=](const std::vector<double> &x, double u) { return std::vector<double>{(u - x[0]) / tau}; };
  const auto H = [=](double f) { return 1.0 / cplx(1.0, 2 * M_PI * f * tau); };
  std::vector<BodePoint> bode;
  for (double f : log_freqs(0.1, 30.0, 25)) bode.push_back(simulate_point(F, 1, f, 10 * tau));
  d6sim::unwrap_phase(bode);
  check_against(bode, H);
  const double want = analytic_bw(H, 0.1, 0.1, 30.0);
  assert_true(std::fabs(want - 3.18) < 0.01);
  const double got = d6sim::bandwidth_3db_hz(bode);
  printf("first order: bandwidth %.4f Hz (analytic %.4f Hz)\n", got, want);
  assert_true(std::fabs(got - want) < 0.01 * want);
}

// Second order, f_n = 2 Hz, ζ = 0.5: phase towards −180°, −3 dB at 1.272·f_n.
static void test_second_order_system(void **state) {
  (void)state;
  const double wn = 2 * M_PI * 2.0, z = 0.5;
  const Deriv F = [=](const std::vector<double> &x, double u) {
    return std::vector<double>{x[1], wn * wn * (u - x[0]) - 2 * z * wn * x[1]};
  };
  const auto H = [=](double f) {
    const double w = 2 * M_PI * f;
    return wn * wn / cplx(wn * wn - w * w, 2 * z * wn * w);
  };
  std::vector<BodePoint> bode;
  for (double f : log_freqs(0.1, 20.0, 31)) bode.push_back(simulate_point(F, 2, f, 10 / (z * wn)));
  d6sim::unwrap_phase(bode);
  check_against(bode, H);
  assert_true(bode.back().phase_deg < -170.0 && bode.back().phase_deg > -180.0);
  const double want = analytic_bw(H, 0.1, 0.1, 20.0);
  assert_true(std::fabs(want - 1.272 * 2.0) < 0.01);
  const double got = d6sim::bandwidth_3db_hz(bode);
  printf("second order: bandwidth %.4f Hz (analytic %.4f Hz)\n", got, want);
  assert_true(std::fabs(got - want) < 0.01 * want);
  // The 1.5 Hz values interpolated in log f between the sweep's points.
  const double eg = d6sim::interp_gain_db(bode, 1.5) - 20 * std::log10(std::abs(H(1.5)));
  const double ep = d6sim::interp_phase_deg(bode, 1.5) - std::arg(H(1.5)) * 180 / M_PI;
  printf("second order at 1.5 Hz, interpolated - analytic: %.4f dB, %.4f deg\n", eg, ep);
  assert_true(std::fabs(eg) < 0.1 && std::fabs(ep) < 1.0);  // points 19 % apart in f
}

// A pure delay T (y = u(t − T)): the phase −360·f·T wraps several times; the
// unwrapped sweep is continuous, equal to it, and delay_s_from_phase gives T
// back at any frequency of the sweep and in between.
static void test_delay_unwrap(void **state) {
  (void)state;
  uint64_t s = 0x5eed0002;
  for (int k = 0; k < 20; ++k) {
    const double T = k == 0 ? 0.25 : uniform(&s, 0.02, 0.3);
    std::vector<BodePoint> bode;
    // Steps of less than 180° between points: df·T < 0.5.
    const double df = std::min(0.5, 0.4 / T);
    for (double f = 0.25; f < 10.0; f += df) {
      std::vector<double> t, u, y;
      for (int i = 0; i < 400; ++i) {
        t.push_back(i / (f * 100));
        u.push_back(std::sin(2 * M_PI * f * t.back()));
        y.push_back(std::sin(2 * M_PI * f * (t.back() - T)));
      }
      const BodePoint b = d6sim::bode_point(f, d6sim::first_harmonic(t, y, f) / d6sim::first_harmonic(t, u, f));
      assert_true(b.phase_deg > -180.0 && b.phase_deg <= 180.0);
      bode.push_back(b);
    }
    d6sim::unwrap_phase(bode);
    if (k == 0) assert_true(bode.back().phase_deg < -720.0);  // wrapped more than twice
    for (size_t i = 1; i < bode.size(); ++i) assert_true(std::fabs(bode[i].phase_deg - bode[i - 1].phase_deg) < 180.0);
    for (const BodePoint &b : bode) {
      assert_true(std::fabs(b.phase_deg + 360.0 * b.f_hz * T) < 1e-6);
      assert_true(std::fabs(b.gain_db) < 1e-9);
    }
    for (const BodePoint &b : bode) assert_true(std::fabs(d6sim::delay_s_from_phase(bode, b.f_hz) - T) < 1e-9);
  }
  // The first point's branch: a small lead stays a lead, a lag under 180° a lag.
  std::vector<BodePoint> lead = {{1.0, 0.0, 5.0 - 360.0}, {2.0, 0.0, -10.0}};
  d6sim::unwrap_phase(lead);
  assert_true(std::fabs(lead[0].phase_deg - 5.0) < 1e-12 && std::fabs(lead[1].phase_deg + 10.0) < 1e-12);
  std::vector<BodePoint> lag = {{1.0, 0.0, 360.0 - 170.0}, {2.0, 0.0, 170.0}, {3.0, 0.0, wrap180(-200.0 - 360.0)}};
  d6sim::unwrap_phase(lag);
  assert_true(std::fabs(lag[0].phase_deg + 170.0) < 1e-12);
  assert_true(std::fabs(lag[1].phase_deg + 190.0) < 1e-12);
  assert_true(std::fabs(lag[2].phase_deg + 200.0) < 1e-12);
}

// Interpolation is linear in log f and clamps outside the measured range;
// the bandwidth is the crossing of (first gain − 3 dB), interpolated in log f.
static void test_interp_and_bandwidth(void **state) {
  (void)state;
  const std::vector<BodePoint> b = {{1.0, 0.0, 0.0}, {4.0, -6.0, -90.0}, {16.0, -12.0, -180.0}};
  assert_true(std::fabs(d6sim::interp_gain_db(b, 2.0) + 3.0) < 1e-12);
  assert_true(std::fabs(d6sim::interp_phase_deg(b, 8.0) + 135.0) < 1e-12);
  assert_true(d6sim::interp_gain_db(b, 0.5) == 0.0 && d6sim::interp_gain_db(b, 100.0) == -12.0);
  assert_true(d6sim::interp_phase_deg(b, 1.0) == 0.0 && d6sim::interp_phase_deg(b, 16.0) == -180.0);
  assert_true(std::fabs(d6sim::bandwidth_3db_hz(b) - 2.0) < 1e-12);
  assert_true(std::fabs(d6sim::delay_s_from_phase(b, 4.0) - 90.0 / 360.0 / 4.0) < 1e-12);
  // The reference is the first point's gain, not 0 dB.
  const std::vector<BodePoint> up = {{1.0, 6.0, 0.0}, {2.0, 5.0, 0.0}, {8.0, 1.0, 0.0}};
  assert_true(std::fabs(d6sim::bandwidth_3db_hz(up) - 4.0) < 1e-12);
  // No crossing inside the sweep, too few points, no points.
  assert_true(d6sim::bandwidth_3db_hz({{1.0, 0.0, 0.0}, {10.0, -2.9, 0.0}}) == -1.0);
  assert_true(d6sim::bandwidth_3db_hz({{1.0, -10.0, 0.0}}) == -1.0);
  assert_true(d6sim::bandwidth_3db_hz({}) == -1.0);
  assert_true(std::isnan(d6sim::interp_gain_db({}, 1.0)) && std::isnan(d6sim::interp_phase_deg({}, 1.0)));
  assert_true(std::isnan(d6sim::delay_s_from_phase({}, 1.0)) && std::isnan(d6sim::delay_s_from_phase(b, 0.0)));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_first_harmonic_random), cmocka_unit_test(test_first_harmonic_empty),
      cmocka_unit_test(test_first_order_system),    cmocka_unit_test(test_second_order_system),
      cmocka_unit_test(test_delay_unwrap),          cmocka_unit_test(test_interp_and_bandwidth),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
