#pragma once
/// @file validate.hpp
/// Validation of the teleop streams at every boundary (server and both
/// nodes): a sample with a non-finite or out-of-range value, a source time
/// older than the watchdog timeout (or later than now by as much), or a seq
/// that is a duplicate of or older than the last accepted one is dropped and
/// counted, never acted on. A sender that restarted (the stream quiet for
/// longer than the timeout, then a seq not above the last one but with a newer
/// source time) starts its seq anew, as the nodes' own teleop rule does. Pure:
/// time passed in (ns), no I/O.
#include <climits>
#include <cstdint>

#include "d6lcm/teleop_feedback_t.hpp"
#include "d6lcm/teleop_setpoint_t.hpp"

namespace d6::teleop {

/// Ranges a sample must lie in (per component, inclusive).
struct Limits {
  double dx_translation_m = 1.0;        ///< |dx, dy, dz| of the setpoint
  double angle_rad = 3.1415926535897931;  ///< |roll, pitch, yaw| (setpoint and pose)
  double gripper_min_m = 0.0;           ///< gripper opening, m
  double gripper_max_m = 0.2;
  double force_n = 200.0;               ///< |Fx, Fy, Fz| of the feedback wrench
  double moment_nm = 20.0;              ///< |Mx, My, Mz|
  double pose_translation_m = 3.0;      ///< |x, y, z| of the follower TCP pose
  double gripper_force_n = 200.0;       ///< |grip force|
};

enum class Verdict {
  kAccepted,
  kInvalid,   ///< non-finite or out of range, or seq ≤ 0
  kLate,      ///< source time older than the timeout (or in the future by more)
  kStaleSeq,  ///< seq duplicate or older than the last accepted
};
const char *verdict_name(Verdict v);

/// Counters of one stream at one receiver.
struct StreamCounters {
  uint64_t received = 0;   ///< samples taken (valid data)
  uint64_t accepted = 0;
  uint64_t invalid = 0;
  uint64_t late = 0;
  uint64_t stale_seq = 0;
  void count(Verdict v);
  uint64_t dropped() const { return invalid + late + stale_seq; }
};

/// Content checks only (finite, in range, seq > 0).
bool setpoint_in_range(const d6lcm::teleop_setpoint_t &m, const Limits &lim);
bool feedback_in_range(const d6lcm::teleop_feedback_t &m, const Limits &lim);

/// One receiver's gate for one stream: content, age and sequence order.
class StreamGate {
 public:
  explicit StreamGate(int64_t timeout_ns = 250000000LL, Limits lim = {}) : timeout_ns_(timeout_ns), lim_(lim) {}
  Verdict check(const d6lcm::teleop_setpoint_t &m, int64_t now_ns);
  Verdict check(const d6lcm::teleop_feedback_t &m, int64_t now_ns);
  /// A sample refused before the checks above (its payload names another
  /// session than the receiver's): counted invalid; the gate's state (last
  /// seq and times) is left as it was, so it cannot hold back the own stream.
  Verdict refuse() {
    c_.count(Verdict::kInvalid);
    return Verdict::kInvalid;
  }
  const StreamCounters &counters() const { return c_; }
  /// Forget the last seq (a new session or a restarted sender).
  void reset_seq() { last_seq_ = 0; }
  int64_t last_seq() const { return last_seq_; }
  int64_t timeout_ns() const { return timeout_ns_; }

 private:
  Verdict finish(bool in_range, int64_t seq, int64_t source_ns, int64_t now_ns);
  int64_t timeout_ns_;
  Limits lim_;
  int64_t last_seq_ = 0;
  int64_t last_source_ns_ = INT64_MIN;  ///< of the last accepted sample
  int64_t last_accept_ns_ = INT64_MAX;  ///< when it was accepted (INT64_MAX: none yet)
  StreamCounters c_;
};

}  // namespace d6::teleop
