#include "control/follower.hpp"

#include <cmath>

namespace d6 {
namespace control {

const char *damping_on_name(DampingOn d) {
  switch (d) {
    case DampingOn::Velocity:
      return "velocity";
    case DampingOn::VelocityError:
      return "velocity_error";
  }
  return "?";
}

ParamError FollowerParams::validate() const {
  ParamError e = detail::check_nonnegative("stiffness", stiffness);
  if (!e.ok()) return e;
  if (!(e = detail::check_nonnegative("damping", damping)).ok()) return e;
  if (!(e = detail::check_nonnegative("tau_v_s", tau_v_s)).ok()) return e;
  if (!(e = detail::check_nonnegative("kp", kp)).ok()) return e;
  if (!(e = detail::check_nonnegative("ki", ki)).ok()) return e;
  if (!(e = detail::check_nonnegative("kd", kd)).ok()) return e;
  if (!(e = detail::check_positive("max_step", max_step)).ok()) return e;
  if (!(e = detail::check_nonnegative("integral_limit", integral_limit)).ok()) return e;
  if (!(e = detail::check_nonnegative("contact_wrench", contact_wrench)).ok()) return e;
  if (damping_on != DampingOn::Velocity && damping_on != DampingOn::VelocityError)
    return ParamError::bad("damping_on", "expected velocity or velocity_error");
  if (!(e = detail::check_positive("max_input_wrench", max_input_wrench)).ok()) return e;
  if (!(e = detail::check_positive("max_target_distance_m", max_target_distance_m)).ok()) return e;
  if (!(e = detail::check_positive("dt_max_s", dt_max_s)).ok()) return e;
  return detail::check_positive("rate_hz", rate_hz);
}

ParamError FollowerController::configure(const FollowerParams &p) {
  ParamError e = detail::check_configurable(state_);
  if (!e.ok()) return e;
  e = p.validate();
  if (!e.ok()) return e;
  PidParams pp;
  pp.kp = p.kp * kFollowerGainToSi;
  pp.ki = p.ki * (kFollowerGainToSi * (p.ki_per_step ? p.rate_hz : 1.0));
  pp.kd = p.kd * kFollowerGainToSi;
  pp.output_limit = p.max_step;
  pp.integral_limit = p.integral_limit;
  pp.derivative_tau_s = p.tau_v_s;
  Pid6 pid;
  e = pid.configure(pp);
  if (!e.ok()) return e;
  params_ = p;
  pid_ = pid;
  vel_filter_.set_tau(p.tau_v_s);
  state_ = Lifecycle::Inactive;
  return e;
}

bool FollowerController::activate(const FrameState &flange_measured,
                                  const FrameState &delta6_measured) {
  if (state_ == Lifecycle::Unconfigured) return false;
  if (!flange_measured.finite() || !delta6_measured.finite()) return false;
  const Vec6 x0 = pose_compose(flange_measured.pose, delta6_measured.pose);
  if (!all_finite(x0)) return false;
  tcp_pose_0_ = x0;
  held_target_ = x0;
  pid_.reset();
  vel_filter_.reset();
  prev_pose_error_.setZero();
  prev_tcp_pose_ = x0;
  have_prev_error_ = false;
  in_contact_ = false;
  for (Sent &h : history_) h = Sent{};  // seq_ keeps counting: old reports never match
  last_ = FollowerCommand{};
  last_.seq = seq_;
  last_.flange = FrameState::at(flange_measured.pose);
  last_.delta6_target = delta6_measured.pose;
  last_.tcp_pose = x0;
  last_.tcp_target = x0;
  state_ = Lifecycle::Active;
  return true;
}

void FollowerController::hold_with(Fault f) {
  if (last_.fault == Fault::None) last_.fault = f;
  last_.flange.stop();
  last_.increment.setZero();
}

const FollowerCommand &FollowerController::step(const FollowerInput &in, double dt_s) {
  if (detail::step_refused(state_, last_, dt_s, params_.dt_max_s,
                           [this](Fault f) { hold_with(f); })) {
    return last_;
  }
  const bool fresh = in.target_fresh;
  if (!in.flange.finite() || !in.delta6.finite() || !all_finite(in.wrench) ||
      (fresh && !all_finite(in.tcp_target))) {
    hold_with(Fault::NonFiniteInput);
    return last_;
  }
  for (int i = 0; i < 6; ++i) {
    if (std::fabs(in.wrench[i]) > params_.max_input_wrench[i]) {
      hold_with(Fault::InputOutOfRange);
      return last_;
    }
  }

  // Flange base for eq. 6: the report plus the increments sent after the
  // command it contains (outstanding), so that no commanded increment is lost.
  FrameState flange_base = in.flange;
  bool rebased = false;
  if (in.flange_command_seq != 0 && in.flange_command_seq < seq_) {
    const Sent &then = history_[in.flange_command_seq % kHistory];
    const Sent &now = history_[seq_ % kHistory];
    if (then.seq == in.flange_command_seq && now.seq == seq_) {
      flange_base.pose = pose_compose(in.flange.pose, pose_between(then.pose, now.pose));
      rebased = true;
    }
  }
  // Measured TCP state X = ᴳχ_M ⊕ ᴹχ_T.
  const FrameState tcp = compose(flange_base, in.delta6);
  const Vec6 target = fresh ? in.tcp_target : held_target_;
  if ((target.head<3>() - tcp.pose.head<3>()).norm() > params_.max_target_distance_m) {
    hold_with(Fault::InputOutOfRange);
    return last_;
  }
  if (fresh) held_target_ = target;

  // Impedance reference W_d = K ⊙ e_p + B ⊙ ĕ_v, e_p = "X − X_d" in the TCP frame.
  const Vec6 e_p = -pose_between(tcp.pose, target);
  Vec6 raw_v = Vec6::Zero();
  if (have_prev_error_) {
    raw_v = params_.damping_on == DampingOn::Velocity
                ? Vec6(pose_between(prev_tcp_pose_, tcp.pose) / dt_s)  // TCP motion (eq. 5)
                : Vec6((e_p - prev_pose_error_) / dt_s);              // pose-error rate
  }
  prev_pose_error_ = e_p;
  prev_tcp_pose_ = tcp.pose;
  have_prev_error_ = true;
  const Vec6 e_v = vel_filter_.step(raw_v, dt_s);
  const Vec6 w_d = params_.stiffness.cwiseProduct(e_p) + params_.damping.cwiseProduct(e_v);
  const Vec6 w_err = in.wrench - w_d;

  // PID → incremental pose Δ (TCP frame) → target Delta6 state ᴹχ̂_T = ᴹχ_T ⊕ Δ⁻¹.
  // Contact state (with hysteresis) gates the integral; losing contact clears it.
  bool any_on = false, any_above_off = false;
  for (int i = 0; i < 6; ++i) {
    const double a = std::fabs(in.wrench[i]), c = params_.contact_wrench[i];
    any_on = any_on || a >= c;
    any_above_off = any_above_off || a >= 0.5 * c;
  }
  const bool was_in_contact = in_contact_;
  in_contact_ = any_on || (in_contact_ && any_above_off);
  if (was_in_contact && !in_contact_) pid_.clear_integral();
  unsigned mask = 0;
  const Vec6 delta = pid_.step(w_err, dt_s, &mask, in_contact_);
  const Vec6 delta_inv = pose_between(delta, Vec6::Zero());
  FrameState target_d6;
  target_d6.pose = pose_compose(in.delta6.pose, delta_inv);
  target_d6.twist = in.delta6.twist;
  // Flange command, eq. 6: (ᴳχ_M ⊕ ᴹχ_T) ⊖ ᴹχ̂_T.
  FrameState flange = difference(tcp, target_d6);
  flange.accel.setZero();
  if (!flange.finite() || !all_finite(w_err) || !all_finite(delta)) {
    hold_with(Fault::NumericalFailure);
    return last_;
  }
  ++seq_;
  history_[seq_ % kHistory] = Sent{seq_, flange.pose};
  last_.seq = seq_;
  last_.flange_base = flange_base.pose;
  last_.flange_rebased = rebased;
  last_.in_contact = in_contact_;
  last_.flange = flange;
  last_.delta6_target = target_d6.pose;
  last_.tcp_pose = tcp.pose;
  last_.tcp_target = target;
  last_.pose_error = e_p;
  last_.velocity_error = e_v;
  last_.wrench_reference = w_d;
  last_.wrench_error = w_err;
  last_.increment = delta;
  last_.wrench_external = in.wrench;
  last_.saturated_mask = mask;
  last_.target_held = !fresh;
  return last_;
}

const FollowerCommand &FollowerController::deactivate() {
  if (state_ == Lifecycle::Active) state_ = Lifecycle::Inactive;
  last_.flange.stop();
  return last_;
}

}  // namespace control
}  // namespace d6
