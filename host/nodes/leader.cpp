#include "nodes/leader.hpp"

#include <algorithm>
#include <cmath>

#include "nodes/common.hpp"

namespace d6 {
namespace nodes {

control::ParamError LeaderNodeParams::validate() const {
  const control::ParamError e = controller.validate();
  if (!e.ok()) return control::ParamError::bad("controller." + e.parameter, e.reason);
  const std::string t = timing.invalid_field();
  if (!t.empty()) return control::ParamError::bad("timing." + t, "must be finite and > 0 (teleop_max_age_s: >= 0)");
  if (const control::ParamError w = control::detail::check_positive("max_feedback_wrench", max_feedback_wrench); !w.ok())
    return w;
  return control::detail::check_positive("gripper_max_force_n", gripper_max_force_n);
}

control::ParamError LeaderNode::configure(const LeaderNodeParams &p) {
  const control::ParamError e = p.validate();
  if (!e.ok()) return e;
  const control::ParamError c = ctl_.configure(p.controller);
  if (!c.ok()) return control::ParamError::bad("controller." + c.parameter, c.reason);
  params_ = p;
  fb_.set_params(p.timing.teleop);
  return control::ParamError::none();
}

bool LeaderNode::activate(const ArmState &arm, const SensorSample &sensor) {
  if (!arm.present || !sensor.present || !sensor.valid) return false;
  if (!ctl_.activate(arm.flange, control::FrameState::at(sensor.pose_tcp))) return false;
  last_pose_ = ctl_.last().flange.pose;
  return true;
}

Offer LeaderNode::offer_feedback(const TeleopFeedback &m, std::int64_t arrival_ns) {
  const bool finite = geometry::all_finite(m.follower_tcp_pose) && std::isfinite(m.gripper_force_n) &&
                      std::isfinite(m.gripper_position_m);
  if (m.seq == 0 || !finite || !detail::within(m.wrench_ext, params_.max_feedback_wrench) ||
      !(std::fabs(m.gripper_force_n) <= 10.0 * params_.gripper_max_force_n)) {
    ++counters_.teleop_invalid;
    return Offer::Invalid;
  }
  if (detail::sender_restarted(fb_, m.seq, m.source_time_ns, arrival_ns)) fb_.restart_sequence();
  if (detail::too_old(m.source_time_ns, arrival_ns, params_.timing) ||
      !fb_.offer(m, m.seq, m.source_time_ns, arrival_ns)) {
    ++counters_.teleop_late;
    return Offer::Late;
  }
  ++counters_.teleop_received;
  return Offer::Accepted;
}

const LeaderNodeOutput &LeaderNode::step(const LeaderNodeInputs &in, std::int64_t now_ns) {
  ++counters_.steps;
  out_.arm.send = false;
  out_.gripper.send = false;
  const Hold h = detail::input_hold(in.arm, in.sensor, params_.timing, now_ns);
  if (!active() && (h != Hold::None || !activate(in.arm, in.sensor))) {
    out_.hold = h == Hold::NoArmState ? Hold::NoArmState : Hold::NotActive;
    out_.active = false;
    out_.reference_fresh = false;
    return out_;
  }
  out_.active = true;
  const control::WatchdogStatus ws = fb_.poll(now_ns);
  counters_.teleop_timeouts = fb_.timeouts();
  out_.reference_fresh = ws.fresh;
  if (h != Hold::None) {
    // Inputs not usable: the controller does not integrate; the last command is sent again.
    out_.hold = h;
    detail::count_hold(h, counters_);
    ++counters_.holds;
  } else {
    control::LeaderInput li;
    li.wrench_hand = in.sensor.wrench_tcp;
    li.wrench_reference = control::haptic_reference(fb_.value().wrench_ext);
    li.reference_fresh = ws.fresh;
    const control::LeaderCommand &cmd = ctl_.step(li, params_.timing.dt_s);
    ++counters_.controller_steps;
    if (!cmd.ok()) ++counters_.controller_faults;
    out_.hold = cmd.ok() ? Hold::None : Hold::ControllerFault;
    last_pose_ = cmd.flange.pose;
  }
  out_.arm.send = true;
  out_.arm.seq = ++seq_;
  out_.arm.flange_pose = last_pose_;
  ++counters_.commands;
  // The handle renders the follower's grip force ς as ς̂ (zero when the feedback is stale).
  if (detail::gripper_fresh(in.gripper, params_.timing, now_ns)) {
    out_.gripper.send = true;
    out_.gripper.seq = ++gripper_seq_;
    out_.gripper.mode = GripperCommandOut::Mode::Force;
    const double f = ws.fresh ? fb_.value().gripper_force_n : 0.0;
    out_.gripper.force_target_n = std::clamp(f, -params_.gripper_max_force_n, params_.gripper_max_force_n);
    out_.gripper.force_limit_n = params_.gripper_max_force_n;
    out_.gripper.position_target_m = in.gripper.position_m;
  }
  return out_;
}

std::optional<TeleopSetpoint> LeaderNode::setpoint(const LeaderNodeInputs &in, std::int64_t now_ns) {
  if (!active() || detail::input_hold(in.arm, in.sensor, params_.timing, now_ns) != Hold::None) return std::nullopt;
  TeleopSetpoint m;
  m.seq = ++setpoint_seq_;
  m.source_time_ns = now_ns;
  m.dx_leader = control::leader_increment(ctl_.tcp_pose_0(), geometry::pose_compose(in.arm.flange.pose, in.sensor.pose_tcp));
  m.gripper_valid = detail::gripper_fresh(in.gripper, params_.timing, now_ns);
  m.gripper_position_ref_m = m.gripper_valid ? in.gripper.position_m : 0.0;
  ++counters_.teleop_sent;
  return m;
}

}  // namespace nodes
}  // namespace d6
