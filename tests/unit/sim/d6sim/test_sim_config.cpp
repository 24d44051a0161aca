// Config loader: the shipped params.yaml has Table II's values; --set
// overrides by dotted name and 6-vector component; unknown names and bad
// values are errors that name the key; malformed YAML is an error.
#include <cmath>
#include <cstdio>
#include <string>

#include "d6sim/config.hpp"
#include "d6sim/session.hpp"
#include "netem/netem.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using d6sim::ConfigError;
using d6sim::Params;

static std::string error_of(Params &p, const std::string &a) {
  try {
    p.set(a);
  } catch (const ConfigError &e) {
    return e.what();
  }
  return "";
}

static void test_defaults_are_table_ii(void **state) {
  (void)state;
  Params p = Params::load_file(D6SIM_DEFAULT_PARAMS);
  assert_true(p.vec6("leader.B")[2] == 100.0);
  assert_true(p.vec6("follower.K")[2] == 500.0);
  assert_true(p.vec6("follower.kp")[2] == 0.25);
  assert_true(p.num("rates.f_admt_hz") == 150.0);
  assert_true(p.num("rates.f_tele_hz") == 50.0);
  assert_true(p.num("leader.notch.lambda") == 0.27);
  assert_true(p.flag("leader.notch.enabled"));
  assert_true(p.num("network.poor.delay_mean_ms") == 120.0);
  assert_true(p.num("network.fair.loss_pct") == 0.5);
  const auto nets = p.children("network");
  assert_int_equal(nets.size(), 4);
  // The YAML's Table I is the one host/netem names (they cannot drift apart).
  for (const auto &pr : d6::netem::profiles()) {
    const std::string k = std::string("network.") + pr.name + ".";
    assert_true(p.num(k + "delay_mean_ms") == 1e3 * pr.delay_mean_s);
    assert_true(p.num(k + "delay_std_ms") == 1e3 * pr.delay_std_s);
    assert_true(std::fabs(p.num(k + "loss_pct") - 1e2 * pr.loss_probability) < 1e-12);
  }
  // The simulated sensor runs the firmware's pipeline by default.
  assert_string_equal(p.str("delta6.sensing").c_str(), "fixed");
  d6sim::validate_params(p);  // the shipped set is valid as a whole
}

// validate_params checks every shared group, whatever an experiment uses,
// and names the YAML key.
static void test_validate_names_the_key(void **state) {
  (void)state;
  const Params base = Params::load_file(D6SIM_DEFAULT_PARAMS);
  const char *cases[][2] = {{"leader.B.z=-5", "leader.B.z"},
                            {"follower.ki.roll=-1", "follower.ki.roll"},
                            {"leader.notch.kappa=0", "leader.notch.kappa"},
                            {"network.good.delay_mean_ms=-1", "network.good.delay_mean_ms"},
                            {"follower.arm.a_max_mps2=0", "follower.arm.a_max_mps2"},
                            {"rates.f_tele_hz=0", "rates.f_tele_hz"},
                            {"teleop.watchdog_timeout_s=-1", "teleop.watchdog_timeout_s"}};
  for (const auto &c : cases) {
    Params p = base;
    p.set(c[0]);
    std::string msg;
    try {
      d6sim::validate_params(p);
    } catch (const ConfigError &e) {
      msg = e.what();
    }
    print_message("%s -> %s\n", c[0], msg.c_str());
    assert_true(msg.find(c[1]) != std::string::npos);
  }
}

static void test_set_overrides(void **state) {
  (void)state;
  Params p = Params::load_file(D6SIM_DEFAULT_PARAMS);
  p.set("leader.B.z=60");
  assert_true(p.vec6("leader.B")[2] == 60.0);
  assert_true(p.vec6("leader.B")[0] == 60.0);
  p.set("leader.B.yaw=0.5");
  assert_true(p.vec6("leader.B")[5] == 0.5);
  p.set("leader.notch.enabled=false");
  assert_false(p.flag("leader.notch.enabled"));
  p.set("leader_bode.freqs_hz=[0.5, 1.5]");
  assert_int_equal(p.list("leader_bode.freqs_hz").size(), 2);
  p.set("follower.K=1,2,3,4,5,6");
  assert_true(p.vec6("follower.K")[5] == 6.0);
  p.set("delta6.variant=double-springs-roll-pitch");
  assert_string_equal(p.str("delta6.variant").c_str(), "double-springs-roll-pitch");
  assert_int_equal(p.overrides().size(), 6);
}

static void test_errors_name_the_key(void **state) {
  (void)state;
  Params p = Params::load_file(D6SIM_DEFAULT_PARAMS);
  std::string e = error_of(p, "leader.B.w=60");
  assert_true(e.find("leader.B.w") != std::string::npos);
  e = error_of(p, "leader.nothing=1");
  assert_true(e.find("unknown parameter 'leader.nothing'") != std::string::npos);
  e = error_of(p, "leader.B.z=abc");
  assert_true(e.find("leader.B.z") != std::string::npos && e.find("abc") != std::string::npos);
  e = error_of(p, "leader.notch.enabled=maybe");
  assert_true(e.find("leader.notch.enabled") != std::string::npos);
  e = error_of(p, "follower.K=1,2,3");
  assert_true(e.find("follower.K") != std::string::npos);
  e = error_of(p, "rates.f_admt_hz=nan");
  assert_true(e.find("rates.f_admt_hz") != std::string::npos);
  e = error_of(p, "rates.f_admt_hz=1e999");
  assert_true(e.find("rates.f_admt_hz") != std::string::npos);
  e = error_of(p, "novalue");
  assert_true(e.find("name=value") != std::string::npos);
  // Values are untouched by a failed set.
  assert_true(p.vec6("leader.B")[2] == 100.0);
  bool threw = false;
  try {
    (void)p.num("leader.B");  // a list asked as a number
  } catch (const ConfigError &err) {
    threw = std::string(err.what()).find("leader.B") != std::string::npos;
  }
  assert_true(threw);
}

static void test_malformed_yaml(void **state) {
  (void)state;
  const char *bad[] = {"a: [1, 2", "a: {b: [x, 1]}", "- 1\n- 2", "a.b: 1", "a: ~"};
  for (const char *y : bad) {
    bool threw = false;
    try {
      Params::load_string(y);
    } catch (const ConfigError &) {
      threw = true;
    }
    assert_true(threw);
  }
  bool threw = false;
  try {
    Params::load_file("/nonexistent/params.yaml");
  } catch (const ConfigError &e) {
    threw = std::string(e.what()).find("/nonexistent/params.yaml") != std::string::npos;
  }
  assert_true(threw);
}

static std::string load_error(const std::string &yaml) {
  try {
    Params::load_string(yaml);
  } catch (const ConfigError &e) {
    return e.what();
  }
  return "";
}

// A duplicate key is an error naming it (yaml-cpp would keep one silently);
// anchors that expand a million-fold, and deep nesting, are refused; a
// directory given as the parameter file is an error, not an abort.
static void test_yaml_defects(void **state) {
  (void)state;
  std::string e = load_error("a:\n  b: 1\n  c: 2\n  b: 3\n");
  assert_true(e.find("duplicate key 'a.b'") != std::string::npos);
  assert_true(e.find("line 4") != std::string::npos);
  assert_true(load_error("a: {b: 1}\nc: 2\n").empty());
  // Each level doubles (10 lists of 10 numbers, 2^17 copies: 13 million values).
  std::string bomb = "l0: &a0 [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n";
  for (int i = 1; i <= 17; ++i)
    bomb += "l" + std::to_string(i) + ": &a" + std::to_string(i) + " {x: *a" + std::to_string(i - 1) + ", y: *a" +
            std::to_string(i - 1) + "}\n";
  e = load_error(bomb);
  assert_true(e.find("more than " + std::to_string(Params::kMaxValues) + " values") != std::string::npos);
  std::string deep = "x: 1\n";
  for (int i = 0; i < 20; ++i) deep = "k" + std::to_string(i) + ": {" + deep.substr(0, deep.size() - 1) + "}\n";
  e = load_error(deep);
  assert_true(e.find("nested deeper") != std::string::npos);
  bool threw = false;
  try {
    Params::load_file("/");
  } catch (const ConfigError &err) {
    threw = std::string(err.what()).find("is a directory") != std::string::npos;
  }
  assert_true(threw);
}

// Bounds that keep a run finite, string parameters against their allowed
// values, and the physics rate the world needs: errors name the key.
static void test_run_bounds(void **state) {
  (void)state;
  const Params base = Params::load_file(D6SIM_DEFAULT_PARAMS);
  d6sim::check_bounds(base);
  const char *bad[][2] = {
      {"leader_bode.freqs_hz=[1e-300]", "leader_bode.freqs_hz"},
      {"collision.hold_s=1e30", "collision.hold_s"},
      {"collision.velocity=1e-9", "collision.velocity"},
      {"leader_bode.cycles=-3", "leader_bode.cycles"},
      {"follower_bode.min_measure_s=-1", "follower_bode.min_measure_s"},
      {"bilateral.repeats=2.5", "bilateral.repeats"},
      {"bilateral.repeats=100", "bilateral.repeats"},  // with 1 h phases below
      {"leader.arm.profile=x\"y", "leader.arm.profile"},
      {"rates.f_physics_hz=200", "rates.f_physics_hz"},
      {"rates.f_physics_hz=499", "rates.f_physics_hz"},
  };
  for (const auto &b : bad) {
    Params p = base;
    p.set(b[0]);
    if (std::string(b[0]).rfind("bilateral.repeats=100", 0) == 0) p.set("bilateral.press_s=3600");
    std::string e;
    try {
      d6sim::check_bounds(p);
    } catch (const ConfigError &err) {
      e = err.what();
    }
    if (e.find(b[1]) == std::string::npos) std::printf("%s: '%s'\n", b[0], e.c_str());
    assert_true(e.find(b[1]) != std::string::npos);
  }
  {
    // 80 frequencies of 0.01 Hz: each in range, the sweep over 10 h.
    Params q = base;
    std::string many = "follower_bode.freqs_hz=[0.01";
    for (int i = 1; i < 80; ++i) many += ",0.01";
    q.set(many + "]");
    std::string e;
    try {
      d6sim::check_bounds(q);
    } catch (const ConfigError &err) {
      e = err.what();
    }
    assert_true(e.find("follower_bode.freqs_hz: the sweep would simulate") != std::string::npos);
  }
  Params p = base;
  p.set("rates.f_physics_hz=2000");
  p.set("leader_bode.settle_s=1000");  // long, but finite and bounded
  d6sim::check_bounds(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_yaml_defects),
      cmocka_unit_test(test_run_bounds),
      cmocka_unit_test(test_defaults_are_table_ii),
      cmocka_unit_test(test_validate_names_the_key),
      cmocka_unit_test(test_set_overrides),
      cmocka_unit_test(test_errors_name_the_key),
      cmocka_unit_test(test_malformed_yaml),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
