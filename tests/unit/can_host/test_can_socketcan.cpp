// SocketCAN backend on a virtual CAN interface (vcan0, or $D6_SOCKETCAN_IF).
// Skipped (exit 77, reason printed) where the kernel has no AF_CAN or the
// interface does not exist.
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
extern "C" {
#include <cmocka.h>
}

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "can/port.hpp"
#include "can/sensor_client.hpp"

using d6::can::IoResult;
using d6::can::TimedFrame;

static std::string ifname() {
  const char *e = std::getenv("D6_SOCKETCAN_IF");
  return e != nullptr && *e != '\0' ? e : "vcan0";
}

static void test_fan_out_and_filters(void **) {
  auto a = d6::can::open_port("socketcan:" + ifname());
  auto b = d6::can::open_port("socketcan:" + ifname());
  d6_can_status_t st{};
  st.rate_hz = 1000;
  d6_can_frame_t f;
  assert_int_equal(d6_can_pack_status(4, &st, &f), D6_CAN_OK);
  assert_int_equal(a->send(f), IoResult::Ok);
  TimedFrame tf;
  assert_int_equal(b->receive(tf, 500), IoResult::Ok);
  assert_int_equal(tf.frame.id, f.id);
  assert_memory_equal(tf.frame.data, f.data, 8);
  assert_false(tf.frame.fd);
  const int64_t age = d6::can::monotonic_ns() - tf.t_ns;
  assert_true(age >= 0 && age < 1000000000LL);
  assert_int_equal(a->receive(tf, 50), IoResult::Timeout);  // not our own frame
  if (a->fd_capable()) {
    d6_can_fd_sample_t s{};
    s.content = D6_CAN_CONTENT_WRENCH;
    s.wrench[0] = -5;
    assert_int_equal(d6_can_pack_fd_sample(4, &s, &f), D6_CAN_OK);
    assert_int_equal(a->send(f), IoResult::Ok);
    assert_int_equal(b->receive(tf, 500), IoResult::Ok);
    assert_true(tf.frame.fd);
    assert_true(tf.frame.brs);
    assert_int_equal(tf.frame.len, 32);
    assert_memory_equal(tf.frame.data, f.data, 32);
  } else {
    std::printf("%s is not CAN FD (MTU 16): FD part not run\n", ifname().c_str());
  }
  // Kernel filter: node 5 only.
  b->set_filters({{5, D6_CAN_NODE_MASK}});
  assert_int_equal(d6_can_pack_status(4, &st, &f), D6_CAN_OK);
  assert_int_equal(a->send(f), IoResult::Ok);
  assert_int_equal(d6_can_pack_status(5, &st, &f), D6_CAN_OK);
  assert_int_equal(a->send(f), IoResult::Ok);
  assert_int_equal(b->receive(tf, 500), IoResult::Ok);
  assert_int_equal(tf.frame.id & D6_CAN_NODE_MASK, 5);
  assert_int_equal(b->receive(tf, 50), IoResult::Timeout);
  b->close();
  assert_int_equal(b->receive(tf, 50), IoResult::Closed);
}

int main(void) {
  try {
    d6::can::open_port("socketcan:" + ifname());
  } catch (const d6::can::PortError &e) {
    if (e.error_number() == EAFNOSUPPORT) {
      std::printf("no AF_CAN in this kernel: EAFNOSUPPORT\n");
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
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_fan_out_and_filters)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
