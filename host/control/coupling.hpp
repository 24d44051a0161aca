#pragma once
/// @file coupling.hpp
/// Teleoperation coupling (paper Sec. IV-D): motion leader → follower,
/// haptic wrench follower → leader.
///
/// Motion. The leader sends its TCP motion relative to X^L_0, expressed in the
/// X^L_0 frame,
///   ΔX^L = vec_XYZ(T(X^L_0)⁻¹·T(X^L)),
/// and the follower applies it in its own initial TCP frame (eq. 8),
///   X^F_d = X^F_0 ⊕ ΔX^L = vec_XYZ(T(X^F_0)·T(ΔX^L)).
/// Convention note: the paper's eq. 7 prints T(X^L)⁻¹·T(X^L_0), which is the
/// inverse motion (the initial pose seen from the current one); composed by
/// eq. 8 it would move the follower *against* the leader. We use the
/// convention under which the follower moves with the leader: when the leader
/// moves +5 cm along its initial tool z and yaws +0.1 rad, so does the follower.
///
/// Haptics. The leader's reference is the wrench the follower exerts on its
/// environment, i.e. the reaction of the measured external wrench:
///   ᵀW^L_d = −ᵀW^F_ext.
/// With eq. 2 this makes the operator push with +3 N to hold the follower in a
/// 3 N contact (W^F_ext = −3 N): the paper's "F^F_ext and −F^L_hand near −3 N".
/// Both TCP frames correspond (the follower's TCP tracks X^F_0 ⊕ ΔX^L, the
/// leader's X^L_0 ⊕ ΔX^L), so the components map one to one.

#include "control/types.hpp"

namespace d6 {
namespace control {

/// ΔX^L = vec(T(X^L_0)⁻¹·T(X^L)): leader TCP motion since activation, in the X^L_0 frame.
Vec6 leader_increment(const Vec6 &leader_tcp_pose_0, const Vec6 &leader_tcp_pose);
/// X^F_d = X^F_0 ⊕ ΔX^L.
Vec6 follower_target(const Vec6 &follower_tcp_pose_0, const Vec6 &leader_increment);
/// ᵀW^L_d = −ᵀW^F_ext.
Vec6 haptic_reference(const Vec6 &follower_external_wrench);

}  // namespace control
}  // namespace d6
