#pragma once
/// @file frames.hpp
/// Pose conventions at the Lite6 boundary. The controller speaks
/// [x y z (mm), roll pitch yaw (rad)] with roll/pitch/yaw about the fixed base
/// axes X, Y, Z in that order: R = Rz(yaw)·Ry(pitch)·Rx(roll). The project's
/// poses are [x y z (m), φ ϑ ψ (rad)] intrinsic XYZ: R = Rx(φ)·Ry(ϑ)·Rz(ψ)
/// (common/se3). Single-axis rotations read the same in both; combined ones do not.
#include <array>

namespace d6::lite6 {

/// Project pose (m, intrinsic XYZ) from a controller pose (mm, fixed-axis XYZ).
std::array<double, 6> project_pose(const std::array<double, 6> &lite6_mm_rad);
/// Controller pose (mm, fixed-axis XYZ) from a project pose (m, intrinsic XYZ).
std::array<double, 6> lite6_pose(const std::array<double, 6> &project_m_rad);

}  // namespace d6::lite6
