// FCI v10 codec (host/arm/fr3/fci.hpp): round trips over random states and
// commands (fixed seed), the wire sizes, every truncation refused, NaN/Inf in
// any float field named, out-of-range modes and non-bool flags refused,
// error bits named as libfranka names them.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "arm/fr3/fci.hpp"
#include "d6_splitmix.h"
#include "cmocka.hpp"

using namespace d6::fr3;

namespace {
double uni(uint64_t *s, double lo, double hi) { return lo + (hi - lo) * d6_splitmix_unit(s); }

template <size_t N>
void fill(uint64_t *s, std::array<double, N> &a) {
  // Values exactly representable as float, so the float fields round-trip.
  for (auto &x : a) x = static_cast<float>(uni(s, -3, 3));
}

RobotState random_state(uint64_t *s) {
  RobotState st;
  st.message_id = d6_splitmix64(s);
  fill(s, st.O_T_EE);
  fill(s, st.O_T_EE_c);
  fill(s, st.O_dP_EE_c);
  fill(s, st.q);
  fill(s, st.dq);
  st.motion_generator_mode = static_cast<uint8_t>(d6_splitmix64(s) % 6);
  st.controller_mode = static_cast<uint8_t>(d6_splitmix64(s) % 4);
  st.robot_mode = static_cast<uint8_t>(d6_splitmix64(s) % 7);
  for (int i = 0; i < kErrorCount; ++i) {
    st.errors[static_cast<size_t>(i)] = d6_splitmix64(s) % 5 == 0;
    st.reflex_reason[static_cast<size_t>(i)] = d6_splitmix64(s) % 5 == 0;
  }
  st.control_command_success_rate = static_cast<float>(uni(s, 0, 1));
  return st;
}

void test_state_round_trip(void **) {
  uint64_t seed = 0xf3f3;
  for (int k = 0; k < 2000; ++k) {
    RobotState a = random_state(&seed), b;
    uint8_t buf[kRobotStateBytes];
    encode_state(a, buf);
    Status s = decode_state(buf, sizeof buf, b);
    assert_true(s.ok);
    assert_true(a.message_id == b.message_id);
    assert_true(a.O_T_EE == b.O_T_EE);
    assert_true(a.O_T_EE_c == b.O_T_EE_c);
    assert_true(a.O_dP_EE_c == b.O_dP_EE_c);
    assert_true(a.q == b.q && a.dq == b.dq);
    assert_int_equal(a.motion_generator_mode, b.motion_generator_mode);
    assert_int_equal(a.controller_mode, b.controller_mode);
    assert_int_equal(a.robot_mode, b.robot_mode);
    assert_true(a.errors == b.errors && a.reflex_reason == b.reflex_reason);
    assert_true(a.control_command_success_rate == b.control_command_success_rate);
  }
}

void test_state_layout(void **) {
  // Known offsets of the v10 layout: message_id at 0, O_T_EE at 8, the
  // modes at 1288 after 320 floats, robot_mode at 1372, the rate last.
  RobotState a;
  a.message_id = 0x0102030405060708ull;
  a.O_T_EE[0] = 1.5;
  a.motion_generator_mode = 3;
  a.controller_mode = 2;
  a.errors[25] = true;
  a.reflex_reason[19] = true;
  a.robot_mode = kModeReflex;
  a.control_command_success_rate = 0.5;
  uint8_t buf[kRobotStateBytes];
  encode_state(a, buf);
  assert_int_equal(buf[0], 0x08);
  assert_int_equal(buf[7], 0x01);
  float f;
  std::memcpy(&f, buf + 8, 4);
  assert_true(f == 1.5f);
  assert_int_equal(buf[1288], 3);
  assert_int_equal(buf[1289], 2);
  assert_int_equal(buf[1290 + 25], 1);
  assert_int_equal(buf[1331 + 19], 1);
  assert_int_equal(buf[1372], kModeReflex);
  std::memcpy(&f, buf + 1373, 4);
  assert_true(f == 0.5f);
  assert_string_equal(error_name(25), "communication_constraints_violation");
  assert_string_equal(error_name(19), "cartesian_motion_generator_velocity_discontinuity");
  assert_string_equal(error_name(20), "cartesian_motion_generator_acceleration_discontinuity");
  assert_string_equal(error_name(41), "unknown");
  assert_string_equal(error_names(a.errors).c_str(), "communication_constraints_violation");
}

void test_state_truncated_and_oversized(void **) {
  uint64_t seed = 7;
  RobotState a = random_state(&seed), b;
  uint8_t buf[kRobotStateBytes + 8] = {};
  encode_state(a, buf);
  for (size_t n = 0; n < kRobotStateBytes; n += 13) {
    Status s = decode_state(buf, n, b);
    assert_false(s.ok);
    assert_non_null(std::strstr(s.error.c_str(), "1377"));
  }
  assert_false(decode_state(buf, kRobotStateBytes - 1, b).ok);
  assert_false(decode_state(buf, kRobotStateBytes + 1, b).ok);
  assert_false(decode_state(buf, 2373, b).ok);  // a v9 (doubles) state size
}

void test_state_non_finite_named(void **) {
  uint64_t seed = 11;
  RobotState a = random_state(&seed), b;
  b.message_id = 42;
  uint8_t clean[kRobotStateBytes];
  encode_state(a, clean);
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  // Every float slot of the state (8 .. 1284, and the rate at 1373).
  for (size_t off = 8; off <= 1288; off += 4) {
    size_t o = off <= 1284 ? off : 1373;
    for (float v : bad) {
      uint8_t buf[kRobotStateBytes];
      std::memcpy(buf, clean, sizeof buf);
      std::memcpy(buf + o, &v, 4);
      Status s = decode_state(buf, sizeof buf, b);
      assert_false(s.ok);
      assert_non_null(std::strstr(s.error.c_str(), "non-finite"));
      assert_true(b.message_id == 42);  // untouched
    }
    if (o == 1373) break;
  }
  uint8_t buf[kRobotStateBytes];
  std::memcpy(buf, clean, sizeof buf);
  float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(buf + 8 + 4 * 3, &nan, 4);
  Status s = decode_state(buf, sizeof buf, b);
  assert_string_equal(s.error.c_str(), "non-finite value in robot state field O_T_EE[3]");
}

void test_state_out_of_range(void **) {
  uint64_t seed = 13;
  RobotState a = random_state(&seed), b;
  uint8_t clean[kRobotStateBytes];
  encode_state(a, clean);
  struct {
    size_t off;
    uint8_t v;
    const char *what;
  } cases[] = {{1288, 6, "motion_generator_mode"}, {1289, 4, "controller_mode"}, {1290, 2, "errors[0]"},
               {1290 + 40, 255, "errors[40]"},    {1331, 2, "reflex_reason[0]"}, {1372, 7, "robot_mode"}};
  for (const auto &c : cases) {
    uint8_t buf[kRobotStateBytes];
    std::memcpy(buf, clean, sizeof buf);
    buf[c.off] = c.v;
    Status s = decode_state(buf, sizeof buf, b);
    assert_false(s.ok);
    assert_non_null(std::strstr(s.error.c_str(), c.what));
  }
}

void test_command_round_trip(void **) {
  uint64_t seed = 0xc0;
  for (int k = 0; k < 2000; ++k) {
    RobotCommand a, b;
    a.message_id = d6_splitmix64(&seed);
    for (auto &x : a.q_c) x = uni(&seed, -3, 3);
    for (auto &x : a.dq_c) x = uni(&seed, -3, 3);
    for (auto &x : a.O_T_EE_c) x = uni(&seed, -3, 3);
    for (auto &x : a.O_dP_EE_c) x = uni(&seed, -3, 3);
    for (auto &x : a.elbow_c) x = uni(&seed, -3, 3);
    for (auto &x : a.tau_J_d) x = uni(&seed, -3, 3);
    a.valid_elbow = k & 1;
    a.motion_generation_finished = k & 2;
    a.torque_command_finished = k & 4;
    uint8_t buf[kRobotCommandBytes];
    encode_command(a, buf);
    assert_true(decode_command(buf, sizeof buf, b).ok);
    assert_true(a.message_id == b.message_id && a.q_c == b.q_c && a.dq_c == b.dq_c && a.O_T_EE_c == b.O_T_EE_c &&
                a.O_dP_EE_c == b.O_dP_EE_c && a.elbow_c == b.elbow_c && a.tau_J_d == b.tau_J_d);
    assert_true(a.valid_elbow == b.valid_elbow && a.motion_generation_finished == b.motion_generation_finished &&
                a.torque_command_finished == b.torque_command_finished);
    // Layout: O_T_EE_c[0] at 8 + 14*8, motion_generation_finished at 313.
    double d;
    std::memcpy(&d, buf + 8 + 14 * 8, 8);
    assert_true(d == a.O_T_EE_c[0]);
    assert_int_equal(buf[313], a.motion_generation_finished ? 1 : 0);
    for (size_t n = 0; n < kRobotCommandBytes; n += 7) assert_false(decode_command(buf, n, b).ok);
  }
  RobotCommand a, b;
  a.O_T_EE_c[5] = std::nan("");
  uint8_t buf[kRobotCommandBytes];
  encode_command(a, buf);
  assert_false(decode_command(buf, sizeof buf, b).ok);
}

void test_tcp_messages(void **) {
  uint8_t req[kConnectRequestBytes];
  encode_connect_request(7, kFciVersion, 0xBEEF, req);
  Header h;
  assert_true(decode_header(req, sizeof req, h).ok);
  assert_int_equal(h.command, 0);
  assert_int_equal(h.command_id, 7);
  assert_int_equal(h.size, 16);
  assert_int_equal(req[12], 10);
  assert_int_equal(req[13], 0);
  assert_int_equal(req[14], 0xEF);
  assert_int_equal(req[15], 0xBE);
  for (size_t n = 0; n < kHeaderBytes; ++n) assert_false(decode_header(req, n, h).ok);
  uint8_t bad[kHeaderBytes];
  encode_header(Header{12, 1, 12}, bad);
  assert_false(decode_header(bad, sizeof bad, h).ok);  // unknown command
  encode_header(Header{1, 1, 11}, bad);
  assert_false(decode_header(bad, sizeof bad, h).ok);  // size below the header
  uint8_t move[kMoveRequestBytes];
  encode_move_cartesian(9, move);
  assert_true(decode_header(move, sizeof move, h).ok);
  assert_int_equal(h.size, 125);
  assert_int_equal(h.command, 1);
  assert_int_equal(move[16], 2);  // Cartesian position generator
  double dev;
  std::memcpy(&dev, move + 20, 8);
  assert_true(dev == 10.0);
  uint8_t resp[3] = {1, 9, 0}, st = 0;
  uint16_t ver = 0;
  assert_true(decode_connect_response(resp, 3, st, ver).ok);
  assert_int_equal(st, 1);
  assert_int_equal(ver, 9);
  assert_false(decode_connect_response(resp, 2, st, ver).ok);
  resp[0] = 2;
  assert_false(decode_connect_response(resp, 3, st, ver).ok);
  assert_string_equal(move_status_name(8), "reflex_aborted");
  assert_string_equal(robot_mode_name(4), "reflex");
}
}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_state_round_trip),       cmocka_unit_test(test_state_layout),
      cmocka_unit_test(test_state_truncated_and_oversized), cmocka_unit_test(test_state_non_finite_named),
      cmocka_unit_test(test_state_out_of_range),     cmocka_unit_test(test_command_round_trip),
      cmocka_unit_test(test_tcp_messages),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
