#include "control/pid.hpp"

#include <algorithm>
#include <cmath>

namespace d6 {
namespace control {

const Vec6 &LowPass6::step(const Vec6 &x, double dt_s) {
  if (!primed_ || tau_s_ <= 0.0) {
    y_ = x;
    primed_ = true;
    return y_;
  }
  const double a = dt_s / (tau_s_ + dt_s);
  y_ += a * (x - y_);
  return y_;
}

ParamError PidParams::validate() const {
  ParamError e = detail::check_nonnegative("kp", kp);
  if (!e.ok()) return e;
  if (!(e = detail::check_nonnegative("ki", ki)).ok()) return e;
  if (!(e = detail::check_nonnegative("kd", kd)).ok()) return e;
  if (!(e = detail::check_positive("output_limit", output_limit)).ok()) return e;
  if (!(e = detail::check_nonnegative("integral_limit", integral_limit)).ok()) return e;
  return detail::check_nonnegative("derivative_tau_s", derivative_tau_s);
}

ParamError Pid6::configure(const PidParams &p) {
  ParamError e = p.validate();
  if (!e.ok()) return e;
  params_ = p;
  dfilt_.set_tau(p.derivative_tau_s);
  reset();
  return e;
}

void Pid6::reset() {
  integral_.setZero();
  prev_error_.setZero();
  u_.setZero();
  dfilt_.reset();
  primed_ = false;
}

const Vec6 &Pid6::step(const Vec6 &error, double dt_s, unsigned *saturated_mask, bool integrate) {
  Vec6 deriv = Vec6::Zero();
  if (primed_) deriv = (error - prev_error_) / dt_s;
  const Vec6 &d = dfilt_.step(deriv, dt_s);
  prev_error_ = error;
  primed_ = true;

  unsigned mask = 0;
  for (int i = 0; i < 6; ++i) {
    const double ki = params_.ki[i];
    const double lim = params_.output_limit[i];
    const double pd = params_.kp[i] * error[i] + params_.kd[i] * d[i];
    double integ = integral_[i];
    if (ki > 0.0 && integrate) {
      double cand = integ + error[i] * dt_s;
      const double ilim = params_.integral_limit[i] / ki;
      cand = std::clamp(cand, -ilim, ilim);
      const double u_cand = pd + ki * cand;
      // Conditional integration: integrate only up to the point where the
      // output reaches its limit, never beyond; error that drives the output
      // back out of saturation is always integrated.
      if (u_cand > lim && cand > integ)
        integ = std::max(integ, (lim - pd) / ki);
      else if (u_cand < -lim && cand < integ)
        integ = std::min(integ, (-lim - pd) / ki);
      else
        integ = cand;
    }
    integral_[i] = integ;
    double u = pd + ki * integ;
    if (u > lim) {
      u = lim;
      mask |= 1u << i;
    } else if (u < -lim) {
      u = -lim;
      mask |= 1u << i;
    }
    u_[i] = u;
  }
  if (saturated_mask) *saturated_mask = mask;
  return u_;
}

}  // namespace control
}  // namespace d6
