#pragma once
/// @file sensor_client.hpp
/// Client of one Delta6 sensor (one node id) on a CAN port: assembles the
/// stream frames of each sample into a time-stamped Sample in SI units,
/// counts lost samples and frames by sequence number (with wrap-around,
/// see "Sequence" below),
/// tracks the heartbeat (STATUS + INFO), and sends commands and waits for
/// their acknowledgement with a timeout.
///
/// Single-threaded: the thread that calls poll()/command() owns the client
/// and the port. Frames can also be fed from another loop with handle().
///
/// Sequence. Each frame's counter (classic: 8 bits, FD: 32 bits) is placed
/// relative to the newest sample seen, using the frames' arrival times (the
/// kernel's, from the port, so a reader that paused does not change them)
/// and the stream rate (STATUS, or the rate a SET_STREAM was acknowledged
/// with; unknown: D6_CAN_RATE_MAX_HZ bounds it):
///  - the number of samples since the newest one is the forward distance
///    plus the 256-wraps the elapsed time says (classic), and it may not
///    exceed what the elapsed time allows: (elapsed + 20 ms) × rate × 1.1 + 2.
///    Lost samples are that number − 1, so loss is bounded by elapsed time.
///  - anything else is a frame of an earlier sample (reordered, replayed,
///    duplicated): counted in late_frames and never delivered; a second copy
///    of a part of the sample being assembled is counted in duplicate_frames
///    and ignored. Delivered samples' seq therefore only grows.
///  - a frame from another source (TimedFrame::source: a restarted sensor
///    process on the udp bus) starts the counter afresh (seq_restarts);
///  - on a bus without sender ids (SocketCAN): a counter at 0 that looks
///    earlier, as the first stream frame after a STATUS with uptime 0 (the
///    heartbeat the firmware sends at boot, before its first sample), or a
///    counter at 0 or 1 after the stream was quiet for kQuietRestartNs, is a
///    restarted sensor (seq_restarts);
///  - kRestartRun consecutive samples that all look earlier but follow each
///    other are a stream that restarted its counter (seq_restarts).
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "can/d6_can.h"
#include "can/port.hpp"

namespace d6::can {

/// One sensor sample in SI units.
struct Sample {
  int64_t t_ns = 0;  ///< monotonic receive time of the frame that completed it
  uint8_t node = 0;
  uint64_t seq = 0;       ///< sample counter, unwrapped (classic: from its 8 wire bits)
  uint32_t wire_seq = 0;  ///< the counter as on the wire (classic: 0..255)
  d6_can_layout_t layout = D6_CAN_LAYOUT_CLASSIC;
  uint8_t parts = 0;               ///< D6_CAN_CONTENT_* bits received
  bool complete = false;           ///< every part of the expected content arrived
  /// False when a frame of it carries D6_CAN_ST_ENC_FAULT (an encoder reading
  /// was invalid) or D6_CAN_ST_KIN_FAULT (out of the joint range): the sensor
  /// computed no wrench and no pose for it, and wrench/pose below are only
  /// the last valid values it holds on the wire. Never use them as a
  /// measurement of this sample.
  bool valid = true;
  uint8_t status = 0;              ///< OR of the D6_CAN_ST_* bits of its frames
  uint16_t sat_mask = 0;           ///< bit i: value i of wrench[0..5], pose[0..5] saturated
  std::array<double, 6> wrench{};  ///< Fx Fy Fz (N), Mx My Mz (N·m), TCP frame (see valid)
  std::array<double, 6> pose{};    ///< x y z (m), roll pitch yaw (rad, intrinsic XYZ) (see valid)
  std::array<uint16_t, 6> raw{};   ///< encoder counts 0..16383
  uint8_t raw_err = 0;             ///< bit i: encoder i+1 invalid
};

/// Heartbeat as last received.
struct Heartbeat {
  d6_can_status_t status{};
  int64_t status_t_ns = 0;  ///< 0: none yet
  d6_can_info_t info{};
  int64_t info_t_ns = 0;
};

struct ClientStats {
  uint64_t frames = 0;              ///< frames of this node handled
  uint64_t other_nodes = 0;         ///< frames of other nodes (ignored)
  uint64_t not_delta6 = 0;          ///< ids that are not Delta6 messages
  uint64_t malformed = 0;           ///< Delta6 ids the codec refused (length, reserved bits, ...)
  uint64_t samples = 0;             ///< samples delivered
  uint64_t incomplete_samples = 0;  ///< delivered with a part missing
  uint64_t lost_samples = 0;        ///< gaps in the sample counter
  uint64_t lost_frames = 0;         ///< frames of lost samples + missing parts
  uint64_t late_frames = 0;         ///< frames of an already delivered or earlier sample (not delivered)
  uint64_t duplicate_frames = 0;    ///< second copies of a part of the sample being assembled
  uint64_t seq_restarts = 0;        ///< counter jumped backwards (sensor restarted the stream)
  uint64_t heartbeats = 0;          ///< STATUS frames
  uint64_t reboots = 0;             ///< uptime went backwards
  uint64_t acks = 0;                ///< ACK frames (matched or not)
  uint64_t protocol_mismatch_samples = 0;  ///< withheld: INFO names another protocol version
};

/// Why a command failed.
enum class CommandError {
  Ok,
  Timeout,     ///< no matching ACK within the timeout
  Nack,        ///< the sensor refused it; CommandResult::nack says why
  SendFailed,  ///< the port failed (send or receive error)
  Closed,      ///< the port is closed
  BadArgument  ///< the command does not pack (codec refused it)
};
const char *to_string(CommandError e);
/// Name of an ACK result code ("ok", "unknown opcode", ...).
const char *nack_string(uint8_t result);

struct CommandResult {
  CommandError error = CommandError::Ok;
  uint8_t nack = D6_CAN_ACK_OK;  ///< d6_can_ack_result_t when error == Nack
  uint32_t detail = 0;           ///< ACK detail (SET_STREAM: rate in effect; QUERY: config CRC)
  int64_t latency_ns = 0;        ///< send → ACK
  bool ok() const { return error == CommandError::Ok; }
  std::string message() const;  ///< one line, e.g. "nack: argument out of range"
};

class SensorClient {
 public:
  static constexpr int kDefaultTimeoutMs = 200;
  /// Consecutive samples behind the newest one that make a restart (see Sequence).
  static constexpr int kRestartRun = 8;
  /// Time-stamp jitter the loss bound tolerates, ns (see Sequence).
  static constexpr int64_t kJitterNs = 20000000;
  /// A counter back at 0 or 1 after the stream was quiet this long: the sensor restarted.
  static constexpr int64_t kQuietRestartNs = 100000000;

  /// port must outlive the client. Sets the port's filter to this node's ids.
  SensorClient(Port &port, uint8_t node);

  /// Called for every delivered sample.
  void on_sample(std::function<void(const Sample &)> cb) { on_sample_ = std::move(cb); }
  /// Called for every frame of this node that the codec accepts (before assembly).
  void on_message(std::function<void(const d6_can_msg_t &, int64_t t_ns)> cb) {
    on_message_ = std::move(cb);
  }

  /// Feeds one received frame.
  void handle(const TimedFrame &tf);
  /// Receives and handles frames for up to timeout_ms; returns the number handled,
  /// or -1 when the port is closed or failed (also after handling frames: a port
  /// may report an error only once).
  int poll(int timeout_ms);
  /// Delivers the sample being assembled, if any (e.g. at the end of a stream).
  void flush();

  /// Sends a command and waits for its ACK (frames arriving meanwhile are handled).
  CommandResult command(d6_can_command_t cmd, int timeout_ms = kDefaultTimeoutMs);
  CommandResult tare(int timeout_ms = kDefaultTimeoutMs);
  CommandResult clear_tare(int timeout_ms = kDefaultTimeoutMs);
  CommandResult zero(int timeout_ms = kDefaultTimeoutMs);
  CommandResult set_stream(uint16_t rate_hz, uint8_t content, d6_can_layout_t layout,
                           int timeout_ms = kDefaultTimeoutMs);
  CommandResult start(int timeout_ms = kDefaultTimeoutMs);
  CommandResult stop(int timeout_ms = kDefaultTimeoutMs);
  CommandResult reboot(int timeout_ms = kDefaultTimeoutMs);
  /// ACK, then waits (same timeout) for the STATUS and INFO that follow it.
  CommandResult query(int timeout_ms = kDefaultTimeoutMs);
  CommandResult set_node_id(uint8_t new_node, int timeout_ms = kDefaultTimeoutMs);
  /// Sends any frame (e.g. a malformed command) and waits for an ACK echoing
  /// opcode and token.
  CommandResult send_and_wait_ack(const d6_can_frame_t &frame, uint8_t opcode, uint8_t token,
                                  int timeout_ms);

  uint8_t node() const { return node_; }
  const ClientStats &stats() const { return stats_; }
  const Heartbeat &heartbeat() const { return hb_; }
  /// Age of the last STATUS at `now_ns`; negative if none was received.
  int64_t heartbeat_age_ns(int64_t now_ns) const;
  const std::optional<Sample> &latest() const { return latest_; }
  /// Content the assembler expects: from STATUS/SET_STREAM, else learned from the frames.
  uint8_t expected_content() const;
  /// True once an INFO frame reported a protocol version other than
  /// D6_CAN_PROTOCOL_VERSION (e.g. a sensor still on the v1 wire scales, whose
  /// values this host would decode wrongly). From then on samples are not
  /// delivered (counted in ClientStats::protocol_mismatch_samples) until an
  /// INFO with the right version arrives; frames, STATUS and ACKs still are.
  /// Before the first INFO (≤ 100 ms into a stream) the version is unknown.
  bool protocol_mismatch() const {
    return hb_.info_t_ns != 0 && hb_.info.protocol != D6_CAN_PROTOCOL_VERSION;
  }
  /// One line for a user when protocol_mismatch(), else empty.
  std::string protocol_error() const;

 private:
  void handle_stream(const d6_can_msg_t &m, int64_t t_ns, uint32_t source);
  bool place(d6_can_layout_t layout, uint32_t wire, int64_t t_ns, uint32_t source,
             bool after_boot_status, uint64_t &step);
  void restarted();
  void begin_sample(d6_can_layout_t layout, uint32_t wire_seq, int64_t t_ns, uint32_t source,
                    uint64_t step);
  uint32_t stream_rate_hz() const;
  void deliver();
  uint32_t frames_per_sample(uint8_t parts, d6_can_layout_t layout) const;

  Port &port_;
  uint8_t node_;
  uint8_t token_ = 0;
  std::function<void(const Sample &)> on_sample_;
  std::function<void(const d6_can_msg_t &, int64_t)> on_message_;
  ClientStats stats_;
  Heartbeat hb_;
  std::optional<Sample> latest_;
  // Assembly.
  bool pending_ = false;
  Sample cur_;
  bool have_last_ = false;
  uint32_t last_wire_ = 0;
  uint64_t last_seq_ = 0;
  int64_t last_t_ns_ = 0;
  d6_can_layout_t last_layout_ = D6_CAN_LAYOUT_CLASSIC;
  uint8_t learned_content_ = 0;
  uint8_t fd_content_ = 0;
  uint8_t commanded_content_ = 0;
  uint16_t commanded_rate_hz_ = 0;  // rate in effect of the last acknowledged SET_STREAM
  // Frames behind the newest sample (restart detection).
  int old_run_ = 0;
  uint32_t cur_source_ = 0, last_source_ = 0;  // TimedFrame::source of the samples
  uint32_t old_wire_ = 0;
  bool boot_status_ = false;  // no stream frame since a STATUS with uptime 0 (a boot heartbeat)
  // Ack matching.
  bool waiting_ = false;
  uint8_t wait_opcode_ = 0, wait_token_ = 0;
  bool ack_seen_ = false;
  d6_can_ack_t ack_{};
  int64_t ack_t_ns_ = 0;
};

}  // namespace d6::can
