#pragma once
/// @file inputs.hpp
/// What the node classes (leader.hpp, follower.hpp) take and return: the
/// latest samples of their local inputs, the teleop messages, the commands,
/// the validation of received teleop messages, the timeouts and the counters.
/// Plain data with SI units; the processes convert their LCM messages to and
/// from these (host/apps), the in-process simulation fills them from its world.
#include <cstdint>

#include "control/types.hpp"
#include "control/watchdog.hpp"
#include "geometry/pose.hpp"

namespace d6 {
namespace nodes {

using geometry::Vec6;

/// The latest Delta6 sample (DELTA6_SAMPLE).
struct SensorSample {
  bool present = false;              ///< a sample has been received
  std::int64_t t_ns = 0;             ///< host receive time (monotonic ns)
  bool valid = false;                ///< the sensor vouches for wrench and pose
  Vec6 wrench_tcp = Vec6::Zero();    ///< ᵀW: external wrench at the TCP, TCP frame (N, N·m)
  Vec6 pose_tcp = Vec6::Zero();      ///< ᴹX_T: TCP pose in the flange frame (m, rad)
};

/// The latest arm state (ARM_STATE).
struct ArmState {
  bool present = false;
  std::int64_t t_ns = 0;                      ///< time of the driver's read (monotonic ns)
  control::FrameState flange;                 ///< ᴳχ_M: flange pose and twist (accel unused)
  std::uint64_t command_seq_applied = 0;      ///< ArmCommand::seq the state already contains (0: unknown)
  bool ok = true;                             ///< false: armd reports e-stop or fault (the node holds)
};

/// The latest gripper state (GRIPPER_STATE): the leader's handle or the follower's gripper.
struct GripperState {
  bool present = false;
  std::int64_t t_ns = 0;
  double position_m = 0.0;  ///< opening δ (leader handle) / follower jaw opening
  double force_n = 0.0;     ///< grip force ς (follower) / handle force (leader)
};

/// Leader → follower (TELEOP_SETPOINT).
struct TeleopSetpoint {
  std::uint64_t seq = 0;                 ///< > 0, increasing per sender
  std::int64_t source_time_ns = 0;       ///< sender's clock at send
  Vec6 dx_leader = Vec6::Zero();         ///< ΔX^L (coupling.hpp)
  bool gripper_valid = false;            ///< the leader has a handle reading
  double gripper_position_ref_m = 0.0;   ///< δ: the follower's position reference δ̂
};

/// Follower → leader (TELEOP_FEEDBACK).
struct TeleopFeedback {
  std::uint64_t seq = 0;
  std::int64_t source_time_ns = 0;
  Vec6 wrench_ext = Vec6::Zero();        ///< W^F_ext, TCP frame
  Vec6 follower_tcp_pose = Vec6::Zero(); ///< X^F in the follower's base frame
  double gripper_force_n = 0.0;          ///< ς: the leader handle's force reference ς̂
  double gripper_position_m = 0.0;
};

/// The arm command to publish (ARM_COMMAND); send = false: publish nothing.
struct ArmCommandOut {
  bool send = false;
  std::uint64_t seq = 0;                 ///< the node's command counter (> 0, increasing)
  Vec6 flange_pose = Vec6::Zero();       ///< ᴳX̂_M target
};

/// The gripper command to publish (GRIPPER_COMMAND); send = false: nothing.
struct GripperCommandOut {
  enum class Mode : std::uint8_t { Position = 1, Force = 2 };  ///< as gripper_command_t's MODE_*
  bool send = false;
  std::uint64_t seq = 0;
  Mode mode = Mode::Position;
  double position_target_m = 0.0;
  double force_target_n = 0.0;
  double force_limit_n = 0.0;
};

/// Why a step did not run the controller (Hold::None: it did).
enum class Hold : std::uint8_t {
  None = 0,
  NoArmState,       ///< no arm state yet: no command at all
  NotActive,        ///< waiting for usable inputs to activate: no command
  ArmStale,         ///< arm state older than its timeout
  ArmFault,         ///< armd reports e-stop or fault
  SensorMissing,    ///< no sensor sample yet
  SensorStale,      ///< sensor sample older than its timeout
  SensorInvalid,    ///< the sensor flagged the sample (or it is not finite)
  ControllerFault   ///< the controller latched a fault: its safe command is held
};
/// "none", "no-arm-state", "not-active", "arm-stale", ...
const char *hold_name(Hold h);

/// Timeouts and limits of a node's inputs.
struct NodeTiming {
  double dt_s = 1.0 / 150.0;          ///< controller step (1 / f_admt or 1 / f_impd), s
  double sensor_timeout_s = 0.02;     ///< a sensor sample older than this is stale, s
  double arm_state_timeout_s = 0.05;  ///< an arm state older than this is stale, s
  double gripper_timeout_s = 0.1;     ///< a gripper state older than this is not used, s
  /// The teleop stream's latest-sample hold: stale after this long without an
  /// accepted message (follower: hold the target; leader: zero reference).
  control::WatchdogParams teleop{};
  /// A teleop message whose source time is older than this on arrival is
  /// dropped as late, s; 0 turns the check off (the in-process simulation, whose
  /// emulated two-leg server may exceed it while the arrival-time hold decides).
  double teleop_max_age_s = 0.25;
  /// Empty if valid, else the offending field name.
  const char *invalid_field() const;
};

/// What happened to an offered teleop message.
enum class Offer : std::uint8_t {
  Accepted = 0,
  Invalid,  ///< non-finite or out-of-range content, or seq 0
  Late      ///< duplicate or older seq, or source time older than teleop_max_age_s
};

/// A node's counters (health: invalid, late, ...).
struct NodeCounters {
  std::uint64_t steps = 0;              ///< step() calls
  std::uint64_t controller_steps = 0;   ///< steps that ran the controller
  std::uint64_t commands = 0;           ///< arm commands output
  std::uint64_t holds = 0;              ///< active steps that held instead of stepping
  std::uint64_t sensor_invalid = 0;     ///< steps on an invalid sample
  std::uint64_t sensor_stale = 0;       ///< steps on a missing or stale sample
  std::uint64_t arm_stale = 0;          ///< steps on a stale or faulted arm state
  std::uint64_t controller_faults = 0;  ///< steps whose command carries a latched fault
  std::uint64_t teleop_received = 0;    ///< teleop messages accepted
  std::uint64_t teleop_invalid = 0;     ///< dropped: Offer::Invalid
  std::uint64_t teleop_late = 0;        ///< dropped: Offer::Late
  std::uint64_t teleop_timeouts = 0;    ///< fresh → stale transitions of the teleop hold
  std::uint64_t teleop_sent = 0;        ///< teleop messages output
};

namespace detail {
/// Age of a sample stamped t_ns at now_ns, s.
inline double age_s(std::int64_t now_ns, std::int64_t t_ns) { return static_cast<double>(now_ns - t_ns) * 1e-9; }
}  // namespace detail

}  // namespace nodes
}  // namespace d6
