#include "teleop/convert.hpp"

#include <cstring>

namespace d6::teleop {

namespace {
template <size_t N>
void copy_session(char (&dst)[N], const std::string &s) {
  std::memset(dst, 0, N);
  std::memcpy(dst, s.data(), s.size() < N - 1 ? s.size() : N - 1);
}
}  // namespace

d6dds_TeleopSetpoint to_dds(const d6lcm::teleop_setpoint_t &m, const std::string &session) {
  d6dds_TeleopSetpoint d{};
  copy_session(d.session, session);
  d.seq = m.seq;
  d.source_time_ns = m.source_time_ns;
  for (int i = 0; i < 6; ++i) d.dx_leader_m_rad[i] = m.dx_leader_m_rad[i];
  d.gripper_position_ref_m = m.gripper_position_ref_m;
  return d;
}

d6dds_TeleopFeedback to_dds(const d6lcm::teleop_feedback_t &m, const std::string &session) {
  d6dds_TeleopFeedback d{};
  copy_session(d.session, session);
  d.seq = m.seq;
  d.source_time_ns = m.source_time_ns;
  for (int i = 0; i < 6; ++i) {
    d.wrench_ext_n_nm[i] = m.wrench_ext_n_nm[i];
    d.follower_tcp_pose_m_rad[i] = m.follower_tcp_pose_m_rad[i];
  }
  d.gripper_force_n = m.gripper_force_n;
  d.gripper_position_m = m.gripper_position_m;
  return d;
}

d6lcm::teleop_setpoint_t to_lcm(const d6dds_TeleopSetpoint &d) {
  d6lcm::teleop_setpoint_t m{};
  m.seq = d.seq;
  m.source_time_ns = d.source_time_ns;
  for (int i = 0; i < 6; ++i) m.dx_leader_m_rad[i] = d.dx_leader_m_rad[i];
  m.gripper_position_ref_m = d.gripper_position_ref_m;
  return m;
}

d6lcm::teleop_feedback_t to_lcm(const d6dds_TeleopFeedback &d) {
  d6lcm::teleop_feedback_t m{};
  m.seq = d.seq;
  m.source_time_ns = d.source_time_ns;
  for (int i = 0; i < 6; ++i) {
    m.wrench_ext_n_nm[i] = d.wrench_ext_n_nm[i];
    m.follower_tcp_pose_m_rad[i] = d.follower_tcp_pose_m_rad[i];
  }
  m.gripper_force_n = d.gripper_force_n;
  m.gripper_position_m = d.gripper_position_m;
  return m;
}

}  // namespace d6::teleop
