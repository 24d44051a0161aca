// FCI v10 codec: explicit little-endian reads/writes, one table for the
// RobotState float fields so offsets and error messages come from one place.
#include "arm/fr3/fci.hpp"

#include <cmath>
#include <cstring>

namespace d6::fr3 {

namespace {

void put_u16(uint8_t *p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void put_u32(uint8_t *p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
void put_u64(uint8_t *p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint16_t get_u16(const uint8_t *p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t get_u32(const uint8_t *p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
uint64_t get_u64(const uint8_t *p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
void put_f32(uint8_t *p, double d) {
  float f = static_cast<float>(d);
  uint32_t u;
  std::memcpy(&u, &f, 4);
  put_u32(p, u);
}
float get_f32(const uint8_t *p) {
  uint32_t u = get_u32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
void put_f64(uint8_t *p, double d) {
  uint64_t u;
  std::memcpy(&u, &d, 8);
  put_u64(p, u);
}
double get_f64(const uint8_t *p) {
  uint64_t u = get_u64(p);
  double d;
  std::memcpy(&d, &u, 8);
  return d;
}

struct Field {
  const char *name;
  int count;
};
// RobotState float arrays in wire order (after the u64 message_id).
const Field kStateFloats[] = {
    {"O_T_EE", 16},        {"O_T_EE_d", 16},       {"F_T_EE", 16},
    {"EE_T_K", 16},        {"F_T_NE", 16},         {"NE_T_EE", 16},
    {"m_ee", 1},           {"I_ee", 9},            {"F_x_Cee", 3},
    {"m_load", 1},         {"I_load", 9},          {"F_x_Cload", 3},
    {"elbow", 2},          {"elbow_d", 2},         {"tau_J", 7},
    {"tau_J_d", 7},        {"dtau_J", 7},          {"q", 7},
    {"q_d", 7},            {"dq", 7},              {"dq_d", 7},
    {"ddq_d", 7},          {"joint_contact", 7},   {"cartesian_contact", 6},
    {"joint_collision", 7}, {"cartesian_collision", 6}, {"tau_ext_hat_filtered", 7},
    {"O_F_ext_hat_K", 6},  {"K_F_ext_hat_K", 6},   {"O_dP_EE_d", 6},
    {"O_ddP_O", 3},        {"elbow_c", 2},         {"delbow_c", 2},
    {"ddelbow_c", 2},      {"O_T_EE_c", 16},       {"O_dP_EE_c", 6},
    {"O_ddP_EE_c", 6},     {"theta", 7},           {"dtheta", 7},
    {"accelerometer_top", 18}, {"accelerometer_bottom", 18},
};
constexpr size_t kFloatsStart = 8;

size_t float_offset(const char *name) {
  size_t off = kFloatsStart;
  for (const Field &f : kStateFloats) {
    if (std::strcmp(f.name, name) == 0) return off;
    off += 4 * static_cast<size_t>(f.count);
  }
  return 0;
}
size_t floats_end() {
  size_t off = kFloatsStart;
  for (const Field &f : kStateFloats) off += 4 * static_cast<size_t>(f.count);
  return off;
}

const char *const kErrorNames[kErrorCount] = {
    "joint_position_limits_violation",
    "cartesian_position_limits_violation",
    "self_collision_avoidance_violation",
    "joint_velocity_violation",
    "cartesian_velocity_violation",
    "force_control_safety_violation",
    "joint_reflex",
    "cartesian_reflex",
    "max_goal_pose_deviation_violation",
    "max_path_pose_deviation_violation",
    "cartesian_velocity_profile_safety_violation",
    "joint_position_motion_generator_start_pose_invalid",
    "joint_motion_generator_position_limits_violation",
    "joint_motion_generator_velocity_limits_violation",
    "joint_motion_generator_velocity_discontinuity",
    "joint_motion_generator_acceleration_discontinuity",
    "cartesian_position_motion_generator_start_pose_invalid",
    "cartesian_motion_generator_elbow_limit_violation",
    "cartesian_motion_generator_velocity_limits_violation",
    "cartesian_motion_generator_velocity_discontinuity",
    "cartesian_motion_generator_acceleration_discontinuity",
    "cartesian_motion_generator_elbow_sign_inconsistent",
    "cartesian_motion_generator_start_elbow_invalid",
    "force_controller_desired_force_tolerance_violation",
    "start_elbow_sign_inconsistent",
    "communication_constraints_violation",
    "power_limit_violation",
    "cartesian_motion_generator_joint_position_limits_violation",
    "cartesian_motion_generator_joint_velocity_limits_violation",
    "cartesian_motion_generator_joint_velocity_discontinuity",
    "cartesian_motion_generator_joint_acceleration_discontinuity",
    "cartesian_position_motion_generator_invalid_frame_flag",
    "controller_torque_discontinuity",
    "joint_p2p_insufficient_torque_for_planning",
    "tau_J_range_violation",
    "instability_detected",
    "joint_move_in_wrong_direction",
    "cartesian_spline_motion_generator_violation",
    "joint_via_motion_generator_planning_joint_limit_violation",
    "base_acceleration_initialization_timeout",
    "base_acceleration_invalid_reading",
};

template <size_t N>
void put_floats(uint8_t *buf, const char *name, const std::array<double, N> &v) {
  size_t off = float_offset(name);
  for (size_t i = 0; i < N; ++i) put_f32(buf + off + 4 * i, v[i]);
}
template <size_t N>
void get_floats(const uint8_t *buf, const char *name, std::array<double, N> &v) {
  size_t off = float_offset(name);
  for (size_t i = 0; i < N; ++i) v[i] = get_f32(buf + off + 4 * i);
}
template <size_t N>
uint8_t *put_doubles(uint8_t *p, const std::array<double, N> &v) {
  for (size_t i = 0; i < N; ++i) put_f64(p + 8 * i, v[i]);
  return p + 8 * N;
}
template <size_t N>
const uint8_t *get_doubles(const uint8_t *p, std::array<double, N> &v) {
  for (size_t i = 0; i < N; ++i) v[i] = get_f64(p + 8 * i);
  return p + 8 * N;
}
template <size_t N>
bool all_finite(const std::array<double, N> &v) {
  for (double d : v)
    if (!std::isfinite(d)) return false;
  return true;
}

}  // namespace

const char *error_name(int bit) { return bit >= 0 && bit < kErrorCount ? kErrorNames[bit] : "unknown"; }

std::string error_names(const std::bitset<kErrorCount> &bits) {
  std::string s;
  for (int i = 0; i < kErrorCount; ++i)
    if (bits[static_cast<size_t>(i)]) {
      if (!s.empty()) s += ", ";
      s += kErrorNames[i];
    }
  return s;
}

const char *move_status_name(uint8_t status) {
  static const char *const names[] = {"success",
                                      "motion_started",
                                      "preempted",
                                      "preempted_due_to_activated_safety_functions",
                                      "command_rejected_due_to_activated_safety_functions",
                                      "command_not_possible_rejected",
                                      "start_at_singular_pose_rejected",
                                      "invalid_argument_rejected",
                                      "reflex_aborted",
                                      "emergency_aborted",
                                      "input_error_aborted",
                                      "aborted"};
  return status < sizeof(names) / sizeof(names[0]) ? names[status] : "unknown";
}

const char *robot_mode_name(uint8_t mode) {
  static const char *const names[] = {"other", "idle",   "move", "guiding", "reflex", "user_stopped",
                                      "automatic_error_recovery"};
  return mode <= kModeAutomaticErrorRecovery ? names[mode] : "unknown";
}

void encode_header(const Header &h, uint8_t out[kHeaderBytes]) {
  put_u32(out, h.command);
  put_u32(out + 4, h.command_id);
  put_u32(out + 8, h.size);
}

Status decode_header(const uint8_t *buf, size_t n, Header &h) {
  if (n < kHeaderBytes) return Status::fail("truncated command header (" + std::to_string(n) + " of 12 bytes)");
  Header t{get_u32(buf), get_u32(buf + 4), get_u32(buf + 8)};
  if (t.command > kCommandMax) return Status::fail("unknown command " + std::to_string(t.command));
  if (t.size < kHeaderBytes || t.size > 1u << 20)
    return Status::fail("bad message size " + std::to_string(t.size));
  h = t;
  return {};
}

void encode_connect_request(uint32_t command_id, uint16_t version, uint16_t udp_port,
                            uint8_t out[kConnectRequestBytes]) {
  encode_header(Header{static_cast<uint32_t>(Command::kConnect), command_id, kConnectRequestBytes}, out);
  put_u16(out + 12, version);
  put_u16(out + 14, udp_port);
}

Status decode_connect_response(const uint8_t *payload, size_t n, uint8_t &status, uint16_t &version) {
  if (n < 3) return Status::fail("truncated Connect response (" + std::to_string(n) + " of 3 payload bytes)");
  if (payload[0] > 1) return Status::fail("Connect response status " + std::to_string(payload[0]) + " out of range");
  status = payload[0];
  version = get_u16(payload + 1);
  return {};
}

void encode_move_cartesian(uint32_t command_id, uint8_t out[kMoveRequestBytes]) {
  std::memset(out, 0, kMoveRequestBytes);
  encode_header(Header{static_cast<uint32_t>(Command::kMove), command_id, kMoveRequestBytes}, out);
  put_u32(out + 12, 0);  // controller: joint impedance
  put_u32(out + 16, 2);  // motion generator: Cartesian position
  const double dev[6] = {10.0, 3.12, 2.0 * M_PI, 10.0, 3.12, 2.0 * M_PI};  // path, goal deviations
  for (int i = 0; i < 6; ++i) put_f64(out + 20 + 8 * i, dev[i]);
  // out[68]: use_async_motion_generator = false; out[69..124]: maximum_velocity = 0.
}

void encode_state(const RobotState &s, uint8_t out[kRobotStateBytes]) {
  std::memset(out, 0, kRobotStateBytes);
  put_u64(out, s.message_id);
  std::array<double, 16> eye{};
  eye[0] = eye[5] = eye[10] = eye[15] = 1.0;
  for (const char *f : {"O_T_EE_d", "F_T_EE", "EE_T_K", "F_T_NE", "NE_T_EE"}) put_floats(out, f, eye);
  put_floats(out, "O_T_EE", s.O_T_EE);
  put_floats(out, "O_T_EE_c", s.O_T_EE_c);
  put_floats(out, "O_dP_EE_c", s.O_dP_EE_c);
  put_floats(out, "q", s.q);
  put_floats(out, "dq", s.dq);
  uint8_t *p = out + floats_end();
  *p++ = s.motion_generator_mode;
  *p++ = s.controller_mode;
  for (int i = 0; i < kErrorCount; ++i) *p++ = s.errors[static_cast<size_t>(i)] ? 1 : 0;
  for (int i = 0; i < kErrorCount; ++i) *p++ = s.reflex_reason[static_cast<size_t>(i)] ? 1 : 0;
  *p++ = s.robot_mode;
  put_f32(p, s.control_command_success_rate);
}

Status decode_state(const uint8_t *buf, size_t n, RobotState &s) {
  if (n != kRobotStateBytes)
    return Status::fail("robot state of " + std::to_string(n) + " bytes (FCI v10 sends " +
                        std::to_string(kRobotStateBytes) + ")");
  size_t off = kFloatsStart;
  for (const Field &f : kStateFloats) {
    for (int i = 0; i < f.count; ++i)
      if (!std::isfinite(get_f32(buf + off + 4 * static_cast<size_t>(i))))
        return Status::fail(std::string("non-finite value in robot state field ") + f.name + "[" +
                            std::to_string(i) + "]");
    off += 4 * static_cast<size_t>(f.count);
  }
  const uint8_t *p = buf + off;
  RobotState t;
  t.message_id = get_u64(buf);
  get_floats(buf, "O_T_EE", t.O_T_EE);
  get_floats(buf, "O_T_EE_c", t.O_T_EE_c);
  get_floats(buf, "O_dP_EE_c", t.O_dP_EE_c);
  get_floats(buf, "q", t.q);
  get_floats(buf, "dq", t.dq);
  t.motion_generator_mode = *p++;
  t.controller_mode = *p++;
  if (t.motion_generator_mode > 5)
    return Status::fail("robot state motion_generator_mode " + std::to_string(t.motion_generator_mode) +
                        " out of range");
  if (t.controller_mode > 3)
    return Status::fail("robot state controller_mode " + std::to_string(t.controller_mode) + " out of range");
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < kErrorCount; ++i) {
      uint8_t b = *p++;
      if (b > 1)
        return Status::fail(std::string("robot state ") + (k ? "reflex_reason" : "errors") + "[" +
                            std::to_string(i) + "] = " + std::to_string(b) + " is not a bool");
      (k ? t.reflex_reason : t.errors)[static_cast<size_t>(i)] = b != 0;
    }
  t.robot_mode = *p++;
  if (t.robot_mode > kModeAutomaticErrorRecovery)
    return Status::fail("robot state robot_mode " + std::to_string(t.robot_mode) + " out of range");
  float rate = get_f32(p);
  if (!std::isfinite(rate)) return Status::fail("non-finite value in robot state field control_command_success_rate");
  t.control_command_success_rate = rate;
  s = t;
  return {};
}

void encode_command(const RobotCommand &c, uint8_t out[kRobotCommandBytes]) {
  put_u64(out, c.message_id);
  uint8_t *p = out + 8;
  p = put_doubles(p, c.q_c);
  p = put_doubles(p, c.dq_c);
  p = put_doubles(p, c.O_T_EE_c);
  p = put_doubles(p, c.O_dP_EE_c);
  p = put_doubles(p, c.elbow_c);
  *p++ = c.valid_elbow ? 1 : 0;
  *p++ = c.motion_generation_finished ? 1 : 0;
  p = put_doubles(p, c.tau_J_d);
  *p = c.torque_command_finished ? 1 : 0;
}

Status decode_command(const uint8_t *buf, size_t n, RobotCommand &c) {
  if (n != kRobotCommandBytes)
    return Status::fail("robot command of " + std::to_string(n) + " bytes (FCI v10: " +
                        std::to_string(kRobotCommandBytes) + ")");
  RobotCommand t;
  t.message_id = get_u64(buf);
  const uint8_t *p = buf + 8;
  p = get_doubles(p, t.q_c);
  p = get_doubles(p, t.dq_c);
  p = get_doubles(p, t.O_T_EE_c);
  p = get_doubles(p, t.O_dP_EE_c);
  p = get_doubles(p, t.elbow_c);
  uint8_t b1 = *p++, b2 = *p++;
  p = get_doubles(p, t.tau_J_d);
  uint8_t b3 = *p;
  if (b1 > 1 || b2 > 1 || b3 > 1) return Status::fail("robot command flag is not a bool");
  t.valid_elbow = b1;
  t.motion_generation_finished = b2;
  t.torque_command_finished = b3;
  if (!all_finite(t.q_c) || !all_finite(t.dq_c) || !all_finite(t.O_T_EE_c) || !all_finite(t.O_dP_EE_c) ||
      !all_finite(t.elbow_c) || !all_finite(t.tau_J_d))
    return Status::fail("non-finite value in robot command");
  c = t;
  return {};
}

}  // namespace d6::fr3
