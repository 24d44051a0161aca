// Sensor client against a protocol peer (responder.hpp) on a private udp
// bus: decoded values, saturation flags, loss counting with wrap-around,
// incomplete samples, commands with ACK / NACK / timeout, two sensors on one
// bus, heartbeat tracking.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include "cmocka.hpp"

#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>
#include <memory>
#include <vector>

#include "can/d6_can_phys.h"
#include "can/sensor_client.hpp"
#include "can/udp_bus.hpp"
#include "responder.hpp"
#include "test_util.hpp"

using d6::can::CommandError;
using d6::can::Sample;
using d6::can::SensorClient;

namespace {

int16_t clip(int32_t v) {
  return d6_can_sat16(v, nullptr);
}

// Checks a sample against the responder's formula for counter value `seq`.
bool matches(const Sample &s, uint32_t seq, bool raw_expected) {
  const d6_can_sample_t e = d6test::expected_sample(seq);
  if (s.parts & D6_CAN_CONTENT_WRENCH) {
    for (int i = 0; i < 3; ++i) {
      if (s.wrench[i] != d6_can_force_n(clip(e.force[i]))) return false;
      if (s.wrench[3 + i] != d6_can_moment_nm(clip(e.moment[i]))) return false;
    }
    const bool sat = e.force[0] != clip(e.force[0]);
    if (sat != ((s.sat_mask & 1U) != 0) || sat != ((s.status & D6_CAN_ST_SATURATED) != 0))
      return false;
  }
  if (s.parts & D6_CAN_CONTENT_POSE) {
    for (int i = 0; i < 3; ++i) {
      if (s.pose[i] != d6_can_position_m(i, clip(e.position[i]))) return false;
      if (s.pose[3 + i] != d6_can_orientation_rad(clip(e.orientation[i]))) return false;
    }
  }
  if (raw_expected) {
    for (int i = 0; i < 6; ++i) {
      if (s.raw[i] != e.raw[i]) return false;
    }
    if (s.raw_err != e.raw_err) return false;
  }
  return true;
}

struct Rig {
  std::unique_ptr<d6::can::Port> port;
  std::unique_ptr<SensorClient> client;
  std::unique_ptr<d6test::Responder> responder;
  std::vector<Sample> samples;
  Rig(int bus, d6test::ResponderConfig cfg, uint8_t client_node = 0xFF) {
    const std::string uri = d6test::private_bus(bus);
    port = d6::can::open_port(uri);  // before the responder: no frame is missed
    client = std::make_unique<SensorClient>(*port, client_node == 0xFF ? cfg.node : client_node);
    client->on_sample([this](const Sample &s) { samples.push_back(s); });
    responder = std::make_unique<d6test::Responder>(d6::can::open_port(uri), std::move(cfg));
  }
  void run_ms(int ms) { client->poll(ms); }
};

}  // namespace

static void test_stream_values_classic(void **) {
  d6test::ResponderConfig cfg;
  cfg.node = 1;
  Rig rig(0, cfg);
  rig.run_ms(350);
  const auto &st = rig.client->stats();
  assert_true(rig.samples.size() > 150);
  assert_int_equal(st.lost_samples, 0);
  assert_int_equal(st.incomplete_samples, 0);
  assert_int_equal(st.malformed, 0);
  assert_true(st.heartbeats >= 2);
  assert_true(rig.client->heartbeat_age_ns(d6::can::monotonic_ns()) < 300000000LL);
  assert_int_equal(rig.client->heartbeat().info.config_crc, 0xC0FFEE11U);
  // The 8-bit wire counter: find the responder counter of the first sample.
  const Sample &first = rig.samples.front();
  bool found = false;
  uint32_t base = 0;
  for (uint32_t b = first.wire_seq; b <= rig.responder->samples_made(); b += 256) {
    if (matches(first, b, false)) {
      base = b;
      found = true;
      break;
    }
  }
  assert_true(found);
  int saturated = 0;
  for (size_t k = 0; k < rig.samples.size(); ++k) {
    const Sample &s = rig.samples[k];
    assert_true(s.complete);
    assert_int_equal(s.parts, D6_CAN_CONTENT_WRENCH | D6_CAN_CONTENT_POSE);
    assert_int_equal(s.seq - first.seq, k);  // consecutive, unwrapped across 255 → 0
    assert_true(matches(s, base + static_cast<uint32_t>(k), false));
    if (k > 0) assert_true(s.t_ns >= rig.samples[k - 1].t_ns);
    saturated += (s.sat_mask & 1U) != 0;
  }
  assert_true(saturated >= 1);  // every 97th sample clips Fx at INT16_MAX (wire, +65.534 N)
}

static void test_loss_counting_wraparound(void **) {
  d6test::ResponderConfig cfg;
  cfg.node = 2;
  // 20 + 1 + 300 lost samples (the last gap is longer than the 8-bit counter),
  // and one frame (MOMENT) of sample 800 lost.
  cfg.drop_sample = [](uint32_t s) {
    return (s >= 500 && s < 520) || s == 600 || (s >= 700 && s < 1000);
  };
  cfg.drop_frame = [](uint32_t s, size_t k) { return s == 1100 && k == 1; };
  Rig rig(1, cfg);
  while (rig.responder->samples_made() < 1250) rig.run_ms(20);
  rig.run_ms(20);
  rig.responder->stop();
  rig.run_ms(20);
  rig.client->flush();
  const auto &st = rig.client->stats();
  assert_int_equal(rig.port->stats().rx_gaps, 0);  // the udp bus itself lost nothing
  assert_int_equal(st.lost_samples, 321);
  assert_int_equal(st.incomplete_samples, 1);
  assert_int_equal(st.lost_frames, 321 * 4 + 1);
  assert_int_equal(st.seq_restarts, 0);
  // Unwrapped counter: last − first + 1 = delivered + lost.
  const uint64_t span = rig.samples.back().seq - rig.samples.front().seq + 1;
  assert_int_equal(span, rig.samples.size() + st.lost_samples);
  int incomplete = 0;
  for (const Sample &s : rig.samples) {
    if (!s.complete) {
      ++incomplete;
      assert_int_equal(s.parts, D6_CAN_CONTENT_POSE);  // wrench half-missing
    }
  }
  assert_int_equal(incomplete, 1);
}

static void test_commands_ack_nack(void **) {
  d6test::ResponderConfig cfg;
  cfg.node = 3;
  cfg.mute_opcodes_mask = 1U << D6_CAN_OP_REBOOT;
  Rig rig(2, cfg);
  SensorClient &c = *rig.client;
  rig.run_ms(50);

  auto r = c.tare();
  assert_true(r.ok());
  assert_true(r.latency_ns > 0 && r.latency_ns < 200000000LL);
  rig.samples.clear();
  rig.run_ms(50);
  assert_false(rig.samples.empty());
  assert_true(rig.samples.back().status & D6_CAN_ST_TARED);
  assert_true(c.clear_tare().ok());
  assert_true(c.zero().ok());

  // Raw counts at 1500 Hz.
  r = c.set_stream(1500, D6_CAN_CONTENT_RAW, D6_CAN_LAYOUT_CLASSIC);
  assert_true(r.ok());
  assert_int_equal(r.detail, 1500);
  rig.run_ms(30);
  rig.samples.clear();
  rig.run_ms(100);
  assert_true(rig.samples.size() > 50);
  for (const Sample &s : rig.samples) assert_int_equal(s.parts, D6_CAN_CONTENT_RAW);

  // 4 kHz wrench+pose does not fit classic CAN (max 1846 Hz), fits CAN FD.
  r = c.set_stream(4000, D6_CAN_CONTENT_DEFAULT, D6_CAN_LAYOUT_CLASSIC);
  assert_int_equal(r.error, CommandError::Nack);
  assert_int_equal(r.nack, D6_CAN_NACK_RATE);
  r = c.set_stream(4000, D6_CAN_CONTENT_ALL, D6_CAN_LAYOUT_FD);
  assert_true(r.ok());
  rig.run_ms(30);
  rig.samples.clear();
  rig.run_ms(150);
  assert_true(rig.samples.size() > 200);
  for (const Sample &s : rig.samples) {
    assert_int_equal(s.layout, D6_CAN_LAYOUT_FD);
    assert_int_equal(s.parts, D6_CAN_CONTENT_ALL);
    assert_true(s.complete);
    assert_true(matches(s, s.wire_seq, true));  // 32-bit counter: exact
  }

  // Stop, then nothing streams; start again.
  assert_true(c.stop().ok());
  rig.run_ms(30);
  rig.samples.clear();
  rig.run_ms(100);
  assert_true(rig.samples.empty());
  assert_true(c.start().ok());
  rig.run_ms(50);
  assert_false(rig.samples.empty());

  // Query: ACK, then a fresh STATUS.
  r = c.query();
  assert_true(r.ok());
  assert_int_equal(r.detail, 0xC0FFEE11U);
  assert_int_equal(c.heartbeat().status.rate_hz, 4000);
  assert_int_equal(c.heartbeat().status.layout, D6_CAN_LAYOUT_FD);
  assert_true(c.heartbeat().status.streaming);

  // Typed NACKs for malformed commands, decided by the peer with the codec.
  d6_can_frame_t f{};
  f.id = d6_can_id(D6_CAN_MSG_COMMAND, 3);
  f.len = 5;
  f.data[0] = D6_CAN_OP_TARE;
  f.data[1] = 0x77;
  r = c.send_and_wait_ack(f, D6_CAN_OP_TARE, 0x77, 200);
  assert_int_equal(r.error, CommandError::Nack);
  assert_int_equal(r.nack, D6_CAN_NACK_LENGTH);
  f.len = 0;
  r = c.send_and_wait_ack(f, 0, 0, 200);
  assert_int_equal(r.nack, D6_CAN_NACK_LENGTH);
  f.len = 8;
  f.data[0] = 0x42;
  r = c.send_and_wait_ack(f, 0x42, 0x77, 200);
  assert_int_equal(r.nack, D6_CAN_NACK_OPCODE);
  f.data[0] = D6_CAN_OP_START;
  f.data[6] = 1;  // reserved byte
  r = c.send_and_wait_ack(f, D6_CAN_OP_START, 0x77, 200);
  assert_int_equal(r.nack, D6_CAN_NACK_ARGUMENT);
  f.data[6] = 0;
  f.data[0] = D6_CAN_OP_SET_STREAM;  // rate 0
  r = c.send_and_wait_ack(f, D6_CAN_OP_SET_STREAM, 0x77, 200);
  assert_int_equal(r.nack, D6_CAN_NACK_ARGUMENT);
  assert_string_equal(r.message().c_str(), "nack 3: argument out of range");
  r = c.set_node_id(5);
  assert_int_equal(r.nack, D6_CAN_NACK_STORAGE);

  // Timeout: the peer does not answer REBOOT.
  const int64_t t0 = d6::can::monotonic_ns();
  r = c.reboot(80);
  const int64_t dt = d6::can::monotonic_ns() - t0;
  assert_int_equal(r.error, CommandError::Timeout);
  assert_true(dt >= 80000000LL && dt < 1000000000LL);
  // The client refuses what the codec refuses, without sending.
  r = c.set_stream(0, D6_CAN_CONTENT_WRENCH, D6_CAN_LAYOUT_CLASSIC);
  assert_int_equal(r.error, CommandError::BadArgument);
  assert_int_equal(c.stats().malformed, 0);
}

static void test_timeout_no_sensor(void **) {
  auto port = d6::can::open_port(d6test::private_bus(3));
  SensorClient c(*port, 9);
  const int64_t t0 = d6::can::monotonic_ns();
  const auto r = c.tare(60);
  const int64_t dt = d6::can::monotonic_ns() - t0;
  assert_int_equal(r.error, CommandError::Timeout);
  assert_true(dt >= 60000000LL && dt < 1000000000LL);
  assert_string_equal(r.message().c_str(), "timeout");
  assert_true(c.heartbeat_age_ns(d6::can::monotonic_ns()) < 0);
  port->close();
  assert_int_equal(c.tare(60).error, CommandError::Closed);
  assert_int_equal(c.poll(10), -1);
}

static void test_two_sensors_one_bus(void **) {
  const std::string uri = d6test::private_bus(4);
  auto p1 = d6::can::open_port(uri);
  auto p2 = d6::can::open_port(uri);
  SensorClient leader(*p1, 1), follower(*p2, 2);
  // Kernel-side filters see only their node; feed the leader's client the
  // follower's frames by hand too, to check it ignores them.
  std::vector<Sample> s1, s2;
  leader.on_sample([&](const Sample &s) { s1.push_back(s); });
  follower.on_sample([&](const Sample &s) { s2.push_back(s); });
  d6test::ResponderConfig a, b;
  a.node = 1;
  a.layout = b.layout = D6_CAN_LAYOUT_FD;
  b.node = 2;
  b.rate_hz = 500;
  d6test::Responder r1(d6::can::open_port(uri), a), r2(d6::can::open_port(uri), b);
  for (int i = 0; i < 15; ++i) {
    leader.poll(10);
    follower.poll(10);
  }
  assert_true(s1.size() > 80);
  assert_true(s2.size() > 40);
  for (const Sample &s : s1) assert_int_equal(s.node, 1);
  for (const Sample &s : s2) assert_int_equal(s.node, 2);
  assert_int_equal(leader.heartbeat().status.rate_hz, 1000);
  assert_int_equal(follower.heartbeat().status.rate_hz, 500);
  d6::can::TimedFrame tf;
  d6_can_status_t st{};
  assert_int_equal(d6_can_pack_status(2, &st, &tf.frame), D6_CAN_OK);
  const uint64_t before = leader.stats().other_nodes;
  leader.handle(tf);
  assert_int_equal(leader.stats().other_nodes, before + 1);
  tf.frame.id = 0x7F3;  // not a Delta6 id
  leader.handle(tf);
  assert_int_equal(leader.stats().not_delta6, 1);
  tf.frame.id = d6_can_id(D6_CAN_MSG_STATUS, 1);
  tf.frame.len = 7;  // malformed
  leader.handle(tf);
  assert_int_equal(leader.stats().malformed, 1);
}

// Deterministic assembly and loss counting, frames fed by hand with chosen
// receive times: gaps of 1, 127, 200, 255, 256 and 300 samples on the 8-bit
// counter, a reboot, and random garbage (never crashes, always counted).
namespace {
struct Feeder {
  d6::can::UdpBusPort::Address unused;
  std::unique_ptr<d6::can::Port> port;
  std::unique_ptr<SensorClient> c;
  std::vector<Sample> got;
  int64_t t = 1000000000LL;
  explicit Feeder(int bus) {
    port = d6::can::open_port(d6test::private_bus(bus));
    c = std::make_unique<SensorClient>(*port, 6);
    c->on_sample([this](const Sample &s) { got.push_back(s); });
  }
  void feed(const d6_can_frame_t &f) {
    d6::can::TimedFrame tf;
    tf.frame = f;
    tf.t_ns = t;
    c->handle(tf);
  }
  void info(uint8_t protocol) {
    const d6_can_info_t in{0, 1, 0, protocol, 0x12345678U};
    d6_can_frame_t f;
    assert_int_equal(d6_can_pack_info(6, &in, &f), D6_CAN_OK);
    feed(f);
  }
  void status(uint32_t uptime_s) {
    d6_can_status_t st{};
    st.streaming = true;
    st.content = D6_CAN_CONTENT_WRENCH;
    st.rate_hz = 1000;
    st.uptime_s = uptime_s;
    d6_can_frame_t f;
    assert_int_equal(d6_can_pack_status(6, &st, &f), D6_CAN_OK);
    feed(f);
  }
  // Sample `seq` (full counter) at 1 kHz time.
  void sample(uint32_t seq, bool send_moment = true, uint8_t status = 0) {
    t = 1000000000LL + static_cast<int64_t>(seq) * 1000000LL;
    d6_can_sample_t s = d6test::expected_sample(seq);
    s.status = static_cast<uint8_t>(s.status | status);
    d6_can_frame_t fr[6];
    assert_int_equal(d6_can_pack_sample(6, &s, D6_CAN_CONTENT_WRENCH, D6_CAN_LAYOUT_CLASSIC, fr, 6),
                     2);
    feed(fr[0]);
    if (send_moment) feed(fr[1]);
  }
  // Sample `seq`'s frames at time t_ns (only the first when !whole).
  void sample_at(uint32_t seq, int64_t t_ns, bool whole = true) {
    t = t_ns;
    d6_can_sample_t s = d6test::expected_sample(seq);
    d6_can_frame_t fr[6];
    assert_int_equal(
        d6_can_pack_sample(6, &s, D6_CAN_CONTENT_WRENCH, D6_CAN_LAYOUT_CLASSIC, fr, 6), 2);
    feed(fr[0]);
    if (whole) feed(fr[1]);
  }
};
}  // namespace

static void test_assembly_by_hand(void **) {
  Feeder f(5);
  f.status(10);
  uint32_t seq = 0;
  uint64_t want_lost = 0;
  f.sample(seq);
  const uint32_t gaps[] = {1, 2, 128, 201, 256, 257, 301, 1, 1000};
  for (uint32_t g : gaps) {
    seq += g;
    want_lost += g - 1;
    f.sample(seq);
    f.status(10);  // keep the rate known
  }
  const auto &st = f.c->stats();
  assert_int_equal(st.lost_samples, want_lost);
  assert_int_equal(st.lost_frames, 2 * want_lost);
  assert_int_equal(st.seq_restarts, 0);
  assert_int_equal(f.got.size(), 1 + sizeof gaps / sizeof gaps[0]);
  assert_int_equal(f.got.back().seq - f.got.front().seq, seq);
  for (const Sample &s : f.got) assert_true(s.complete);
  // A frame of an already delivered sample is late, not a new sample.
  d6_can_sample_t s = d6test::expected_sample(seq);
  d6_can_frame_t fr[6];
  d6_can_pack_sample(6, &s, D6_CAN_CONTENT_WRENCH, D6_CAN_LAYOUT_CLASSIC, fr, 6);
  f.feed(fr[1]);
  assert_int_equal(st.late_frames, 1);
  // A missing MOMENT: delivered incomplete when the next sample starts.
  f.sample(++seq, false);
  f.sample(++seq);
  assert_int_equal(st.incomplete_samples, 1);
  assert_int_equal(st.lost_frames, 2 * want_lost + 1);
  assert_false(f.got[f.got.size() - 2].complete);
  assert_int_equal(f.got[f.got.size() - 2].parts, 0);
  // Reboot: uptime goes back, the counter restarts without counting a loss.
  f.status(2);
  assert_int_equal(st.reboots, 1);
  f.sample(0);
  f.sample(1);
  assert_int_equal(st.lost_samples, want_lost);
  assert_int_equal(f.c->heartbeat().status.uptime_s, 2);

  // Garbage: frames of node 6 with random ids/lengths/bytes.
  uint64_t x = 0x5eed;
  auto rnd = [&x]() {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return static_cast<uint32_t>(x);
  };
  const uint64_t before = st.frames + st.malformed + st.not_delta6 + st.other_nodes;
  for (int i = 0; i < 50000; ++i) {
    d6_can_frame_t g{};
    g.id = (rnd() % 0x80U) << 4 | (rnd() % 3U == 0 ? rnd() % 16U : 6U);
    g.fd = (rnd() & 1U) != 0;
    g.brs = g.fd && (rnd() & 1U);
    g.len = static_cast<uint8_t>(
        rnd() % 3U == 0 ? rnd() % 65U : d6_can_msg_len(static_cast<d6_can_msg_type_t>(g.id >> 4)));
    for (int k = 0; k < 64; ++k) g.data[k] = (rnd() % 4U == 0) ? static_cast<uint8_t>(rnd()) : 0;
    f.t += 1000;
    f.feed(g);
  }
  assert_int_equal(st.frames + st.malformed + st.not_delta6 + st.other_nodes, before + 50000);
  assert_true(st.malformed > 0 && st.not_delta6 > 0 && st.other_nodes > 0);
}

// A sensor whose INFO names another protocol version (e.g. v1, other wire
// scales): the client flags it and withholds its samples until an INFO with
// our version arrives; before any INFO samples are delivered.
static void test_protocol_version_mismatch(void **) {
  Feeder f(7);
  f.status(10);
  f.sample(0);
  f.sample(1);
  assert_int_equal(f.got.size(), 2);
  assert_false(f.c->protocol_mismatch());
  assert_true(f.c->protocol_error().empty());
  f.info(D6_CAN_PROTOCOL_VERSION);
  f.sample(2);
  assert_int_equal(f.got.size(), 3);
  assert_false(f.c->protocol_mismatch());

  f.info(static_cast<uint8_t>(D6_CAN_PROTOCOL_VERSION - 1U));
  assert_true(f.c->protocol_mismatch());
  const std::string why = f.c->protocol_error();
  assert_non_null(std::strstr(why.c_str(), "protocol version 1"));
  for (uint32_t k = 3; k < 10; ++k) f.sample(k);
  assert_int_equal(f.got.size(), 3);  // none delivered
  assert_int_equal(f.c->stats().protocol_mismatch_samples, 7);
  assert_true(f.c->latest().has_value());
  assert_int_equal(f.c->latest()->seq, 2);  // latest() is not updated either
  assert_int_equal(f.c->stats().lost_samples, 0);  // still tracked by sequence

  f.info(D6_CAN_PROTOCOL_VERSION + 1U);
  assert_true(f.c->protocol_mismatch());
  f.info(D6_CAN_PROTOCOL_VERSION);
  assert_false(f.c->protocol_mismatch());
  f.sample(10);
  assert_int_equal(f.got.size(), 4);
  assert_int_equal(f.got.back().seq, 10);
}

// Frames flagged ENC_FAULT / KIN_FAULT: the sample is delivered (sequence,
// raw counts, status) but marked invalid: no wrench or pose of its own.
static void test_invalid_samples_flagged(void **) {
  Feeder f(9);
  f.status(10);
  f.sample(0);
  f.sample(1, true, D6_CAN_ST_ENC_FAULT);
  f.sample(2, true, D6_CAN_ST_KIN_FAULT | D6_CAN_ST_TARED);
  f.sample(3, true, D6_CAN_ST_TARED | D6_CAN_ST_NOT_ZEROED);
  assert_int_equal(f.got.size(), 4);
  const bool want[4] = {true, false, false, true};
  for (int k = 0; k < 4; ++k) {
    assert_int_equal(f.got[k].seq, k);
    assert_true(f.got[k].complete);
    assert_int_equal(f.got[k].valid, want[k]);
  }
  assert_int_equal(f.c->stats().lost_samples, 0);
}

// A reader that stops reading for ~300 sample periods (a full stdout pipe, a
// stopped process) loses nothing: the frames wait in the socket, and their
// arrival times are the kernel's, so the 8-bit counter's wraps are not
// inferred from the time the reader took them (that gave 256 false losses).
static void test_reader_pause_no_false_loss(void **) {
  d6test::ResponderConfig cfg;
  cfg.node = 3;
  Rig rig(8, cfg);
  rig.run_ms(150);
  const size_t before = rig.samples.size();
  assert_true(before > 50);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  rig.run_ms(150);
  rig.responder->stop();
  rig.run_ms(20);
  rig.client->flush();
  const auto &st = rig.client->stats();
  assert_int_equal(rig.port->stats().rx_overflow, 0);
  assert_int_equal(rig.port->stats().rx_gaps, 0);
  assert_true(rig.samples.size() > before + 300);
  assert_int_equal(st.lost_samples, 0);
  assert_int_equal(st.seq_restarts, 0);
  const uint64_t span = rig.samples.back().seq - rig.samples.front().seq + 1;
  assert_int_equal(span, rig.samples.size());
  for (size_t k = 1; k < rig.samples.size(); ++k) {
    assert_int_equal(rig.samples[k].seq, rig.samples[k - 1].seq + 1);
    // Kernel stamps (CLOCK_REALTIME mapped onto the monotonic clock) may step
    // back by a little between datagrams; never by a sample period.
    assert_true(rig.samples[k].t_ns >= rig.samples[k - 1].t_ns - 1000000);
  }
}

// Duplicated, reordered and replayed frames are counted as such and never
// delivered; the sequence never jumps; loss never exceeds what the elapsed
// time at the stream rate allows; a run of earlier-looking consecutive samples
// is a restarted counter.
static void test_late_duplicate_reordered_frames(void **) {
  Feeder f(9);
  f.status(10);  // rate 1000 Hz, wrench
  auto frames = [](uint32_t seq, d6_can_frame_t fr[6]) {
    d6_can_sample_t s = d6test::expected_sample(seq);
    assert_int_equal(
        d6_can_pack_sample(6, &s, D6_CAN_CONTENT_WRENCH, D6_CAN_LAYOUT_CLASSIC, fr, 6), 2);
  };
  d6_can_frame_t fr[6];
  for (uint32_t k = 0; k < 10; ++k) f.sample(k);
  assert_int_equal(f.got.size(), 10);
  const auto &st = f.c->stats();
  // Replayed: sample 5's frames again, 1 ms after sample 9.
  frames(5, fr);
  f.t += 1000000;
  f.feed(fr[0]);
  f.feed(fr[1]);
  assert_int_equal(f.got.size(), 10);
  assert_int_equal(st.late_frames, 2);
  // A part twice while assembling: the first copy counts, the second is a duplicate.
  frames(10, fr);
  f.t += 1000000;
  f.feed(fr[0]);
  f.feed(fr[0]);
  f.feed(fr[1]);
  assert_int_equal(st.duplicate_frames, 1);
  assert_int_equal(f.got.size(), 11);
  assert_int_equal(f.got.back().seq, 10);
  // Reordered: 12 before 11. 11 arrives late: counted, not delivered, no jump.
  d6_can_frame_t f11[6], f12[6];
  frames(11, f11);
  frames(12, f12);
  f.t += 2000000;
  f.feed(f12[0]);
  f.feed(f12[1]);
  f.feed(f11[0]);
  f.feed(f11[1]);
  assert_int_equal(f.got.size(), 12);
  assert_int_equal(f.got.back().seq, 12);
  assert_int_equal(st.late_frames, 4);
  assert_int_equal(st.lost_samples, 1);  // 11 was not delivered
  f.sample(13);
  assert_int_equal(f.got.back().seq, 13);
  assert_int_equal(st.seq_restarts, 0);
  // A counter 100 ahead only 1 ms later is more than 1000 Hz can send: late.
  frames(113, fr);
  f.t += 1000000;
  f.feed(fr[0]);
  assert_int_equal(st.late_frames, 5);
  assert_int_equal(st.lost_samples, 1);
  // The same 100 ahead 100 ms later is 99 lost samples.
  f.t += 100000000;
  f.feed(fr[0]);
  f.feed(fr[1]);
  assert_int_equal(f.got.back().seq, 113);
  assert_int_equal(st.lost_samples, 100);
  // Random frames and times: loss never exceeds (elapsed + jitter) × rate × 1.1 + 2 per step.
  uint64_t x = 0x1234;
  uint32_t wire = 114;
  int64_t t_ref = f.t;  // arrival of the newest sample's latest accepted frame
  for (int i = 0; i < 20000; ++i) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    const uint32_t r = static_cast<uint32_t>(x >> 33);
    const uint64_t lost0 = st.lost_samples, late0 = st.late_frames, dup0 = st.duplicate_frames;
    const size_t got0 = f.got.size();
    const int64_t dt = static_cast<int64_t>(r % 5000000U);
    f.t += dt;
    wire += (r >> 23) % 8U == 0 ? (r >> 8) % 300U : 1U;
    frames(wire, fr);
    f.feed(fr[(r >> 20) & 1U]);
    const double bound =
        (static_cast<double>(f.t - t_ref) * 1e-9 + 0.02) * 1000.0 * 1.1 + 2.0;
    assert_true(static_cast<double>(st.lost_samples - lost0) <= bound);
    if (st.late_frames == late0 && st.duplicate_frames == dup0) t_ref = f.t;
    if (f.got.size() > got0 && got0 > 0) assert_true(f.got.back().seq > f.got[got0 - 1].seq);
  }
  // A restarted counter (no reboot seen): after kRestartRun samples it is followed.
  const size_t before = f.got.size();
  const uint64_t restarts = st.seq_restarts;
  const uint32_t base = wire - 50;
  for (uint32_t k = 0; k < 20; ++k) {
    frames(base + k, fr);
    f.t += 1000000;
    f.feed(fr[0]);
    f.feed(fr[1]);
  }
  assert_int_equal(st.seq_restarts, restarts + 1);
  assert_true(f.got.size() >= before + 20 - SensorClient::kRestartRun);
  for (size_t k = before + 1; k < f.got.size(); ++k) assert_true(f.got[k].seq > f.got[k - 1].seq);
}

// SocketCAN names no sender (TimedFrame::source 0, as the Feeder's frames): a
// sensor that restarts soon after its old stream, well within
// kQuietRestartNs, is known by the heartbeat the firmware sends at boot
// (STATUS with uptime 0, then INFO) before its counter's 0, and followed at
// once: its first sample delivered, no late frames, no loss, the delivered
// counter going on by one. A counter at 0 anywhere else in a live stream is an
// earlier sample's frame.
static void test_fast_restart_without_sender_ids(void **) {
  Feeder f(10);
  f.status(0);  // a sensor that booted less than a second ago, 1000 Hz
  for (uint32_t k = 0; k < 100; ++k) f.sample(k);
  const auto &st = f.c->stats();
  assert_int_equal(f.got.size(), 100);
  // Its process restarts: 3 ms later the boot heartbeat, then the counter from 0.
  int64_t t = f.t + 3000000;
  f.t = t;
  f.status(0);
  f.info(D6_CAN_PROTOCOL_VERSION);
  for (uint32_t k = 0; k < 5; ++k) f.sample_at(k, t + (k + 1) * 1000000LL);
  assert_int_equal(f.got.size(), 105);
  assert_int_equal(f.got[100].wire_seq, 0);
  assert_int_equal(st.seq_restarts, 1);
  assert_int_equal(st.late_frames, 0);
  assert_int_equal(st.lost_samples, 0);
  assert_int_equal(st.reboots, 0);  // uptime 0 → 0: the STATUS alone cannot tell
  for (size_t k = 1; k < f.got.size(); ++k) assert_int_equal(f.got[k].seq, f.got[k - 1].seq + 1);
  assert_true(matches(f.got[100], 0, false));
  // Counter 0 replayed into the live stream (no boot heartbeat before it): late.
  f.sample_at(0, f.t + 1000000, false);
  assert_int_equal(st.late_frames, 1);
  assert_int_equal(f.got.size(), 105);
  // The live stream's own heartbeat (uptime still 0), then its next sample: no restart.
  f.status(0);
  f.sample_at(5, f.t + 1000000);
  assert_int_equal(f.got.size(), 106);
  assert_int_equal(f.got.back().seq, f.got[104].seq + 1);
  // A heartbeat, then an earlier counter that is not 0: late, no restart.
  f.status(0);
  f.sample_at(2, f.t + 1000000, false);
  assert_int_equal(st.late_frames, 2);
  assert_int_equal(st.seq_restarts, 1);
  assert_int_equal(st.lost_samples, 0);
  for (uint32_t k = 6; k <= 100; ++k) f.sample_at(k, f.t + 1000000);
  assert_int_equal(f.got.size(), 201);
  // Without the boot heartbeat, a restart this soon is not recognised before
  // kRestartRun samples (the first ones count as late) ...
  const size_t before = f.got.size();
  t = f.t + 3000000;
  for (uint32_t k = 0; k < SensorClient::kRestartRun; ++k) f.sample_at(k, t + k * 1000000LL);
  assert_int_equal(st.seq_restarts, 2);
  assert_int_equal(f.got.size(), before + 1);
  // ... and after a quiet bus (kQuietRestartNs) a counter at 0 is one at once.
  f.sample_at(0, f.t + SensorClient::kQuietRestartNs + 1000000);
  assert_int_equal(st.seq_restarts, 3);
  assert_int_equal(f.got.size(), before + 2);
  assert_int_equal(f.got.back().seq, f.got[before].seq + 1);
  assert_int_equal(st.lost_samples, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reader_pause_no_false_loss),
      cmocka_unit_test(test_late_duplicate_reordered_frames),
      cmocka_unit_test(test_stream_values_classic), cmocka_unit_test(test_loss_counting_wraparound),
      cmocka_unit_test(test_commands_ack_nack),     cmocka_unit_test(test_timeout_no_sensor),
      cmocka_unit_test(test_two_sensors_one_bus),   cmocka_unit_test(test_assembly_by_hand),
      cmocka_unit_test(test_protocol_version_mismatch),
      cmocka_unit_test(test_invalid_samples_flagged),
      cmocka_unit_test(test_fast_restart_without_sender_ids),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
