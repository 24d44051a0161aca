#include "nodes/follower.hpp"

#include <algorithm>
#include <cmath>

#include "nodes/common.hpp"

namespace d6 {
namespace nodes {

control::ParamError FollowerNodeParams::validate() const {
  const control::ParamError e = controller.validate();
  if (!e.ok()) return control::ParamError::bad("controller." + e.parameter, e.reason);
  const std::string t = timing.invalid_field();
  if (!t.empty()) return control::ParamError::bad("timing." + t, "must be finite and > 0 (teleop_max_age_s: >= 0)");
  if (const control::ParamError m = control::detail::check_positive("max_increment", max_increment); !m.ok()) return m;
  if (const control::ParamError g = control::detail::check_positive("gripper_max_opening_m", gripper_max_opening_m);
      !g.ok())
    return g;
  return control::detail::check_positive("gripper_force_limit_n", gripper_force_limit_n);
}

control::ParamError FollowerNode::configure(const FollowerNodeParams &p) {
  const control::ParamError e = p.validate();
  if (!e.ok()) return e;
  const control::ParamError c = ctl_.configure(p.controller);
  if (!c.ok()) return control::ParamError::bad("controller." + c.parameter, c.reason);
  params_ = p;
  sp_.set_params(p.timing.teleop);
  return control::ParamError::none();
}

bool FollowerNode::activate(const ArmState &arm, const SensorSample &sensor) {
  if (!arm.present || !sensor.present || !sensor.valid) return false;
  return ctl_.activate(arm.flange, control::FrameState::at(sensor.pose_tcp));
}

Offer FollowerNode::offer_setpoint(const TeleopSetpoint &m, std::int64_t arrival_ns) {
  const bool gripper_ok = !m.gripper_valid || (std::isfinite(m.gripper_position_ref_m) &&
                                               std::fabs(m.gripper_position_ref_m) <= 10.0 * params_.gripper_max_opening_m);
  if (m.seq == 0 || !detail::within(m.dx_leader, params_.max_increment) || !gripper_ok) {
    ++counters_.teleop_invalid;
    return Offer::Invalid;
  }
  if (detail::sender_restarted(sp_, m.seq, m.source_time_ns, arrival_ns)) sp_.restart_sequence();
  if (detail::too_old(m.source_time_ns, arrival_ns, params_.timing) ||
      !sp_.offer(m, m.seq, m.source_time_ns, arrival_ns)) {
    ++counters_.teleop_late;
    return Offer::Late;
  }
  ++counters_.teleop_received;
  if (m.gripper_valid) {
    have_gripper_ref_ = true;
    gripper_ref_m_ = std::clamp(m.gripper_position_ref_m, 0.0, params_.gripper_max_opening_m);
  }
  return Offer::Accepted;
}

std::uint64_t FollowerNode::controller_seq_of(std::uint64_t node_seq) const {
  if (node_seq == 0) return 0;
  const SeqPair &p = seq_map_[node_seq % kSeqMap];
  return p.node == node_seq ? p.controller : 0;  // unknown: the report is used as it is
}

std::uint64_t FollowerNode::emit(const Vec6 &pose, std::uint64_t controller_seq) {
  ++seq_;
  seq_map_[seq_ % kSeqMap] = SeqPair{seq_, controller_seq};
  out_.arm.send = true;
  out_.arm.seq = seq_;
  out_.arm.flange_pose = pose;
  ++counters_.commands;
  return seq_;
}

const FollowerNodeOutput &FollowerNode::step(const FollowerNodeInputs &in, std::int64_t now_ns) {
  ++counters_.steps;
  out_.arm.send = false;
  out_.gripper.send = false;
  const Hold h = detail::input_hold(in.arm, in.sensor, params_.timing, now_ns);
  if (!active() && (h != Hold::None || !activate(in.arm, in.sensor))) {
    out_.hold = h == Hold::NoArmState ? Hold::NoArmState : Hold::NotActive;
    out_.active = false;
    out_.target_fresh = false;
    return out_;
  }
  out_.active = true;
  const control::WatchdogStatus ws = sp_.poll(now_ns);
  counters_.teleop_timeouts = sp_.timeouts();
  out_.target_fresh = in.local_target ? true : ws.fresh;
  if (h != Hold::None) {
    out_.hold = h;
    detail::count_hold(h, counters_);
    ++counters_.holds;
    // The last command again (after activation: the measured flange pose), as a new command.
    emit(ctl_.last().flange.pose, ctl_.last().seq);
  } else {
    control::FollowerInput fi;
    fi.flange = in.arm.flange;
    fi.flange_command_seq = controller_seq_of(in.arm.command_seq_applied);
    fi.delta6 = control::FrameState::at(in.sensor.pose_tcp);
    fi.wrench = in.sensor.wrench_tcp;
    if (in.local_target) {
      fi.tcp_target = *in.local_target;
      fi.target_fresh = true;
    } else {
      fi.tcp_target = control::follower_target(ctl_.tcp_pose_0(), sp_.value().dx_leader);
      fi.target_fresh = ws.fresh;
    }
    const control::FollowerCommand &cmd = ctl_.step(fi, params_.timing.dt_s);
    ++counters_.controller_steps;
    if (!cmd.ok()) ++counters_.controller_faults;
    out_.hold = cmd.ok() ? Hold::None : Hold::ControllerFault;
    wrench_ext_ = cmd.wrench_external;
    emit(cmd.flange.pose, cmd.seq);
  }
  // δ̂: the operator's opening, held while the stream is stale.
  if (have_gripper_ref_ && detail::gripper_fresh(in.gripper, params_.timing, now_ns)) {
    out_.gripper.send = true;
    out_.gripper.seq = ++gripper_seq_;
    out_.gripper.mode = GripperCommandOut::Mode::Position;
    out_.gripper.position_target_m = gripper_ref_m_;
    out_.gripper.force_limit_n = params_.gripper_force_limit_n;
    out_.gripper.force_target_n = 0.0;
  }
  return out_;
}

std::optional<TeleopFeedback> FollowerNode::feedback(const FollowerNodeInputs &in, std::int64_t now_ns) {
  if (!active() || detail::input_hold(in.arm, in.sensor, params_.timing, now_ns) != Hold::None) return std::nullopt;
  TeleopFeedback m;
  m.seq = ++feedback_seq_;
  m.source_time_ns = now_ns;
  m.wrench_ext = wrench_ext_;
  m.follower_tcp_pose = geometry::pose_compose(in.arm.flange.pose, in.sensor.pose_tcp);
  if (detail::gripper_fresh(in.gripper, params_.timing, now_ns)) {
    m.gripper_force_n = in.gripper.force_n;
    m.gripper_position_m = in.gripper.position_m;
  }
  ++counters_.teleop_sent;
  return m;
}

}  // namespace nodes
}  // namespace d6
