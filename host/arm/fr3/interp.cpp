#include "arm/fr3/interp.hpp"

#include <algorithm>
#include <cmath>

namespace d6::fr3 {

namespace {
Eigen::Vector3d clamp_norm(const Eigen::Vector3d &x, double max) {
  double n = x.norm();
  return n > max ? Eigen::Vector3d(x * (max / n)) : x;
}
Eigen::Vector3d rotvec(const Eigen::Matrix3d &R) {
  Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}
Eigen::Matrix3d exp_rot(const Eigen::Vector3d &phi) {
  double n = phi.norm();
  if (n < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(n, phi / n).toRotationMatrix();
}
}  // namespace

MotionLimits fr3_cartesian_limits() {
  return MotionLimits{{3.0 - 1e-3, 9.0 - 1e-3, 4500.0 - 1e-3}, {2.5 - 1e-3, 17.0 - 1e-3, 8500.0 - 1e-3}};
}

MotionLimits scaled(const MotionLimits &l, double f) {
  auto s = [f](const AxisLimits &a) { return AxisLimits{a.v * f, a.a * f, a.j * f}; };
  return MotionLimits{s(l.trans), s(l.rot)};
}

Vec3Tracker::Vec3Tracker(const AxisLimits &lim, double dt_s) : lim_(lim), dt_(dt_s) {
  // Loop time constants, each ~4x the inner one: the acceleration loop is as
  // fast as the jerk limit lets it be (a full a_max swing in ~3 steps), the
  // velocity and position loops slower, so the cascade is well damped.
  t_a_ = std::max(3.0 * dt_, 2.0 * lim_.a / lim_.j);
  t_v_ = 4.0 * t_a_;
  t_p_ = 4.0 * t_v_;
  a_dec_ = 0.5 * lim_.a;      // braking profile: half the acceleration limit
  v_ref_max_ = 0.9 * lim_.v;  // the acceleration lag overshoots the reference slightly
}

void Vec3Tracker::reset(const Eigen::Vector3d &p) {
  p_ = p;
  v_.setZero();
  a_.setZero();
  j_.setZero();
}

const Eigen::Vector3d &Vec3Tracker::step(const Eigen::Vector3d &target) {
  Eigen::Vector3d e = target - p_;
  double d = e.norm();
  Eigen::Vector3d v_ref = Eigen::Vector3d::Zero();
  if (d > 0) {
    // Brake in time: the speed that stops in d at a_dec, counting the
    // distance covered while the acceleration loop catches up.
    double lag = t_v_ + t_a_;
    double s_brake = std::sqrt(a_dec_ * a_dec_ * lag * lag + 2.0 * a_dec_ * d) - a_dec_ * lag;
    double speed = std::min({v_ref_max_, d / t_p_, s_brake});
    v_ref = e * (speed / d);
  }
  Eigen::Vector3d a_ref = clamp_norm((v_ref - v_) / t_v_, lim_.a);
  j_ = clamp_norm((a_ref - a_) / t_a_, lim_.j);
  a_ += j_ * dt_;
  v_ += a_ * dt_;
  p_ += v_ * dt_;
  return p_;
}

namespace {
// The rotation tracker runs on rotation-vector coordinates; the robot
// differentiates rotation matrices. The two rates differ by the SO(3)
// Jacobian (|omega| <= |phi_dot|, but its rate of change adds to the
// acceleration and jerk the robot sees), so that tracker keeps 10% in hand.
AxisLimits rot_internal(const AxisLimits &l) { return AxisLimits{l.v * 0.9, l.a * 0.9, l.j * 0.9}; }
}  // namespace

PoseInterpolator::PoseInterpolator(const MotionLimits &limits, double dt_s)
    : lim_(limits), trans_(limits.trans, dt_s), rot_(rot_internal(limits.rot), dt_s) {}

void PoseInterpolator::reset(const Eigen::Isometry3d &pose) {
  r0_ = pose.linear();
  trans_.reset(pose.translation());
  rot_.reset(Eigen::Vector3d::Zero());
  target_ = pose;
}

bool PoseInterpolator::set_target(const Eigen::Isometry3d &target) {
  if (!target.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = target.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0) return false;
  target_ = target;
  return true;
}

Eigen::Vector3d PoseInterpolator::target_phi() const { return rotvec(target_.linear() * r0_.transpose()); }

Eigen::Isometry3d PoseInterpolator::step() {
  trans_.step(target_.translation());
  // The rotation vector is taken relative to R0. The same rotation is
  // (angle + 2 pi k) * axis for every k: take the one nearest the current
  // vector, so a target crossing the +-pi seam is not a 2 pi jump.
  Eigen::Vector3d phi_t = target_phi();
  double n = phi_t.norm();
  if (n > 1e-9) {
    Eigen::Vector3d axis = phi_t / n;
    double k0 = std::round((axis.dot(rot_.p()) - n) / (2.0 * M_PI));
    Eigen::Vector3d best = phi_t;
    for (double k = k0 - 1; k <= k0 + 1; k += 1) {
      Eigen::Vector3d c = axis * (n + 2.0 * M_PI * k);
      if ((c - rot_.p()).norm() < (best - rot_.p()).norm()) best = c;
    }
    phi_t = best;
  }
  rot_.step(phi_t);
  return pose();
}

Eigen::Isometry3d PoseInterpolator::pose() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = exp_rot(rot_.p()) * r0_;
  T.translation() = trans_.p();
  return T;
}

Eigen::Matrix<double, 6, 1> PoseInterpolator::twist() const {
  Eigen::Matrix<double, 6, 1> t;
  t << trans_.v(), rot_.v();
  return t;
}

double PoseInterpolator::distance() const {
  double dp = (target_.translation() - trans_.p()).norm();
  double dr = rotvec(target_.linear() * pose().linear().transpose()).norm();
  return std::max(dp, dr);
}

}  // namespace d6::fr3
