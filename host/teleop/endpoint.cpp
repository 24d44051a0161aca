#include "teleop/endpoint.hpp"

#include <unistd.h>

#include <cstring>
#include <stdexcept>

#include "runtime/clock.hpp"
#include "teleop/convert.hpp"
#include "teleop/topics.hpp"
#include "teleop_types.h"

namespace d6::teleop {

const char *role_name(Role r) { return r == Role::kLeader ? "leader" : "follower"; }

namespace {
dds_entity_t make_topic(dds_entity_t pp, const dds_topic_descriptor_t *desc, const char *name) {
  return dds_check(dds_create_topic(pp, desc, name, nullptr, nullptr), std::string("topic ") + name);
}
dds_entity_t make_writer(dds_entity_t pub, dds_entity_t topic, dds_qos_t *q, const char *name) {
  return dds_check(dds_create_writer(pub, topic, q, nullptr), std::string("writer on ") + name);
}
dds_entity_t make_reader(dds_entity_t sub, dds_entity_t topic, dds_qos_t *q, const char *name) {
  return dds_check(dds_create_reader(sub, topic, q, nullptr), std::string("reader on ") + name);
}
template <size_t N>
void copy_str(char (&dst)[N], const std::string &s) {
  std::memset(dst, 0, N);
  std::memcpy(dst, s.data(), s.size() < N - 1 ? s.size() : N - 1);
}
bool same_guid(const uint8_t *a, const Guid &b) { return std::memcmp(a, b.data(), 16) == 0; }
}  // namespace

TeleopEndpoint::TeleopEndpoint(Role role, const EndpointOptions &o)
    : role_(role), opt_(o), gate_(static_cast<int64_t>(o.watchdog_timeout_s * 1e9), o.limits) {
  if (!valid_session_name(o.session.c_str()))
    throw DdsError("session name '" + o.session + "' must be 1-31 of [A-Za-z0-9_]");
  if (!(o.watchdog_timeout_s > 0.0) || !(o.announce_period_s > 0.0))
    throw DdsError("watchdog_timeout_s and announce_period_s must be > 0");
  const RoleConfig cfg = load_role_config(o.xml_path);
  if (!cfg.secure && !o.insecure)
    throw DdsError("DDS Security is on by default, but " +
                   (o.xml_path.empty() ? std::string("no role XML was given") : "'" + o.xml_path + "' has no <Security>") +
                   ": use the role's cyclone.xml from scripts/pki, or insecure mode on a closed lab LAN");
  if (cfg.secure && o.insecure) throw DdsError("insecure mode, but '" + o.xml_path + "' enables DDS Security");
  participant_ = std::make_unique<Participant>(o.domain_id, cfg);
  const dds_entity_t pp = participant_->handle();
  // The session is this side's partition: the permissions allow nothing else.
  {
    Qos pq(dds_create_qos());
    dds_qset_partition1(pq.get(), o.session.c_str());
    pub_ = dds_check(dds_create_publisher(pp, pq.get(), nullptr), "publisher");
    sub_ = dds_check(dds_create_subscriber(pp, pq.get(), nullptr), "subscriber");
  }
  Qos stream_w(stream_qos(1)), stream_r(stream_qos(o.stream_depth)), state(state_qos()), cmd(command_qos());
  if (role == Role::kLeader) {
    stream_writer_ = make_writer(pub_, make_topic(pp, &d6dds_TeleopSetpoint_desc, kTopicSetpointUp), stream_w.get(),
                                 kTopicSetpointUp);
    stream_reader_ = make_reader(sub_, make_topic(pp, &d6dds_TeleopFeedback_desc, kTopicFeedbackDown),
                                 stream_r.get(), kTopicFeedbackDown);
  } else {
    stream_writer_ = make_writer(pub_, make_topic(pp, &d6dds_TeleopFeedback_desc, kTopicFeedbackUp), stream_w.get(),
                                 kTopicFeedbackUp);
    stream_reader_ = make_reader(sub_, make_topic(pp, &d6dds_TeleopSetpoint_desc, kTopicSetpointDown),
                                 stream_r.get(), kTopicSetpointDown);
  }
  announce_writer_ =
      make_writer(pub_, make_topic(pp, &d6dds_SessionAnnounce_desc, kTopicAnnounce), state.get(), kTopicAnnounce);
  command_writer_ =
      make_writer(pub_, make_topic(pp, &d6dds_SessionCommand_desc, kTopicCommand), cmd.get(), kTopicCommand);
  status_reader_ =
      make_reader(sub_, make_topic(pp, &d6dds_SessionStatus_desc, kTopicStatus), state.get(), kTopicStatus);
  reply_reader_ = make_reader(sub_, make_topic(pp, &d6dds_SessionReply_desc, kTopicReply), state.get(), kTopicReply);
  waitset_ = dds_check(dds_create_waitset(pp), "waitset");
  stream_cond_ = dds_check(dds_create_readcondition(stream_reader_, DDS_ANY_STATE), "read condition");
  dds_check(dds_waitset_attach(waitset_, stream_cond_, 0), "waitset attach");
  if (opt_.client_name.empty()) {
    char host[64] = {0};
    gethostname(host, sizeof host - 1);
    opt_.client_name = std::string(role_name(role)) + "@" + host + ":" + std::to_string(getpid());
  }
}

TeleopEndpoint::~TeleopEndpoint() = default;  // the participant deletes its children

bool TeleopEndpoint::send_setpoint(const d6lcm::teleop_setpoint_t &m) {
  if (role_ != Role::kLeader) throw std::logic_error("send_setpoint on a follower endpoint");
  const d6dds_TeleopSetpoint d = to_dds(m, opt_.session);
  if (dds_write(stream_writer_, &d) < 0) {
    ++write_errors_;
    return false;
  }
  return true;
}

bool TeleopEndpoint::send_feedback(const d6lcm::teleop_feedback_t &m) {
  if (role_ != Role::kFollower) throw std::logic_error("send_feedback on a leader endpoint");
  const d6dds_TeleopFeedback d = to_dds(m, opt_.session);
  if (dds_write(stream_writer_, &d) < 0) {
    ++write_errors_;
    return false;
  }
  return true;
}

template <class DdsT, class LcmT, class Fn>
int TeleopEndpoint::poll_stream(const Fn &cb) {
  constexpr int kMax = 16;
  DdsT samples[kMax];
  void *ptrs[kMax];
  dds_sample_info_t info[kMax];
  for (int i = 0; i < kMax; ++i) ptrs[i] = &samples[i];
  int accepted = 0;
  for (;;) {
    const int n = dds_take(stream_reader_, ptrs, info, kMax, kMax);
    if (n <= 0) break;
    const int64_t t = rt::now_ns();
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const LcmT m = to_lcm(samples[i]);
      if (observer_) observer_(m.seq, m.source_time_ns, t);
      // A sample of another session can't arrive (partition), but the
      // payload must agree with it too.
      const bool right_session = std::strncmp(samples[i].session, opt_.session.c_str(), 32) == 0;
      const Verdict v = right_session ? gate_.check(m, t) : gate_.refuse();
      if (v != Verdict::kAccepted) continue;
      ++accepted;
      cb(m, t);
    }
    if (n < kMax) break;
  }
  return accepted;
}

int TeleopEndpoint::poll_feedback(const FeedbackFn &cb) {
  if (role_ != Role::kLeader) throw std::logic_error("poll_feedback on a follower endpoint");
  return poll_stream<d6dds_TeleopFeedback, d6lcm::teleop_feedback_t>(cb);
}

int TeleopEndpoint::poll_setpoint(const SetpointFn &cb) {
  if (role_ != Role::kFollower) throw std::logic_error("poll_setpoint on a leader endpoint");
  return poll_stream<d6dds_TeleopSetpoint, d6lcm::teleop_setpoint_t>(cb);
}

bool TeleopEndpoint::wait_stream(int64_t timeout_ns) {
  dds_attach_t a;
  return dds_waitset_wait(waitset_, &a, 1, timeout_ns) > 0;
}

void TeleopEndpoint::announce(int64_t now_ns) {
  d6dds_SessionAnnounce a{};
  std::memcpy(a.client_guid, participant_->guid().data(), 16);
  copy_str(a.session, opt_.session);
  a.role = role_ == Role::kLeader ? d6dds_ROLE_LEADER : d6dds_ROLE_FOLLOWER;
  a.t_ns = now_ns;
  copy_str(a.client_name, opt_.client_name);
  if (dds_write(announce_writer_, &a) < 0) ++write_errors_;
}

bool TeleopEndpoint::send_command(d6dds_SessionCommandKind kind, const std::string &net) {
  d6dds_SessionCommand c{};
  copy_str(c.session, opt_.session);
  c.command = kind;
  copy_str(c.net, net);
  c.t_ns = rt::now_ns();
  return dds_write(command_writer_, &c) >= 0;
}

void TeleopEndpoint::read_session() {
  const Guid &me = participant_->guid();
  {
    d6dds_SessionStatus s[4];
    void *p[4] = {&s[0], &s[1], &s[2], &s[3]};
    dds_sample_info_t info[4];
    const int n = dds_take(status_reader_, p, info, 4, 4);
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data || std::strncmp(s[i].session, opt_.session.c_str(), 32) != 0) continue;
      view_.have_status = true;
      view_.state = s[i].state;
      view_.leader_present = s[i].leader_present;
      view_.follower_present = s[i].follower_present;
      const uint8_t *mine = role_ == Role::kLeader ? s[i].leader_guid : s[i].follower_guid;
      const bool present = role_ == Role::kLeader ? s[i].leader_present : s[i].follower_present;
      view_.paired = s[i].state == d6dds_SESSION_ACTIVE && present && same_guid(mine, me);
      view_.net = s[i].net;
      view_.status_reason = s[i].reason;
    }
  }
  {
    d6dds_SessionReply r[4];
    void *p[4] = {&r[0], &r[1], &r[2], &r[3]};
    dds_sample_info_t info[4];
    const int n = dds_take(reply_reader_, p, info, 4, 4);
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data || !same_guid(r[i].client_guid, me)) continue;
      view_.have_reply = true;
      view_.accepted = r[i].accepted;
      view_.reply_reason = r[i].reason;
    }
  }
}

void TeleopEndpoint::spin(int64_t now_ns) {
  if (now_ns >= next_announce_ns_) {
    announce(now_ns);
    next_announce_ns_ = now_ns + static_cast<int64_t>(opt_.announce_period_s * 1e9);
  }
  read_session();
}

}  // namespace d6::teleop
