#pragma once
/// @file topics.hpp
/// The DDS topics of the teleop system and their QoS, in one place (the
/// permissions that scripts/pki writes use the same names).
///
/// Each stream has an "up" topic (a side → d6-server) and a "down" topic
/// (d6-server → the other side), so the server is the only path between the
/// two sides and the permissions can say who may write what. A session is a
/// DDS partition named after it: a side's publisher and subscriber are in its
/// session's partition only; the server reads "*" and writes per session.
#include <dds/dds.h>

#include <cstdint>

namespace d6::teleop {

inline constexpr const char *kTopicSetpointUp = "d6_setpoint_up";
inline constexpr const char *kTopicSetpointDown = "d6_setpoint_down";
inline constexpr const char *kTopicFeedbackUp = "d6_feedback_up";
inline constexpr const char *kTopicFeedbackDown = "d6_feedback_down";
inline constexpr const char *kTopicVideoUp = "d6_video_up";
inline constexpr const char *kTopicVideoDown = "d6_video_down";
inline constexpr const char *kTopicAnnounce = "d6_session_announce";
inline constexpr const char *kTopicStatus = "d6_session_status";
inline constexpr const char *kTopicReply = "d6_session_reply";
inline constexpr const char *kTopicCommand = "d6_session_command";

/// Session names: 1..31 characters of [A-Za-z0-9_] (a partition name, and a
/// file name for the server's log).
bool valid_session_name(const char *s);

/// QoS of the 50 Hz streams: best-effort, keep-last-depth (1: the latest
/// sample wins, nothing queues). The caller dds_delete_qos()es it.
dds_qos_t *stream_qos(int32_t depth = 1);
/// QoS of session state (announce, status, reply): reliable,
/// transient-local, keep-last-1 per instance.
dds_qos_t *state_qos();
/// QoS of session commands: reliable, volatile (a restarted server must not
/// replay old commands), keep-last-8.
dds_qos_t *command_qos();

}  // namespace d6::teleop
