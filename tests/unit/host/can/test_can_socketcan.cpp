// SocketCAN backend on a virtual CAN interface (vcan0, or $D6_SOCKETCAN_IF).
// In `make test` it runs inside Debian's kernel under QEMU (tests/kernel),
// once on an FD interface (MTU 72) and once on a classic-only one (MTU 16):
//  - classic frames fan out to the other sockets, never back to the sender,
//    with the kernel's receive time stamp (not the time of the read);
//  - the kernel acceptance filter;
//  - frames the backend must refuse (id > 0x7FF, bad lengths, BRS without FD);
//  - FD half: FD frames with BRS, every FD length (skipped on a classic
//    interface, reported by cmocka as SKIPPED);
//  - classic half: FD frames refused cleanly on a classic interface (skipped
//    on an FD one);
//  - the interface going down and up again: send and receive report it and
//    the same port works again (needs CAP_NET_ADMIN: root in the guest).
// Run directly it is skipped (exit 77, reason printed) where the kernel has
// no AF_CAN or the interface does not exist.
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>
#include "cmocka.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "can/port.hpp"
#include "can/sensor_client.hpp"

using d6::can::IoResult;
using d6::can::TimedFrame;

namespace {

std::string ifname() {
  const char *e = std::getenv("D6_SOCKETCAN_IF");
  return e != nullptr && *e != '\0' ? e : "vcan0";
}

std::unique_ptr<d6::can::Port> open_if() {
  return d6::can::open_port("socketcan:" + ifname());
}

uint64_t rng = 0x5EED0C4Eu;
uint32_t rnd() {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return static_cast<uint32_t>(rng >> 11);
}

/// Sets the interface up or down (SIOCSIFFLAGS); false without CAP_NET_ADMIN.
bool set_link(bool up) {
  const int s = socket(AF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) return false;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname().c_str(), IFNAMSIZ - 1);
  bool ok = ioctl(s, SIOCGIFFLAGS, &ifr) == 0;
  if (ok) {
    if (up)
      ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP);
    else
      ifr.ifr_flags = static_cast<short>(ifr.ifr_flags & ~IFF_UP);
    ok = ioctl(s, SIOCSIFFLAGS, &ifr) == 0;
  }
  close(s);
  return ok;
}

void test_fan_out_and_timestamps(void **) {
  auto a = open_if();
  auto b = open_if();
  auto c = open_if();
  d6_can_status_t st{};
  st.rate_hz = 1000;
  d6_can_frame_t f;
  assert_int_equal(d6_can_pack_status(4, &st, &f), D6_CAN_OK);
  // Random classic frames of every length reach both other sockets intact.
  for (int k = 0; k < 200; ++k) {
    d6_can_frame_t r{};
    r.id = rnd() & 0x7FF;
    r.len = static_cast<uint8_t>(rnd() % 9);
    for (unsigned i = 0; i < r.len; ++i) r.data[i] = static_cast<uint8_t>(rnd());
    assert_int_equal(a->send(r), IoResult::Ok);
    for (auto *p : {b.get(), c.get()}) {
      TimedFrame tf;
      assert_int_equal(p->receive(tf, 500), IoResult::Ok);
      assert_int_equal(tf.frame.id, r.id);
      assert_int_equal(tf.frame.len, r.len);
      assert_false(tf.frame.fd);
      assert_false(tf.frame.brs);
      if (r.len != 0) assert_memory_equal(tf.frame.data, r.data, r.len);
    }
  }
  TimedFrame tf;
  assert_int_equal(a->receive(tf, 50), IoResult::Timeout);  // not our own frames
  // The receive time is the kernel's arrival stamp: a frame read 150 ms after
  // it was sent is stamped about 150 ms in the past, not at the read.
  const int64_t t_send = d6::can::monotonic_ns();
  assert_int_equal(a->send(f), IoResult::Ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  const int64_t t_read = d6::can::monotonic_ns();
  assert_int_equal(b->receive(tf, 500), IoResult::Ok);
  assert_int_equal(tf.frame.id, f.id);
  assert_memory_equal(tf.frame.data, f.data, 8);
  std::printf("kernel stamp: %.3f ms after send, read %.3f ms after send\n",
              (tf.t_ns - t_send) * 1e-6, (t_read - t_send) * 1e-6);
  assert_true(tf.t_ns >= t_send - 1000000);  // 1 ms slack for the clock conversion
  assert_true(tf.t_ns < t_read - 100000000);
  assert_int_equal(c->receive(tf, 500), IoResult::Ok);
  const auto s = a->stats();
  assert_int_equal(s.tx_frames, 201);
  assert_int_equal(s.tx_dropped, 0);
  assert_int_equal(b->stats().rx_frames, 201);
}

void test_filters(void **) {
  auto a = open_if();
  auto b = open_if();
  d6_can_status_t st{};
  d6_can_frame_t f;
  b->set_filters({{5, D6_CAN_NODE_MASK}});  // node 5 only
  for (uint8_t node = 0; node < 16; ++node) {
    assert_int_equal(d6_can_pack_status(node, &st, &f), D6_CAN_OK);
    assert_int_equal(a->send(f), IoResult::Ok);
  }
  TimedFrame tf;
  assert_int_equal(b->receive(tf, 500), IoResult::Ok);
  assert_int_equal(tf.frame.id & D6_CAN_NODE_MASK, 5);
  assert_int_equal(b->receive(tf, 50), IoResult::Timeout);
  b->set_filters({});  // all again
  assert_int_equal(a->send(f), IoResult::Ok);
  assert_int_equal(b->receive(tf, 500), IoResult::Ok);
  b->close();
  assert_false(b->is_open());
  assert_int_equal(b->receive(tf, 50), IoResult::Closed);
  assert_int_equal(b->send(f), IoResult::Closed);
}

void test_invalid_frames_refused(void **) {
  auto a = open_if();
  auto b = open_if();
  d6_can_frame_t bad[4]{};
  bad[0].id = 0x800;  // not an 11-bit id
  bad[0].len = 8;
  bad[1].id = 0x123;
  bad[1].len = 9;  // classic > 8
  bad[2].id = 0x123;
  bad[2].len = 33;  // no FD length
  bad[2].fd = true;
  bad[3].id = 0x123;
  bad[3].len = 8;
  bad[3].brs = true;  // BRS without FD
  for (const auto &f : bad) {
    assert_int_equal(a->send(f), IoResult::Error);
    assert_false(a->last_error().empty());
  }
  assert_int_equal(a->stats().tx_dropped, 4);
  assert_int_equal(a->stats().tx_frames, 0);
  TimedFrame tf;
  assert_int_equal(b->receive(tf, 50), IoResult::Timeout);
}

// The test bodies that can be skipped return false for "skipped"; their
// wrappers call cmocka's skip() (a longjmp) once the ports are destroyed.
bool fd_frames() {
  auto a = open_if();
  if (!a->fd_capable()) {
    std::printf("%s is not CAN FD (MTU 16): the FD half is skipped here\n", ifname().c_str());
    return false;
  }
  auto b = open_if();
  assert_true(b->fd_capable());
  d6_can_fd_sample_t s{};
  s.content = D6_CAN_CONTENT_WRENCH;
  s.wrench[0] = -5;
  d6_can_frame_t f;
  assert_int_equal(d6_can_pack_fd_sample(4, &s, &f), D6_CAN_OK);
  assert_int_equal(a->send(f), IoResult::Ok);
  TimedFrame tf;
  assert_int_equal(b->receive(tf, 500), IoResult::Ok);
  assert_true(tf.frame.fd);
  assert_true(tf.frame.brs);
  assert_int_equal(tf.frame.len, 32);
  assert_memory_equal(tf.frame.data, f.data, 32);
  // Every FD length, with and without BRS, and classic frames on the same socket.
  const uint8_t lens[] = {0, 1, 5, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int k = 0; k < 100; ++k) {
    d6_can_frame_t r{};
    r.id = rnd() & 0x7FF;
    r.fd = (k % 3) != 0;
    r.len = r.fd ? lens[rnd() % sizeof lens] : static_cast<uint8_t>(rnd() % 9);
    r.brs = r.fd && (rnd() & 1);
    for (unsigned i = 0; i < r.len; ++i) r.data[i] = static_cast<uint8_t>(rnd());
    assert_int_equal(a->send(r), IoResult::Ok);
    assert_int_equal(b->receive(tf, 500), IoResult::Ok);
    assert_int_equal(tf.frame.id, r.id);
    assert_int_equal(tf.frame.len, r.len);
    assert_int_equal(tf.frame.fd, r.fd);
    assert_int_equal(tf.frame.brs, r.brs);
    if (r.len != 0) assert_memory_equal(tf.frame.data, r.data, r.len);
  }
  return true;
}

bool fd_refused_on_classic() {
  auto a = open_if();
  if (a->fd_capable()) {
    std::printf("%s is CAN FD (MTU 72): the classic-only half is skipped here\n",
                ifname().c_str());
    return false;
  }
  auto b = open_if();
  d6_can_fd_sample_t s{};
  s.content = D6_CAN_CONTENT_WRENCH;
  d6_can_frame_t f;
  assert_int_equal(d6_can_pack_fd_sample(4, &s, &f), D6_CAN_OK);
  assert_int_equal(a->send(f), IoResult::Error);
  assert_non_null(std::strstr(a->last_error().c_str(), "not CAN FD"));
  assert_int_equal(a->stats().tx_dropped, 1);
  TimedFrame tf;
  assert_int_equal(b->receive(tf, 50), IoResult::Timeout);  // nothing truncated went out
  // FD frame of ≤ 8 bytes is still FD: refused too. Classic frames go on.
  f.len = 8;
  assert_int_equal(a->send(f), IoResult::Error);
  f.fd = false;
  f.brs = false;
  assert_int_equal(a->send(f), IoResult::Ok);
  assert_int_equal(b->receive(tf, 500), IoResult::Ok);
  assert_false(tf.frame.fd);
  assert_int_equal(tf.frame.len, 8);
  // The kernel side: a raw socket that asks for FD frames on this interface
  // is told the frame is too long (EINVAL), so the backend's check is the
  // clean form of what the kernel does anyway.
  const int raw = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  assert_true(raw >= 0);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname().c_str(), IFNAMSIZ - 1);
  assert_int_equal(ioctl(raw, SIOCGIFINDEX, &ifr), 0);
  const int one = 1;
  assert_int_equal(setsockopt(raw, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one), 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  assert_int_equal(bind(raw, reinterpret_cast<sockaddr *>(&addr), sizeof addr), 0);
  canfd_frame cf{};
  cf.can_id = 0x123;
  cf.len = 32;
  assert_int_equal(write(raw, &cf, CANFD_MTU), -1);
  assert_int_equal(errno, EINVAL);
  close(raw);
  assert_int_equal(b->receive(tf, 50), IoResult::Timeout);
  return true;
}

bool link_down_and_up() {
  auto a = open_if();
  auto b = open_if();
  d6_can_status_t st{};
  d6_can_frame_t f;
  assert_int_equal(d6_can_pack_status(3, &st, &f), D6_CAN_OK);
  if (!set_link(false)) {
    std::printf("cannot set %s down (%s; needs CAP_NET_ADMIN): skipped\n", ifname().c_str(),
                std::strerror(errno));
    return false;
  }
  // The receiver hears of it once, with the reason; the sender's writes fail.
  TimedFrame tf;
  assert_int_equal(b->receive(tf, 500), IoResult::Error);
  assert_non_null(std::strstr(b->last_error().c_str(), "is down"));
  assert_int_equal(a->send(f), IoResult::Error);
  assert_int_equal(b->receive(tf, 50), IoResult::Timeout);  // then just silence
  assert_true(b->is_open());
  assert_true(set_link(true));
  // Up again: the same ports work, without reopening.
  assert_int_equal(a->send(f), IoResult::Ok);
  IoResult r = b->receive(tf, 500);
  if (r == IoResult::Error) r = b->receive(tf, 500);  // a second event (e.g. up) may be reported
  assert_int_equal(r, IoResult::Ok);
  assert_int_equal(tf.frame.id, f.id);
  return true;
}

void test_fd_frames(void **) {
  if (!fd_frames()) skip();
}
void test_fd_refused_on_classic(void **) {
  if (!fd_refused_on_classic()) skip();
}
void test_link_down_and_up(void **) {
  if (!link_down_and_up()) skip();
}

}  // namespace

int main(void) {
  try {
    open_if();
  } catch (const d6::can::PortError &e) {
    if (e.error_number() == EAFNOSUPPORT) {
      std::printf("no AF_CAN in this kernel: EAFNOSUPPORT (make test runs this in a guest)\n");
      return 77;
    }
    if (e.error_number() == ENODEV) {
      std::printf("no %s interface (ip link add dev %s type vcan && ip link set up %s): %s\n",
                  ifname().c_str(), ifname().c_str(), ifname().c_str(), e.what());
      return 77;
    }
    std::printf("socketcan:%s: %s\n", ifname().c_str(), e.what());
    return 1;
  }
  std::printf("socketcan:%s (%s)\n", ifname().c_str(),
              open_if()->fd_capable() ? "CAN FD, MTU 72" : "classic only, MTU 16");
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fan_out_and_timestamps), cmocka_unit_test(test_filters),
      cmocka_unit_test(test_invalid_frames_refused), cmocka_unit_test(test_fd_frames),
      cmocka_unit_test(test_fd_refused_on_classic),  cmocka_unit_test(test_link_down_and_up)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
