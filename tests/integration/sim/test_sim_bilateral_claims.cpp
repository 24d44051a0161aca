// Bilateral claims (paper Sec. V-D, Fig. 15-16), two repetitions:
// E_sum >= 0 throughout; contact force near 3 N; the follower's external force
// tracks the operator's hand force; under poor, oscillations do not grow.
#include <cmath>

#include "sim_test_util.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using d6sim::Metrics;

static Metrics run(const char *net, const char *extra = nullptr) {
  d6sim::Params p = d6test::params();
  if (extra) p.set(extra);
  p.set("bilateral.repeats=2");
  p.set("bilateral.approach_s=1.5");
  p.set("bilateral.press_s=1.0");
  p.set("bilateral.drag_s=2.0");
  p.set("bilateral.lift_s=1.0");
  p.set("bilateral.rest_s=0.5");
  return d6sim::run_bilateral(p, d6test::options("bil", net));
}

static void check(const Metrics &m, double rmse_max) {
  for (const char *k : {"E_sum_min_j", "E_sum_final_j", "contact_force_mean_n", "force_tracking_rmse_n",
                        "osc_growth_ratio"})
    d6test::show(m.get("packets_lost") > 0 ? "bilateral (lossy)" : "bilateral", m, k);
  assert_true(m.get("E_sum_min_j") > -1e-6);
  assert_true(m.get("E_sum_final_j") > 0.1);
  assert_true(m.get("contact_force_mean_n") > 2.3 && m.get("contact_force_mean_n") < 3.7);
  assert_true(m.get("force_tracking_rmse_n") < rmse_max);
  assert_true(m.get("leader_faults") == 0 && m.get("follower_faults") == 0);
  assert_true(m.get("ik_failures") == 0);
  // Poor's 120 ± 40 ms and 1 % loss stay inside the 0.25 s hold.
  assert_true(m.get("leader_watchdog_timeouts") == 0 && m.get("follower_watchdog_timeouts") == 0);
}

static void test_local(void **state) {
  (void)state;
  check(run("local"), 0.5);
}

static void test_poor(void **state) {
  (void)state;
  const Metrics m = run("poor");
  check(m, 1.2);
  assert_true(m.get("osc_growth_ratio") < 1.5);  // mild oscillations that do not grow
}

// A hold timeout shorter than the 20 ms message period: both receivers go
// stale between messages, both report it, and holding is not a fault.
static void test_watchdog_reports(void **state) {
  (void)state;
  const Metrics m = run("local", "teleop.watchdog_timeout_s=0.005");
  assert_true(m.get("leader_watchdog_timeouts") > 50 && m.get("follower_watchdog_timeouts") > 50);
  assert_true(m.get("leader_faults") == 0 && m.get("follower_faults") == 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_local),
      cmocka_unit_test(test_poor),
      cmocka_unit_test(test_watchdog_reports),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
