#pragma once
/// @file session.hpp
/// One simulated teleoperation session: the ODE world with the leader and/or
/// follower rig, the real controllers (host/control: LeaderController,
/// FollowerController, coupling, latest-sample hold + watchdog) at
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

#include "control/coupling.hpp"
#include "control/follower.hpp"
#include "control/leader.hpp"
#include "control/watchdog.hpp"
#include "d6sim/config.hpp"
#include "netem/netem.hpp"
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
  d6::control::LeaderController &leader_ctl() { return lctl_; }
  d6::control::FollowerController &follower_ctl() { return fctl_; }
  /// Measured TCP poses (flange state as published at f_c ⊕ Delta6 measurement).
  Vec6 leader_tcp_measured() const;
  Vec6 follower_tcp_measured() const;
  /// The held teleop samples at the receivers.
  /// (Zero before the first sample.)
  Vec6 leader_reference_held() const { return lref_.value(); }
  Vec6 follower_increment_held() const { return fdx_.value(); }
  /// The initial TCP poses captured at activation (X^L_0, X^F_0).
  const Vec6 &leader_tcp0() const { return lctl_.tcp_pose_0(); }
  const Vec6 &follower_tcp0() const { return fctl_.tcp_pose_0(); }
  /// Fresh → stale transitions of the held teleop streams (the watchdog fired):
  /// the leader's haptic reference W^L_d and the follower's target ΔX^L.
  uint64_t leader_watchdog_timeouts() const { return lref_.timeouts(); }
  uint64_t follower_watchdog_timeouts() const { return fdx_.timeouts(); }
  uint64_t leader_faults() const { return lfaults_; }
  uint64_t follower_faults() const { return ffaults_; }
  uint64_t packets_lost() const;
  uint64_t packets_sent() const;

 private:
  void publish_arm_states();
  void leader_tick();
  void follower_tick();
  void tele_tick();
  void deliver();
  static d6::control::FrameState flange_state(const Rig &r);
  static d6::control::FrameState delta6_state(const Rig &r);

  World world_;
  Rig *leader_ = nullptr;
  Rig *follower_ = nullptr;
  d6::control::LeaderController lctl_;
  d6::control::FollowerController fctl_;
  d6::control::FrameState lflange_meas_, fflange_meas_;
  uint64_t fflange_seq_ = 0;  ///< follower command seq the published state contains (0: measured)
  struct TeleMsg {
    uint64_t seq = 0;
    int64_t stamp_ns = 0;  ///< sender's clock at send time
    Vec6 value = Vec6::Zero();
  };
  /// Leader → server and follower → server legs; with server.legs = 2 the
  /// server forwards each message on arrival over a second, independent leg
  /// (l2f2_: server → follower, f2l2_: server → leader) with the same profile.
  d6::netem::DelayLine<TeleMsg> l2f_, f2l_, l2f2_, f2l2_;
  int legs_ = 1;
  d6::control::LatestSampleHold<Vec6> lref_, fdx_;
  Vec6 fext_last_ = Vec6::Zero();
  int64_t fc_period_ns_, loop_l_ns_, loop_f_ns_, tele_ns_;
  int64_t next_fc_ = 0, next_l_ = 0, next_f_ = 0, next_tele_ = 0;
  double dt_l_, dt_f_;
  uint64_t seq_l2f_ = 0, seq_f2l_ = 0;
  uint64_t lfaults_ = 0, ffaults_ = 0;
  const volatile std::sig_atomic_t *stop_ = nullptr;
};

}  // namespace d6sim
