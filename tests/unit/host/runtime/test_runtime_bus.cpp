// The LCM bus: a typed subscription hands over only messages that decode as
// its type; garbage, truncated and other-typed messages are dropped and
// counted per channel, and so are messages whose strings are not their
// type's own encoding (decode_exact). Lanes: each high-rate channel on a port
// of its own (only its subscribers hear it; a recorder on that lane's URL
// does), the lane table and lane URLs, and the arrival stamp (when the kernel
// received the datagram, not when the process dispatched it). Runs on
// private multicast ports (skipped, with the reason, when udpm can't start:
// no loopback multicast route).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "cmocka.hpp"
#include "d6lcm/arm_command_t.hpp"
#include "d6lcm/arm_state_t.hpp"
#include "d6lcm/delta6_sample_t.hpp"
#include "runtime/bus.hpp"
#include "runtime/clock.hpp"

// This test's base port; its lanes take the 8 ports above it.
static int port() { return 52000 + static_cast<int>(getpid() % 500) * 20; }
static std::string url() { return "udpm://239.255.76.67:" + std::to_string(port()) + "?ttl=0"; }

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

static void test_lane_table(void **) {
  using d6::rt::lane_of;
  // Each side's high-rate channels on lanes of their own, the rest on 0.
  const char *high[] = {"DELTA6_SAMPLE", "SIM_TRUTH", "ARM_STATE", "ARM_COMMAND"};
  std::vector<int> seen;
  for (const char *pre : {"L.", "F."})
    for (const char *b : high) {
      const int k = lane_of(std::string(pre) + b);
      assert_true(k >= 1 && k < d6::rt::kLanes);
      for (int o : seen) assert_int_not_equal(o, k);
      seen.push_back(k);
    }
  assert_int_equal(lane_of("L.GRIPPER_STATE"), lane_of("L.ARM_STATE"));
  assert_int_equal(lane_of("F.GRIPPER_COMMAND"), lane_of("F.ARM_COMMAND"));
  assert_int_equal(lane_of("DELTA6_SAMPLE"), lane_of("L.DELTA6_SAMPLE"));  // no prefix: a robot PC's own bus
  for (const char *c : {"L.HEALTH", "TELEOP_SETPOINT", "TELEOP_FEEDBACK", "F.SENSOR_REQUEST", "", ".", "X.DELTA6_SAMPLEX",
                        "SERVER_RELAY"})
    assert_int_equal(lane_of(c), 0);
  // Lane URLs: the port + lane, options kept; other providers unchanged.
  assert_string_equal(d6::rt::lane_url("udpm://239.255.76.67:7667?ttl=0", 3).c_str(), "udpm://239.255.76.67:7670?ttl=0");
  assert_string_equal(d6::rt::lane_url("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304", 8).c_str(),
                      "udpm://239.255.76.67:7675?ttl=0&recv_buf_size=4194304");
  assert_string_equal(d6::rt::lane_url("udpm://239.255.76.67:7667", 0).c_str(), "udpm://239.255.76.67:7667");
  assert_string_equal(d6::rt::lane_url("udpm://", 1).c_str(), "udpm://239.255.76.67:7668");
  assert_string_equal(d6::rt::lane_url("memq://", 5).c_str(), "memq://");
  // lanes=off: every channel on the URL's own port (the option is ours, not LCM's).
  assert_false(d6::rt::lanes_enabled("udpm://239.255.76.67:7667?ttl=0&lanes=off"));
  assert_true(d6::rt::lanes_enabled("udpm://239.255.76.67:7667?lanes=on&ttl=0"));
  assert_false(d6::rt::lanes_enabled("memq://"));
  assert_string_equal(d6::rt::lane_url("udpm://239.255.76.67:7667?ttl=0&lanes=off", 3).c_str(),
                      "udpm://239.255.76.67:7667?ttl=0");
  assert_string_equal(d6::rt::lane_url("udpm://239.255.76.67:7667?lanes=off", 3).c_str(), "udpm://239.255.76.67:7667");
  assert_string_equal(d6::rt::lane_url("udpm://239.255.76.67:7667?lanes=on&ttl=0", 1).c_str(),
                      "udpm://239.255.76.67:7668?ttl=0");
  for (const char *bad : {"udpm://239.255.76.67:65530?ttl=0", "udpm://239.255.76.67:x", "udpm://239.255.76.67:",
                          "udpm://239.255.76.67:0", "udpm://239.255.76.67:99999", "udpm://239.255.76.67:7667?lanes=2"}) {
    bool threw = false;
    try {
      d6::rt::Bus b(bad);
    } catch (const d6::rt::BusError &e) {
      threw = true;
      assert_true(std::strstr(e.what(), "port") != nullptr || std::strstr(e.what(), "lanes=") != nullptr);
    }
    assert_true(threw);
  }
}

// A high-rate channel travels on its own lane: its subscriber gets it, a
// process on the base port (lane 0) never hears it, a recorder on the lane's
// URL (d6-launch lanes:) does.
static void test_lanes_isolate(void **state) {
  auto *bus = static_cast<d6::rt::Bus *>(*state);
  const std::string ch = "T.DELTA6_SAMPLE";
  const int lane = d6::rt::lane_of(ch);
  assert_int_not_equal(lane, 0);
  int got = 0, on_base = 0, on_lane = 0;
  bus->subscribe<d6lcm::delta6_sample_t>(ch, [&](const d6lcm::delta6_sample_t &, const d6::rt::RxMeta &) { ++got; });
  lcm::LCM base(url()), rec(d6::rt::lane_url(url(), lane));
  assert_true(base.good() && rec.good());
  auto count = [](const lcm_recv_buf_t *, const char *, void *u) { ++*static_cast<int *>(u); };
  lcm_subscribe(base.getUnderlyingLCM(), ".*", count, &on_base);
  lcm_subscribe(rec.getUnderlyingLCM(), ".*", count, &on_lane);
  d6::rt::Bus sender(url());
  d6lcm::delta6_sample_t m{};
  for (int i = 0; i < 5; ++i) {
    m.sensor_seq = i;
    assert_int_equal(sender.publish(ch, m), 0);
  }
  const int64_t end = d6::rt::now_ns() + 300000000LL;
  while (d6::rt::now_ns() < end) {
    bus->handle(2);
    base.handleTimeout(1);
    rec.handleTimeout(1);
  }
  assert_int_equal(got, 5);
  assert_int_equal(on_lane, 5);
  assert_int_equal(on_base, 0);
}

// lanes=off: a high-rate channel on the base port, as on plain LCM.
static void test_lanes_off(void **) {
  const std::string off = url() + "&lanes=off";
  d6::rt::Bus bus(off);
  int got = 0, on_base = 0;
  bus.subscribe<d6lcm::delta6_sample_t>("T.DELTA6_SAMPLE", [&](const d6lcm::delta6_sample_t &, const d6::rt::RxMeta &) { ++got; });
  lcm::LCM base(url());
  assert_true(base.good());
  lcm_subscribe(base.getUnderlyingLCM(), "T.DELTA6_SAMPLE", [](const lcm_recv_buf_t *, const char *, void *u) { ++*static_cast<int *>(u); }, &on_base);
  d6lcm::delta6_sample_t m{};
  for (int i = 0; i < 3; ++i) assert_int_equal(bus.publish("T.DELTA6_SAMPLE", m), 0);
  const int64_t end = d6::rt::now_ns() + 300000000LL;
  while (d6::rt::now_ns() < end) {
    bus.handle(2);
    base.handleTimeout(1);
  }
  assert_int_equal(got, 3);
  assert_int_equal(on_base, 3);
}

// The arrival stamp is when the datagram came, also when the process drains
// its bus later (as the nodes do, once per loop period).
static void test_arrival_stamp(void **state) {
  auto *bus = static_cast<d6::rt::Bus *>(*state);
  int64_t arrival = 0;
  bus->subscribe<d6lcm::arm_command_t>("T2.ARM_COMMAND", [&](const d6lcm::arm_command_t &, const d6::rt::RxMeta &meta) {
    arrival = meta.arrival_ns;
  });
  d6lcm::arm_command_t c{};
  const int64_t t_pub = d6::rt::now_ns();
  assert_int_equal(bus->publish("T2.ARM_COMMAND", c), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const int64_t t_drain = d6::rt::now_ns();
  pump(*bus, 100);
  assert_true(arrival > 0);
  printf("arrival %.3f ms after publish, drained %.3f ms after it\n", 1e-6 * static_cast<double>(arrival - t_pub),
         1e-6 * static_cast<double>(t_drain - t_pub));
  // Stamped by the kernel's receive, well before the drain 50 ms later (the
  // microsecond stamp may read up to 1 µs before the publish).
  assert_true(arrival >= t_pub - 2000);
  assert_true(arrival < t_drain - 20000000LL);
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
                                     cmocka_unit_test(test_bad_strings_dropped), cmocka_unit_test(test_lane_table),
                                     cmocka_unit_test(test_lanes_isolate), cmocka_unit_test(test_lanes_off),
                                     cmocka_unit_test(test_arrival_stamp)};
  return cmocka_run_group_tests(tests, setup, teardown);
}
