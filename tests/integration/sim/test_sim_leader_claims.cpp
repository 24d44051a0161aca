// Leader-side claims (paper Sec. V-B, Fig. 9-10), short runs:
// - notch off, local: B_z = 60 peaks at ~10 dB near 1.5 Hz (the calibration
//   target: checks the shipped profile still reproduces it);
// - B_z = 100 (prediction): lower peak at a lower frequency;
// - notch on (prediction): the peak drops by >= 1 dB, to 3-4.5 dB;
// - network (prediction): magnitude barely changes local -> poor, phase lag at
//   1.5 Hz grows; under good ~2-3 dB and -95..-140 deg at 1.5 Hz.
#include <cmath>

#include "sim_test_util.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using d6sim::Metrics;

static d6sim::Params short_params(const char *freqs) {
  d6sim::Params p = d6test::params();
  p.set("leader_bode.freqs_hz", freqs);
  p.set("leader_bode.settle_s=1.2");
  p.set("leader_bode.cycles=3");
  p.set("leader_bode.min_measure_s=0.8");
  return p;
}

static void test_damping_sweep_notch_off(void **state) {
  (void)state;
  d6sim::Params p60 = short_params("[0.9, 1.2, 1.5, 1.8, 2.2]");
  p60.set("leader.B.z=60");
  p60.set("leader.notch.enabled=false");
  const Metrics m60 = d6sim::run_leader_bode(p60, d6test::options("lb60"));
  d6test::show("B_z=60 notch off local", m60, "peak_gain_db");
  d6test::show("", m60, "peak_freq_hz");
  assert_true(m60.get("peak_gain_db") > 8.0 && m60.get("peak_gain_db") < 12.0);
  assert_true(m60.get("peak_freq_hz") > 1.25 && m60.get("peak_freq_hz") < 1.8);
  d6sim::Params p100 = short_params("[0.7, 0.9, 1.1, 1.3, 1.5, 1.8]");
  p100.set("leader.notch.enabled=false");
  const Metrics m100 = d6sim::run_leader_bode(p100, d6test::options("lb100"));
  d6test::show("B_z=100 notch off local", m100, "peak_gain_db");
  d6test::show("", m100, "peak_freq_hz");
  assert_true(m100.get("peak_gain_db") < m60.get("peak_gain_db") - 2.0);
  assert_true(m100.get("peak_freq_hz") < m60.get("peak_freq_hz") - 0.1);
  assert_true(m100.get("peak_gain_db") > 4.0 && m100.get("peak_gain_db") < 8.0);  // paper: ~6 dB
  // Notch on: the dominant peak drops to about 3-4 dB.
  d6sim::Params pn = short_params("[0.7, 0.9, 1.1, 1.3, 1.5, 1.8]");
  const Metrics mn = d6sim::run_leader_bode(pn, d6test::options("lbn"));
  d6test::show("B_z=100 notch on local", mn, "peak_gain_db");
  assert_true(mn.get("peak_gain_db") < m100.get("peak_gain_db") - 1.0);
  assert_true(mn.get("peak_gain_db") > 2.5 && mn.get("peak_gain_db") < 4.5);
}

static void test_network_sweep_notch_on(void **state) {
  (void)state;
  d6sim::Params p = short_params("[1.0, 1.25, 1.5, 1.75]");
  const Metrics ml = d6sim::run_leader_bode(p, d6test::options("lbnet", "local"));
  const Metrics mg = d6sim::run_leader_bode(p, d6test::options("lbnet", "good"));
  const Metrics mp = d6sim::run_leader_bode(p, d6test::options("lbnet", "poor"));
  for (const auto *m : {&ml, &mg, &mp}) {
    d6test::show("notch on", *m, "gain_db_at_1p5hz");
    d6test::show("", *m, "phase_deg_at_1p5hz");
  }
  // Magnitude largely unchanged across conditions, phase lag grows.
  assert_true(std::fabs(mp.get("gain_db_at_1p5hz") - ml.get("gain_db_at_1p5hz")) < 1.0);
  assert_true(mg.get("phase_deg_at_1p5hz") < ml.get("phase_deg_at_1p5hz") - 10.0);
  assert_true(mp.get("phase_deg_at_1p5hz") < mg.get("phase_deg_at_1p5hz") - 15.0);
  // Good: ~2 dB and ~-125 deg in the paper.
  assert_true(mg.get("gain_db_at_1p5hz") > 1.0 && mg.get("gain_db_at_1p5hz") < 4.0);
  assert_true(mg.get("phase_deg_at_1p5hz") > -140.0 && mg.get("phase_deg_at_1p5hz") < -95.0);
  // Stable under poor: no controller faults, packets were lost (1 %).
  assert_true(mp.get("controller_faults") == 0);
  assert_true(mp.get("packets_lost") > 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_damping_sweep_notch_off),
      cmocka_unit_test(test_network_sweep_notch_on),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
