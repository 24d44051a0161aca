// d6-launch's launch file (host/tools/d6-launch/launch.hpp): parsing and
// ${var} substitution. Round trip: random argument strings with random
// variable references (fixed seed) expand to the same text built directly;
// malformed files and references are errors naming the entry and key.
#include <cstring>
#include <map>
#include <string>

#include "d6_splitmix.h"
#include "launch.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using namespace d6::launch;

static void test_parse(void **) {
  const LaunchFile f = parse_launch(R"(
vars: {a: "1"}
processes:
  - {name: rec, role: recorder, argv: [lcm-logger, "${out}/x"]}
  - name: w
    after: rec
    delay_s: 0.25
    rt_priority: 40
    env: {K: "${a}"}
    argv: ["${bin}/d6sim", world]
pre:
  - {name: pk, argv: [echo, "${out}"]}
post:
  - {name: m, argv: [echo, done]}
)");
  assert_int_equal(f.pre.size(), 1);
  assert_int_equal(f.processes.size(), 2);
  assert_true(f.processes[0].recorder);
  assert_false(f.processes[1].recorder);
  assert_string_equal(f.processes[1].after.c_str(), "rec");
  assert_true(f.processes[1].delay_s == 0.25);
  assert_int_equal(f.processes[1].rt_priority, 40);
  assert_int_equal(f.processes[0].rt_priority, 0);
  assert_int_equal(f.post.size(), 1);
  const LaunchFile g = expand(f, {{"out", "/o"}, {"bin", "/b"}, {"a", "1"}});
  assert_string_equal(g.processes[0].argv[1].c_str(), "/o/x");
  assert_string_equal(g.processes[1].argv[0].c_str(), "/b/d6sim");
  assert_string_equal(g.processes[1].env.at("K").c_str(), "1");
  assert_string_equal(g.pre[0].argv[1].c_str(), "/o");
}

static void expect_error(const std::string &yaml, const std::string &needle) {
  try {
    parse_launch(yaml);
  } catch (const LaunchError &e) {
    if (std::string(e.what()).find(needle) == std::string::npos) {
      print_error("error '%s' lacks '%s'\n", e.what(), needle.c_str());
      fail();
    }
    return;
  }
  print_error("no error for: %s\n", yaml.c_str());
  fail();
}

static void test_errors(void **) {
  expect_error("", "expected a map");
  expect_error("processes: []", "processes: missing or empty");
  expect_error("processes: [{argv: [x]}]", "processes[0].name");
  expect_error("processes: [{name: 'a b', argv: [x]}]", "processes[0].name");
  expect_error("processes: [{name: a}]", "processes[0].argv: missing");
  expect_error("processes: [{name: a, argv: []}]", "processes[0].argv: expected a non-empty list");
  expect_error("processes: [{name: a, argv: [[1]]}]", "processes[0].argv[0]");
  expect_error("processes: [{name: a, argv: [x], after: a}]", "processes[0].after");
  expect_error("processes: [{name: a, argv: [x], delay_s: x}]", "processes[0].delay_s");
  expect_error("processes: [{name: a, argv: [x], env: [1]}]", "processes[0].env");
  expect_error("processes: [{name: a, argv: [x], rt_priority: 0}]", "processes[0].rt_priority");
  expect_error("processes: [{name: a, argv: [x], rt_priority: 100}]", "processes[0].rt_priority");
  expect_error("processes: [{name: a, argv: [x], rt_priority: high}]", "processes[0].rt_priority");
  expect_error("processes: [{name: a, argv: [x]}]\npost: [{name: p, argv: [y], rt_priority: 5}]", "post[0].rt_priority: unknown key");
  expect_error("processes: [{name: a, argv: [x]}]\npost: [{name: a, argv: [y]}]", "used twice");
  expect_error("processes: [{name: a, argv: [x]}]\npost: [{name: p, argv: [y], after: a}]", "post[0].after: unknown key");
  expect_error("processes: [{name: a, argv: [x]}]\nextra: 1", "extra: unknown key");
  expect_error("pre: [{name: a, argv: [y]}]\nprocesses: [{name: a, argv: [x]}]", "used twice");
  expect_error("pre: [{name: p, argv: [y], delay_s: 1}]\nprocesses: [{name: a, argv: [x]}]", "pre[0].delay_s: unknown key");
  expect_error("processes: [{name: a, argv: [x]\n", "YAML");
  assert_string_equal(substitute("$$HOME ${x}$", {{"x", "1"}}).c_str(), "$HOME 1$");
  try {
    substitute("${x", {{"x", "1"}});
    fail();
  } catch (const LaunchError &e) {
    assert_non_null(std::strstr(e.what(), "unclosed"));
  }
  try {
    expand(parse_launch("processes: [{name: a, argv: [\"${nope}\"]}]"), {});
    fail();
  } catch (const LaunchError &e) {
    assert_non_null(std::strstr(e.what(), "a: unknown variable ${nope}"));
  }
}

// `arms:` (d6-launch --arms): a name twice only for two modes; select_arms
// keeps the unmarked entries and the mode's, in file order.
static void test_arms(void **) {
  const LaunchFile f = parse_launch(R"(
processes:
  - {name: w, argv: [world]}
  - {name: emu, arms: emulated, after: w, argv: [lite6-emu]}
  - {name: armd, arms: sim, after: w, argv: [armd, sim]}
  - {name: armd, arms: emulated, after: emu, argv: [armd, lite6]}
  - {name: node, after: w, argv: [node]}
)");
  const LaunchFile s = select_arms(f, "sim"), e = select_arms(f, "emulated");
  assert_int_equal(s.processes.size(), 3);
  assert_string_equal(s.processes[1].argv[1].c_str(), "sim");
  assert_int_equal(e.processes.size(), 4);
  assert_string_equal(e.processes[1].name.c_str(), "emu");
  assert_string_equal(e.processes[2].argv[1].c_str(), "lite6");
  expect_error("processes: [{name: a, arms: real, argv: [x]}]", "processes[0].arms: expected sim or emulated");
  expect_error("processes: [{name: a, argv: [x]}, {name: a, arms: sim, argv: [y]}]", "used twice");
  expect_error("processes: [{name: a, arms: sim, argv: [x]}, {name: a, arms: sim, argv: [y]}]", "used twice");
  const LaunchFile g = parse_launch(
      "processes: [{name: e, arms: emulated, argv: [x]}, {name: b, after: e, argv: [y]}]");
  bool threw = false;
  try {
    select_arms(g, "sim");
  } catch (const LaunchError &err) {
    threw = std::strstr(err.what(), "b.after: 'e' is not a process of --arms sim") != nullptr;
  }
  assert_true(threw);
}

static void test_substitute_round_trip(void **) {
  uint64_t s = 2026;
  const char *names[] = {"out", "net", "bin", "lcm_url", "x_1"};
  std::map<std::string, std::string> vars;
  for (const char *n : names) vars[n] = "<" + std::string(n) + ":" + std::to_string(d6_splitmix64(&s) % 1000) + ">";
  for (int k = 0; k < 500; ++k) {
    std::string in, want;
    const int parts = static_cast<int>(d6_splitmix64(&s) % 8);
    for (int i = 0; i < parts; ++i) {
      switch (d6_splitmix64(&s) % 4) {
        case 0: {
          const char *n = names[d6_splitmix64(&s) % 5];
          in += "${" + std::string(n) + "}";
          want += vars[n];
          break;
        }
        case 1:
          in += "$$";
          want += "$";
          break;
        default: {
          const char alphabet[] = "abc/:.-_ {}=";
          const char c = alphabet[d6_splitmix64(&s) % (sizeof alphabet - 1)];
          in += c;
          want += c;
        }
      }
    }
    assert_string_equal(substitute(in, vars).c_str(), want.c_str());
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_parse),
      cmocka_unit_test(test_errors),
      cmocka_unit_test(test_substitute_round_trip),
      cmocka_unit_test(test_arms),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
