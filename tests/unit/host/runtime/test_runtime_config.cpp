// Config: defaults, file and --set overlays; every error names the dotted key.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "cmocka.hpp"
#include "runtime/config.hpp"

using d6::rt::Config;
using d6::rt::ConfigError;

static const char *kDefaults =
    "loop:\n"
    "  rate_hz: 150\n"
    "  name: leader\n"
    "  realtime: true\n"
    "gains:\n"
    "  kp: [0.1, 0.1, 0.25, 20, 20, 40]\n";

static std::string error_of(void (*f)(Config &), Config &c) {
  try {
    f(c);
  } catch (const ConfigError &e) {
    return e.what();
  }
  return "";
}

static void test_defaults(void **) {
  Config c(kDefaults);
  assert_true(c.num("loop.rate_hz") == 150.0);
  assert_string_equal(c.str("loop.name").c_str(), "leader");
  assert_true(c.flag("loop.realtime"));
  assert_true(c.vec6("gains.kp")[5] == 40.0);
  assert_true(c.has("loop.rate_hz"));
  assert_false(c.has("loop.nope"));
}

static void test_set_overlay_and_errors(void **) {
  Config c(kDefaults);
  c.set("loop.rate_hz=200");
  assert_true(c.num("loop.rate_hz") == 200.0);
  c.set("gains.kp=[1,2,3,4,5,6]");
  assert_true(c.vec6("gains.kp")[0] == 1.0);
  const std::string unknown = error_of([](Config &x) { x.set("loop.rte_hz=1"); }, c);
  assert_non_null(strstr(unknown.c_str(), "loop.rte_hz"));
  assert_non_null(strstr(unknown.c_str(), "unknown"));
  const std::string not_kv = error_of([](Config &x) { x.set("loop.rate_hz"); }, c);
  assert_non_null(strstr(not_kv.c_str(), "key=value"));
  c.set("loop.rate_hz=fast");
  const std::string type = error_of([](Config &x) { (void)x.num("loop.rate_hz"); }, c);
  assert_non_null(strstr(type.c_str(), "loop.rate_hz"));
  c.set("loop.rate_hz=5000");
  const std::string range = error_of([](Config &x) { (void)x.num_in("loop.rate_hz", 1, 1000); }, c);
  assert_non_null(strstr(range.c_str(), "loop.rate_hz"));
  assert_non_null(strstr(range.c_str(), "out of range"));
  c.set("loop.rate_hz=.nan");
  const std::string nan = error_of([](Config &x) { (void)x.num("loop.rate_hz"); }, c);
  assert_non_null(strstr(nan.c_str(), "finite"));
  c.set("gains.kp=[1,2,3]");
  const std::string len = error_of([](Config &x) { (void)x.vec6("gains.kp"); }, c);
  assert_non_null(strstr(len.c_str(), "gains.kp"));
  c.set("loop.name=follower");
  const std::string ch = error_of([](Config &x) { (void)x.choice("loop.name", {"leader"}); }, c);
  assert_non_null(strstr(ch.c_str(), "loop.name"));
  // A value where a mapping is expected.
  const std::string map = error_of([](Config &x) { x.set("loop=3"); }, c);
  assert_non_null(strstr(map.c_str(), "loop"));
}

static void test_file(void **) {
  char path[] = "/tmp/d6cfgXXXXXX";
  const int fd = mkstemp(path);
  assert_true(fd >= 0);
  close(fd);
  {
    std::ofstream f(path);
    f << "loop:\n  rate_hz: 100\n";
  }
  Config c(kDefaults);
  c.load_file(path);
  assert_true(c.num("loop.rate_hz") == 100.0);
  {
    std::ofstream f(path);
    f << "loop:\n  rate: 100\n";
  }
  try {
    c.load_file(path);
    fail_msg("unknown key accepted");
  } catch (const ConfigError &e) {
    assert_non_null(strstr(e.what(), "loop.rate"));
  }
  {
    std::ofstream f(path);
    f << "loop: [unclosed\n";
  }
  try {
    c.load_file(path);
    fail_msg("bad YAML accepted");
  } catch (const ConfigError &e) {
    assert_non_null(strstr(e.what(), path));
  }
  unlink(path);
  try {
    c.load_file("/tmp");
    fail_msg("a directory accepted");
  } catch (const ConfigError &e) {
    assert_non_null(strstr(e.what(), "not a regular file"));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defaults),
      cmocka_unit_test(test_set_overlay_and_errors),
      cmocka_unit_test(test_file),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
