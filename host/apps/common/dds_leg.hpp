#pragma once
/// @file dds_leg.hpp
/// The nodes' teleop leg over DDS through d6-server (`--teleop dds`), beside
/// the LCM leg (`TeleopLeg`): the same LCM message content goes out through a
/// teleop::TeleopEndpoint of the node's role, and what arrives (validated at
/// the boundary by the endpoint's StreamGate) is handed to the same callback
/// the LCM subscription calls, so the node's own validation and watchdog are
/// the one path for both legs. No network model on the node: with DDS the
/// server emulates the network (`d6-server --net`).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>

#include "d6lcm/teleop_feedback_t.hpp"
#include "d6lcm/teleop_setpoint_t.hpp"
#include "runtime/config.hpp"
#include "teleop/endpoint.hpp"

namespace d6::apps {

/// teleop.transport and teleop.dds.*, read and checked from the config.
struct DdsSettings {
  bool enabled = false;     ///< teleop.transport == dds
  std::string session;      ///< teleop.dds.session
  std::string xml;          ///< teleop.dds.xml: the role's Cyclone XML (scripts/pki OUT/ROLE.S/cyclone.xml)
  uint32_t domain = 0;      ///< teleop.dds.domain
  bool insecure = false;    ///< teleop.dds.insecure (closed lab LAN only)
};
/// Throws rt::ConfigError naming the key. With transport dds, teleop.net
/// must be local: the server emulates the network, not the node.
DdsSettings read_dds(const rt::Config &c);

class DdsLeg {
 public:
  /// Throws teleop::DdsError (Cyclone's reason) when the participant is refused.
  DdsLeg(teleop::Role role, const DdsSettings &s, double watchdog_timeout_s);

  /// Sends one teleop message of the node's role (setpoint: leader, feedback: follower).
  void send(const d6lcm::teleop_setpoint_t &m) { count(ep_.send_setpoint(m)); }
  void send(const d6lcm::teleop_feedback_t &m) { count(ep_.send_feedback(m)); }

  /// Takes what has arrived (the role's input type In) and calls cb(msg, arrival_ns) for each accepted one.
  template <class In, class Fn>
  int poll(const Fn &cb) {
    if constexpr (std::is_same_v<In, d6lcm::teleop_setpoint_t>)
      return ep_.poll_setpoint(cb);
    else
      return ep_.poll_feedback(cb);
  }
  /// The announce heartbeat and the session state; logs `event=session` on a change.
  void spin(int64_t now_ns);

  uint64_t sent() const { return sent_; }
  uint64_t write_errors() const { return ep_.write_errors(); }
  /// Dropped at the boundary (non-finite / out of range; late or stale seq).
  uint64_t invalid() const { return ep_.rx_counters().invalid; }
  uint64_t late() const { return ep_.rx_counters().late + ep_.rx_counters().stale_seq; }
  const teleop::SessionView &session() const { return ep_.session(); }
  std::string describe() const;

 private:
  void count(bool ok) { sent_ += ok ? 1 : 0; }
  teleop::TeleopEndpoint ep_;
  std::string session_;
  uint64_t sent_ = 0;
  bool logged_ = false;
  bool last_paired_ = false, last_accepted_ = false;
  int last_state_ = -1;
  std::string last_reason_;
};

}  // namespace d6::apps
