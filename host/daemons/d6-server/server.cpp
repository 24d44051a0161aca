#include "server.hpp"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <stdexcept>

#include "d6lcm/teleop_feedback_t.hpp"
#include "d6lcm/teleop_setpoint_t.hpp"
#include "runtime/clock.hpp"
#include "teleop/convert.hpp"
#include "teleop/topics.hpp"

namespace d6::server {

using teleop::dds_check;
using teleop::Qos;
using R = d6lcm::server_relay_t;

namespace {
constexpr int kStreamDepth = 64;  // every session shares one keyless instance per topic
constexpr int64_t kIdleWaitNs = 10000000;  // timeouts are checked at least this often

template <size_t N>
void copy_str(char (&dst)[N], const std::string &s) {
  std::memset(dst, 0, N);
  std::memcpy(dst, s.data(), s.size() < N - 1 ? s.size() : N - 1);
}
// FNV-1a: the same per-session seed with every standard library.
uint64_t fnv1a(const std::string &s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}
dds_entity_t topic(dds_entity_t pp, const dds_topic_descriptor_t *d, const char *name) {
  return dds_check(dds_create_topic(pp, d, name, nullptr, nullptr), std::string("topic ") + name);
}
std::string bounded(const char *s, size_t n) { return std::string(s, strnlen(s, n)); }
}  // namespace

Server::Server(const ServerOptions &o) : opt_(o), table_(static_cast<int64_t>(o.side_timeout_s * 1e9)) {
  if (!netem::profile_by_name(o.net)) throw std::runtime_error("unknown network profile '" + o.net + "'");
  const teleop::RoleConfig cfg = teleop::load_role_config(o.xml_path);
  if (!cfg.secure && !o.insecure)
    throw std::runtime_error(
        "DDS Security is on by default, but " +
        (o.xml_path.empty() ? std::string("no --xml was given") : "'" + o.xml_path + "' has no <Security>") +
        ": pass the server's cyclone.xml from scripts/pki, or --insecure on a closed lab LAN");
  if (cfg.secure && o.insecure)
    throw std::runtime_error("--insecure, but '" + o.xml_path + "' enables DDS Security: pass an XML without it");
  if (!o.storage_dir.empty() && mkdir(o.storage_dir.c_str(), 0755) != 0 && errno != EEXIST)
    throw std::runtime_error("cannot create the storage folder '" + o.storage_dir + "': " + std::strerror(errno));
  participant_ = std::make_unique<teleop::Participant>(o.domain_id, cfg);
  const dds_entity_t pp = participant_->handle();
  {
    Qos q(dds_create_qos());
    dds_qset_partition1(q.get(), "*");
    sub_ = dds_check(dds_create_subscriber(pp, q.get(), nullptr), "subscriber");
  }
  Qos stream(teleop::stream_qos(kStreamDepth)), state(teleop::state_qos()), cmd(teleop::command_qos());
  dds_qset_history(state.get(), DDS_HISTORY_KEEP_LAST, 4);
  r_sp_ = dds_check(dds_create_reader(sub_, topic(pp, &d6dds_TeleopSetpoint_desc, teleop::kTopicSetpointUp),
                                      stream.get(), nullptr),
                    "setpoint reader");
  r_fb_ = dds_check(dds_create_reader(sub_, topic(pp, &d6dds_TeleopFeedback_desc, teleop::kTopicFeedbackUp),
                                      stream.get(), nullptr),
                    "feedback reader");
  r_video_ = dds_check(dds_create_reader(sub_, topic(pp, &d6dds_VideoFrame_desc, teleop::kTopicVideoUp),
                                         stream.get(), nullptr),
                       "video reader");
  r_announce_ = dds_check(dds_create_reader(sub_, topic(pp, &d6dds_SessionAnnounce_desc, teleop::kTopicAnnounce),
                                            state.get(), nullptr),
                          "announce reader");
  r_command_ = dds_check(dds_create_reader(sub_, topic(pp, &d6dds_SessionCommand_desc, teleop::kTopicCommand),
                                           cmd.get(), nullptr),
                         "command reader");
  t_sp_down_ = topic(pp, &d6dds_TeleopSetpoint_desc, teleop::kTopicSetpointDown);
  t_fb_down_ = topic(pp, &d6dds_TeleopFeedback_desc, teleop::kTopicFeedbackDown);
  t_video_down_ = topic(pp, &d6dds_VideoFrame_desc, teleop::kTopicVideoDown);
  t_status_ = topic(pp, &d6dds_SessionStatus_desc, teleop::kTopicStatus);
  t_reply_ = topic(pp, &d6dds_SessionReply_desc, teleop::kTopicReply);
  waitset_ = dds_check(dds_create_waitset(pp), "waitset");
  for (dds_entity_t r : {r_sp_, r_fb_, r_video_, r_announce_, r_command_})
    dds_check(dds_waitset_attach(waitset_, dds_check(dds_create_readcondition(r, DDS_ANY_STATE), "condition"), r),
              "waitset");
}

Server::~Server() {
  flush();
  live_.clear();
  participant_.reset();
}

void Server::flush() {
  for (auto &[n, l] : live_)
    if (l.log) l.log->flush();
}

const RelayCounters *Server::counters(const std::string &session) const {
  auto it = live_.find(session);
  return it == live_.end() ? nullptr : &it->second.c;
}

const Server::WriterInfo &Server::writer_info(dds_entity_t reader, dds_instance_handle_t h) {
  auto &m = writers_[reader];
  auto it = m.find(h);
  if (it != m.end() && it->second.ok) return it->second;
  WriterInfo w;
  if (dds_builtintopic_endpoint_t *e = dds_get_matched_publication_data(reader, h)) {
    uint32_t n = 0;
    char **ps = nullptr;
    if (dds_qget_partition(e->qos, &n, &ps) && n == 1 && teleop::valid_session_name(ps[0])) {
      w.ok = true;
      w.session = ps[0];
      std::memcpy(w.participant.data(), e->participant_key.v, 16);
    }
    for (uint32_t i = 0; i < n; ++i) dds_free(ps[i]);
    dds_free(ps);
    dds_builtintopic_free_endpoint(e);
  }
  return m[h] = w;
}

Server::Live &Server::live(const std::string &session) {
  auto it = live_.find(session);
  if (it != live_.end()) return it->second;
  Live &l = live_[session];
  const dds_entity_t pp = participant_->handle();
  Qos pq(dds_create_qos());
  dds_qset_partition1(pq.get(), session.c_str());
  l.pub = dds_check(dds_create_publisher(pp, pq.get(), nullptr), "publisher of " + session);
  Qos stream(teleop::stream_qos(1)), state(teleop::state_qos());
  l.setpoint_w = dds_check(dds_create_writer(l.pub, t_sp_down_, stream.get(), nullptr), "setpoint writer");
  l.feedback_w = dds_check(dds_create_writer(l.pub, t_fb_down_, stream.get(), nullptr), "feedback writer");
  l.video_w = dds_check(dds_create_writer(l.pub, t_video_down_, stream.get(), nullptr), "video writer");
  l.status_w = dds_check(dds_create_writer(l.pub, t_status_, state.get(), nullptr), "status writer");
  l.reply_w = dds_check(dds_create_writer(l.pub, t_reply_, state.get(), nullptr), "reply writer");
  const int64_t to = static_cast<int64_t>(opt_.watchdog_timeout_s * 1e9);
  l.gate[0] = teleop::StreamGate(to, opt_.limits);
  l.gate[1] = teleop::StreamGate(to, opt_.limits);
  set_net(l, session, opt_.net);
  if (!opt_.storage_dir.empty())
    l.log = std::make_unique<SessionLog>(opt_.storage_dir + "/" + session + ".lcmlog",
                                         static_cast<int64_t>(opt_.flush_period_s * 1e9));
  spdlog::info("session={} created net={} log={}", session, opt_.net, l.log ? l.log->path() : "none");
  return l;
}

void Server::set_net(Live &l, const std::string &session, const std::string &name) {
  const auto p = netem::profile_by_name(name);
  if (!p) return;
  const uint64_t base = opt_.seed ^ fnv1a(session);
  l.sp_line.link() = netem::Link(p->link(base * 2 + 1, opt_.allow_reordering));
  l.fb_line.link() = netem::Link(p->link(base * 2 + 2, opt_.allow_reordering));
  // Video goes the feedback's way (follower -> leader), on its own seeded link.
  l.video_line.link() = netem::Link(p->link(base * 2 + 3, opt_.allow_reordering));
  l.net[0] = l.net[1] = name;
}

void Server::publish_status(const std::string &session) {
  const Session *s = table_.find(session);
  if (!s) return;
  Live &l = live(session);
  d6dds_SessionStatus st{};
  copy_str(st.session, session);
  st.state = s->state == State::kActive    ? d6dds_SESSION_ACTIVE
             : s->state == State::kStopped ? d6dds_SESSION_STOPPED
                                           : d6dds_SESSION_WAITING;
  st.leader_present = s->side[0].present;
  st.follower_present = s->side[1].present;
  std::memcpy(st.leader_guid, s->side[0].guid.data(), 16);
  std::memcpy(st.follower_guid, s->side[1].guid.data(), 16);
  copy_str(st.net, l.net[0]);
  st.t_ns = rt::now_ns();
  copy_str(st.reason, s->reason);
  st.relayed_setpoints = static_cast<long long>(l.c.forwarded[0]);
  st.relayed_feedback = static_cast<long long>(l.c.forwarded[1]);
  st.dropped = static_cast<long long>(l.c.dropped());
  dds_write(l.status_w, &st);
  spdlog::info("session={} state={} leader={} follower={} net={} reason=\"{}\"", session,
               s->state == State::kActive ? "active" : s->state == State::kStopped ? "stopped" : "waiting",
               s->side[0].present, s->side[1].present, l.net[0], s->reason);
}

void Server::reply(Live &l, const std::string &session, const Guid &g, SideRole role, bool accepted,
                   const std::string &reason) {
  const std::string key = (accepted ? "1|" : "0|") + reason;
  auto it = l.last_reply.find(g);
  if (it != l.last_reply.end() && it->second == key) return;
  l.last_reply[g] = key;
  d6dds_SessionReply r{};
  std::memcpy(r.client_guid, g.data(), 16);
  copy_str(r.session, session);
  r.role = role == SideRole::kLeader ? d6dds_ROLE_LEADER : d6dds_ROLE_FOLLOWER;
  r.accepted = accepted;
  copy_str(r.reason, reason);
  r.t_ns = rt::now_ns();
  dds_write(l.reply_w, &r);
  if (!accepted) spdlog::warn("session={} refused {} {}: {}", session, side_name(role), teleop::guid_hex(g), reason);
}

void Server::take_announces(int64_t now) {
  d6dds_SessionAnnounce a[8];
  void *p[8];
  dds_sample_info_t info[8];
  for (int i = 0; i < 8; ++i) p[i] = &a[i];
  int n;
  while ((n = dds_take(r_announce_, p, info, 8, 8)) > 0) {
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const WriterInfo &w = writer_info(r_announce_, info[i].publication_handle);
      const std::string session = bounded(a[i].session, sizeof a[i].session);
      if (!w.ok || w.session != session || std::memcmp(w.participant.data(), a[i].client_guid, 16) != 0 ||
          (a[i].role != d6dds_ROLE_LEADER && a[i].role != d6dds_ROLE_FOLLOWER)) {
        ++unknown_;
        continue;
      }
      const SideRole role = a[i].role == d6dds_ROLE_LEADER ? SideRole::kLeader : SideRole::kFollower;
      Live &l = live(session);
      const AnnounceResult r =
          table_.announce(session, role, w.participant, bounded(a[i].client_name, sizeof a[i].client_name), now);
      if (r.changed) {
        l.gate[static_cast<int>(role)].reset_seq();  // a new sender starts its own seq
        publish_status(session);
      }
      reply(l, session, w.participant, role, r.accepted, r.reason);
    }
    if (n < 8) break;
  }
}

void Server::take_commands() {
  d6dds_SessionCommand c[8];
  void *p[8];
  dds_sample_info_t info[8];
  for (int i = 0; i < 8; ++i) p[i] = &c[i];
  const int n = dds_take(r_command_, p, info, 8, 8);
  for (int i = 0; i < n; ++i) {
    if (!info[i].valid_data) continue;
    const WriterInfo &w = writer_info(r_command_, info[i].publication_handle);
    const std::string session = bounded(c[i].session, sizeof c[i].session);
    const Session *s = table_.find(session);
    if (!w.ok || w.session != session || !s) {
      ++unknown_;
      continue;
    }
    const char *by = s->is_side(SideRole::kLeader, w.participant)     ? "leader"
                     : s->is_side(SideRole::kFollower, w.participant) ? "follower"
                                                                      : nullptr;
    Live &l = live(session);
    if (!by) {
      ++l.c.unpaired;
      spdlog::warn("session={} command from a participant that is not its side: ignored", session);
      continue;
    }
    if (c[i].command == d6dds_CMD_SET_NET) {
      const std::string net = bounded(c[i].net, sizeof c[i].net);
      if (!netem::profile_by_name(net)) {
        spdlog::warn("session={} set-net '{}' from the {}: unknown profile, ignored", session, net, by);
        continue;
      }
      set_net(l, session, net);
      table_.get(session).reason = std::string("network emulation set to ") + net + " by the " + by;
      publish_status(session);
    } else if (c[i].command == d6dds_CMD_STOP) {
      table_.stop(session, std::string("the ") + by);
      publish_status(session);
    }
  }
}

void Server::log_relay(Live &l, const std::string &session, int8_t dir, int8_t outcome, int64_t seq, int64_t src,
                       int64_t rx, int64_t fwd) {
  switch (outcome) {
    case R::FORWARDED: ++l.c.forwarded[dir - 1]; break;  // DIR_ 1, 2, 3
    case R::LOST_NETEM: ++l.c.lost_netem; break;
    case R::INVALID: ++l.c.invalid; break;
    case R::LATE: ++l.c.late; break;
    case R::STALE_SEQ: ++l.c.stale_seq; break;
    case R::UNPAIRED: ++l.c.unpaired; break;
    case R::NO_PEER: ++l.c.no_peer; break;
    default: break;
  }
  if (!l.log) return;
  R r;
  r.session = session;
  r.direction = dir;
  r.outcome = outcome;
  r.seq = seq;
  r.source_time_ns = src;
  r.receive_ns = rx;
  r.forward_ns = fwd;
  r.net = l.net[dir == R::DIR_SETPOINT ? 0 : 1];
  l.log->write("SERVER_RELAY", r, fwd ? fwd : rx);
}

namespace {
int8_t outcome_of(teleop::Verdict v) {
  switch (v) {
    case teleop::Verdict::kInvalid: return R::INVALID;
    case teleop::Verdict::kLate: return R::LATE;
    case teleop::Verdict::kStaleSeq: return R::STALE_SEQ;
    default: return R::FORWARDED;
  }
}
}  // namespace

void Server::take_setpoints() {
  constexpr int kN = 32;
  d6dds_TeleopSetpoint m[kN];
  void *p[kN];
  dds_sample_info_t info[kN];
  for (int i = 0; i < kN; ++i) p[i] = &m[i];
  int n;
  while ((n = dds_take(r_sp_, p, info, kN, kN)) > 0) {
    const int64_t rx = rt::now_ns();
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const WriterInfo &w = writer_info(r_sp_, info[i].publication_handle);
      if (!w.ok || !table_.find(w.session)) {
        ++unknown_;
        continue;
      }
      ++live(w.session).c.received[0];
      Live &l = live(w.session);
      const Session &s = *table_.find(w.session);
      int8_t out = R::FORWARDED;
      if (!s.is_side(SideRole::kLeader, w.participant)) {
        out = R::UNPAIRED;
      } else {
        table_.seen(w.session, SideRole::kLeader, w.participant, rx);
        if (bounded(m[i].session, sizeof m[i].session) != w.session)
          out = R::INVALID;
        else
          out = outcome_of(l.gate[0].check(teleop::to_lcm(m[i]), rx));
        if (out == R::FORWARDED && !s.active()) out = R::NO_PEER;
        if (out == R::FORWARDED && !l.sp_line.send(PendingSp{m[i], rx}, rx)) out = R::LOST_NETEM;
      }
      if (out != R::FORWARDED) log_relay(l, w.session, R::DIR_SETPOINT, out, m[i].seq, m[i].source_time_ns, rx, 0);
    }
    if (n < kN) break;
  }
}

void Server::take_feedback() {
  constexpr int kN = 32;
  d6dds_TeleopFeedback m[kN];
  void *p[kN];
  dds_sample_info_t info[kN];
  for (int i = 0; i < kN; ++i) p[i] = &m[i];
  int n;
  while ((n = dds_take(r_fb_, p, info, kN, kN)) > 0) {
    const int64_t rx = rt::now_ns();
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const WriterInfo &w = writer_info(r_fb_, info[i].publication_handle);
      if (!w.ok || !table_.find(w.session)) {
        ++unknown_;
        continue;
      }
      Live &l = live(w.session);
      ++l.c.received[1];
      const Session &s = *table_.find(w.session);
      int8_t out = R::FORWARDED;
      if (!s.is_side(SideRole::kFollower, w.participant)) {
        out = R::UNPAIRED;
      } else {
        table_.seen(w.session, SideRole::kFollower, w.participant, rx);
        if (bounded(m[i].session, sizeof m[i].session) != w.session)
          out = R::INVALID;
        else
          out = outcome_of(l.gate[1].check(teleop::to_lcm(m[i]), rx));
        if (out == R::FORWARDED && !s.active()) out = R::NO_PEER;
        if (out == R::FORWARDED && !l.fb_line.send(PendingFb{m[i], rx}, rx)) out = R::LOST_NETEM;
      }
      if (out != R::FORWARDED) log_relay(l, w.session, R::DIR_FEEDBACK, out, m[i].seq, m[i].source_time_ns, rx, 0);
    }
    if (n < kN) break;
  }
}

void Server::take_video() {
  constexpr int kN = 8;
  void *p[kN] = {nullptr};
  dds_sample_info_t info[kN];
  int n;
  while ((n = dds_take(r_video_, p, info, kN, kN)) > 0) {
    const int64_t rx = rt::now_ns();
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto &m = *static_cast<const d6dds_VideoFrame *>(p[i]);
      const WriterInfo &w = writer_info(r_video_, info[i].publication_handle);
      if (!w.ok || !table_.find(w.session)) {
        ++unknown_;
        continue;
      }
      Live &l = live(w.session);
      ++l.c.received[2];
      const Session &s = *table_.find(w.session);
      // The camera is its own participant: the permissions (follower.S
      // only may write d6_video_up in partition S) say who it is.
      int8_t out = R::FORWARDED;
      const int64_t watchdog = static_cast<int64_t>(opt_.watchdog_timeout_s * 1e9);
      if (bounded(m.session, sizeof m.session) != w.session || m.width_px == 0 || m.height_px == 0 ||
          m.jpeg._length == 0 || m.jpeg._length > opt_.video_max_bytes || m.frame_number <= 0)
        out = R::INVALID;
      else if (rx - m.capture_time_ns > watchdog || m.capture_time_ns - rx > watchdog)
        out = R::LATE;
      else if (m.capture_time_ns <= l.last_video_capture_ns)  // a restarted camera counts from 1 again
        out = R::STALE_SEQ;
      if (out == R::FORWARDED) l.last_video_capture_ns = m.capture_time_ns;
      if (out == R::FORWARDED && !s.active()) out = R::NO_PEER;
      if (out == R::FORWARDED && !l.video_line.send(PendingVideo{video::from_dds(m), rx}, rx)) out = R::LOST_NETEM;
      if (out != R::FORWARDED) log_relay(l, w.session, R::DIR_VIDEO, out, m.frame_number, m.capture_time_ns, rx, 0);
    }
    dds_return_loan(r_video_, p, n);
    if (n < kN) break;
  }
}

void Server::forward_due(int64_t now) {
  for (auto &[name, l] : live_) {
    const Session *s = table_.find(name);
    const bool active = s && s->active();
    PendingSp sp;
    while (l.sp_line.receive(now, sp)) {
      if (!active) {
        log_relay(l, name, R::DIR_SETPOINT, R::NO_PEER, sp.m.seq, sp.m.source_time_ns, sp.rx_ns, 0);
        continue;
      }
      dds_write(l.setpoint_w, &sp.m);
      const int64_t fwd = rt::now_ns();
      log_relay(l, name, R::DIR_SETPOINT, R::FORWARDED, sp.m.seq, sp.m.source_time_ns, sp.rx_ns, fwd);
      if (l.log) l.log->write("TELEOP_SETPOINT", teleop::to_lcm(sp.m), fwd);
    }
    PendingFb fb;
    while (l.fb_line.receive(now, fb)) {
      if (!active) {
        log_relay(l, name, R::DIR_FEEDBACK, R::NO_PEER, fb.m.seq, fb.m.source_time_ns, fb.rx_ns, 0);
        continue;
      }
      dds_write(l.feedback_w, &fb.m);
      const int64_t fwd = rt::now_ns();
      log_relay(l, name, R::DIR_FEEDBACK, R::FORWARDED, fb.m.seq, fb.m.source_time_ns, fb.rx_ns, fwd);
      if (l.log) l.log->write("TELEOP_FEEDBACK", teleop::to_lcm(fb.m), fwd);
    }
    PendingVideo v;
    while (l.video_line.receive(now, v)) {
      if (!active) {
        log_relay(l, name, R::DIR_VIDEO, R::NO_PEER, v.f.frame_number, v.f.capture_time_ns, v.rx_ns, 0);
        continue;
      }
      const d6dds_VideoFrame m = video::to_dds(v.f);
      dds_write(l.video_w, &m);
      const int64_t fwd = rt::now_ns();
      log_relay(l, name, R::DIR_VIDEO, R::FORWARDED, v.f.frame_number, v.f.capture_time_ns, v.rx_ns, fwd);
      record(l, name, v.f);
    }
    if (l.log) l.log->maybe_flush(now);
  }
}

void Server::record(Live &l, const std::string &session, const video::Frame &f) {
  if (!l.log || !opt_.record_video) return;
  if (!l.recorder) {
    l.recorder = std::make_unique<video::Recorder>(video::Recorder::free_path(opt_.storage_dir + "/" + session));
    spdlog::info("session={} recording video to {}", session, l.recorder->path());
  }
  const std::string err = l.recorder->add(f);
  if (!err.empty() && l.recorder->errors() % 30 == 1)
    spdlog::warn("session={} video frame {} not recorded: {} ({} so far)", session, f.frame_number, err,
                 l.recorder->errors());
}

int64_t Server::next_due_ns() const {
  int64_t due = INT64_MAX;
  for (const auto &[name, l] : live_) {
    if (auto a = l.sp_line.next_arrival_ns()) due = std::min(due, *a);
    if (auto a = l.fb_line.next_arrival_ns()) due = std::min(due, *a);
    if (auto a = l.video_line.next_arrival_ns()) due = std::min(due, *a);
    if (l.log) due = std::min(due, l.log->flush_due_ns());
  }
  return due;
}

void Server::step(int64_t max_wait_ns) {
  int64_t now = rt::now_ns();
  const int64_t due = next_due_ns();
  int64_t wait = std::min<int64_t>(std::min<int64_t>(max_wait_ns, kIdleWaitNs), due == INT64_MAX ? INT64_MAX : due - now);
  if (wait > 0) dds_waitset_wait(waitset_, nullptr, 0, wait);
  now = rt::now_ns();
  take_announces(now);
  take_commands();
  take_setpoints();
  take_feedback();
  take_video();
  now = rt::now_ns();
  forward_due(now);
  for (const std::string &s : table_.expire(now)) publish_status(s);
}

}  // namespace d6::server
