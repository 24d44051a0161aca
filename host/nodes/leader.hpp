#pragma once
/// @file leader.hpp
/// The leader node: the leader side's application wiring around the
/// admittance controller (control/leader.hpp), as a pure step function. It
/// takes the latest local samples (Delta6, arm state, gripper handle) and the
/// received teleop feedback, and returns the arm command, the gripper command
/// and the teleop setpoint to send. No I/O, no clock: time is passed in.
///
/// Per step (f^L_admt):
///   - no arm state yet → no command (NoArmState); before activation, the
///     first step with a fresh arm state and a fresh valid sample activates
///     the controller (X^L_0 = flange ⊕ Delta6), else no command (NotActive);
///   - a stale or faulted arm state, a missing, stale or invalid sensor
///     sample → the controller does not run and the last command is sent
///     again (hold): an invalid sample moves nothing;
///   - otherwise the controller steps on W^L_hand and the haptic reference
///     ᵀW^L_d = −W^F_ext of the held feedback, zeroed when the teleop
///     watchdog says it is stale.
/// Gripper (paper): the handle renders the follower's grip force ς as the
/// force reference ς̂ (MODE_FORCE; zero when the feedback is stale); its
/// position δ goes out in the setpoint as the follower's reference.
#include <optional>

#include "control/coupling.hpp"
#include "control/leader.hpp"
#include "nodes/inputs.hpp"

namespace d6 {
namespace nodes {

struct LeaderNodeParams {
  control::LeaderParams controller{};
  NodeTiming timing{};
  /// Feedback wrenches beyond this per-axis magnitude are invalid (N, N·m).
  Vec6 max_feedback_wrench = geometry::vec6(60.0, 60.0, 60.0, 2.0, 2.0, 2.0);
  /// Largest grip force reference rendered on the handle, N (> 0); larger
  /// feedback forces are invalid beyond 10× this.
  double gripper_max_force_n = 20.0;
  /// Ok, or the first offending field ("controller.…", "timing.…", ...).
  control::ParamError validate() const;
};

struct LeaderNodeInputs {
  SensorSample sensor;
  ArmState arm;
  GripperState gripper;
};

struct LeaderNodeOutput {
  ArmCommandOut arm;
  GripperCommandOut gripper;
  Hold hold = Hold::NoArmState;
  bool reference_fresh = false;  ///< the haptic reference was fresh this step
  bool active = false;
};

class LeaderNode {
 public:
  control::ParamError configure(const LeaderNodeParams &p);
  /// Activates the controller on these inputs (X^L_0); false if not usable.
  bool activate(const ArmState &arm, const SensorSample &sensor);
  bool active() const { return ctl_.state() == control::Lifecycle::Active; }

  /// A received TELEOP_FEEDBACK with its local arrival time: validated, then
  /// offered to the latest-sample hold. Dropped messages are counted.
  Offer offer_feedback(const TeleopFeedback &m, std::int64_t arrival_ns);
  /// One control step at now_ns (f^L_admt).
  const LeaderNodeOutput &step(const LeaderNodeInputs &in, std::int64_t now_ns);
  /// The setpoint to send at now_ns (f_tele): ΔX^L of the measured TCP
  /// (flange ⊕ Delta6) and the handle's δ; nullopt while not active or when
  /// the arm state or the sensor sample is not usable (the follower then
  /// holds on its watchdog).
  std::optional<TeleopSetpoint> setpoint(const LeaderNodeInputs &in, std::int64_t now_ns);

  const NodeCounters &counters() const { return counters_; }
  const LeaderNodeParams &params() const { return params_; }
  control::LeaderController &controller() { return ctl_; }
  const control::LeaderController &controller() const { return ctl_; }
  /// The held W^F_ext (zero before the first message).
  const Vec6 &feedback_wrench_held() const { return fb_.value().wrench_ext; }
  const control::LatestSampleHold<TeleopFeedback> &feedback() const { return fb_; }
  const LeaderNodeOutput &last() const { return out_; }

 private:
  LeaderNodeParams params_{};
  control::LeaderController ctl_{};
  control::LatestSampleHold<TeleopFeedback> fb_{};
  NodeCounters counters_{};
  LeaderNodeOutput out_{};
  Vec6 last_pose_ = Vec6::Zero();
  std::uint64_t seq_ = 0, gripper_seq_ = 0, setpoint_seq_ = 0;
};

}  // namespace nodes
}  // namespace d6
