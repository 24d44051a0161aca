#pragma once
/// @file common.hpp
/// The input rules both nodes share (internal to d6_nodes).
#include "nodes/inputs.hpp"

namespace d6 {
namespace nodes {
namespace detail {

/// Hold::None when the arm state and the sensor sample are usable at now_ns,
/// else the first reason not to run the controller.
Hold input_hold(const ArmState &arm, const SensorSample &s, const NodeTiming &t, std::int64_t now_ns);
/// Counts a hold reason into the counters (sensor_invalid, sensor_stale, arm_stale).
void count_hold(Hold h, NodeCounters &c);
bool gripper_fresh(const GripperState &g, const NodeTiming &t, std::int64_t now_ns);
/// The source time is older than teleop_max_age_s at arrival (when the check is on).
bool too_old(std::int64_t source_time_ns, std::int64_t arrival_ns, const NodeTiming &t);
/// A sender that restarted: the stream has been quiet for longer than the hold
/// timeout and a message comes with a seq not above the held one but a newer
/// source time (a reordered old message has an older one).
template <class Hold>
bool sender_restarted(const Hold &h, std::uint64_t seq, std::int64_t source_time_ns, std::int64_t arrival_ns) {
  return h.has_sample() && seq <= h.seq() && source_time_ns > h.sender_stamp_ns() &&
         age_s(arrival_ns, h.arrival_ns()) > h.params().timeout_s;
}
/// |v_i| ≤ limit_i on every axis (false for non-finite values).
bool within(const Vec6 &v, const Vec6 &limit);

}  // namespace detail
}  // namespace nodes
}  // namespace d6
