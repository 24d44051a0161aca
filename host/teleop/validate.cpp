#include "teleop/validate.hpp"

#include <cmath>

namespace d6::teleop {

const char *verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kAccepted: return "accepted";
    case Verdict::kInvalid: return "invalid";
    case Verdict::kLate: return "late";
    case Verdict::kStaleSeq: return "stale_seq";
  }
  return "?";
}

void StreamCounters::count(Verdict v) {
  ++received;
  switch (v) {
    case Verdict::kAccepted: ++accepted; break;
    case Verdict::kInvalid: ++invalid; break;
    case Verdict::kLate: ++late; break;
    case Verdict::kStaleSeq: ++stale_seq; break;
  }
}

namespace {
bool within(double v, double lim) { return std::isfinite(v) && std::fabs(v) <= lim; }
bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
// |a - b| > limit for any int64 times (a source time off the wire can be
// anything: a - b itself would overflow).
bool apart_more_than(int64_t a, int64_t b, int64_t limit) {
  if (limit < 0) return true;
  const uint64_t d = a >= b ? static_cast<uint64_t>(a) - static_cast<uint64_t>(b)
                            : static_cast<uint64_t>(b) - static_cast<uint64_t>(a);
  return d > static_cast<uint64_t>(limit);
}
}  // namespace

bool setpoint_in_range(const d6lcm::teleop_setpoint_t &m, const Limits &lim) {
  for (int i = 0; i < 3; ++i)
    if (!within(m.dx_leader_m_rad[i], lim.dx_translation_m) || !within(m.dx_leader_m_rad[i + 3], lim.angle_rad))
      return false;
  return in(m.gripper_position_ref_m, lim.gripper_min_m, lim.gripper_max_m);
}

bool feedback_in_range(const d6lcm::teleop_feedback_t &m, const Limits &lim) {
  for (int i = 0; i < 3; ++i) {
    if (!within(m.wrench_ext_n_nm[i], lim.force_n) || !within(m.wrench_ext_n_nm[i + 3], lim.moment_nm)) return false;
    if (!within(m.follower_tcp_pose_m_rad[i], lim.pose_translation_m) ||
        !within(m.follower_tcp_pose_m_rad[i + 3], lim.angle_rad))
      return false;
  }
  return within(m.gripper_force_n, lim.gripper_force_n) &&
         in(m.gripper_position_m, lim.gripper_min_m, lim.gripper_max_m);
}

Verdict StreamGate::finish(bool in_range, int64_t seq, int64_t source_ns, int64_t now_ns) {
  Verdict v;
  if (!in_range || seq <= 0) {
    v = Verdict::kInvalid;
  } else if (apart_more_than(now_ns, source_ns, timeout_ns_)) {
    v = Verdict::kLate;
  } else if (seq <= last_seq_ && !(now_ns - last_accept_ns_ > timeout_ns_ && source_ns > last_source_ns_)) {
    v = Verdict::kStaleSeq;
  } else {
    // Newer seq; or a restarted sender: quiet for longer than the timeout, then
    // a lower seq with a newer source time (a reordered old one has an older one).
    v = Verdict::kAccepted;
    last_seq_ = seq;
    last_source_ns_ = source_ns;
    last_accept_ns_ = now_ns;
  }
  c_.count(v);
  return v;
}

Verdict StreamGate::check(const d6lcm::teleop_setpoint_t &m, int64_t now_ns) {
  return finish(setpoint_in_range(m, lim_), m.seq, m.source_time_ns, now_ns);
}

Verdict StreamGate::check(const d6lcm::teleop_feedback_t &m, int64_t now_ns) {
  return finish(feedback_in_range(m, lim_), m.seq, m.source_time_ns, now_ns);
}

}  // namespace d6::teleop
