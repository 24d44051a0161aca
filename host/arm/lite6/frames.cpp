#include "lite6/frames.hpp"

#include <cmath>

#include "se3/se3.h"

namespace d6::lite6 {

std::array<double, 6> project_pose(const std::array<double, 6> &l) {
  const double cr = std::cos(l[3]), sr = std::sin(l[3]);
  const double cp = std::cos(l[4]), sp = std::sin(l[4]);
  const double cy = std::cos(l[5]), sy = std::sin(l[5]);
  // R = Rz(yaw)·Ry(pitch)·Rx(roll)
  const double R[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                          {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                          {-sp, cp * sr, cp * cr}};
  double rpy[3];
  se3_rpy_from_rot(R, rpy);
  return {l[0] * 1e-3, l[1] * 1e-3, l[2] * 1e-3, rpy[0], rpy[1], rpy[2]};
}

std::array<double, 6> lite6_pose(const std::array<double, 6> &p) {
  double R[3][3];
  const double rpy[3] = {p[3], p[4], p[5]};
  se3_rot_from_rpy(rpy, R);
  const double s = std::fmax(-1.0, std::fmin(1.0, -R[2][0]));
  const double pitch = std::asin(s);
  double roll, yaw;
  if (std::fabs(std::cos(pitch)) > 1e-12) {
    roll = std::atan2(R[2][1], R[2][2]);
    yaw = std::atan2(R[1][0], R[0][0]);
  } else {  // gimbal lock: yaw absorbs the rotation about the common axis
    roll = 0.0;
    yaw = std::atan2(-R[0][1], R[1][1]);
  }
  return {p[0] * 1e3, p[1] * 1e3, p[2] * 1e3, roll, pitch, yaw};
}

}  // namespace d6::lite6
