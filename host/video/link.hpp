#pragma once
/// @file link.hpp
/// The video leg over DDS through d6-server, with the teleop layer's
/// participant, security and session (host/teleop): the follower side writes
/// `d6dds_VideoFrame` on d6_video_up, the leader side reads d6_video_down
/// (and, for the overlay, d6_feedback_down and the session status), all in the
/// session's partition with the stream QoS (best-effort, keep-last-1: the
/// latest frame wins, nothing queues). The permissions of scripts/pki let
/// only follower.S publish d6_video_up and only leader.S read d6_video_down
/// in partition S.
#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "teleop/participant.hpp"
#include "video_types.h"

namespace d6::video {

struct LinkOptions {
  uint32_t domain_id = 0;
  std::string xml_path;     ///< the role's Cyclone XML (scripts/pki)
  bool insecure = false;    ///< allow an XML without DDS Security (closed lab LAN only)
  std::string session = "s1";
};

/// Throws teleop::DdsError when the XML and the security choice disagree or
/// Cyclone refuses the participant.
std::unique_ptr<teleop::Participant> make_participant(const LinkOptions &o);

/// A frame as it travels (owns its JPEG bytes).
struct Frame {
  std::string session;
  int64_t frame_number = 0;
  int64_t capture_time_ns = 0;
  int width_px = 0, height_px = 0;
  std::vector<uint8_t> jpeg;
};
/// Copies a taken sample (bounded session string).
Frame from_dds(const d6dds_VideoFrame &m);
/// A view of f for dds_write (points into f.jpeg; valid while f lives).
d6dds_VideoFrame to_dds(const Frame &f);

class VideoSender {
 public:
  explicit VideoSender(const LinkOptions &o);
  bool send(const Frame &f);
  /// Waits until a reader (the server's) matches the writer, at most
  /// timeout_ns (secured discovery takes a moment); true if one did.
  bool wait_matched(int64_t timeout_ns);
  uint64_t write_errors() const { return write_errors_; }

 private:
  LinkOptions opt_;
  std::unique_ptr<teleop::Participant> participant_;
  dds_entity_t writer_ = 0;
  uint64_t write_errors_ = 0;
};

/// What the leader side reads besides the video.
struct Feedback {
  bool have = false;
  double wrench_ext_n_nm[6] = {0, 0, 0, 0, 0, 0};
  double gripper_force_n = 0;
  int64_t source_time_ns = 0;
};

class VideoReceiver {
 public:
  explicit VideoReceiver(const LinkOptions &o);
  /// Blocks until a frame is waiting or timeout_ns passes.
  bool wait(int64_t timeout_ns);
  /// Takes the waiting frames; only the newest of them goes to out (older
  /// ones are counted in skipped). False when none was waiting.
  bool take_latest(Frame &out, uint64_t *skipped = nullptr);
  /// Reads the newest feedback and session status (non-blocking).
  void poll_state();
  const Feedback &feedback() const { return fb_; }
  const std::string &net() const { return net_; }
  bool session_active() const { return active_; }

 private:
  LinkOptions opt_;
  std::unique_ptr<teleop::Participant> participant_;
  dds_entity_t video_r_ = 0, feedback_r_ = 0, status_r_ = 0, waitset_ = 0;
  Feedback fb_;
  std::string net_ = "?";
  bool active_ = false;
};

}  // namespace d6::video
