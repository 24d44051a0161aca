#pragma once
/// @file fr3_driver.hpp
/// `armd --driver fr3 --host ADDR`: a Franka FR3 through FCI v10 (d6_fr3).
/// connect() opens the command connection and starts the 1 kHz loop on its
/// own thread (a Cartesian pose motion, joint impedance); cycle() hands it the
/// newest guarded target (flange pose = the robot's O_T_EE) and takes the
/// newest state. The loop interpolates the f_c targets to 1 kHz within the
/// FR3 limits scaled by driver.fr3.limit_fraction. A reflex/error in the
/// state, a malformed (NaN) state or a lost link: kFaultArm / kFaultProtocol /
/// kFaultLinkError with the robot's error names, no further command; reset()
/// runs automatic error recovery and starts a new motion. Destroying the
/// driver (armd's clean stop) brings a running motion to rest and ends it.
///
/// The gripper channel drives the Franka Hand (TCP hand_port, fr3/hand.hpp)
/// from armd's thread, never waiting: the hand runs one command at a time, so
/// cycle() sends the newest gripper target when the previous command has been
/// answered and the target differs from the last one sent (by more than
/// hand_deadband_m / 1 N). Position mode: a Move to the width, or, closing
/// with force_limit_n > 0, a Grasp with that force (the squeeze bound,
/// at most 70 N) that succeeds at any width. Force mode: a Grasp at that force
/// (force > 0) or a Move to the open width. The reading carries the measured
/// width, the grasp force while the hand reports a grasp (the hand measures no
/// force), and gripper_fault: kHandFaultCommand when a command failed or was
/// aborted (cleared by the next success), kHandFaultProtocol for a malformed
/// hand message, kHandFaultLink when the hand is not connected (retried once a
/// second). E-stop sends Stop and no further hand command until reset().
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "arm/driver.hpp"
#include "arm/fr3/client.hpp"
#include "arm/fr3/hand.hpp"

namespace d6::arm {

struct Fr3DriverParams {
  std::string host = "172.16.0.2";
  int port = 1337;
  int timeout_ms = 2000;         ///< connect / each TCP response
  /// Of the FR3 Cartesian limits table. 0.1 (0.9 m/s², 450 m/s³): the
  /// robot also judges the joint trajectory its IK makes of the poses; at
  /// 0.5, against franka-sim, a 30 s session with steps exceeded joint 7's
  /// 10 rad/s² (10.6) and a 5 cm move joint 4's (10.1); 0.3 ran the move
  /// clean; at 0.15 a session once hit joint 6's jerk limit (5007 of 5000
  /// rad/s³); 0.1 leaves a margin.
  double limit_fraction = 0.1;
  double budget_us = 300.0;      ///< per-cycle computation budget (overruns counted)
  int link_timeout_ms = 50;      ///< no state for this long: link fault
  int hand_port = 1338;          ///< the Franka Hand's command port (0: no hand)
  bool hand_homing = true;       ///< home the hand after it connects (the real hand needs it after power-on)
  double hand_speed_mps = 0.1;   ///< finger speed of Move / Grasp
  double hand_deadband_m = 0.002;  ///< a width change smaller than this sends no new command
  bool record_compute = false;   ///< keep every cycle's computation time in stats() (benchmarks)
};

/// gripper_fault codes of the Franka Hand.
enum HandFault : int32_t { kHandFaultNone = 0, kHandFaultLink = 1, kHandFaultCommand = 2, kHandFaultProtocol = 3 };

class Fr3Driver : public ArmDriver {
 public:
  explicit Fr3Driver(const Fr3DriverParams &p);
  ~Fr3Driver() override;
  Fr3Driver(const Fr3Driver &) = delete;
  Fr3Driver &operator=(const Fr3Driver &) = delete;

  std::string name() const override { return "fr3"; }
  bool connect() override;
  bool cycle(int64_t now_ns, const ArmTarget *arm, const GripperTarget *gripper, ArmReading &out) override;
  void estop() override;
  bool reset() override;
  DriverStatus status() const override;

  /// Loop figures so far (cycles, lost, overruns, peaks).
  fr3::MotionStats stats() const;
  /// Hand commands sent so far, and the text of the last hand fault ("" when none).
  uint64_t hand_commands() const { return hand_sent_; }
  const std::string &hand_fault_text() const { return hand_fault_text_; }
  /// The hand's newest state and gripper fault code (also while the arm is faulted).
  const fr3::HandState &hand_state() const { return hand_state_; }
  int32_t hand_fault_code() const { return hand_fault_; }

 private:
  void loop();
  void stop_loop();
  void set_fault(int32_t code, const std::string &text);
  void hand_connect(int timeout_ms);
  void hand_cycle(int64_t now_ns, const GripperTarget *g);
  void hand_fault(int32_t code, const std::string &text);

  Fr3DriverParams p_;
  fr3::FciClient client_;
  std::unique_ptr<fr3::Fr3Motion> motion_;
  std::thread thread_;
  std::atomic<bool> run_{false};
  mutable std::mutex mu_;
  // Shared with the loop (under mu_):
  bool have_target_ = false, estopped_ = false;
  Eigen::Isometry3d target_ = Eigen::Isometry3d::Identity();
  int64_t target_seq_ = 0, applied_seq_ = 0;
  bool fresh_ = false;
  fr3::RobotState state_;
  int64_t state_t_ns_ = 0;
  DriverStatus status_;
  fr3::MotionStats stats_;
  int64_t last_connect_ns_ = INT64_MIN / 2;
  // The hand (armd's thread only).
  fr3::HandClient hand_;
  fr3::HandState hand_state_;
  bool hand_have_state_ = false, hand_estop_ = false;
  uint32_t hand_inflight_ = 0;  ///< command_id awaiting its answer (0: none)
  uint16_t hand_inflight_cmd_ = 0;
  int hand_sent_kind_ = -1;     ///< last command sent: 0 move, 1 grasp (-1: none)
  double hand_sent_width_ = 0, hand_sent_force_ = 0, hand_force_now_ = 0;
  int32_t hand_fault_ = kHandFaultLink;
  std::string hand_fault_text_ = "hand not connected";
  int64_t hand_last_try_ns_ = INT64_MIN / 2;
  uint64_t hand_sent_ = 0;
};

}  // namespace d6::arm
