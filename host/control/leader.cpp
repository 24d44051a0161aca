#include "control/leader.hpp"

#include <cmath>

namespace d6 {
namespace control {

namespace {
ParamError prefixed(const char *prefix, ParamError e) {
  if (!e.ok()) e.parameter = std::string(prefix) + e.parameter;
  return e;
}
}  // namespace

ParamError LeaderParams::validate() const {
  ParamError e = prefixed("admittance.", admittance.validate());
  if (!e.ok()) return e;
  e = prefixed("notch.", notch.validate());
  if (!e.ok()) return e;
  e = prefixed("render.", render.validate());
  if (!e.ok()) return e;
  e = detail::check_positive("max_input_wrench", max_input_wrench);
  if (!e.ok()) return e;
  return detail::check_positive("dt_max_s", dt_max_s);
}

ParamError LeaderController::configure(const LeaderParams &p) {
  ParamError e = detail::check_configurable(state_);
  if (!e.ok()) return e;
  e = p.validate();
  if (!e.ok()) return e;
  Notch6 notch;
  Admittance adm;
  InverseForceMap render;
  if (!(e = prefixed("notch.", notch.configure(p.notch))).ok()) return e;
  if (!(e = prefixed("admittance.", adm.configure(p.admittance))).ok()) return e;
  if (!(e = prefixed("render.", render.configure(p.render))).ok()) return e;
  params_ = p;
  notch_ = notch;
  admittance_ = adm;
  render_ = render;
  state_ = Lifecycle::Inactive;
  return e;
}

bool LeaderController::activate(const FrameState &flange_measured,
                                const FrameState &delta6_measured) {
  if (state_ == Lifecycle::Unconfigured) return false;
  if (!flange_measured.finite() || !delta6_measured.finite()) return false;
  tcp_pose_0_ = pose_compose(flange_measured.pose, delta6_measured.pose);
  if (!all_finite(tcp_pose_0_)) return false;
  notch_.reset();
  admittance_.reset(tcp_pose_0_);
  render_.reset();
  last_ = LeaderCommand{};
  last_.tcp_desired = admittance_.desired();
  const RenderTarget &rt = render_.last();
  last_.delta6_target = rt.delta6_pose;
  last_.delta6_theta_rad = rt.theta_rad;
  last_.flange = difference(last_.tcp_desired, FrameState::at(rt.delta6_pose));
  last_.flange.stop();
  state_ = Lifecycle::Active;
  return true;
}

void LeaderController::hold_with(Fault f) {
  if (last_.fault == Fault::None) last_.fault = f;
  last_.flange.stop();
  last_.tcp_desired.stop();
}

const LeaderCommand &LeaderController::step(const LeaderInput &in, double dt_s) {
  if (detail::step_refused(state_, last_, dt_s, params_.dt_max_s,
                           [this](Fault f) { hold_with(f); })) {
    return last_;
  }
  const bool use_ref = in.reference_fresh;
  if (!all_finite(in.wrench_hand) || (use_ref && !all_finite(in.wrench_reference))) {
    hold_with(Fault::NonFiniteInput);
    return last_;
  }
  for (int i = 0; i < 6; ++i) {
    if (std::fabs(in.wrench_hand[i]) > params_.max_input_wrench[i] ||
        (use_ref && std::fabs(in.wrench_reference[i]) > params_.max_input_wrench[i])) {
      hold_with(Fault::InputOutOfRange);
      return last_;
    }
  }

  // 1. haptic reference: fallback to zero when stale, then the 6-D notch.
  const Vec6 ref = use_ref ? in.wrench_reference : Vec6::Zero();
  const Vec6 filtered = notch_.step(ref);
  // 2. admittance, eq. 2, against the full filtered reference: beyond what
  //    the Delta6 can render, the arm's admittance motion still conveys it.
  bool clamped = false;
  const FrameState &xd = admittance_.step(in.wrench_hand - filtered, dt_s, &clamped);
  // 3. inverse force mapping (saturated to the render range, warm-started).
  const RenderTarget &rt = render_.solve(filtered);
  // 4. flange command χ̂_M = χ_d ⊖ χ̂_T (target Delta6 state at rest).
  FrameState flange = difference(xd, FrameState::at(rt.delta6_pose));
  if (!flange.finite() || !xd.finite()) {
    hold_with(Fault::NumericalFailure);
    return last_;
  }
  last_.flange = flange;
  last_.tcp_desired = xd;
  last_.delta6_target = rt.delta6_pose;
  last_.delta6_theta_rad = rt.theta_rad;
  last_.reference_filtered = filtered;
  last_.wrench_rendered = rt.wrench_rendered;
  last_.reference_zeroed = !use_ref;
  last_.render_saturated = rt.saturated;
  last_.render_held = rt.held;
  last_.twist_clamped = clamped;
  return last_;
}

const LeaderCommand &LeaderController::deactivate() {
  if (state_ == Lifecycle::Active) state_ = Lifecycle::Inactive;
  last_.flange.stop();
  return last_;
}

}  // namespace control
}  // namespace d6
