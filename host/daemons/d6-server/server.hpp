#pragma once
/// @file server.hpp
/// d6-server: the only path between a leader and a follower. It reads the
/// "up" topics of every session (partition "*"), checks who wrote each sample
/// (the writer's partition is its session, its participant must be the
/// session's side), validates it (teleop::StreamGate), passes it through the
/// per-direction network emulation (host/netem, Table I profiles), writes it
/// on the "down" topic of the session at its arrival time, and records
/// everything in the session's LCM log.
#include <dds/dds.h>

#include <climits>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>

#include "d6lcm/server_relay_t.hpp"
#include "netem/netem.hpp"
#include "session_log.hpp"
#include "session_types.h"
#include "sessions.hpp"
#include "teleop/participant.hpp"
#include "teleop/validate.hpp"
#include "teleop_types.h"
#include "video/link.hpp"
#include "video/recorder.hpp"

namespace d6::server {

struct ServerOptions {
  uint32_t domain_id = 0;
  std::string xml_path;           ///< the server's Cyclone XML (scripts/pki: server/cyclone.xml)
  bool insecure = false;          ///< allow an XML without DDS Security
  std::string net = "local";      ///< Table I profile of both directions at start
  uint64_t seed = 1;
  bool allow_reordering = true;
  double side_timeout_s = 1.0;    ///< a side silent this long ends its part
  double watchdog_timeout_s = 0.25;  ///< older source times are dropped (late)
  std::string storage_dir;        ///< "" = no session logs
  double flush_period_s = 0.05;
  bool record_video = true;       ///< with storage: DIR/SESSION.avi (MJPG) of the forwarded frames
  size_t video_max_bytes = 1 << 20;
  teleop::Limits limits;
};

/// What happened to the messages of one session.
struct RelayCounters {
  uint64_t received[3] = {0, 0, 0};  ///< [0] setpoints, [1] feedback, [2] video frames
  uint64_t forwarded[3] = {0, 0, 0};
  uint64_t lost_netem = 0, invalid = 0, late = 0, stale_seq = 0, unpaired = 0, no_peer = 0;
  uint64_t dropped() const { return lost_netem + invalid + late + stale_seq + unpaired + no_peer; }
};

class Server {
 public:
  /// Throws teleop::DdsError / std::runtime_error with the reason.
  explicit Server(const ServerOptions &o);
  ~Server();
  Server(const Server &) = delete;
  Server &operator=(const Server &) = delete;

  /// Waits up to max_wait_ns for input or the next due forward/flush, then
  /// handles everything that is due.
  void step(int64_t max_wait_ns);
  /// Flushes every session log.
  void flush();

  const SessionTable &table() const { return table_; }
  const RelayCounters *counters(const std::string &session) const;
  /// Samples whose writer could not be identified or whose session was never announced.
  uint64_t unknown() const { return unknown_; }
  bool secure() const { return participant_->secure(); }

 private:
  struct PendingSp {
    d6dds_TeleopSetpoint m;
    int64_t rx_ns;
  };
  struct PendingFb {
    d6dds_TeleopFeedback m;
    int64_t rx_ns;
  };
  struct PendingVideo {
    video::Frame f;
    int64_t rx_ns;
  };
  struct Live {
    dds_entity_t pub = 0, setpoint_w = 0, feedback_w = 0, video_w = 0, status_w = 0, reply_w = 0;
    netem::DelayLine<PendingVideo> video_line;
    int64_t last_video_capture_ns = INT64_MIN;
    std::unique_ptr<video::Recorder> recorder;
    netem::DelayLine<PendingSp> sp_line;
    netem::DelayLine<PendingFb> fb_line;
    std::string net[2];
    teleop::StreamGate gate[2];
    std::unique_ptr<SessionLog> log;
    RelayCounters c;
    std::map<Guid, std::string> last_reply;
  };
  struct WriterInfo {
    bool ok = false;
    std::string session;
    Guid participant{};
  };

  const WriterInfo &writer_info(dds_entity_t reader, dds_instance_handle_t h);
  Live &live(const std::string &session);
  void set_net(Live &l, const std::string &session, const std::string &profile);
  void publish_status(const std::string &session);
  void reply(Live &l, const std::string &session, const Guid &g, SideRole role, bool accepted,
             const std::string &reason);
  void take_announces(int64_t now);
  void take_commands();
  void take_setpoints();
  void take_feedback();
  void take_video();
  void forward_due(int64_t now);
  void record(Live &l, const std::string &session, const video::Frame &f);
  void log_relay(Live &l, const std::string &session, int8_t dir, int8_t outcome, int64_t seq, int64_t src,
                 int64_t rx, int64_t fwd);
  int64_t next_due_ns() const;

  ServerOptions opt_;
  std::unique_ptr<teleop::Participant> participant_;
  dds_entity_t sub_ = 0;
  dds_entity_t t_sp_down_ = 0, t_fb_down_ = 0, t_video_down_ = 0, r_video_ = 0, t_status_ = 0, t_reply_ = 0;
  dds_entity_t r_sp_ = 0, r_fb_ = 0, r_announce_ = 0, r_command_ = 0;
  dds_entity_t waitset_ = 0;
  SessionTable table_;
  std::map<std::string, Live> live_;
  std::map<dds_entity_t, std::unordered_map<dds_instance_handle_t, WriterInfo>> writers_;
  uint64_t unknown_ = 0;
};

}  // namespace d6::server
