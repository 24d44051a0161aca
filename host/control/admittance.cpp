#include "control/admittance.hpp"

#include <algorithm>
#include <cmath>

namespace d6 {
namespace control {

ParamError AdmittanceParams::validate() const {
  ParamError e = detail::check_positive("damping", damping);
  if (!e.ok()) return e;
  return detail::check_positive("max_twist", max_twist);
}

ParamError Admittance::configure(const AdmittanceParams &p) {
  ParamError e = p.validate();
  if (e.ok()) params_ = p;
  return e;
}

void Admittance::reset(const Vec6 &tcp_pose_0) {
  desired_ = FrameState::at(tcp_pose_0);
  twist_tcp_.setZero();
}

const FrameState &Admittance::step(const Vec6 &wrench_error, double dt_s, bool *twist_clamped) {
  bool clamped = false;
  for (int i = 0; i < 6; ++i) {
    double v = wrench_error[i] / params_.damping[i];
    const double lim = params_.max_twist[i];
    if (v > lim) {
      v = lim;
      clamped = true;
    } else if (v < -lim) {
      v = -lim;
      clamped = true;
    }
    twist_tcp_[i] = v;
  }
  if (twist_clamped) *twist_clamped = clamped;

  // Increment in the TCP frame: forward Euler in translation; orientation by
  // the Euler-rate Jacobian at the midpoint of the increment's Euler path.
  Vec6 delta;
  const double w[3] = {twist_tcp_[3], twist_tcp_[4], twist_tcp_[5]};
  const double mid[3] = {0.5 * w[0] * dt_s, 0.5 * w[1] * dt_s, 0.5 * w[2] * dt_s};
  double rates[3];
  if (se3_euler_rates_from_omega(mid, w, SE3_GIMBAL_MIN_COS, rates) != SE3_OK) {
    rates[0] = w[0];
    rates[1] = w[1];
    rates[2] = w[2];
  }
  for (int i = 0; i < 3; ++i) {
    delta[i] = twist_tcp_[i] * dt_s;
    delta[3 + i] = rates[i] * dt_s;
  }
  desired_.pose = pose_compose(desired_.pose, delta);

  // Twist of the desired TCP in G: body twist rotated by R_d.
  double R[3][3];
  const double rpy[3] = {desired_.pose[3], desired_.pose[4], desired_.pose[5]};
  se3_rot_from_rpy(rpy, R);
  for (int r = 0; r < 3; ++r) {
    double v = 0.0, om = 0.0;
    for (int c = 0; c < 3; ++c) {
      v += R[r][c] * twist_tcp_[c];
      om += R[r][c] * twist_tcp_[3 + c];
    }
    desired_.twist[r] = v;
    desired_.twist[3 + r] = om;
  }
  desired_.accel.setZero();
  return desired_;
}

}  // namespace control
}  // namespace d6
