#pragma once
/// @file hand.hpp
/// Operator hand model: an impedance between a hand trajectory and the leader
/// TCP (the operator's arm is a spring–damper pulling the TCP towards where the
/// hand wants it), plus a piecewise-linear hand trajectory of waypoints.
#include <Eigen/Core>

#include <vector>

namespace d6sim {

using Vec6 = Eigen::Matrix<double, 6, 1>;

struct HandParams {
  double k_npm = 300.0;            ///< translational hand stiffness
  double b_nspm = 15.0;            ///< translational hand damping
  double k_rot_nm_per_rad = 1.0;   ///< rotational stiffness (holds the orientation)
  double b_rot_nms_per_rad = 0.05; ///< rotational damping
};

/// Wrench of the hand on the TCP, in G, at the TCP: K·(x_h − x) + B·(v_h − v);
/// rotation by the small-angle error of the XYZ Euler angles.
Vec6 hand_wrench(const HandParams &p, const Vec6 &hand_pose, const Vec6 &hand_rate, const Vec6 &tcp_pose,
                 const Vec6 &tcp_twist);

/// Piecewise-linear trajectory through (time, pose) waypoints; held at the ends.
class Trajectory {
 public:
  struct Waypoint {
    double t_s;
    Vec6 pose;
  };
  /// Waypoint times must be strictly increasing (throws std::invalid_argument).
  explicit Trajectory(std::vector<Waypoint> w);
  Vec6 pose(double t_s) const;
  Vec6 rate(double t_s) const;
  double duration_s() const { return w_.back().t_s; }

 private:
  std::vector<Waypoint> w_;
};

}  // namespace d6sim
