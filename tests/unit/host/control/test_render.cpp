// Delta6 inverse force mapping: the target deflection renders the wrench.
#include "control/inverse_force_map.hpp"
#include "test_util.hpp"

using namespace d6::control;

static void renders_random_wrenches(void **) {
  InverseForceMap m;
  assert_true(m.configure(InverseForceMapParams{}).ok());
  std::mt19937_64 g(21);
  d6_params_t p;
  d6_params_default(&p);
  int max_it = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec6 w = t::rand6(g, vec6(4, 4, 6, 0.1, 0.1, 0.1));  // inside the joint range
    const RenderTarget &r = m.solve(w);
    assert_int_equal(r.status, D6_OK);
    assert_false(r.held);
    assert_false(r.saturated);
    Vec6 back, pose;
    assert_int_equal(d6_wrench(&p, r.theta_rad.data(), back.data(), pose.data()), D6_OK);
    NEAR6(back, w, 1e-8);
    NEAR6(pose, r.delta6_pose, 1e-12);
    NEAR6(r.wrench_rendered, w, 0);
    if (r.iterations > max_it) max_it = r.iterations;
  }
  assert_true(max_it <= 20);
}

// A slowly varying reference (as at 150 Hz) converges in few warm-started steps.
static void warm_start_is_cheap(void **) {
  InverseForceMap m;
  assert_true(m.configure(InverseForceMapParams{}).ok());
  int total = 0;
  for (int k = 0; k < 300; ++k) {
    const double s = std::sin(2 * 3.14159265358979 * 1.5 * k / 150.0);
    const RenderTarget &r = m.solve(vec6(1.0 * s, 0.5 * s, 3.0 * s, 0.05 * s, 0.0, -0.02 * s));
    assert_int_equal(r.status, D6_OK);
    total += r.iterations;
  }
  assert_true(total <= 3 * 300);
}

static void zero_wrench_is_neutral(void **) {
  InverseForceMap m;
  assert_true(m.configure(InverseForceMapParams{}).ok());
  const RenderTarget &r = m.solve(Vec6::Zero());
  assert_int_equal(r.status, D6_OK);
  for (double th : r.theta_rad) NEAR(th, 0.0, 1e-12);
  NEAR6(r.delta6_pose, m.neutral_pose(), 1e-12);
  NEAR(m.neutral_pose()[2], 0.167301, 1e-6);
}

static void saturates_to_render_range(void **) {
  InverseForceMap m;
  assert_true(m.configure(InverseForceMapParams{}).ok());
  const RenderTarget &r = m.solve(vec6(0, 0, 40.0, 0, 0, -1.0));
  assert_true(r.saturated);
  assert_int_equal(r.status, D6_OK);
  NEAR6(r.wrench_rendered, vec6(0, 0, 10.0, 0, 0, -0.25), 0);
}

// A wrench the mechanism cannot produce within its joint range: the previous
// solution is held and reported.
static void holds_previous_solution_on_failure(void **) {
  InverseForceMapParams p;
  p.max_render_wrench = vec6(40, 40, 40, 1, 1, 1);
  InverseForceMap m;
  assert_true(m.configure(p).ok());
  const Vec6 good = vec6(1, 2, 3, 0.01, 0.02, 0.03);
  const RenderTarget before = m.solve(good);
  assert_int_equal(before.status, D6_OK);
  const RenderTarget &r = m.solve(vec6(30, 30, 30, 0.9, 0.9, 0.9));
  assert_true(r.status != D6_OK);
  assert_true(r.held);
  NEAR6(r.delta6_pose, before.delta6_pose, 0);
  NEAR6(r.wrench_rendered, good, 0);
  // And recovers on the next good wrench.
  const RenderTarget &r2 = m.solve(good);
  assert_int_equal(r2.status, D6_OK);
  assert_false(r2.held);
  m.reset();
  NEAR6(m.last().delta6_pose, m.neutral_pose(), 0);
}

static void configure_rejects_bad_params(void **) {
  InverseForceMap m;
  InverseForceMapParams p;
  p.max_render_wrench[3] = 0.0;
  EXPECT_PARAM(m.configure(p), "max_render_wrench[3]");
  p = InverseForceMapParams{};
  p.delta6.rf_mm = -1.0;
  EXPECT_PARAM(m.configure(p), "delta6");
  p = InverseForceMapParams{};
  p.solver.max_iterations = 0;
  EXPECT_PARAM(m.configure(p), "solver.max_iterations");
  p = InverseForceMapParams{};
  p.solver.tol_force_n = NAN;
  EXPECT_PARAM(m.configure(p), "solver.tol_force_n");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(renders_random_wrenches),
      cmocka_unit_test(warm_start_is_cheap),
      cmocka_unit_test(zero_wrench_is_neutral),
      cmocka_unit_test(saturates_to_render_range),
      cmocka_unit_test(holds_previous_solution_on_failure),
      cmocka_unit_test(configure_rejects_bad_params),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
