#include "nodes/inputs.hpp"

#include <cmath>

#include "nodes/common.hpp"

namespace d6 {
namespace nodes {

const char *hold_name(Hold h) {
  switch (h) {
    case Hold::None:
      return "none";
    case Hold::NoArmState:
      return "no-arm-state";
    case Hold::NotActive:
      return "not-active";
    case Hold::ArmStale:
      return "arm-stale";
    case Hold::ArmFault:
      return "arm-fault";
    case Hold::SensorMissing:
      return "sensor-missing";
    case Hold::SensorStale:
      return "sensor-stale";
    case Hold::SensorInvalid:
      return "sensor-invalid";
    case Hold::ControllerFault:
      return "controller-fault";
  }
  return "unknown";
}

static bool positive(double v) { return std::isfinite(v) && v > 0.0; }

const char *NodeTiming::invalid_field() const {
  if (!positive(dt_s)) return "dt_s";
  if (!positive(sensor_timeout_s)) return "sensor_timeout_s";
  if (!positive(arm_state_timeout_s)) return "arm_state_timeout_s";
  if (!positive(gripper_timeout_s)) return "gripper_timeout_s";
  if (!teleop.valid()) return "teleop.timeout_s";
  if (!(std::isfinite(teleop_max_age_s) && teleop_max_age_s >= 0.0)) return "teleop_max_age_s";
  return "";
}

namespace detail {

Hold input_hold(const ArmState &arm, const SensorSample &s, const NodeTiming &t, std::int64_t now_ns) {
  if (!arm.present) return Hold::NoArmState;
  if (age_s(now_ns, arm.t_ns) > t.arm_state_timeout_s) return Hold::ArmStale;
  if (!arm.ok || !arm.flange.finite()) return Hold::ArmFault;
  if (!s.present) return Hold::SensorMissing;
  if (age_s(now_ns, s.t_ns) > t.sensor_timeout_s) return Hold::SensorStale;
  if (!s.valid || !geometry::all_finite(s.wrench_tcp) || !geometry::all_finite(s.pose_tcp)) return Hold::SensorInvalid;
  return Hold::None;
}

void count_hold(Hold h, NodeCounters &c) {
  switch (h) {
    case Hold::ArmStale:
    case Hold::ArmFault:
      ++c.arm_stale;
      break;
    case Hold::SensorMissing:
    case Hold::SensorStale:
      ++c.sensor_stale;
      break;
    case Hold::SensorInvalid:
      ++c.sensor_invalid;
      break;
    default:
      break;
  }
}

bool gripper_fresh(const GripperState &g, const NodeTiming &t, std::int64_t now_ns) {
  return g.present && age_s(now_ns, g.t_ns) <= t.gripper_timeout_s && std::isfinite(g.position_m) &&
         std::isfinite(g.force_n);
}

bool too_old(std::int64_t source_time_ns, std::int64_t arrival_ns, const NodeTiming &t) {
  return t.teleop_max_age_s > 0.0 && age_s(arrival_ns, source_time_ns) > t.teleop_max_age_s;
}

bool within(const Vec6 &v, const Vec6 &limit) {
  for (int i = 0; i < 6; ++i)
    if (!(std::fabs(v[i]) <= limit[i])) return false;  // false for NaN too
  return true;
}

}  // namespace detail
}  // namespace nodes
}  // namespace d6
