#pragma once
/// @file interp.hpp
/// From armd's f_c targets (250 Hz) to the FR3's 1 kHz Cartesian pose
/// stream. The robot differentiates the commanded pose by backward Euler at
/// 1 ms and aborts a motion whose velocity, acceleration or jerk exceeds its
/// limits, so the commanded pose must never jump: a target step becomes a
/// jerk-limited approach. Translation and orientation are each a 3-vector
/// tracker (orientation as the rotation vector of R * R0^T, R0 the pose at
/// reset): a cascade position -> velocity -> acceleration whose commanded
/// velocity, acceleration and jerk are clamped in norm. The state is
/// integrated exactly as the robot differentiates it (a += j dt, v += a dt,
/// p += v dt), so the robot's finite differences equal v, a and j.
/// |a| <= a_max and |j| <= j_max hold by construction; |v| is held under
/// v_max by a velocity reference capped below it (the tests check all three).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace d6::fr3 {

struct AxisLimits {
  double v = 0, a = 0, j = 0;  ///< norm limits: m/s, m/s², m/s³ (rad for rotation)
};
struct MotionLimits {
  AxisLimits trans, rot;
};
/// The FR3's Cartesian pose generator limits (libfranka's table, less its 1e-3).
MotionLimits fr3_cartesian_limits();
/// The table scaled by `fraction` (0, 1]: the driver's margin.
MotionLimits scaled(const MotionLimits &l, double fraction);

class Vec3Tracker {
 public:
  Vec3Tracker() = default;
  Vec3Tracker(const AxisLimits &lim, double dt_s);
  void reset(const Eigen::Vector3d &p);
  /// One dt step towards `target`; returns the new position.
  const Eigen::Vector3d &step(const Eigen::Vector3d &target);
  const Eigen::Vector3d &p() const { return p_; }
  const Eigen::Vector3d &v() const { return v_; }
  const Eigen::Vector3d &a() const { return a_; }
  const Eigen::Vector3d &j() const { return j_; }

 private:
  AxisLimits lim_;
  double dt_ = 0.001, t_p_ = 0, t_v_ = 0, t_a_ = 0, a_dec_ = 0, v_ref_max_ = 0;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero(), a_ = Eigen::Vector3d::Zero(),
                  j_ = Eigen::Vector3d::Zero();
};

class PoseInterpolator {
 public:
  /// `limits` are the ones never to exceed (pass the table with the margin applied).
  explicit PoseInterpolator(const MotionLimits &limits, double dt_s = 0.001);
  /// Starts at rest at `pose` (also the target).
  void reset(const Eigen::Isometry3d &pose);
  /// False (target unchanged) when it is not finite or its rotation is not orthonormal.
  bool set_target(const Eigen::Isometry3d &target);
  /// One 1 ms step; returns the pose to command.
  Eigen::Isometry3d step();
  Eigen::Isometry3d pose() const;
  const Eigen::Isometry3d &target() const { return target_; }
  const Vec3Tracker &trans() const { return trans_; }
  const Vec3Tracker &rot() const { return rot_; }
  /// Twist of the commanded pose [v; omega] (omega in rotation-vector rates).
  Eigen::Matrix<double, 6, 1> twist() const;
  /// Distance to the target: max of |dp| (m) and |dphi| (rad).
  double distance() const;
  const MotionLimits &limits() const { return lim_; }

 private:
  Eigen::Vector3d target_phi() const;
  MotionLimits lim_;
  Vec3Tracker trans_, rot_;
  Eigen::Matrix3d r0_ = Eigen::Matrix3d::Identity();
  Eigen::Isometry3d target_ = Eigen::Isometry3d::Identity();
};

}  // namespace d6::fr3
