#include "control/coupling.hpp"

namespace d6 {
namespace control {

// ΔX^L = vec(T(X^L_0)⁻¹·T(X^L)). The paper's eq. 7 prints the inverse,
// T(X^L)⁻¹·T(X^L_0), which would move the follower against the leader.
Vec6 leader_increment(const Vec6 &leader_tcp_pose_0, const Vec6 &leader_tcp_pose) {
  return pose_between(leader_tcp_pose_0, leader_tcp_pose);
}

Vec6 follower_target(const Vec6 &follower_tcp_pose_0, const Vec6 &leader_increment) {
  return pose_compose(follower_tcp_pose_0, leader_increment);
}

Vec6 haptic_reference(const Vec6 &follower_external_wrench) {
  return -follower_external_wrench;
}

}  // namespace control
}  // namespace d6
