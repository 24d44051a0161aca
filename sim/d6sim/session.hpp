#pragma once
/// @file session.hpp
/// One simulated teleoperation session: the ODE world with the leader and/or
/// follower rig, the real nodes (host/nodes: LeaderNode, FollowerNode, i.e. the
/// controllers of host/control with the coupling, the teleop latest-sample
/// hold + watchdog and the input rules the processes use) at
/// f_admt / f_impd, the arms' state published at f_c, and the teleop streams at
/// f_tele through the network emulation (host/netem DelayLine, one per
/// direction, Table I profile from params.yaml). Messages carry sequence
/// numbers and send stamps; receivers hold the latest sample.
///
/// Experiments replace one end of a stream with a signal generator (the
/// follower-side wrench injection of Fig. 9–10, the leader-side motion of
/// Fig. 12) or drive the follower target locally (collision, Fig. 13–14).
#include <csignal>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "control/follower.hpp"
#include "control/leader.hpp"
#include "d6sim/config.hpp"
#include "netem/netem.hpp"
#include "nodes/follower.hpp"
#include "nodes/leader.hpp"
#include "world/hand.hpp"
#include "world/world.hpp"

namespace d6sim {

/// Parameter groups built from Params (throw ConfigError naming the key).
d6_params_t delta6_params(const Params &p);
RigConfig rig_config(const Params &p, const std::string &side, uint32_t seed);  ///< side: "leader" | "follower"
d6::control::LeaderParams leader_params(const Params &p);
d6::control::FollowerParams follower_params(const Params &p);
d6::netem::LinkParams link_params(const Params &p, const std::string &net, uint64_t seed);
PlateConfig plate_config(const Params &p, double z_m);
HandParams hand_params(const Params &p);
/// Builds and checks every parameter group the experiments share (rates, both
/// rigs and controllers, every network condition, plate, hand, teleop, server),
/// whether or not the experiment uses it; throws ConfigError naming the key.
void validate_params(const Params &p);

struct SessionConfig {
  bool leader = false;
  bool follower = false;
  bool leader_clamped = false;
  std::optional<double> follower_plate_depth_m;  ///< plate this far below X^F_0 along tool z
  std::string net = "local";
  uint64_t seed = 1;
  /// When set and non-zero (a signal handler's flag), step() throws Interrupted.
  const volatile std::sig_atomic_t *stop = nullptr;
};

/// Thrown by Session::step() when SessionConfig::stop is raised.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

class Session {
 public:
  Session(const Params &p, const SessionConfig &c);

  /// Optional generators (time s → value). When set they replace the named
  /// stream's source; the stream still goes through the network emulation
  /// unless stated.
  std::function<Vec6(double)> leader_motion_source;   ///< ΔX^L sent to the follower
  std::function<Vec6(double)> follower_wrench_source; ///< W^F_ext sent to the leader
  std::function<Vec6(double)> follower_local_target;  ///< X^F_d given locally (no network)
  /// Called before every physics step (e.g. the hand model).
  std::function<void(Session &)> before_step;

  /// One physics step and every loop tick that falls due.
  void step();
  /// Steps until t_s.
  void run_until(double t_s);

  double t_s() const { return world_.t_s(); }
  World &world() { return world_; }
  Rig *leader() { return leader_; }
  Rig *follower() { return follower_; }
  d6::control::LeaderController &leader_ctl() { return lnode_.controller(); }
  d6::control::FollowerController &follower_ctl() { return fnode_.controller(); }
  d6::nodes::LeaderNode &leader_node() { return lnode_; }
  d6::nodes::FollowerNode &follower_node() { return fnode_; }
  /// Measured TCP poses (flange state as published at f_c ⊕ Delta6 measurement).
  Vec6 leader_tcp_measured() const;
  Vec6 follower_tcp_measured() const;
  /// The held teleop samples at the receivers.
  /// (Zero before the first sample.)
  Vec6 leader_reference_held() const { return lnode_.feedback_wrench_held(); }
  Vec6 follower_increment_held() const { return fnode_.increment_held(); }
  /// The initial TCP poses captured at activation (X^L_0, X^F_0).
  const Vec6 &leader_tcp0() const { return lnode_.controller().tcp_pose_0(); }
  const Vec6 &follower_tcp0() const { return fnode_.controller().tcp_pose_0(); }
  /// Fresh → stale transitions of the held teleop streams (the watchdog fired):
  /// the leader's haptic reference W^L_d and the follower's target ΔX^L.
  uint64_t leader_watchdog_timeouts() const { return lnode_.feedback().timeouts(); }
  uint64_t follower_watchdog_timeouts() const { return fnode_.setpoints().timeouts(); }
  /// Control steps whose command carried a latched controller fault.
  uint64_t leader_faults() const { return lnode_.counters().controller_faults; }
  uint64_t follower_faults() const { return fnode_.counters().controller_faults; }
  uint64_t packets_lost() const;
  uint64_t packets_sent() const;

 private:
  void publish_arm_states();
  void sample_sensors();
  void leader_tick();
  void follower_tick();
  void tele_tick();
  void deliver();
  static d6::control::FrameState flange_state(const Rig &r);
  static d6::control::FrameState delta6_state(const Rig &r);
  static d6::nodes::SensorSample sensor_sample(const Rig &r, int64_t t_ns);

  World world_;
  Rig *leader_ = nullptr;
  Rig *follower_ = nullptr;
  d6::nodes::LeaderNode lnode_;
  d6::nodes::FollowerNode fnode_;
  /// The nodes' latest inputs: the arm states as published at f_c, the
  /// Delta6 samples of the physics step.
  d6::nodes::LeaderNodeInputs lin_;
  d6::nodes::FollowerNodeInputs fin_;
  /// Leader → server and follower → server legs; with server.legs = 2 the
  /// server forwards each message on arrival over a second, independent leg
  /// (l2f2_: server → follower, f2l2_: server → leader) with the same profile.
  d6::netem::DelayLine<d6::nodes::TeleopSetpoint> l2f_, l2f2_;
  d6::netem::DelayLine<d6::nodes::TeleopFeedback> f2l_, f2l2_;
  int legs_ = 1;
  int64_t fc_period_ns_, loop_l_ns_, loop_f_ns_, tele_ns_;
  int64_t next_fc_ = 0, next_l_ = 0, next_f_ = 0, next_tele_ = 0;
  uint64_t seq_l2f_ = 0, seq_f2l_ = 0;  ///< of the generated streams
  const volatile std::sig_atomic_t *stop_ = nullptr;
};

}  // namespace d6sim
