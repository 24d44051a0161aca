// Follower-side claims (paper Sec. V-C, Fig. 12-14), short runs.
// Where the simulation disagrees with the paper (sim/README.md), the bound is
// the simulation's own prediction band, stated next to the paper's number.
// - bandwidth: local > 3 Hz (paper > 3 Hz), contracting under poor (paper 2.2 Hz);
// - combined delay at 1.5 Hz under good: 110-230 ms (paper ~185 ms);
// - collision at 0.05 and 0.2 m/s, checked on the force the Delta6 measured:
//   before contact it measures no push (the plateau the paper plots is the
//   impedance's virtual force K z_err - B z', eq. 5, which the controller
//   computes and the sensor does not see), |F| below 3 % of that plateau;
//   it feels the plate within 20 ms of the first contact; steady F/z_err
//   within 5 % of K = 500 N/m after a 3 s hold (paper: within measurement
//   uncertainty), no force overshoot beyond 0.1 N, no faults.
#include <cmath>

#include "sim_test_util.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using d6sim::Metrics;

static void test_follower_bode(void **state) {
  (void)state;
  d6sim::Params p = d6test::params();
  p.set("follower_bode.freqs_hz=[0.5, 1.5, 2.0, 3.0, 4.0]");
  p.set("follower_bode.settle_s=0.8");
  p.set("follower_bode.cycles=3");
  p.set("follower_bode.min_measure_s=0.8");
  const Metrics ml = d6sim::run_follower_bode(p, d6test::options("fb", "local"));
  const Metrics mg = d6sim::run_follower_bode(p, d6test::options("fb", "good"));
  const Metrics mp = d6sim::run_follower_bode(p, d6test::options("fb", "poor"));
  for (const auto *m : {&ml, &mg, &mp}) {
    d6test::show("follower", *m, "bandwidth_3db_hz");
    d6test::show("", *m, "delay_ms_at_1p5hz");
  }
  // -1: no -3 dB point up to the highest frequency swept (4 Hz), so the
  // bandwidth is at least that: enough for "local > 3 Hz". The contraction
  // under poor needs a -3 dB point inside the sweep.
  auto bw_at_least = [](const Metrics &m) {
    const double b = m.get("bandwidth_3db_hz");
    return b < 0 ? 4.0 : b;
  };
  assert_true(bw_at_least(ml) > 3.0);
  assert_true(mp.get("bandwidth_3db_hz") > 1.5);
  assert_true(mp.get("bandwidth_3db_hz") < bw_at_least(ml));
  assert_true(mg.get("delay_ms_at_1p5hz") > 110 && mg.get("delay_ms_at_1p5hz") < 230);
  assert_true(mp.get("delay_ms_at_1p5hz") > mg.get("delay_ms_at_1p5hz"));
}

static void check_collision(double v) {
  d6sim::Params p = d6test::params();
  p.set("collision.velocity", d6sim::format_double(v));
  const Metrics m = d6sim::run_collision(p, d6test::options(v < 0.1 ? "coll005" : "coll02"));
  d6test::show("collision", m, "precontact_force_n");
  d6test::show("", m, "precontact_force_measured_n");
  d6test::show("", m, "contact_time_s");
  d6test::show("", m, "contact_time_measured_s");
  d6test::show("", m, "stiffness_recovered_npm");
  d6test::show("", m, "force_overshoot_n");
  const double K = 500.0;
  assert_true(m.get("contact_time_s") > 0);
  // Pre-contact: the Delta6 measures no push while the controller's reference
  // (K z_err - B z') is on its plateau; the sensor, not the controller, tells
  // when the plate is touched.
  const double f_pre = m.get("precontact_force_measured_n"), f_plateau = m.get("precontact_force_n");
  assert_true(f_plateau > 0);
  assert_true(std::fabs(f_pre) < 0.03 * f_plateau);
  const double dt_feel = m.get("contact_time_measured_s") - m.get("contact_time_s");
  assert_true(m.get("contact_time_measured_s") > 0);
  assert_true(dt_feel >= 0 && dt_feel < 0.020);
  // Persistent ~8 mm offset against the plate.
  assert_true(std::fabs(m.get("steady_z_err_m") - 0.008) < 5e-4);
  assert_true(std::fabs(m.get("stiffness_recovered_npm") - K) < 0.05 * K);
  assert_true(m.get("force_overshoot_n") < 0.1);
  assert_true(m.get("controller_faults") == 0);
  assert_true(m.get("ik_failures") == 0);
  assert_true(m.get("invalid_samples") == 0);
}

static void test_collision_slow(void **state) {
  (void)state;
  check_collision(0.05);
}
static void test_collision_fast(void **state) {
  (void)state;
  check_collision(0.2);
}

// A target 108 mm beyond the plate asks for ~54 N, beyond the Delta6's range:
// the firmware pipeline flags the samples invalid, and the follower node, handed
// an invalid sample, holds its last command (the controller does not run, so
// nothing moves and nothing winds up) instead of pressing on against a silent
// zero; holding on an input is not a controller fault.
static void test_sensor_out_of_range_faults(void **state) {
  (void)state;
  d6sim::Params p = d6test::params();
  p.set("collision.target_depth_m=0.30");
  p.set("collision.hold_s=1");
  const Metrics m = d6sim::run_collision(p, d6test::options("collrange"));
  d6test::show("collision beyond range", m, "invalid_samples");
  d6test::show("", m, "sensor_holds");
  d6test::show("", m, "controller_faults");
  assert_true(m.get("invalid_samples") > 0);
  assert_true(m.get("sensor_holds") > 0);
  assert_true(m.get("controller_faults") == 0);
  assert_true(m.get("ik_failures") == 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_follower_bode),
      cmocka_unit_test(test_collision_slow),
      cmocka_unit_test(test_collision_fast),
      cmocka_unit_test(test_sensor_out_of_range_faults),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
