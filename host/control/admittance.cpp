#include "control/admittance.hpp"

#include <algorithm>
#include <cmath>

namespace d6 {
namespace control {

namespace {
// RK4 on φ̇ = J_XYZ(φ)⁻¹·ω, φ(0) = 0, over dt. False at a gimbal singularity.
bool euler_increment(const double w[3], double dt, double phi[3]) {
  double k[4][3], y[3];
  const double c[4] = {0.0, 0.5, 0.5, 1.0};
  for (int s = 0; s < 4; ++s) {
    for (int i = 0; i < 3; ++i) y[i] = s == 0 ? 0.0 : c[s] * dt * k[s - 1][i];
    if (se3_euler_rates_from_omega(y, w, SE3_GIMBAL_MIN_COS, k[s]) != SE3_OK) return false;
  }
  for (int i = 0; i < 3; ++i)
    phi[i] = dt / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
  return true;
}
}  // namespace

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

  // Increment in the TCP frame: forward Euler in translation; in orientation
  // the XYZ angles of the increment integrate φ̇ = J_XYZ(φ)⁻¹·ω from φ = 0 over
  // dt (classical RK4; ω constant over the step).
  Vec6 delta;
  const double w[3] = {twist_tcp_[3], twist_tcp_[4], twist_tcp_[5]};
  double phi[3] = {0.0, 0.0, 0.0};
  if (!euler_increment(w, dt_s, phi)) {
    for (int i = 0; i < 3; ++i) phi[i] = w[i] * dt_s;  // |ϑ| ≈ π/2 within one step: first order
  }
  for (int i = 0; i < 3; ++i) {
    delta[i] = twist_tcp_[i] * dt_s;
    delta[3 + i] = phi[i];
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
