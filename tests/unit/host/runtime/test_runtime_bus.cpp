// The LCM bus: a typed subscription hands over only messages that decode as
// its type; garbage, truncated and other-typed messages are dropped and
// counted per channel, and so are messages whose strings are not their
// type's own encoding (decode_exact). Runs on a private multicast port (skipped, with the
// reason, when udpm can't start: no loopback multicast route).
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "cmocka.hpp"
#include "d6lcm/arm_command_t.hpp"
#include "d6lcm/arm_state_t.hpp"
#include "runtime/bus.hpp"
#include "runtime/clock.hpp"

static std::string url() { return "udpm://239.255.76.67:" + std::to_string(7700 + getpid() % 200) + "?ttl=0"; }

static void pump(d6::rt::Bus &b, int ms) {
  const int64_t end = d6::rt::now_ns() + ms * 1000000LL;
  while (d6::rt::now_ns() < end) b.handle(5);
}

static void test_typed_and_counted(void **state) {
  auto *bus = static_cast<d6::rt::Bus *>(*state);
  std::vector<int64_t> got;
  bus->subscribe<d6lcm::arm_command_t>("T.ARM_COMMAND", [&](const d6lcm::arm_command_t &m, const d6::rt::RxMeta &meta) {
    assert_true(meta.arrival_ns > 0);
    got.push_back(m.seq);
  });
  d6lcm::arm_command_t c{};
  c.seq = 7;
  c.flange_pose_target_m_rad[2] = 0.3;
  bus->publish("T.ARM_COMMAND", c);
  // Another type on the same channel (its fingerprint differs).
  d6lcm::arm_state_t s{};
  s.seq = 8;
  bus->publish("T.ARM_COMMAND", s);
  // Garbage and a truncated encoding.
  const char junk[] = "not an lcm message at all";
  bus->publish_raw("T.ARM_COMMAND", junk, sizeof junk);
  std::vector<uint8_t> buf(static_cast<size_t>(c.getEncodedSize()));
  assert_int_equal(c.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  bus->publish_raw("T.ARM_COMMAND", buf.data(), static_cast<unsigned>(buf.size() - 5));
  bus->publish_raw("T.ARM_COMMAND", buf.data(), 0);
  // Trailing bytes after a valid message are not a valid message either.
  buf.push_back(0);
  bus->publish_raw("T.ARM_COMMAND", buf.data(), static_cast<unsigned>(buf.size()));
  c.seq = 9;
  bus->publish("T.ARM_COMMAND", c);
  pump(*bus, 300);
  assert_int_equal(got.size(), 2);
  assert_int_equal(got[0], 7);
  assert_int_equal(got[1], 9);
  assert_int_equal(bus->stats("T.ARM_COMMAND").received, 2);
  assert_int_equal(bus->stats("T.ARM_COMMAND").malformed, 5);
  assert_int_equal(bus->malformed_total(), 5);
}

// A string field whose bytes are not what its type's encoder writes: a
// length of 0 or less (lcm-gen's decoder throws std::length_error on it, which
// ended the process), a NUL inside, no NUL at the end. Each is dropped and
// counted; the canonical message around them is delivered.
static void test_bad_strings_dropped(void **state) {
  auto *bus = static_cast<d6::rt::Bus *>(*state);
  std::vector<std::string> got;
  bus->subscribe<d6lcm::arm_state_t>("T.ARM_STATE", [&](const d6lcm::arm_state_t &m, const d6::rt::RxMeta &) {
    got.push_back(m.fault_text);
  });
  d6lcm::arm_state_t s{};
  s.fault_code = 3;
  s.fault_text = "abcd";
  std::vector<uint8_t> good(static_cast<size_t>(s.getEncodedSize()));
  assert_int_equal(s.encode(good.data(), 0, static_cast<int>(good.size())), static_cast<int>(good.size()));
  // fault_text is the last field: int32 length (5, big-endian) then "abcd\0".
  const size_t len_at = good.size() - 4 - 5;
  assert_int_equal(good[len_at + 3], 5);
  for (int32_t bad_len : {0, -1, -2147483647 - 1}) {
    std::vector<uint8_t> b(good.begin(), good.begin() + static_cast<long>(len_at));
    for (int k = 3; k >= 0; --k) b.push_back(static_cast<uint8_t>(static_cast<uint32_t>(bad_len) >> (8 * k)));
    bus->publish_raw("T.ARM_STATE", b.data(), static_cast<unsigned>(b.size()));
  }
  std::vector<uint8_t> nul = good;
  nul[len_at + 4 + 1] = 0;  // "a\0cd\0"
  bus->publish_raw("T.ARM_STATE", nul.data(), static_cast<unsigned>(nul.size()));
  std::vector<uint8_t> unterminated = good;
  unterminated.back() = 'e';  // "abcde" without its NUL
  bus->publish_raw("T.ARM_STATE", unterminated.data(), static_cast<unsigned>(unterminated.size()));
  bus->publish("T.ARM_STATE", s);
  pump(*bus, 300);
  assert_int_equal(got.size(), 1);
  assert_string_equal(got[0].c_str(), "abcd");
  assert_int_equal(bus->stats("T.ARM_STATE").received, 1);
  assert_int_equal(bus->stats("T.ARM_STATE").malformed, 5);
}

static int setup(void **state) {
  try {
    *state = new d6::rt::Bus(url());
  } catch (const d6::rt::BusError &e) {
    printf("skipped: %s\n", e.what());
    exit(77);
  }
  return 0;
}
static int teardown(void **state) {
  delete static_cast<d6::rt::Bus *>(*state);
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_typed_and_counted),
                                     cmocka_unit_test(test_bad_strings_dropped)};
  return cmocka_run_group_tests(tests, setup, teardown);
}
