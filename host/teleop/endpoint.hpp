#pragma once
/// @file endpoint.hpp
/// One side's DDS endpoint of the teleop leg through d6-server: the
/// participant (from the role's Cyclone XML), the writers and readers of its
/// role with the stream / session QoS, take-latest, validation at the
/// boundary (StreamGate: non-finite / out of range, late, duplicate or older
/// seq → dropped and counted), the session announce (a heartbeat) and the
/// server's status and reply. The nodes keep their LCM message types:
///
///   leader:   ep.send_setpoint(sp);  ep.poll_feedback([](const teleop_feedback_t &fb, int64_t t) {...});
///   follower: ep.send_feedback(fb);  ep.poll_setpoint([](const teleop_setpoint_t &sp, int64_t t) {...});
///   both:     ep.spin(now_ns) once per loop (announce + session state).
#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "d6lcm/teleop_feedback_t.hpp"
#include "d6lcm/teleop_setpoint_t.hpp"
#include "session_types.h"
#include "teleop/participant.hpp"
#include "teleop/validate.hpp"

namespace d6::teleop {

enum class Role { kLeader, kFollower };
const char *role_name(Role r);

struct EndpointOptions {
  uint32_t domain_id = 0;
  std::string xml_path;          ///< the role's Cyclone XML ("" = Cyclone defaults)
  bool insecure = false;         ///< allow an XML without DDS Security (closed lab LAN only)
  std::string session = "s1";
  std::string client_name;       ///< free text in the announce
  double watchdog_timeout_s = 0.25;  ///< older source times are dropped (late)
  double announce_period_s = 0.2;    ///< heartbeat to the server
  int32_t stream_depth = 1;      ///< keep-last depth of the stream reader (1 = latest wins)
  Limits limits;
};

/// What the endpoint knows about its session, from the server.
struct SessionView {
  bool have_status = false;
  d6dds_SessionState state = d6dds_SESSION_WAITING;
  bool leader_present = false;
  bool follower_present = false;
  bool paired = false;        ///< active, and this participant is its side of it
  std::string net;
  std::string status_reason;  ///< why the state last changed
  bool have_reply = false;
  bool accepted = false;
  std::string reply_reason;   ///< why the server accepted / refused this participant
};

class TeleopEndpoint {
 public:
  /// Throws DdsError (with Cyclone's reason) when the participant, a topic
  /// or an endpoint is refused, e.g. by DDS Security.
  TeleopEndpoint(Role role, const EndpointOptions &o);
  ~TeleopEndpoint();
  TeleopEndpoint(const TeleopEndpoint &) = delete;
  TeleopEndpoint &operator=(const TeleopEndpoint &) = delete;

  using SetpointFn = std::function<void(const d6lcm::teleop_setpoint_t &, int64_t arrival_ns)>;
  using FeedbackFn = std::function<void(const d6lcm::teleop_feedback_t &, int64_t arrival_ns)>;
  /// Every stream sample taken, before validation (for latency statistics).
  using ObserverFn = std::function<void(int64_t seq, int64_t source_time_ns, int64_t arrival_ns)>;

  /// Leader only (std::logic_error otherwise). False when the write failed.
  bool send_setpoint(const d6lcm::teleop_setpoint_t &m);
  /// Leader only: takes the waiting feedback, calls cb for each accepted one
  /// in order; returns how many were accepted.
  int poll_feedback(const FeedbackFn &cb);
  /// Follower only.
  bool send_feedback(const d6lcm::teleop_feedback_t &m);
  int poll_setpoint(const SetpointFn &cb);

  /// Announces on its period and reads the session status / reply.
  void spin(int64_t now_ns);
  /// Blocks until a stream sample is waiting or timeout_ns passes; true if one is.
  bool wait_stream(int64_t timeout_ns);
  /// A command on this session (CMD_SET_NET with a profile name, CMD_STOP).
  bool send_command(d6dds_SessionCommandKind kind, const std::string &net = "");

  void set_observer(ObserverFn f) { observer_ = std::move(f); }
  Role role() const { return role_; }
  const SessionView &session() const { return view_; }
  const StreamCounters &rx_counters() const { return gate_.counters(); }
  uint64_t write_errors() const { return write_errors_; }
  const Participant &participant() const { return *participant_; }

 private:
  void announce(int64_t now_ns);
  void read_session();
  template <class DdsT, class LcmT, class Fn>
  int poll_stream(const Fn &cb);

  Role role_;
  EndpointOptions opt_;
  std::unique_ptr<Participant> participant_;
  dds_entity_t pub_ = 0, sub_ = 0;
  dds_entity_t stream_writer_ = 0, stream_reader_ = 0;
  dds_entity_t announce_writer_ = 0, command_writer_ = 0;
  dds_entity_t status_reader_ = 0, reply_reader_ = 0;
  dds_entity_t waitset_ = 0, stream_cond_ = 0;
  StreamGate gate_;
  SessionView view_;
  ObserverFn observer_;
  int64_t next_announce_ns_ = 0;
  uint64_t write_errors_ = 0;
};

}  // namespace d6::teleop
