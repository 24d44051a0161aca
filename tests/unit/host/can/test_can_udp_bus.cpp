// UDP loopback bus: fan-out between three nodes (each receives the others'
// frames, never its own), malformed datagrams dropped and counted, URI
// parsing, filters, close() waking a blocked receive, invalid frames refused,
// a burst longer than one batched read returned whole and in order.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/socket.h>
#include <unistd.h>
#include "cmocka.hpp"

#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "can/port.hpp"
#include "can/udp_bus.hpp"
#include "test_util.hpp"

using d6::can::IoResult;
using d6::can::Port;
using d6::can::TimedFrame;

static d6_can_frame_t frame_of(uint32_t id, uint8_t tag, uint32_t k) {
  d6_can_frame_t f{};
  f.id = id;
  f.len = 8;
  f.data[0] = tag;
  std::memcpy(&f.data[1], &k, sizeof k);
  return f;
}

static void test_fan_out_three_nodes(void **) {
  const std::string uri = d6test::private_bus(0);
  std::vector<std::unique_ptr<Port>> nodes;
  for (int i = 0; i < 3; ++i) nodes.push_back(d6::can::open_port(uri));
  const uint32_t kFrames = 200;
  for (uint32_t k = 0; k < kFrames; ++k) {
    for (int i = 0; i < 3; ++i) {
      assert_int_equal(nodes[i]->send(frame_of(0x100 + i, static_cast<uint8_t>(i), k)),
                       IoResult::Ok);
    }
  }
  // FD frame from node 2 as well.
  d6_can_frame_t fd{};
  fd.id = 0x182;
  fd.len = 32;
  fd.fd = fd.brs = true;
  fd.data[0] = 2;
  fd.data[31] = 0xA5;
  assert_int_equal(nodes[2]->send(fd), IoResult::Ok);
  for (int i = 0; i < 3; ++i) {
    std::map<int, uint32_t> next;  // sender tag → next k expected (in order per sender)
    int fd_frames = 0;
    for (;;) {
      TimedFrame tf;
      const IoResult r = nodes[i]->receive(tf, 100);
      if (r == IoResult::Timeout) break;
      assert_int_equal(r, IoResult::Ok);
      const int tag = tf.frame.data[0];
      assert_int_not_equal(tag, i);  // never our own
      if (tf.frame.fd) {
        assert_int_equal(tf.frame.len, 32);
        assert_true(tf.frame.brs);
        assert_int_equal(tf.frame.data[31], 0xA5);
        ++fd_frames;
        continue;
      }
      uint32_t k;
      std::memcpy(&k, &tf.frame.data[1], sizeof k);
      assert_int_equal(tf.frame.id, 0x100U + static_cast<uint32_t>(tag));
      assert_int_equal(k, next[tag]);
      next[tag] = k + 1;
      assert_true(tf.t_ns > 0);
    }
    assert_int_equal(next.size(), 2);
    for (auto &kv : next) assert_int_equal(kv.second, kFrames);
    assert_int_equal(fd_frames, i == 2 ? 0 : 1);
    const auto st = nodes[i]->stats();
    assert_int_equal(st.rx_frames, 2 * kFrames + (i == 2 ? 0 : 1));
    assert_int_equal(st.rx_own, kFrames + (i == 2 ? 1 : 0));
    assert_int_equal(st.rx_gaps, 0);
    assert_int_equal(st.tx_frames, kFrames + (i == 2 ? 1 : 0));
  }
}

// A burst larger than one batched read (the port takes up to 16 datagrams per
// recvmmsg): every frame once, in order, each with its own arrival stamp.
static void test_burst_in_order(void **) {
  const std::string uri = d6test::private_bus(7);
  auto rx = d6::can::open_port(uri);
  auto tx = d6::can::open_port(uri);
  constexpr uint32_t kN = 50;
  for (uint32_t k = 0; k < kN; ++k) assert_int_equal(tx->send(frame_of(0x100 + (k % 4), 3, k)), IoResult::Ok);
  int64_t last_t = 0;
  for (uint32_t k = 0; k < kN; ++k) {
    TimedFrame tf;
    assert_int_equal(rx->receive(tf, 500), IoResult::Ok);
    uint32_t got = 0;
    std::memcpy(&got, &tf.frame.data[1], sizeof got);
    assert_int_equal(got, k);
    assert_int_equal(tf.frame.id, 0x100 + (k % 4));
    assert_true(tf.t_ns >= last_t);
    last_t = tf.t_ns;
  }
  TimedFrame tf;
  assert_int_equal(rx->receive(tf, 50), IoResult::Timeout);
  assert_int_equal(rx->stats().rx_frames, kN);
  assert_int_equal(rx->stats().rx_malformed, 0);
}

static void test_malformed_datagrams(void **) {
  const std::string uri = d6test::private_bus(1);
  auto rx = d6::can::open_port(uri);
  auto tx = d6::can::open_port(uri);
  const auto addr = d6::can::UdpBusPort::parse_address(uri.substr(4));
  // A plain UDP socket that sends garbage to the bus.
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  assert_true(s >= 0);
  in_addr lo{};
  lo.s_addr = htonl(INADDR_LOOPBACK);
  assert_int_equal(setsockopt(s, IPPROTO_IP, IP_MULTICAST_IF, &lo, sizeof lo), 0);
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_port = htons(addr.port);
  inet_pton(AF_INET, addr.group.c_str(), &dst.sin_addr);
  uint8_t good[84];
  d6_can_frame_t f = frame_of(0x123, 7, 42);
  const size_t n = d6::can::UdpBusPort::encode(f, 0xABCDEF01U, 0, good, sizeof good);
  assert_int_equal(n, 28);
  std::vector<std::vector<uint8_t>> bad;
  bad.push_back({});                                        // empty
  bad.push_back(std::vector<uint8_t>(good, good + 19));     // short header
  bad.push_back(std::vector<uint8_t>(good, good + n - 1));  // truncated data
  auto mutate = [&](size_t i, uint8_t v) {
    std::vector<uint8_t> d(good, good + n);
    d[i] = v;
    bad.push_back(d);
  };
  mutate(0, 'X');    // magic
  mutate(4, 2);      // version
  mutate(5, 0x02);   // BRS without FD
  mutate(5, 0x80);   // unknown flag
  mutate(6, 9);      // classic len 9
  mutate(6, 7);      // len disagrees with size
  mutate(7, 1);      // reserved
  mutate(17, 0x08);  // id 0x823 > 0x7FF
  {
    std::vector<uint8_t> d(good, good + n);
    d.push_back(0);  // one byte too long
    bad.push_back(d);
  }
  {
    std::vector<uint8_t> d(good, good + n);
    d[5] = 0x01;  // FD with len 13 (not an FD length)
    d[6] = 13;
    d.resize(20 + 13);
    bad.push_back(d);
  }
  bad.push_back(std::vector<uint8_t>(300, 0x55));  // oversized
  for (const auto &d : bad) {
    assert_int_equal(
        sendto(s, d.data(), d.size(), 0, reinterpret_cast<sockaddr *>(&dst), sizeof dst),
        static_cast<ssize_t>(d.size()));
  }
  assert_int_equal(sendto(s, good, n, 0, reinterpret_cast<sockaddr *>(&dst), sizeof dst),
                   static_cast<ssize_t>(n));
  close(s);
  TimedFrame tf;
  assert_int_equal(rx->receive(tf, 500), IoResult::Ok);  // garbage skipped, good frame arrives
  assert_int_equal(tf.frame.id, 0x123);
  assert_memory_equal(tf.frame.data, f.data, 8);
  assert_int_equal(rx->receive(tf, 50), IoResult::Timeout);
  assert_int_equal(rx->stats().rx_malformed, bad.size());
  assert_int_equal(rx->stats().rx_frames, 1);
  // The bus still works for ports.
  assert_int_equal(tx->send(frame_of(0x321, 1, 1)), IoResult::Ok);
  assert_int_equal(rx->receive(tf, 500), IoResult::Ok);
  assert_int_equal(tf.frame.id, 0x321);
}

static void test_sender_gaps_filters_invalid(void **) {
  const std::string uri = d6test::private_bus(2);
  auto rx = d6::can::open_port(uri);
  auto tx = d6::can::open_port(uri);
  rx->set_filters({{0x103, 0x00F}});  // node 3 only
  for (uint32_t k = 0; k < 10; ++k) {
    assert_int_equal(tx->send(frame_of(k % 2 ? 0x103 : 0x104, 0, k)), IoResult::Ok);
  }
  int got = 0;
  TimedFrame tf;
  while (rx->receive(tf, 100) == IoResult::Ok) {
    assert_int_equal(tf.frame.id & 0xF, 3);
    ++got;
  }
  assert_int_equal(got, 5);
  assert_int_equal(rx->stats().rx_filtered, 5);
  d6_can_frame_t bad = frame_of(0x800, 0, 0);
  assert_int_equal(tx->send(bad), IoResult::Error);
  bad = frame_of(0x100, 0, 0);
  bad.len = 9;
  assert_int_equal(tx->send(bad), IoResult::Error);
  bad.len = 8;
  bad.brs = true;
  assert_int_equal(tx->send(bad), IoResult::Error);
  assert_int_equal(tx->stats().tx_dropped, 3);
  assert_false(tx->last_error().empty());
}

static void test_close_wakes_receive(void **) {
  auto p = d6::can::open_port(d6test::private_bus(3));
  const int64_t t0 = d6::can::monotonic_ns();
  std::thread closer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    p->close();
  });
  TimedFrame tf;
  assert_int_equal(p->receive(tf, -1), IoResult::Closed);
  closer.join();
  assert_true(d6::can::monotonic_ns() - t0 < 2000000000LL);
  assert_int_equal(p->send(frame_of(0x100, 0, 0)), IoResult::Closed);
  p->close();  // idempotent
  assert_false(p->is_open());
}

static void test_timeout_and_uris(void **) {
  auto p = d6::can::open_port(d6test::private_bus(4));
  TimedFrame tf;
  const int64_t t0 = d6::can::monotonic_ns();
  assert_int_equal(p->receive(tf, 30), IoResult::Timeout);
  const int64_t dt = d6::can::monotonic_ns() - t0;
  assert_true(dt >= 29000000LL && dt < 1000000000LL);
  assert_int_equal(p->receive(tf, 0), IoResult::Timeout);
  auto a = d6::can::UdpBusPort::parse_address("");
  assert_string_equal(a.group.c_str(), "239.255.6.6");
  assert_int_equal(a.port, 7606);
  a = d6::can::UdpBusPort::parse_address("7000");
  assert_int_equal(a.port, 7000);
  a = d6::can::UdpBusPort::parse_address("239.1.2.3");
  assert_string_equal(a.group.c_str(), "239.1.2.3");
  a = d6::can::UdpBusPort::parse_address("239.1.2.3:7001");
  assert_int_equal(a.port, 7001);
  const char *bad[] = {"udp:10.0.0.1:7000",
                       "udp:239.1.2.3:0",
                       "udp:239.1.2.3:70000",
                       "udp:x",
                       "tcp:1",
                       "socketcan:",
                       "socketcan:a/b",
                       "socketcan:an-interface-name-too-long",
                       "socketcan",
                       "udp:239.1.2.3:12x",
                       ""};
  for (const char *u : bad) {
    bool threw = false;
    try {
      d6::can::open_port(u);
    } catch (const d6::can::PortError &e) {
      threw = true;
      assert_true(std::strlen(e.what()) > 0);
      assert_true(e.bad_uri());  // a usage error, not a failed open
    }
    assert_true(threw);
    threw = false;
    try {
      d6::can::check_uri(u);
    } catch (const d6::can::PortError &e) {
      threw = e.bad_uri();
    }
    assert_true(threw);
  }
  d6::can::check_uri("udp:239.1.2.3:7001");
  d6::can::check_uri("socketcan:vcan0");
  assert_string_equal(to_string(IoResult::WouldBlock), "would block");
}

// A reader that does not read: the kernel drops datagrams at the port once
// its receive buffer is full, and the port's stats say how many (SO_RXQ_OVFL).
static void test_rx_overflow_counted(void **) {
  const std::string uri = d6test::private_bus(5);
  auto rx = d6::can::open_port(uri);
  auto tx = d6::can::open_port(uri);
  const d6_can_frame_t f = frame_of(0x101, 8, 1);
  int sent = 0;
  for (int i = 0; i < 40000; ++i) sent += tx->send(f) == IoResult::Ok;
  TimedFrame tf;
  uint64_t got = 0;
  while (rx->receive(tf, 50) == IoResult::Ok) ++got;
  // The kernel tells the count with the next datagram queued after the drops.
  sent += tx->send(f) == IoResult::Ok;
  if (rx->receive(tf, 1000) == IoResult::Ok) ++got;
  const auto st = rx->stats();
  std::printf("sent %d, received %llu, dropped at the port %llu\n", sent,
              static_cast<unsigned long long>(got), static_cast<unsigned long long>(st.rx_overflow));
  assert_true(st.rx_overflow > 0);
  assert_int_equal(got + st.rx_overflow, static_cast<uint64_t>(sent));
}

// Datagrams from ever new sender ids: the port tracks at most kMaxSenders.
static void test_sender_table_bounded(void **) {
  const std::string uri = d6test::private_bus(6);
  auto p = d6::can::open_port(uri);
  auto *rx = dynamic_cast<d6::can::UdpBusPort *>(p.get());
  assert_non_null(rx);
  const auto addr = d6::can::UdpBusPort::parse_address(uri.substr(4));
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  assert_true(s >= 0);
  const unsigned char ttl = 0;
  setsockopt(s, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  in_addr lo{};
  lo.s_addr = htonl(INADDR_LOOPBACK);
  setsockopt(s, IPPROTO_IP, IP_MULTICAST_IF, &lo, sizeof lo);
  sockaddr_in g{};
  g.sin_family = AF_INET;
  g.sin_port = htons(addr.port);
  inet_pton(AF_INET, addr.group.c_str(), &g.sin_addr);
  const d6_can_frame_t f = frame_of(0x102, 2, 3);
  TimedFrame tf;
  for (uint32_t id = 1; id <= 1000; ++id) {
    uint8_t buf[64];
    const size_t n = d6::can::UdpBusPort::encode(f, 0x10000000U + id, 0, buf, sizeof buf);
    assert_true(sendto(s, buf, n, 0, reinterpret_cast<sockaddr *>(&g), sizeof g) ==
                static_cast<ssize_t>(n));
    assert_int_equal(p->receive(tf, 1000), IoResult::Ok);
    assert_int_equal(tf.source, 0x10000000U + id);
    assert_true(rx->tracked_senders() <= d6::can::UdpBusPort::kMaxSenders);
  }
  close(s);
  assert_int_equal(rx->tracked_senders(), d6::can::UdpBusPort::kMaxSenders);
  assert_int_equal(p->stats().rx_gaps, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rx_overflow_counted), cmocka_unit_test(test_sender_table_bounded), cmocka_unit_test(test_burst_in_order),
      cmocka_unit_test(test_fan_out_three_nodes),
      cmocka_unit_test(test_malformed_datagrams),
      cmocka_unit_test(test_sender_gaps_filters_invalid),
      cmocka_unit_test(test_close_wakes_receive),
      cmocka_unit_test(test_timeout_and_uris),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
