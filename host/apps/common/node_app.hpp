#pragma once
/// @file node_app.hpp
/// What d6-leader and d6-follower share: their common config keys, the
/// validated conversion of the LCM input messages into the nodes' inputs
/// (host/nodes), the teleop leg through the network model (host/netem) on the
/// sending side, the health counters, and the loop that waits on the buses
/// until the next control tick.
#include <poll.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "d6lcm/arm_command_t.hpp"
#include "d6lcm/arm_state_t.hpp"
#include "d6lcm/delta6_sample_t.hpp"
#include "d6lcm/gripper_command_t.hpp"
#include "d6lcm/gripper_state_t.hpp"
#include "d6lcm/teleop_feedback_t.hpp"
#include "d6lcm/teleop_setpoint_t.hpp"
#include "netem/netem.hpp"
#include "nodes/inputs.hpp"
#include "runtime/bus.hpp"
#include "runtime/config.hpp"
#include "runtime/health.hpp"
#include "runtime/loop.hpp"
#include "runtime/stats.hpp"

namespace d6::apps {

/// The config keys both nodes have (YAML text, merged into each node's defaults).
extern const char *const kCommonDefaultsYaml;

/// A vector config key whose components must all be finite and > 0 (or >= 0).
geometry::Vec6 vec6_key(const rt::Config &c, const std::string &key, bool allow_zero = false);
/// A finite number in [lo, hi] (the error names the key).
double num_key(const rt::Config &c, const std::string &key, double lo, double hi);

/// The common settings, read and checked from the config.
struct CommonSettings {
  std::string lcm_url, prefix;        ///< local bus, prefix of every local channel
  std::string teleop_url, teleop_prefix;
  double loop_rate_hz = 150.0, tele_rate_hz = 50.0;
  int realtime_priority = 80;
  nodes::NodeTiming timing;
  netem::LinkParams link;             ///< the sending side's network model
  std::string net = "local";
};
/// Reads lcm.*, teleop.*, loop.*, timeouts.*; throws rt::ConfigError naming the key.
CommonSettings read_common(const rt::Config &c);

/// Sequence and age rules of one input stream at its subscriber: a message
/// whose time is older than the timeout is late; a seq that is a duplicate or
/// older than the last is late, unless the stream had gone quiet for longer
/// than the timeout (a restarted source counts from anew). Gaps count as lost.
class StreamCheck {
 public:
  explicit StreamCheck(double timeout_s = 0.05) : timeout_ns_(static_cast<int64_t>(timeout_s * 1e9)) {}
  enum class Verdict { Accept, Late, Invalid };
  Verdict check(int64_t seq, int64_t t_ns, int64_t arrival_ns);
  uint64_t lost() const { return lost_; }

 private:
  int64_t timeout_ns_;
  bool has_ = false;
  int64_t seq_ = 0, arrival_ns_ = 0;
  uint64_t lost_ = 0;
};

/// Counters of the local input streams.
struct InputCounters {
  uint64_t received = 0, invalid = 0, late = 0;
};

/// Subscribes to <prefix>DELTA6_SAMPLE, <prefix>ARM_STATE, <prefix>GRIPPER_STATE
/// and keeps the latest validated samples. A sensor sample that is flagged,
/// non-finite or out of range becomes an invalid sample (the node holds); a
/// late one is dropped. Arm and gripper states that are non-finite are dropped.
class LocalInputs {
 public:
  LocalInputs(rt::Bus &bus, const std::string &prefix, const nodes::NodeTiming &t);
  nodes::SensorSample sensor;
  nodes::ArmState arm;
  nodes::GripperState gripper;
  InputCounters counters;
  uint64_t lost() const { return sensor_check_.lost() + arm_check_.lost() + gripper_check_.lost(); }
  /// Sensor sample → node: arrival (bus dispatch) − the sample's t_ns (delta6d's receive time).
  rt::Histogram sensor_latency;

 private:
  StreamCheck sensor_check_, arm_check_, gripper_check_;
};

/// " sensor_latency_p99_us=… command_latency_p99_us=…" for HEALTH detail and the stop log.
std::string latency_text(const rt::Histogram &sensor, const rt::Histogram &command);

/// LCM ↔ node messages. from_lcm() returns false for a message that cannot be
/// represented (seq <= 0); the node validates the content.
bool from_lcm(const d6lcm::teleop_setpoint_t &m, nodes::TeleopSetpoint &out);
bool from_lcm(const d6lcm::teleop_feedback_t &m, nodes::TeleopFeedback &out);
d6lcm::teleop_setpoint_t to_lcm(const nodes::TeleopSetpoint &m);
d6lcm::teleop_feedback_t to_lcm(const nodes::TeleopFeedback &m);
d6lcm::arm_command_t to_lcm(const nodes::ArmCommandOut &c, int64_t t_ns);
d6lcm::gripper_command_t to_lcm(const nodes::GripperCommandOut &c, int64_t t_ns);

/// The sending side of the teleop leg: messages go through the network model
/// and are published on the teleop bus when they "arrive".
template <class Msg>
class TeleopLeg {
 public:
  TeleopLeg(rt::Bus &bus, std::string channel, const netem::LinkParams &p)
      : bus_(bus), channel_(std::move(channel)), line_(p) {}
  void send(const Msg &m, int64_t now_ns) {
    line_.send(m, now_ns);
    flush(now_ns);
  }
  /// Publishes what has arrived by now_ns.
  void flush(int64_t now_ns) {
    Msg m;
    while (line_.receive(now_ns, m)) bus_.publish(channel_, m);
  }
  std::optional<int64_t> next_arrival_ns() const { return line_.next_arrival_ns(); }
  uint64_t sent() const { return line_.link().sent(); }
  uint64_t lost() const { return line_.link().lost(); }

 private:
  rt::Bus &bus_;
  std::string channel_;
  netem::DelayLine<Msg> line_;
};

/// The process loop: waits (ppoll, ns resolution) on the buses and the stop
/// fd until the next control tick or teleop arrival, dispatching messages as
/// they come; calls tick(now) at the control rate and tele(now) at the teleop
/// rate; returns when a stop is requested.
struct LoopHooks {
  std::function<void(int64_t)> tick;
  std::function<void(int64_t)> tele;
  std::function<std::optional<int64_t>()> next_arrival;  ///< of the teleop leg
  std::function<void(int64_t)> flush;                    ///< publish what has arrived
};
void run_loop(const std::vector<rt::Bus *> &buses, int stop_fd, rt::PeriodicLoop &loop, int64_t tele_period_ns,
              const LoopHooks &h);

}  // namespace d6::apps
