/// @file fuzz_fr3.cpp
/// Fuzz target: the FR3 FCI v10 decoders (host/arm/fr3/fci.cpp): the 1 kHz
/// RobotState datagram the driver acts on, the RobotCommand (the test peer's
/// side), the TCP command header and the Connect response. Byte 0 picks one;
/// the rest is the message (any length, so the size checks are reached).
/// Invariants: a rejected message says why and leaves the caller's struct
/// untouched (no half-decoded state reaches the interpolator); a decoded
/// state has finite values and modes in range, and encode -> decode gives it
/// back exactly; a decoded command re-encodes to the same 371 bytes; a
/// header re-encodes to its 12 bytes.
#include <cmath>
#include <cstring>
#include <string>

#include "arm/fr3/fci.hpp"
#include "fuzz.h"

using namespace d6::fr3;

namespace {

template <size_t N>
bool finite_all(const std::array<double, N> &a) {
  for (double v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

bool same(const RobotState &a, const RobotState &b) {
  return a.message_id == b.message_id && a.O_T_EE == b.O_T_EE && a.O_T_EE_c == b.O_T_EE_c &&
         a.O_dP_EE_c == b.O_dP_EE_c && a.q == b.q && a.dq == b.dq &&
         a.motion_generator_mode == b.motion_generator_mode && a.controller_mode == b.controller_mode &&
         a.errors == b.errors && a.reflex_reason == b.reflex_reason && a.robot_mode == b.robot_mode &&
         a.control_command_success_rate == b.control_command_success_rate;
}

RobotState state_sentinel() {
  RobotState s;
  s.message_id = 0xDEADBEEFULL;
  s.q.fill(-777.0);
  s.robot_mode = 0xEE;
  return s;
}

RobotCommand command_sentinel() {
  RobotCommand c;
  c.message_id = 0xDEADBEEFULL;
  c.O_T_EE_c.fill(-777.0);
  return c;
}

void fuzz_state(const uint8_t *p, size_t n) {
  RobotState s = state_sentinel();
  const Status st = decode_state(p, n, s);
  if (!st.ok) {
    D6_FUZZ_CHECK(!st.error.empty() && same(s, state_sentinel()));
    return;
  }
  D6_FUZZ_CHECK(n == kRobotStateBytes);
  D6_FUZZ_CHECK(finite_all(s.O_T_EE) && finite_all(s.O_T_EE_c) && finite_all(s.O_dP_EE_c) && finite_all(s.q) &&
                finite_all(s.dq) && std::isfinite(s.control_command_success_rate));
  D6_FUZZ_CHECK(s.motion_generator_mode <= 5 && s.controller_mode <= 3 && s.robot_mode <= kModeAutomaticErrorRecovery);
  D6_FUZZ_CHECK(robot_mode_name(s.robot_mode) != nullptr);
  (void)error_names(s.errors);
  (void)error_names(s.reflex_reason);
  uint8_t again[kRobotStateBytes];
  encode_state(s, again);
  RobotState back = state_sentinel();
  D6_FUZZ_CHECK(decode_state(again, sizeof again, back).ok);
  D6_FUZZ_CHECK(same(back, s));
  D6_FUZZ_CHECK(std::memcmp(again, p, 8) == 0);  // message_id, the field the answer echoes
}

void fuzz_command(const uint8_t *p, size_t n) {
  RobotCommand c = command_sentinel();
  const Status st = decode_command(p, n, c);
  if (!st.ok) {
    const RobotCommand z = command_sentinel();
    D6_FUZZ_CHECK(!st.error.empty() && c.message_id == z.message_id && c.O_T_EE_c == z.O_T_EE_c);
    return;
  }
  D6_FUZZ_CHECK(finite_all(c.q_c) && finite_all(c.dq_c) && finite_all(c.O_T_EE_c) && finite_all(c.O_dP_EE_c) &&
                finite_all(c.elbow_c) && finite_all(c.tau_J_d));
  uint8_t again[kRobotCommandBytes];
  encode_command(c, again);
  D6_FUZZ_CHECK(n == kRobotCommandBytes && std::memcmp(again, p, n) == 0);
}

void fuzz_header(const uint8_t *p, size_t n) {
  Header h{0xEEEEEEEEu, 1, 2};
  const Status st = decode_header(p, n, h);
  if (!st.ok) {
    D6_FUZZ_CHECK(!st.error.empty() && h.command == 0xEEEEEEEEu && h.command_id == 1 && h.size == 2);
    return;
  }
  D6_FUZZ_CHECK(h.command <= kCommandMax && h.size >= kHeaderBytes);
  uint8_t again[kHeaderBytes];
  encode_header(h, again);
  D6_FUZZ_CHECK(std::memcmp(again, p, kHeaderBytes) == 0);
  if (h.command == static_cast<uint32_t>(Command::kConnect)) {
    uint8_t status = 0xEE;
    uint16_t version = 0xEEEE;
    const Status cs = decode_connect_response(p + kHeaderBytes, n - kHeaderBytes, status, version);
    if (cs.ok) {
      D6_FUZZ_CHECK(status <= 1 && n >= kConnectResponseBytes);
      D6_FUZZ_CHECK(version == static_cast<uint16_t>(p[13] | (p[14] << 8)));
    } else {
      D6_FUZZ_CHECK(!cs.error.empty() && status == 0xEE && version == 0xEEEE);
    }
  } else if (h.command == static_cast<uint32_t>(Command::kMove) && n > kHeaderBytes) {
    D6_FUZZ_CHECK(move_status_name(p[kHeaderBytes]) != nullptr);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size == 0) return 0;
  const uint8_t sel = data[0];
  const uint8_t *p = data + 1;
  const size_t n = size - 1;
  switch (sel % 3) {
    case 0: fuzz_state(p, n); break;
    case 1: fuzz_command(p, n); break;
    default: fuzz_header(p, n); break;
  }
  return 0;
}

extern "C" void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  auto emit = [sd](uint8_t sel, const uint8_t *body, size_t n) {
    uint8_t buf[1 + kRobotStateBytes];
    buf[0] = sel;
    std::memcpy(buf + 1, body, n);
    d6_fuzz_emit(sd, buf, n + 1);
  };
  RobotState s;
  s.message_id = 4242;
  for (int i = 0; i < 16; ++i) s.O_T_EE[static_cast<size_t>(i)] = s.O_T_EE_c[static_cast<size_t>(i)] = (i % 5 == 0);
  s.O_T_EE[12] = 0.3;
  s.O_T_EE[14] = 0.5;
  for (size_t i = 0; i < 7; ++i) s.q[i] = 0.1 * static_cast<double>(i);
  s.motion_generator_mode = 2;
  s.controller_mode = 1;
  s.robot_mode = kModeMove;
  s.errors[25] = true;
  s.reflex_reason[3] = true;
  s.control_command_success_rate = 0.99;
  uint8_t st[kRobotStateBytes];
  encode_state(s, st);
  emit(0, st, sizeof st);
  s.robot_mode = kModeIdle;
  s.errors.reset();
  encode_state(s, st);
  emit(3, st, sizeof st);
  RobotCommand c;
  c.message_id = 4242;
  c.O_T_EE_c = s.O_T_EE;
  c.motion_generation_finished = true;
  uint8_t cmd[kRobotCommandBytes];
  encode_command(c, cmd);
  emit(1, cmd, sizeof cmd);
  uint8_t conn[kConnectResponseBytes];
  encode_header(Header{static_cast<uint32_t>(Command::kConnect), 1, kConnectResponseBytes}, conn);
  conn[12] = 0;
  conn[13] = kFciVersion & 0xFF;
  conn[14] = kFciVersion >> 8;
  emit(2, conn, sizeof conn);
  uint8_t move[kMoveRequestBytes];
  encode_move_cartesian(2, move);
  emit(2, move, sizeof move);
}
