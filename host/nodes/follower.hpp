#pragma once
/// @file follower.hpp
/// The follower node: the follower side's application wiring around the
/// impedance controller (control/follower.hpp), as a pure step function. It
/// takes the latest local samples (Delta6, arm state, gripper) and the
/// received teleop setpoints, and returns the arm command, the gripper
/// command and the teleop feedback to send. No I/O, no clock.
///
/// Per step (f^F_impd): the same input rules as the leader node (no arm
/// state → no command; stale/faulted arm state, missing/stale/invalid sample
/// → hold the last command); otherwise the controller steps towards
/// X^F_d = X^F_0 ⊕ ΔX^L of the held setpoint, holding its last fresh target
/// when the teleop watchdog says the stream is stale.
///
/// Command sequence numbers: the node numbers its arm commands itself (a
/// held command is a new command at the old pose) and maps the arm's
/// `command_seq_applied` back to the controller's own command numbers for
/// eq. 6's rebasing.
///
/// Gripper (paper): the follower writes the position reference δ̂ (MODE_POSITION,
/// with a force limit) from the setpoint's δ and reads the grip force ς, sent
/// back in the feedback.
#include <optional>

#include "control/coupling.hpp"
#include "control/follower.hpp"
#include "nodes/inputs.hpp"

namespace d6 {
namespace nodes {

struct FollowerNodeParams {
  control::FollowerParams controller{};
  NodeTiming timing{};
  /// ΔX^L beyond this per-axis magnitude is invalid: m (x y z), rad (roll pitch yaw).
  Vec6 max_increment = geometry::vec6(1.0, 1.0, 1.0, 3.15, 3.15, 3.15);
  /// The gripper's opening range: references are clamped to [0, max], m (> 0);
  /// beyond 10× it they are invalid.
  double gripper_max_opening_m = 0.08;
  /// Squeeze limit sent with every position command, N (> 0).
  double gripper_force_limit_n = 20.0;
  control::ParamError validate() const;
};

struct FollowerNodeInputs {
  SensorSample sensor;
  ArmState arm;
  GripperState gripper;
  /// When set, X^F_d given locally instead of the teleop stream (always fresh).
  std::optional<Vec6> local_target;
};

struct FollowerNodeOutput {
  ArmCommandOut arm;
  GripperCommandOut gripper;
  Hold hold = Hold::NoArmState;
  bool target_fresh = false;
  bool active = false;
};

class FollowerNode {
 public:
  control::ParamError configure(const FollowerNodeParams &p);
  bool activate(const ArmState &arm, const SensorSample &sensor);
  bool active() const { return ctl_.state() == control::Lifecycle::Active; }

  /// A received TELEOP_SETPOINT with its local arrival time: validated, then
  /// offered to the latest-sample hold; dropped messages are counted.
  Offer offer_setpoint(const TeleopSetpoint &m, std::int64_t arrival_ns);
  const FollowerNodeOutput &step(const FollowerNodeInputs &in, std::int64_t now_ns);
  /// The feedback to send at now_ns (f_tele): W^F_ext of the last step, the
  /// TCP pose, the gripper; nullopt while not active or when the sensor
  /// sample or arm state is not usable (the leader's watchdog then zeroes its
  /// reference).
  std::optional<TeleopFeedback> feedback(const FollowerNodeInputs &in, std::int64_t now_ns);

  const NodeCounters &counters() const { return counters_; }
  const FollowerNodeParams &params() const { return params_; }
  control::FollowerController &controller() { return ctl_; }
  const control::FollowerController &controller() const { return ctl_; }
  /// The held ΔX^L (zero before the first message).
  const Vec6 &increment_held() const { return sp_.value().dx_leader; }
  const control::LatestSampleHold<TeleopSetpoint> &setpoints() const { return sp_; }
  /// W^F_ext of the last controller step (zero before).
  const Vec6 &wrench_external() const { return wrench_ext_; }
  const FollowerNodeOutput &last() const { return out_; }

 private:
  std::uint64_t controller_seq_of(std::uint64_t node_seq) const;
  std::uint64_t emit(const Vec6 &pose, std::uint64_t controller_seq);

  FollowerNodeParams params_{};
  control::FollowerController ctl_{};
  control::LatestSampleHold<TeleopSetpoint> sp_{};
  NodeCounters counters_{};
  FollowerNodeOutput out_{};
  Vec6 wrench_ext_ = Vec6::Zero();
  bool have_gripper_ref_ = false;
  double gripper_ref_m_ = 0.0;
  static constexpr std::size_t kSeqMap = 256;  ///< > the controller's 32-command history
  struct SeqPair {
    std::uint64_t node = 0, controller = 0;
  };
  SeqPair seq_map_[kSeqMap]{};
  std::uint64_t seq_ = 0, gripper_seq_ = 0, feedback_seq_ = 0;
};

}  // namespace nodes
}  // namespace d6
