#include "lite6/lite6_driver.hpp"

#include "lite6/frames.hpp"
#include "runtime/clock.hpp"
#include "runtime/config.hpp"

#include <cmath>

#include "se3/se3.h"

namespace d6::arm {

namespace l6 = d6::lite6;

Lite6Driver::Lite6Driver(const Lite6DriverParams &p) : p_(p), c_(p.client) {}

bool Lite6Driver::connect() {
  next_connect_ns_ = rt::now_ns() + int64_t{p_.reconnect_interval_ms} * 1000000;
  if (!c_.connect() || !c_.start_servo()) return false;
  ever_connected_ = true;
  have_prev_ = false;
  return true;
}

void Lite6Driver::take_report(ArmReading &out) {
  if (c_.report_packets() == last_packets_) return;
  last_packets_ = c_.report_packets();
  std::array<double, 6> l{};
  for (size_t i = 0; i < 6; ++i) l[i] = c_.report().pose_mm_rad[i];
  const std::array<double, 6> p = l6::project_pose(l);
  const int64_t t = c_.report_t_ns();
  ArmReading r = newest_;
  r.t_ns = t;
  for (int i = 0; i < 6; ++i) r.flange_pose[i] = p[static_cast<size_t>(i)];
  // Twist from successive reports: v by difference, ω = J_XYZ · Euler rates.
  if (have_prev_ && t > prev_t_ns_) {
    const double dt = static_cast<double>(t - prev_t_ns_) * 1e-9;
    double rates[3], mid[3];
    for (int i = 0; i < 3; ++i) {
      r.flange_twist[i] = (p[static_cast<size_t>(i)] - prev_[static_cast<size_t>(i)]) / dt;
      const double d = std::remainder(p[static_cast<size_t>(i + 3)] - prev_[static_cast<size_t>(i + 3)], 2.0 * M_PI);
      rates[i] = d / dt;
      mid[i] = prev_[static_cast<size_t>(i + 3)] + 0.5 * d;
    }
    double J[3][3];
    se3_euler_rate_jacobian(mid, J);
    for (int i = 0; i < 3; ++i) r.flange_twist[3 + i] = J[i][0] * rates[0] + J[i][1] * rates[1] + J[i][2] * rates[2];
  } else {
    r.flange_twist.setZero();
  }
  prev_ = p;
  prev_t_ns_ = t;
  have_prev_ = true;
  r.command_seq_applied = 0;  // the controller's report names no client command
  r.has_gripper = gripper_state_ >= 0;
  r.gripper_position_m = gripper_state_ == 1 ? p_.gripper_open_m : 0.0;  // as commanded: no sensor
  newest_ = r;
  out = r;
}

bool Lite6Driver::cycle(int64_t now_ns, const ArmTarget *arm, const GripperTarget *gripper, ArmReading &out) {
  if (!c_.connected()) {
    if (now_ns < next_connect_ns_ || !connect()) return false;
  }
  c_.poll(0);
  const bool e_stopped = c_.fault() == l6::Fault::kEstop;
  if (c_.fault() != l6::Fault::kNone && !e_stopped) return false;
  if (arm && !estopped_) {
    std::array<double, 6> p{};
    for (int i = 0; i < 6; ++i) p[static_cast<size_t>(i)] = arm->flange_pose[i];
    if (!c_.servo_cartesian(l6::lite6_pose(p))) {
      if (c_.fault() != l6::Fault::kNone) return false;
    }
  }
  if (gripper && !estopped_ && gripper->mode == 1) {
    // The Lite6 gripper is open/closed on two tool outputs: write on change only.
    const int want = gripper->position_m > p_.gripper_open_m * 0.5 ? 1 : 0;
    if (want != gripper_state_ && (want ? c_.gripper_open() : c_.gripper_close())) gripper_state_ = want;
  }
  take_report(out);
  return c_.fault() == l6::Fault::kNone || e_stopped;
}

void Lite6Driver::estop() {
  estopped_ = true;
  if (c_.connected()) c_.estop();
}

bool Lite6Driver::reset() {
  estopped_ = false;
  have_prev_ = false;
  return c_.recover();
}

DriverStatus Lite6Driver::status() const {
  DriverStatus s;
  s.connected = c_.connected();
  const std::string text = std::string(l6::fault_name(c_.fault())) + ": " + c_.fault_text();
  switch (c_.fault()) {
    case l6::Fault::kNone:
    case l6::Fault::kEstop:  // armd latches and reports the e-stop itself
      s.fault_code = s.connected ? kFaultNone : kFaultNotConnected;
      s.fault_text = s.connected ? "" : "not connected";
      break;
    case l6::Fault::kConnect:
      s.fault_code = ever_connected_ ? kFaultLinkError : kFaultNotConnected;
      s.fault_text = text;
      break;
    case l6::Fault::kCommandTimeout:
    case l6::Fault::kReportLost:
      s.fault_code = kFaultLinkTimeout;
      s.fault_text = text;
      break;
    case l6::Fault::kProtocol:
    case l6::Fault::kReport:
    case l6::Fault::kVersion:
      s.fault_code = kFaultProtocol;
      s.fault_text = text;
      break;
    case l6::Fault::kController:
    case l6::Fault::kNotReady:
      s.fault_code = kFaultArm;
      s.fault_text = c_.fault_code() ? "arm error " + std::to_string(c_.fault_code()) + ": " + c_.fault_text() : text;
      break;
  }
  return s;
}

DriverInfo lite6_driver_info() {
  return DriverInfo{
      "lite6",
      "a UFactory Lite6 controller (commands on port 502, real-time report on 30003)",
      "host: 192.168.1.185     # the controller's address\n"
      "cmd_port: 502\n"
      "report_port: 30003      # the real-time report (100 Hz)\n"
      "f_c_hz: 250             # armd's cycle rate: the step limits are sized for it\n"
      "cmd_timeout_ms: 200\n"
      "report_timeout_ms: 200  # no report for this long: fault, stop commanding\n"
      "max_step_mm: 8          # a target's distance from the reported pose (the controller errs at 10)\n"
      "v_max_mm_s: 500         # Lite6 TCP speed limit, target to target\n"
      "gripper_open_m: 0.01\n",
      {},
      [](const rt::Config &cfg) -> std::unique_ptr<ArmDriver> {
        Lite6DriverParams p;
        p.client.host = cfg.str("driver.lite6.host");
        p.client.cmd_port = static_cast<uint16_t>(cfg.integer("driver.lite6.cmd_port", 1, 65535));
        p.client.report_port = static_cast<uint16_t>(cfg.integer("driver.lite6.report_port", 1, 65535));
        p.client.limits.f_c_hz = cfg.num_in("driver.lite6.f_c_hz", 100, 250);
        p.client.cmd_timeout_ms = static_cast<int>(cfg.integer("driver.lite6.cmd_timeout_ms", 1, 10000));
        p.client.report_timeout_ms = static_cast<int>(cfg.integer("driver.lite6.report_timeout_ms", 20, 10000));
        p.client.limits.max_step_mm = cfg.num_in("driver.lite6.max_step_mm", 0.1, 9.5);
        p.client.limits.v_max_mm_s = cfg.num_in("driver.lite6.v_max_mm_s", 1, 500);
        p.gripper_open_m = cfg.num_in("driver.lite6.gripper_open_m", 0.0, 0.1);
        return std::make_unique<Lite6Driver>(p);
      }};
}

}  // namespace d6::arm
