// delta6d end to end, on a private udp: CAN bus and a private LCM URL:
// delta6-virtual (the firmware loop, counts on stdin, 1 kHz real time) ->
// CAN frames -> delta6d -> DELTA6_SAMPLE. The samples match what a sensor
// client of the test decodes from the same frames, one per sensor sample, the
// seq unbroken; requests (tare, clear tare, set stream, query, bad ones) are
// answered; garbage requests are counted; invalid samples are flagged; kill -9
// and restart of delta6-virtual: delta6d reports the heartbeat loss and picks
// the sensor up again without counting the outage as loss; SIGTERM: exit 0.
// Exit 77 when the loopback multicast route is missing (scripts/setup adds it).
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <array>
#include <filesystem>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>

#include "can/port.hpp"
#include "can/sensor_client.hpp"
#include "d6lcm/delta6_sample_t.hpp"
#include "d6lcm/node_health_t.hpp"
#include "d6lcm/sensor_reply_t.hpp"
#include "d6lcm/sensor_request_t.hpp"
#include "daemon_test_util.hpp"
#include "cmocka.hpp"

namespace {

struct Env {
  std::string dir, can, url, prefix = "T.";
  std::unique_ptr<d6::rt::Bus> bus;
  std::unique_ptr<d6::can::Port> port;
  std::unique_ptr<d6::can::SensorClient> client;
  std::unique_ptr<dt::Child> daemon, sensor;
  std::deque<d6lcm::delta6_sample_t> samples;
  std::deque<d6::can::Sample> direct;
  std::optional<d6lcm::sensor_reply_t> reply;
  std::optional<d6lcm::node_health_t> health;
  int sensor_runs = 0;

  void start_sensor() {
    sensor = std::make_unique<dt::Child>(
        std::vector<std::string>{dt::bin("delta6-virtual"), "--can", can, "--flash", dir + "/flash.bin", "--quiet"},
        dir + "/virtual" + std::to_string(++sensor_runs) + ".log", true);
    sensor->line("0 0 0 0 0 0");
  }
  /// Both sides for a while (frames to the test's client, LCM to the test).
  void pump(int ms) {
    const int64_t end = d6::rt::now_ns() + ms * 1000000LL;
    while (d6::rt::now_ns() < end) {
      client->poll(1);
      bus->handle(0);
    }
  }
  bool pump_until(int ms, const std::function<bool()> &pred) {
    const int64_t end = d6::rt::now_ns() + ms * 1000000LL;
    while (d6::rt::now_ns() < end) {
      if (pred()) return true;
      client->poll(1);
      bus->handle(0);
    }
    return pred();
  }
  d6lcm::sensor_reply_t request(int8_t op, int64_t id, int32_t rate = 0, int32_t content = 0, int32_t layout = 0) {
    d6lcm::sensor_request_t r{};
    r.t_ns = d6::rt::now_ns();
    r.request_id = id;
    r.op = op;
    r.rate_hz = rate;
    r.content = content;
    r.layout = layout;
    reply.reset();
    bus->publish(prefix + "DELTA6_REQUEST", r);
    pump_until(2000, [&] { return reply && reply->request_id == id; });
    if (!reply || reply->request_id != id) {
      d6lcm::sensor_reply_t none{};
      none.request_id = -1;
      return none;
    }
    return *reply;
  }
};

Env *g_env = nullptr;

int setup(void **state) {
  auto *e = new Env;
  e->dir = dt::tmpdir();
  e->can = dt::can_bus(1);
  e->url = dt::lcm_url(1);
  try {
    e->port = d6::can::open_port(e->can);
    e->bus = std::make_unique<d6::rt::Bus>(e->url);
  } catch (const std::exception &ex) {
    std::printf("SKIP: %s\n", ex.what());
    delete e;
    std::exit(77);
  }
  e->client = std::make_unique<d6::can::SensorClient>(*e->port, 0);
  e->client->on_sample([e](const d6::can::Sample &s) { e->direct.push_back(s); });
  e->bus->subscribe<d6lcm::delta6_sample_t>(e->prefix + "DELTA6_SAMPLE",
                                            [e](const d6lcm::delta6_sample_t &m, const d6::rt::RxMeta &) {
                                              e->samples.push_back(m);
                                            });
  e->bus->subscribe<d6lcm::sensor_reply_t>(e->prefix + "DELTA6_REPLY",
                                           [e](const d6lcm::sensor_reply_t &m, const d6::rt::RxMeta &) { e->reply = m; });
  e->bus->subscribe<d6lcm::node_health_t>(e->prefix + "HEALTH",
                                          [e](const d6lcm::node_health_t &m, const d6::rt::RxMeta &) {
                                            if (m.node == "delta6d") e->health = m;
                                          });
  e->daemon = std::make_unique<dt::Child>(
      std::vector<std::string>{dt::bin("delta6d"), "--can", e->can, "--lcm-url", e->url, "--set", "lcm.prefix=T.",
                               "--no-realtime", "--log-level", "debug"},
      e->dir + "/delta6d.log");
  e->start_sensor();
  g_env = e;
  *state = e;
  return 0;
}

int teardown(void **state) {
  auto *e = static_cast<Env *>(*state);
  const std::string dir = e->dir;
  delete e;  // stops the children first
  std::filesystem::remove_all(dir);
  return 0;
}

bool same(const d6lcm::delta6_sample_t &m, const d6::can::Sample &s) {
  for (size_t i = 0; i < 6; ++i)
    if (m.wrench_tcp_n_nm[i] != s.wrench[i] || m.pose_tcp_m_rad[i] != s.pose[i]) return false;
  return m.status == s.status && m.valid == (s.valid && s.complete);
}

}  // namespace

/// Every sample arrives, unbroken, equal to the test client's decode of the same frames.
static void samples_arrive_and_match(void **state) {
  auto *e = static_cast<Env *>(*state);
  const bool up = e->pump_until(5000, [&] { return e->samples.size() >= 50; });
  if (!up) dt::dump_log(e->dir + "/delta6d.log");
  assert_true(up);
  // A new pose: 50 counts on encoder 1, 16333 (= -50) on encoder 2.
  e->sensor->line("50 16333 20 0 0 0");
  assert_true(e->pump_until(2000, [&] {
    return !e->samples.empty() && std::fabs(e->samples.back().pose_tcp_m_rad[0]) > 1e-4;
  }));
  e->samples.clear();
  e->direct.clear();
  e->pump(500);
  assert_true(e->samples.size() >= 200);  // ~500 at 1 kHz
  for (size_t i = 1; i < e->samples.size(); ++i) {
    assert_int_equal(e->samples[i].sensor_seq, e->samples[i - 1].sensor_seq + 1);
    assert_true(e->samples[i].t_ns >= e->samples[i].sensor_t_ns);
  }
  // The same samples as the test's client: each LCM sample equals a direct one.
  size_t matched = 0;
  for (const auto &m : e->samples) {
    assert_true(m.valid);
    assert_int_equal(m.node, 0);
    for (const auto &s : e->direct)
      if (same(m, s)) {
        ++matched;
        break;
      }
  }
  assert_int_equal(matched, e->samples.size());
  // Within a sample count or two of what the client saw over the same window.
  assert_true(std::labs(static_cast<long>(e->samples.size()) - static_cast<long>(e->direct.size())) < 50);
}

/// Tare, clear tare, set stream, query; bad ones refused with a reason.
static void requests_answered(void **state) {
  auto *e = static_cast<Env *>(*state);
  d6lcm::sensor_reply_t r = e->request(d6lcm::sensor_request_t::OP_TARE, 101);
  assert_int_equal(r.request_id, 101);
  assert_true(r.ok);
  e->samples.clear();
  assert_true(e->pump_until(1000, [&] { return e->samples.size() > 20; }));
  const auto &t = e->samples.back();
  assert_true(t.status & D6_CAN_ST_TARED);
  for (int i = 0; i < 6; ++i) assert_true(std::fabs(t.wrench_tcp_n_nm[i]) < 0.01);
  r = e->request(d6lcm::sensor_request_t::OP_CLEAR_TARE, 102);
  assert_true(r.ok);
  r = e->request(d6lcm::sensor_request_t::OP_QUERY, 103);
  assert_true(r.ok);
  r = e->request(d6lcm::sensor_request_t::OP_SET_STREAM, 104, 500, D6_CAN_CONTENT_DEFAULT, 0);
  assert_true(r.ok);
  assert_int_equal(r.detail, 500);
  r = e->request(d6lcm::sensor_request_t::OP_SET_STREAM, 105, 500, 0, 0);
  assert_false(r.ok);
  assert_true(r.error_code < 0);
  assert_false(r.message.empty());
  r = e->request(99, 106);
  assert_false(r.ok);
  assert_non_null(strstr(r.message.c_str(), "unknown op"));
  r = e->request(d6lcm::sensor_request_t::OP_SET_STREAM, 107, 1000, D6_CAN_CONTENT_DEFAULT, 0);
  assert_true(r.ok);
  assert_int_equal(r.detail, 1000);
  // Garbage and a wrong type on the request channel: no reply, counted invalid.
  const uint8_t junk[] = {0xde, 0xad, 0xbe, 0xef, 1, 2, 3};
  e->bus->publish_raw(e->prefix + "DELTA6_REQUEST", junk, sizeof junk);
  d6lcm::sensor_reply_t wrong{};
  e->bus->publish(e->prefix + "DELTA6_REQUEST", wrong);
  e->health.reset();
  assert_true(e->pump_until(3000, [&] { return e->health && e->health->invalid >= 4; }));
  assert_int_equal(e->health->state, d6lcm::node_health_t::STATE_OK);
}

/// A faulted encoder: the sample is published flagged invalid and counted.
static void invalid_samples_flagged(void **state) {
  auto *e = static_cast<Env *>(*state);
  e->sensor->line("0 M 0 0 0 0");
  e->samples.clear();
  assert_true(e->pump_until(1000, [&] { return e->samples.size() > 20; }));
  const auto &s = e->samples.back();
  assert_false(s.valid);
  assert_true(s.status & D6_CAN_ST_ENC_FAULT);
  const int64_t invalid_before = e->health ? e->health->invalid : 0;
  e->health.reset();
  assert_true(e->pump_until(3000, [&] { return e->health && e->health->invalid > invalid_before + 20; }));
  e->sensor->line("0 0 0 0 0 0");
  e->samples.clear();
  assert_true(e->pump_until(1000, [&] { return e->samples.size() > 5 && e->samples.back().valid; }));
}

/// kill -9 the sensor: heartbeat loss reported; restart: samples resume, the
/// seq keeps increasing, the outage is not counted as loss.
static void sensor_restart_recovered(void **state) {
  auto *e = static_cast<Env *>(*state);
  assert_true(e->pump_until(2000, [&] { return !e->samples.empty(); }));
  const int64_t last_seq = e->samples.back().sensor_seq;
  assert_int_equal(e->sensor->stop(SIGKILL), 128 + SIGKILL);
  e->health.reset();
  assert_true(e->pump_until(4000, [&] {
    return e->health && e->health->state == d6lcm::node_health_t::STATE_FAULT &&
           strstr(e->health->detail.c_str(), "hb_losses=1") != nullptr;
  }));
  assert_non_null(strstr(e->health->detail.c_str(), "no heartbeat"));
  e->samples.clear();
  e->start_sensor();
  assert_true(e->pump_until(4000, [&] { return e->samples.size() > 100; }));
  assert_true(e->samples.front().sensor_seq > last_seq);
  for (size_t i = 1; i < e->samples.size(); ++i)
    assert_int_equal(e->samples[i].sensor_seq, e->samples[i - 1].sensor_seq + 1);
  e->health.reset();
  assert_true(e->pump_until(4000, [&] { return e->health && e->health->state == d6lcm::node_health_t::STATE_OK; }));
  assert_int_equal(e->health->lost, 0);
  assert_true(e->health->received > 1000);
}

/// SIGTERM: a STOPPING health message, exit 0.
static void clean_stop(void **state) {
  auto *e = static_cast<Env *>(*state);
  assert_int_equal(e->daemon->stop(SIGTERM, 3000), 0);
  e->health.reset();
  e->pump(200);
  assert_true(e->health.has_value());
  assert_int_equal(e->health->state, d6lcm::node_health_t::STATE_STOPPING);
  e->sensor->stop(SIGTERM);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(samples_arrive_and_match), cmocka_unit_test(requests_answered),
      cmocka_unit_test(invalid_samples_flagged),  cmocka_unit_test(sensor_restart_recovered),
      cmocka_unit_test(clean_stop),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
