#pragma once
/// @file lite6_driver.hpp
/// `armd --driver lite6`: the runtime's ArmDriver (host/arm/driver.hpp) over
/// the native Lite6 client. Built only where the d6_arm library exists (see
/// CMakeLists.txt). Targets and readings are project poses (m, intrinsic XYZ,
/// frames.hpp); the controller's TCP pose is the flange pose when its TCP
/// offset is zero (set it so on the pendant, or the reading is the TCP's).
#include "arm/driver.hpp"
#include "lite6/client.hpp"

#include <array>
#include <cstdint>

namespace d6::arm {

struct Lite6DriverParams {
  lite6::Options client;         ///< host, ports, timeouts, limits (f_c_hz = armd's rate)
  double gripper_open_m = 0.01;  ///< position targets above this open the gripper, others close it
  int reconnect_interval_ms = 1000;
};

class Lite6Driver : public ArmDriver {
 public:
  explicit Lite6Driver(const Lite6DriverParams &p);
  std::string name() const override { return "lite6"; }
  bool connect() override;
  bool cycle(int64_t now_ns, const ArmTarget *arm, const GripperTarget *gripper, ArmReading &out) override;
  void estop() override;
  bool reset() override;
  DriverStatus status() const override;
  const lite6::Client &client() const { return c_; }

 private:
  void take_report(ArmReading &out);

  Lite6DriverParams p_;
  lite6::Client c_;
  bool estopped_ = false;
  bool ever_connected_ = false;
  int64_t next_connect_ns_ = 0;
  uint64_t last_packets_ = 0;
  bool have_prev_ = false;
  std::array<double, 6> prev_{};
  int64_t prev_t_ns_ = 0;
  ArmReading newest_;
  int gripper_state_ = -1;  ///< -1 unknown, 0 closed, 1 open (as last commanded)
};

/// The registry entry (host/arm/registry.cpp adds it to drivers()).
DriverInfo lite6_driver_info();

}  // namespace d6::arm
