#include "video/link.hpp"

#include <cstring>

#include "session_types.h"
#include "teleop/topics.hpp"
#include "teleop_types.h"

namespace d6::video {

using teleop::dds_check;
using teleop::DdsError;
using teleop::Qos;

std::unique_ptr<teleop::Participant> make_participant(const LinkOptions &o) {
  if (!teleop::valid_session_name(o.session.c_str()))
    throw DdsError("session name '" + o.session + "' must be 1-31 of [A-Za-z0-9_]");
  const teleop::RoleConfig cfg = teleop::load_role_config(o.xml_path);
  if (!cfg.secure && !o.insecure)
    throw DdsError("DDS Security is on by default, but " +
                   (o.xml_path.empty() ? std::string("no role XML was given") : "'" + o.xml_path + "' has no <Security>") +
                   ": use the role's cyclone.xml from scripts/pki, or --insecure on a closed lab LAN");
  if (cfg.secure && o.insecure) throw DdsError("--insecure, but '" + o.xml_path + "' enables DDS Security");
  return std::make_unique<teleop::Participant>(o.domain_id, cfg);
}

Frame from_dds(const d6dds_VideoFrame &m) {
  Frame f;
  f.session.assign(m.session, strnlen(m.session, sizeof m.session));
  f.frame_number = m.frame_number;
  f.capture_time_ns = m.capture_time_ns;
  f.width_px = m.width_px;
  f.height_px = m.height_px;
  if (m.jpeg._length && m.jpeg._buffer) f.jpeg.assign(m.jpeg._buffer, m.jpeg._buffer + m.jpeg._length);
  return f;
}

d6dds_VideoFrame to_dds(const Frame &f) {
  d6dds_VideoFrame m{};
  std::memcpy(m.session, f.session.data(), std::min(f.session.size(), sizeof m.session - 1));
  m.frame_number = f.frame_number;
  m.capture_time_ns = f.capture_time_ns;
  m.width_px = static_cast<uint16_t>(f.width_px);
  m.height_px = static_cast<uint16_t>(f.height_px);
  m.jpeg._buffer = const_cast<uint8_t *>(f.jpeg.data());
  m.jpeg._length = m.jpeg._maximum = static_cast<uint32_t>(f.jpeg.size());
  m.jpeg._release = false;
  return m;
}

namespace {
dds_entity_t partitioned(dds_entity_t pp, const std::string &session, bool publisher) {
  Qos q(dds_create_qos());
  dds_qset_partition1(q.get(), session.c_str());
  return publisher ? dds_check(dds_create_publisher(pp, q.get(), nullptr), "publisher")
                   : dds_check(dds_create_subscriber(pp, q.get(), nullptr), "subscriber");
}
dds_entity_t topic(dds_entity_t pp, const dds_topic_descriptor_t *d, const char *name) {
  return dds_check(dds_create_topic(pp, d, name, nullptr, nullptr), std::string("topic ") + name);
}
}  // namespace

VideoSender::VideoSender(const LinkOptions &o) : opt_(o), participant_(make_participant(o)) {
  const dds_entity_t pp = participant_->handle();
  const dds_entity_t pub = partitioned(pp, o.session, true);
  Qos q(teleop::stream_qos(1));
  writer_ = dds_check(dds_create_writer(pub, topic(pp, &d6dds_VideoFrame_desc, teleop::kTopicVideoUp), q.get(), nullptr),
                      "writer on d6_video_up");
}

bool VideoSender::wait_matched(int64_t timeout_ns) {
  const int64_t end = dds_time() + timeout_ns;
  for (;;) {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(writer_, &st) >= 0 && st.current_count > 0) return true;
    if (dds_time() >= end) return false;
    dds_sleepfor(DDS_MSECS(10));
  }
}

bool VideoSender::send(const Frame &f) {
  const d6dds_VideoFrame m = to_dds(f);
  if (dds_write(writer_, &m) < 0) {
    ++write_errors_;
    return false;
  }
  return true;
}

VideoReceiver::VideoReceiver(const LinkOptions &o) : opt_(o), participant_(make_participant(o)) {
  const dds_entity_t pp = participant_->handle();
  const dds_entity_t sub = partitioned(pp, o.session, false);
  Qos stream(teleop::stream_qos(1)), state(teleop::state_qos());
  video_r_ = dds_check(
      dds_create_reader(sub, topic(pp, &d6dds_VideoFrame_desc, teleop::kTopicVideoDown), stream.get(), nullptr),
      "reader on d6_video_down");
  feedback_r_ = dds_check(
      dds_create_reader(sub, topic(pp, &d6dds_TeleopFeedback_desc, teleop::kTopicFeedbackDown), stream.get(), nullptr),
      "reader on d6_feedback_down");
  status_r_ = dds_check(
      dds_create_reader(sub, topic(pp, &d6dds_SessionStatus_desc, teleop::kTopicStatus), state.get(), nullptr),
      "reader on d6_session_status");
  waitset_ = dds_check(dds_create_waitset(pp), "waitset");
  dds_check(dds_waitset_attach(waitset_, dds_check(dds_create_readcondition(video_r_, DDS_ANY_STATE), "condition"), 0),
            "waitset attach");
}

bool VideoReceiver::wait(int64_t timeout_ns) { return dds_waitset_wait(waitset_, nullptr, 0, timeout_ns) > 0; }

bool VideoReceiver::take_latest(Frame &out, uint64_t *skipped) {
  constexpr int kN = 4;
  void *p[kN] = {nullptr, nullptr, nullptr, nullptr};
  dds_sample_info_t info[kN];
  bool got = false;
  for (;;) {
    const int n = dds_take(video_r_, p, info, kN, kN);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      if (got && skipped) ++*skipped;
      out = from_dds(*static_cast<const d6dds_VideoFrame *>(p[i]));
      got = true;
    }
    dds_return_loan(video_r_, p, n);
    if (n < kN) break;
  }
  return got;
}

void VideoReceiver::poll_state() {
  {
    d6dds_TeleopFeedback m[4];
    void *p[4] = {&m[0], &m[1], &m[2], &m[3]};
    dds_sample_info_t info[4];
    const int n = dds_take(feedback_r_, p, info, 4, 4);
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data || std::strncmp(m[i].session, opt_.session.c_str(), 32) != 0) continue;
      fb_.have = true;
      std::memcpy(fb_.wrench_ext_n_nm, m[i].wrench_ext_n_nm, sizeof fb_.wrench_ext_n_nm);
      fb_.gripper_force_n = m[i].gripper_force_n;
      fb_.source_time_ns = m[i].source_time_ns;
    }
  }
  {
    d6dds_SessionStatus s[4];
    void *p[4] = {&s[0], &s[1], &s[2], &s[3]};
    dds_sample_info_t info[4];
    const int n = dds_take(status_r_, p, info, 4, 4);
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data || std::strncmp(s[i].session, opt_.session.c_str(), 32) != 0) continue;
      net_.assign(s[i].net, strnlen(s[i].net, sizeof s[i].net));
      active_ = s[i].state == d6dds_SESSION_ACTIVE;
    }
  }
}

}  // namespace d6::video
