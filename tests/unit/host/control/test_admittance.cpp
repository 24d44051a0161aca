// Leader admittance (eq. 2): integrates W/B in translation and rotation.
#include "control/admittance.hpp"
#include "test_util.hpp"

using namespace d6::control;

static void defaults_are_table_ii(void **) {
  AdmittanceParams p;
  NEAR6(p.damping, vec6(60, 60, 100, 0.3, 0.3, 0.2), 0);
}

// Pure force: p_N = p_0 + R_0·(F/B)·N·dt exactly; orientation unchanged.
static void translation_integrates_force_over_damping(void **) {
  std::mt19937_64 g(11);
  for (int trial = 0; trial < 20; ++trial) {
    Admittance a;
    assert_true(a.configure(AdmittanceParams{}).ok());
    const Vec6 x0 = t::rand6(g, vec6(0.5, 0.5, 0.5, 1.0, 0.6, 2.0));
    a.reset(x0);
    Vec6 w = t::rand6(g, vec6(10, 10, 10, 0, 0, 0));
    const double dt = 1.0 / 150.0;
    const int n = 150;
    for (int k = 0; k < n; ++k) a.step(w, dt);
    const Eigen::Vector3d v = w.head<3>().cwiseQuotient(AdmittanceParams{}.damping.head<3>());
    const Eigen::Vector3d expect = x0.head<3>() + t::rot(x0) * v * (n * dt);
    for (int i = 0; i < 3; ++i) NEAR(a.desired().pose[i], expect[i], 1e-12);
    assert_true(t::rot_dist(t::rot(a.desired().pose), t::rot(x0)) < 1e-12);
    // Twist in G = R·v.
    const Eigen::Vector3d vg = t::rot(x0) * v;
    for (int i = 0; i < 3; ++i) NEAR(a.desired().twist[i], vg[i], 1e-12);
  }
}

// Pure moment about any axis: R_N = R_0·exp(ω·N·dt), ω = M/B (TCP frame).
static void rotation_integrates_moment_over_damping(void **) {
  std::mt19937_64 g(12);
  AdmittanceParams p;
  for (int trial = 0; trial < 20; ++trial) {
    Admittance a;
    assert_true(a.configure(p).ok());
    const Vec6 x0 = t::rand6(g, vec6(0.5, 0.5, 0.5, 1.0, 0.6, 2.0));
    a.reset(x0);
    Vec6 w = t::rand6(g, vec6(0, 0, 0, 0.3, 0.3, 0.3));
    const double dt = 1.0 / 150.0;
    const int n = 300;  // 2 s: up to ~2.5 rad total
    for (int k = 0; k < n; ++k) a.step(w, dt);
    const Eigen::Vector3d om = w.tail<3>().cwiseQuotient(p.damping.tail<3>());
    const Eigen::Matrix3d expect = t::rot(x0) * t::expso3(om * (n * dt));
    const double err = t::rot_dist(t::rot(a.desired().pose), expect);
    assert_true(err < 1e-6);
    for (int i = 0; i < 3; ++i) NEAR(a.desired().pose[i], x0[i], 1e-12);
    const Eigen::Vector3d og = t::rot(a.desired().pose) * om;
    for (int i = 0; i < 3; ++i) NEAR(a.desired().twist[3 + i], og[i], 1e-12);
  }
}

// Zero net wrench: the desired pose stays put.
static void zero_wrench_error_holds(void **) {
  Admittance a;
  assert_true(a.configure(AdmittanceParams{}).ok());
  const Vec6 x0 = vec6(0.1, -0.2, 0.3, 0.1, 0.2, 0.3);
  a.reset(x0);
  for (int k = 0; k < 1000; ++k) a.step(Vec6::Zero(), 0.01);
  NEAR6(a.desired().pose, x0, 1e-15);
  NEAR6(a.desired().twist, Vec6::Zero(), 0);
}

static void twist_is_clamped(void **) {
  AdmittanceParams p;
  p.max_twist = vec6(0.1, 0.1, 0.1, 0.5, 0.5, 0.5);
  Admittance a;
  assert_true(a.configure(p).ok());
  a.reset(Vec6::Zero());
  bool clamped = false;
  a.step(vec6(100, 0, 0, 0, 0, 0), 0.01, &clamped);
  assert_true(clamped);
  NEAR(a.twist_tcp()[0], 0.1, 1e-15);
  a.step(vec6(1, 0, 0, 0, 0, 0), 0.01, &clamped);
  assert_false(clamped);
  NEAR(a.twist_tcp()[0], 1.0 / 60.0, 1e-15);
  a.step(vec6(0, 0, 0, 0, 0, -10), 0.01, &clamped);
  assert_true(clamped);
  NEAR(a.twist_tcp()[5], -0.5, 1e-15);
}

static void configure_rejects_bad_params(void **) {
  Admittance a;
  AdmittanceParams p;
  p.damping[2] = 0.0;
  EXPECT_PARAM(a.configure(p), "damping[2]");
  p = AdmittanceParams{};
  p.damping[5] = -1.0;
  EXPECT_PARAM(a.configure(p), "damping[5]");
  p = AdmittanceParams{};
  p.max_twist[0] = INFINITY;
  EXPECT_PARAM(a.configure(p), "max_twist[0]");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(defaults_are_table_ii),
      cmocka_unit_test(translation_integrates_force_over_damping),
      cmocka_unit_test(rotation_integrates_moment_over_damping),
      cmocka_unit_test(zero_wrench_error_holds),
      cmocka_unit_test(twist_is_clamped),
      cmocka_unit_test(configure_rejects_bad_params),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
