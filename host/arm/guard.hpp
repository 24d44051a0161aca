#pragma once
/// @file guard.hpp
/// The arm command guard: what armd puts between the latest ARM_COMMAND and
/// the driver, once per f_c cycle. Pure (time and state passed in, no I/O).
///
///  - offer(): a command as it arrives. Non-finite targets, a seq that is not
///    newer than the last accepted one, or a source time older than the
///    watchdog timeout are dropped (Offer::Invalid / Offer::Late), never acted
///    on. A stale stream (watchdog expired) may restart at any seq (a
///    restarted node). E-stop requests are honoured from any well-formed
///    message; a reset needs a fresh one.
///  - step(): the next setpoint. The workspace box (position) clamps or
///    refuses the target; the setpoint moves from the previous setpoint
///    towards it by at most min(max_step, max_speed * dt) in translation and
///    in rotation (geodesic angle), clamping or refusing a larger step; a
///    target farther than max_jump from the setpoint is refused. A refused
///    target holds the setpoint. No accepted command within the watchdog
///    timeout: hold. The e-stop latches (no target sent) until a reset. After
///    an e-stop, a driver fault/reconnect or the very first command, the
///    setpoint starts from the arm's current pose; after a watchdog hold or
///    a refusal it continues from the held setpoint (the pose the arm is
///    commanded to), so no sent setpoint ever steps by more than the limit.
#include <cstdint>
#include <string>

#include "arm/driver.hpp"

namespace d6::arm {

enum class Action { Clamp, Refuse };

struct GuardParams {
  Eigen::Vector3d box_min{-0.5, -0.5, -0.5};  ///< workspace box, flange position (m), base frame
  Eigen::Vector3d box_max{0.5, 0.5, 0.5};
  Action workspace_action = Action::Clamp;
  double max_step_m = 0.002;       ///< translation per cycle, whatever dt
  double max_step_rad = 0.02;      ///< rotation per cycle (geodesic)
  double max_speed_mps = 0.25;     ///< translation speed
  double max_speed_radps = 1.0;    ///< rotation rate
  Action step_action = Action::Clamp;
  double max_jump_m = 0.05;        ///< a target farther than this from the setpoint is refused
  double max_jump_rad = 0.5;
  double command_timeout_s = 0.1;  ///< watchdog: hold when no fresh command for this long
  /// Empty when valid, else the first bad field ("max_step_m must be > 0").
  std::string check() const;
};

/// A command as armd received it (arm_command_t, without LCM).
struct Command {
  int64_t t_ns = 0;  ///< sender's CLOCK_MONOTONIC
  int64_t seq = 0;
  Vec6 target = Vec6::Zero();
  int8_t request = 0;  ///< 0 none, 1 e-stop, 2 reset (arm_command_t::REQUEST_*)
};

enum class Offer {
  Accepted,  ///< a new target
  EStop,     ///< e-stop latched (the caller stops the driver)
  Reset,     ///< e-stop/refusal cleared (the caller resets the driver)
  Invalid,   ///< non-finite, seq <= 0, bad request code: dropped
  Late,      ///< duplicate/older seq, or source time too old: dropped
};
const char *to_string(Offer o);

/// arm_state_t::MODE_* and GUARD_* values.
enum Mode : int8_t { kModeIdle = 0, kModePosition = 1, kModeHold = 2, kModeEstop = 3, kModeFault = 4 };
enum Flags : int32_t {
  kGuardNone = 0,
  kGuardClampedWorkspace = 1,
  kGuardClampedStep = 2,
  kGuardRefused = 4,
  kGuardWatchdog = 8,
};

struct GuardOutput {
  bool send = false;  ///< false: send no target (idle, e-stop, fault)
  ArmTarget target;   ///< the setpoint when send
  int8_t mode = kModeIdle;
  int32_t flags = kGuardNone;  ///< GUARD_* of this cycle
  std::string reason;          ///< one line when flags or mode say something ("" otherwise)
};

struct GuardCounters {
  uint64_t accepted = 0, invalid = 0, late = 0, lost = 0;  ///< lost: seq gaps of accepted commands
  uint64_t refused = 0, clamped_workspace = 0, clamped_step = 0, watchdog_holds = 0, estops = 0;
};

class Guard {
 public:
  explicit Guard(const GuardParams &p);
  /// A command arriving at arrival_ns (receiver's clock, the sender's on one host).
  Offer offer(const Command &c, int64_t arrival_ns);
  /// The cycle at now_ns, dt_s since the previous one. arm_ok: the driver has
  /// a fresh state without fault; current: the arm's reported flange pose.
  GuardOutput step(int64_t now_ns, double dt_s, bool arm_ok, const Vec6 &current);

  bool estop_latched() const { return estop_; }
  const GuardCounters &counters() const { return n_; }
  const GuardParams &params() const { return p_; }

 private:
  bool stream_fresh(int64_t now_ns) const;
  GuardParams p_;
  GuardCounters n_;
  int64_t timeout_ns_;
  bool have_cmd_ = false;   ///< a target was accepted since the last rebase
  int64_t last_seq_ = 0;
  int64_t last_accept_ns_ = 0;
  Command cmd_;
  bool new_cmd_ = false;    ///< cmd_ not yet seen by step()
  bool refused_ = false;    ///< the current target was refused (hold until a new one)
  bool estop_ = false;
  bool base_valid_ = false; ///< setpoint_ is meaningful (else start from the current pose)
  bool holding_ = false;    ///< watchdog hold in effect
  int32_t invalid_flag_ = 0;///< REFUSED to report for a dropped non-finite command
  int32_t target_flags_ = 0;///< CLAMPED_WORKSPACE while the current target is clamped
  std::string refuse_reason_;
  Vec6 target_ = Vec6::Zero();   ///< the current target after the workspace box
  Vec6 setpoint_ = Vec6::Zero(); ///< the last setpoint sent
};

/// Geodesic angle (rad) between two XYZ-Euler orientations.
double rotation_angle(const Vec6 &a, const Vec6 &b);
/// Orientation of a rotated towards b by at most max_rad (geodesic), as XYZ Euler.
Eigen::Vector3d rotate_towards(const Vec6 &a, const Vec6 &b, double max_rad);

/// Gripper command checks: ranges, seq order, staleness (then: force mode
/// renders zero force, position mode holds its target).
struct GripperGuardParams {
  double max_opening_m = 0.1;
  double max_force_n = 40.0;
  double command_timeout_s = 0.25;
  std::string check() const;
};

class GripperGuard {
 public:
  explicit GripperGuard(const GripperGuardParams &p) : p_(p) {}
  /// t_ns: sender's clock. Returns Accepted, Invalid or Late.
  Offer offer(const GripperTarget &g, int64_t t_ns, int64_t arrival_ns);
  /// The target to send (false: none yet).
  bool target(int64_t now_ns, GripperTarget &out) const;
  uint64_t invalid() const { return invalid_; }
  uint64_t late() const { return late_; }
  uint64_t accepted() const { return accepted_; }

 private:
  GripperGuardParams p_;
  bool have_ = false;
  GripperTarget g_;
  int64_t last_seq_ = 0;
  int64_t last_accept_ns_ = 0;
  uint64_t invalid_ = 0, late_ = 0, accepted_ = 0;
};

}  // namespace d6::arm
