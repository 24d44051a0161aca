#include "world/hand.hpp"

#include <stdexcept>

namespace d6sim {

Vec6 hand_wrench(const HandParams &p, const Vec6 &hand_pose, const Vec6 &hand_rate, const Vec6 &tcp_pose,
                 const Vec6 &tcp_twist) {
  Vec6 w;
  w.head<3>() = p.k_npm * (hand_pose.head<3>() - tcp_pose.head<3>()) +
                p.b_nspm * (hand_rate.head<3>() - tcp_twist.head<3>());
  w.tail<3>() = p.k_rot_nm_per_rad * (hand_pose.tail<3>() - tcp_pose.tail<3>()) -
                p.b_rot_nms_per_rad * tcp_twist.tail<3>();
  return w;
}

Trajectory::Trajectory(std::vector<Waypoint> w) : w_(std::move(w)) {
  if (w_.empty()) throw std::invalid_argument("trajectory: no waypoints");
  for (size_t i = 1; i < w_.size(); ++i)
    if (!(w_[i].t_s > w_[i - 1].t_s)) throw std::invalid_argument("trajectory: times must increase");
}

Vec6 Trajectory::pose(double t) const {
  if (t <= w_.front().t_s) return w_.front().pose;
  for (size_t i = 1; i < w_.size(); ++i) {
    if (t <= w_[i].t_s) {
      const double a = (t - w_[i - 1].t_s) / (w_[i].t_s - w_[i - 1].t_s);
      return (1.0 - a) * w_[i - 1].pose + a * w_[i].pose;
    }
  }
  return w_.back().pose;
}

Vec6 Trajectory::rate(double t) const {
  for (size_t i = 1; i < w_.size(); ++i)
    if (t >= w_[i - 1].t_s && t < w_[i].t_s)
      return (w_[i].pose - w_[i - 1].pose) / (w_[i].t_s - w_[i - 1].t_s);
  return Vec6::Zero();
}

}  // namespace d6sim
