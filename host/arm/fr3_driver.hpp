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
/// runs automatic error recovery and starts a new motion.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "arm/driver.hpp"
#include "arm/fr3/client.hpp"

namespace d6::arm {

struct Fr3DriverParams {
  std::string host = "172.16.0.2";
  int port = 1337;
  int timeout_ms = 2000;         ///< connect / each TCP response
  double limit_fraction = 0.5;   ///< of the FR3 Cartesian limits table
  double budget_us = 300.0;      ///< per-cycle computation budget (overruns counted)
  int link_timeout_ms = 50;      ///< no state for this long: link fault
};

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

 private:
  void loop();
  void stop_loop();
  void set_fault(int32_t code, const std::string &text);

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
};

}  // namespace d6::arm
