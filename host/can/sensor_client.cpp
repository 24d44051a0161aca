#include "can/sensor_client.hpp"

#include <algorithm>
#include <cmath>

#include "can/d6_can_phys.h"

namespace d6::can {
namespace {

// Frame bits of a sample (internal): classic frames 0..5, FD frames 6..7.
constexpr uint8_t kFrForce = 0x01, kFrMoment = 0x02, kFrPosition = 0x04, kFrOrientation = 0x08,
                  kFrRawA = 0x10, kFrRawB = 0x20, kFrFdSample = 0x40, kFrFdRaw = 0x80;

uint8_t frames_for_content(uint8_t content, d6_can_layout_t layout) {
  uint8_t f = 0;
  if (layout == D6_CAN_LAYOUT_CLASSIC) {
    if (content & D6_CAN_CONTENT_WRENCH) f |= kFrForce | kFrMoment;
    if (content & D6_CAN_CONTENT_POSE) f |= kFrPosition | kFrOrientation;
    if (content & D6_CAN_CONTENT_RAW) f |= kFrRawA | kFrRawB;
  } else {
    if (content & (D6_CAN_CONTENT_WRENCH | D6_CAN_CONTENT_POSE)) f |= kFrFdSample;
    if (content & D6_CAN_CONTENT_RAW) f |= kFrFdRaw;
  }
  return f;
}

/// The frame bit of a stream message type (0 for others).
uint8_t frame_bit(d6_can_msg_type_t type) {
  switch (type) {
    case D6_CAN_MSG_FORCE:
      return kFrForce;
    case D6_CAN_MSG_MOMENT:
      return kFrMoment;
    case D6_CAN_MSG_POSITION:
      return kFrPosition;
    case D6_CAN_MSG_ORIENTATION:
      return kFrOrientation;
    case D6_CAN_MSG_RAW_A:
      return kFrRawA;
    case D6_CAN_MSG_RAW_B:
      return kFrRawB;
    case D6_CAN_MSG_FD_SAMPLE:
      return kFrFdSample;
    case D6_CAN_MSG_FD_RAW:
      return kFrFdRaw;
    default:
      return 0;
  }
}

int popcount8(uint8_t v) {
  int n = 0;
  for (; v != 0; v &= static_cast<uint8_t>(v - 1)) ++n;
  return n;
}

int to_ms(int64_t ns) {
  return ns <= 0 ? 0 : static_cast<int>((ns + 999999) / 1000000);
}

}  // namespace

const char *to_string(CommandError e) {
  switch (e) {
    case CommandError::Ok:
      return "ok";
    case CommandError::Timeout:
      return "timeout";
    case CommandError::Nack:
      return "nack";
    case CommandError::SendFailed:
      return "port failed";
    case CommandError::Closed:
      return "port closed";
    case CommandError::BadArgument:
      return "bad argument";
  }
  return "unknown";
}

const char *nack_string(uint8_t result) {
  switch (result) {
    case D6_CAN_ACK_OK:
      return "ok";
    case D6_CAN_NACK_OPCODE:
      return "unknown opcode";
    case D6_CAN_NACK_LENGTH:
      return "wrong command length";
    case D6_CAN_NACK_ARGUMENT:
      return "argument out of range";
    case D6_CAN_NACK_RATE:
      return "stream rate/content not sustainable";
    case D6_CAN_NACK_STATE:
      return "not possible in this state";
    case D6_CAN_NACK_FAULT:
      return "refused: sensor fault";
    case D6_CAN_NACK_STORAGE:
      return "configuration storage failed";
    default:
      return "unknown nack code";
  }
}

std::string CommandResult::message() const {
  if (error == CommandError::Nack) {
    return std::string("nack ") + std::to_string(nack) + ": " + nack_string(nack);
  }
  return to_string(error);
}

SensorClient::SensorClient(Port &port, uint8_t node) : port_(port), node_(node) {
  port_.set_filters({Filter{node_, D6_CAN_NODE_MASK}});
}

uint8_t SensorClient::expected_content() const {
  return commanded_content_ != 0 ? commanded_content_ : learned_content_;
}

uint32_t SensorClient::frames_per_sample(uint8_t content, d6_can_layout_t layout) const {
  return static_cast<uint32_t>(popcount8(frames_for_content(content, layout)));
}

std::string SensorClient::protocol_error() const {
  if (!protocol_mismatch()) return {};
  return "sensor node " + std::to_string(node_) + " speaks CAN protocol version " +
         std::to_string(hb_.info.protocol) + ", this host version " +
         std::to_string(D6_CAN_PROTOCOL_VERSION) + " (wire scales differ): samples withheld";
}

int64_t SensorClient::heartbeat_age_ns(int64_t now_ns) const {
  return hb_.status_t_ns == 0 ? -1 : now_ns - hb_.status_t_ns;
}

void SensorClient::handle(const TimedFrame &tf) {
  d6_can_msg_type_t type;
  uint8_t node;
  const d6_can_err_t ce = d6_can_classify(&tf.frame, &type, &node);
  if (ce == D6_CAN_ERR_ID || ce == D6_CAN_ERR_ARG) {
    ++stats_.not_delta6;
    return;
  }
  if ((tf.frame.id & D6_CAN_NODE_MASK) != node_) {
    ++stats_.other_nodes;
    return;
  }
  d6_can_msg_t m;
  if (d6_can_unpack(&tf.frame, &m) != D6_CAN_OK) {
    ++stats_.malformed;
    return;
  }
  ++stats_.frames;
  if (on_message_) on_message_(m, tf.t_ns);
  switch (m.type) {
    case D6_CAN_MSG_STATUS: {
      if (hb_.status_t_ns != 0 && m.u.status.uptime_s + 1U < hb_.status.uptime_s) {
        ++stats_.reboots;
        deliver();
        have_last_ = false;  // the counter restarts; not a loss
      }
      // The firmware sends a heartbeat at boot, before its first sample.
      boot_status_ = m.u.status.uptime_s == 0;
      hb_.status = m.u.status;
      hb_.status_t_ns = tf.t_ns;
      ++stats_.heartbeats;
      if (m.u.status.content != 0) commanded_content_ = m.u.status.content;
      break;
    }
    case D6_CAN_MSG_INFO:
      hb_.info = m.u.info;
      hb_.info_t_ns = tf.t_ns;
      break;
    case D6_CAN_MSG_ACK:
      ++stats_.acks;
      if (waiting_ && m.u.ack.opcode == wait_opcode_ && m.u.ack.token == wait_token_) {
        ack_ = m.u.ack;
        ack_t_ns_ = tf.t_ns;
        ack_seen_ = true;
      }
      break;
    case D6_CAN_MSG_COMMAND:
      break;  // another host talking to our sensor
    default:
      handle_stream(m, tf.t_ns, tf.source);
      break;
  }
}

uint32_t SensorClient::stream_rate_hz() const {
  const uint32_t status_rate = hb_.status_t_ns != 0 ? hb_.status.rate_hz : 0U;
  return status_rate > commanded_rate_hz_ ? status_rate : commanded_rate_hz_;
}

void SensorClient::restarted() {
  old_run_ = 0;
  ++stats_.seq_restarts;
}

bool SensorClient::place(d6_can_layout_t layout, uint32_t wire, int64_t t_ns, uint32_t source,
                         bool after_boot_status, uint64_t &step) {
  step = 0;
  const bool have_ref = pending_ || have_last_;
  const uint32_t ref_source = pending_ ? cur_source_ : last_source_;
  if (have_ref && source != ref_source) {
    // Another sender (a restarted sensor process on the udp bus): its counter
    // starts afresh; no loss, no late frames against the old one's.
    restarted();
    return true;
  }
  const uint32_t ref_wire = pending_ ? cur_.wire_seq : last_wire_;
  const d6_can_layout_t ref_layout = pending_ ? cur_.layout : last_layout_;
  const int64_t ref_t = pending_ ? cur_.t_ns : last_t_ns_;
  if (!have_ref || layout != ref_layout) {
    old_run_ = 0;
    return true;
  }
  const bool classic = layout == D6_CAN_LAYOUT_CLASSIC;
  const uint64_t modulo = classic ? 256U : (1ULL << 32);
  const uint64_t d = (static_cast<uint64_t>(wire) + modulo - ref_wire) % modulo;
  const uint32_t rate = stream_rate_hz();
  const double elapsed_s = static_cast<double>(t_ns > ref_t ? t_ns - ref_t : 0) * 1e-9;
  uint64_t n = d;
  bool wraps_from_time = false;
  if (classic && rate != 0) {
    // An 8-bit counter aliases after 256 samples: the elapsed time and the
    // rate pick the number of wraps.
    const double expected = elapsed_s * rate;
    const double k = std::floor((expected - static_cast<double>(d)) / 256.0 + 0.5);
    if (k > 0) n = d + static_cast<uint64_t>(std::min(k, 1e12)) * 256U;
    wraps_from_time = true;
  }
  const double bound_rate = rate != 0 ? rate : static_cast<double>(D6_CAN_RATE_MAX_HZ);
  const double allowed = (elapsed_s + static_cast<double>(kJitterNs) * 1e-9) * bound_rate * 1.1 + 2.0;
  const bool behind = n == 0 || static_cast<double>(n) > allowed ||
                      (!wraps_from_time && d > modulo / 2);
  if (!behind) {
    old_run_ = 0;
    step = n;
    return true;
  }
  // A sensor that restarted on a bus without sender ids (SocketCAN) starts its
  // counter again at 0, right after the heartbeat it sends at boot (uptime
  // 0 s): a counter at 0 behind the newest sample with that heartbeat just
  // before it is the restart, however soon after the old stream it came. A
  // low counter after the stream was quiet is one too (the boot heartbeat
  // missed), not a replay (an old frame replayed into a live stream comes
  // within jitter).
  if ((wire == 0U && after_boot_status) || (wire <= 1U && t_ns - ref_t > kQuietRestartNs)) {
    restarted();
    return true;  // step 0: continues the unwrapped counter by one
  }
  // A frame of an earlier sample, unless a run of them says the counter restarted.
  if (old_run_ > 0 && (wire == old_wire_ || wire == (old_wire_ + 1) % modulo)) {
    if (wire != old_wire_) ++old_run_;
  } else {
    old_run_ = 1;
  }
  old_wire_ = wire;
  if (old_run_ >= kRestartRun) {
    restarted();
    return true;  // step 0: continues the unwrapped counter by one
  }
  ++stats_.late_frames;
  return false;
}

void SensorClient::begin_sample(d6_can_layout_t layout, uint32_t wire, int64_t t_ns,
                                uint32_t source, uint64_t step) {
  cur_ = Sample{};
  cur_source_ = source;
  cur_.node = node_;
  cur_.layout = layout;
  cur_.wire_seq = wire;
  cur_.t_ns = t_ns;
  pending_ = true;
  if (step == 0) {
    cur_.seq = have_last_ ? last_seq_ + 1 : wire;
    return;
  }
  stats_.lost_samples += step - 1;
  stats_.lost_frames += (step - 1) * frames_per_sample(expected_content(), layout);
  cur_.seq = last_seq_ + step;
}

void SensorClient::deliver() {
  if (!pending_) return;
  pending_ = false;
  const uint8_t got = cur_.parts;  // frame bits while assembling
  uint8_t parts = 0;
  if ((got & (kFrForce | kFrMoment)) == (kFrForce | kFrMoment)) parts |= D6_CAN_CONTENT_WRENCH;
  if ((got & (kFrPosition | kFrOrientation)) == (kFrPosition | kFrOrientation)) {
    parts |= D6_CAN_CONTENT_POSE;
  }
  if ((got & (kFrRawA | kFrRawB)) == (kFrRawA | kFrRawB)) parts |= D6_CAN_CONTENT_RAW;
  if (got & kFrFdRaw) parts |= D6_CAN_CONTENT_RAW;
  if (got & kFrFdSample) parts |= fd_content_;
  const uint8_t want = frames_for_content(expected_content(), cur_.layout);
  const uint8_t missing = static_cast<uint8_t>(want & ~got);
  cur_.parts = parts;
  cur_.complete = missing == 0;
  cur_.valid = (cur_.status & (D6_CAN_ST_ENC_FAULT | D6_CAN_ST_KIN_FAULT)) == 0;
  ++stats_.samples;
  if (!cur_.complete) {
    ++stats_.incomplete_samples;
    stats_.lost_frames += static_cast<uint64_t>(popcount8(missing));
  }
  have_last_ = true;
  last_wire_ = cur_.wire_seq;
  last_seq_ = cur_.seq;
  last_t_ns_ = cur_.t_ns;
  last_layout_ = cur_.layout;
  last_source_ = cur_source_;
  if (protocol_mismatch()) {
    ++stats_.protocol_mismatch_samples;  // scales differ: values would be wrong
    return;
  }
  latest_ = cur_;
  if (on_sample_) on_sample_(cur_);
}

void SensorClient::flush() {
  deliver();
}

void SensorClient::handle_stream(const d6_can_msg_t &m, int64_t t_ns, uint32_t source) {
  const bool fd = m.type == D6_CAN_MSG_FD_SAMPLE || m.type == D6_CAN_MSG_FD_RAW;
  const d6_can_layout_t layout = fd ? D6_CAN_LAYOUT_FD : D6_CAN_LAYOUT_CLASSIC;
  uint32_t wire = 0;
  switch (m.type) {
    case D6_CAN_MSG_FD_SAMPLE:
      wire = m.u.fd_sample.seq;
      break;
    case D6_CAN_MSG_FD_RAW:
      wire = m.u.fd_raw.seq;
      break;
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      wire = m.u.raw3.seq;
      break;
    default:
      wire = m.u.vec3.seq;
      break;
  }
  const bool after_boot_status = boot_status_;  // only the first stream frame after it
  boot_status_ = false;
  if (!(pending_ && layout == cur_.layout && wire == cur_.wire_seq && source == cur_source_)) {
    uint64_t step = 0;
    // An earlier sample's frame: counted, not delivered.
    if (!place(layout, wire, t_ns, source, after_boot_status, step)) return;
    deliver();
    begin_sample(layout, wire, t_ns, source, step);
  } else if ((cur_.parts & frame_bit(m.type)) != 0) {
    ++stats_.duplicate_frames;  // this part arrived already: keep the first copy
    return;
  }
  cur_.t_ns = t_ns;
  uint8_t bit = 0;
  switch (m.type) {
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION: {
      const int q = static_cast<int>(m.type) - static_cast<int>(D6_CAN_MSG_FORCE);
      bit = static_cast<uint8_t>(1U << q);
      double *dst = q < 2 ? &cur_.wrench[3 * q] : &cur_.pose[3 * (q - 2)];
      const bool sat = (m.u.vec3.status & D6_CAN_ST_SATURATED) != 0;
      for (int i = 0; i < 3; ++i) {
        dst[i] = d6_can_phys_vec3(m.type, i, m.u.vec3.v[i]);
        if (sat && (m.u.vec3.v[i] == INT16_MAX || m.u.vec3.v[i] == INT16_MIN)) {
          cur_.sat_mask = static_cast<uint16_t>(cur_.sat_mask | (1U << (3 * q + i)));
        }
      }
      cur_.status |= m.u.vec3.status;
      learned_content_ |= q < 2 ? D6_CAN_CONTENT_WRENCH : D6_CAN_CONTENT_POSE;
      break;
    }
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B: {
      const int h = m.type == D6_CAN_MSG_RAW_B ? 1 : 0;
      bit = h ? kFrRawB : kFrRawA;
      for (int i = 0; i < 3; ++i) cur_.raw[3 * h + i] = m.u.raw3.count[i];
      cur_.raw_err = static_cast<uint8_t>(cur_.raw_err | (m.u.raw3.err_mask << (3 * h)));
      cur_.status |= m.u.raw3.status;
      learned_content_ |= D6_CAN_CONTENT_RAW;
      break;
    }
    case D6_CAN_MSG_FD_SAMPLE: {
      bit = kFrFdSample;
      d6_can_phys_t p;
      d6_can_phys_from_fd_sample(&m.u.fd_sample, &p);
      for (int i = 0; i < 6; ++i) {
        cur_.wrench[i] = p.wrench[i];
        cur_.pose[i] = p.pose[i];
      }
      cur_.sat_mask = static_cast<uint16_t>(cur_.sat_mask | m.u.fd_sample.sat_mask);
      cur_.status |= m.u.fd_sample.status;
      fd_content_ = m.u.fd_sample.content;
      learned_content_ |= m.u.fd_sample.content;
      break;
    }
    case D6_CAN_MSG_FD_RAW:
      bit = kFrFdRaw;
      for (int i = 0; i < 6; ++i) cur_.raw[i] = m.u.fd_raw.count[i];
      cur_.raw_err = m.u.fd_raw.err_mask;
      cur_.status |= m.u.fd_raw.status;
      learned_content_ |= D6_CAN_CONTENT_RAW;
      break;
    default:
      return;
  }
  cur_.parts |= bit;
  // Without a STATUS or an acknowledged SET_STREAM the content is learned from
  // one whole sample first (delivered when the counter moves on).
  if (commanded_content_ == 0 && !have_last_) return;
  const uint8_t want = frames_for_content(expected_content(), layout);
  if (want != 0 && (cur_.parts & want) == want) deliver();
}

int SensorClient::poll(int timeout_ms) {
  const int64_t deadline = monotonic_ns() + static_cast<int64_t>(timeout_ms) * 1000000LL;
  int n = 0;
  for (;;) {
    TimedFrame tf;
    const int left = to_ms(deadline - monotonic_ns());
    const IoResult r = port_.receive(tf, left);
    if (r == IoResult::Ok) {
      handle(tf);
      ++n;
      continue;
    }
    if (r == IoResult::Timeout) {
      if (monotonic_ns() >= deadline) return n;
      if (left > 0) return n;  // interrupted by a signal: give the caller a look
      continue;
    }
    // A port error is reported even after frames were handled in this call:
    // the port reports some (e.g. SocketCAN ENETDOWN) only once.
    if (r == IoResult::Error) return -1;
    return n > 0 ? n : -1;
  }
}

CommandResult SensorClient::send_and_wait_ack(const d6_can_frame_t &frame, uint8_t opcode,
                                              uint8_t token, int timeout_ms) {
  CommandResult res;
  waiting_ = true;
  ack_seen_ = false;
  wait_opcode_ = opcode;
  wait_token_ = token;
  const int64_t t0 = monotonic_ns();
  const int64_t deadline = t0 + static_cast<int64_t>(timeout_ms) * 1000000LL;
  const IoResult s = port_.send(frame);
  if (s != IoResult::Ok) {
    waiting_ = false;
    res.error = s == IoResult::Closed ? CommandError::Closed : CommandError::SendFailed;
    return res;
  }
  while (!ack_seen_) {
    const int64_t left = deadline - monotonic_ns();
    if (left <= 0) break;
    TimedFrame tf;
    const IoResult r = port_.receive(tf, to_ms(left));
    if (r == IoResult::Ok) {
      handle(tf);
    } else if (r == IoResult::Closed) {
      waiting_ = false;
      res.error = CommandError::Closed;
      return res;
    } else if (r == IoResult::Error) {
      waiting_ = false;
      res.error = CommandError::SendFailed;
      return res;
    }
  }
  waiting_ = false;
  if (!ack_seen_) {
    res.error = CommandError::Timeout;
    return res;
  }
  res.latency_ns = ack_t_ns_ - t0;
  res.detail = ack_.detail;
  res.nack = ack_.result;
  res.error = ack_.result == D6_CAN_ACK_OK ? CommandError::Ok : CommandError::Nack;
  return res;
}

CommandResult SensorClient::command(d6_can_command_t cmd, int timeout_ms) {
  token_ = static_cast<uint8_t>(token_ == 255 ? 1 : token_ + 1);  // 0 is kept for "unknown"
  cmd.token = token_;
  d6_can_frame_t f;
  if (d6_can_pack_command(node_, &cmd, &f) != D6_CAN_OK) {
    CommandResult r;
    r.error = CommandError::BadArgument;
    return r;
  }
  CommandResult r = send_and_wait_ack(f, cmd.opcode, cmd.token, timeout_ms);
  if (r.ok() && cmd.opcode == D6_CAN_OP_SET_STREAM) {
    commanded_content_ = cmd.content;
    commanded_rate_hz_ = static_cast<uint16_t>(r.detail != 0 && r.detail <= D6_CAN_RATE_MAX_HZ
                                                   ? r.detail
                                                   : cmd.rate_hz);
  }
  return r;
}

namespace {
d6_can_command_t simple(d6_can_opcode_t op) {
  d6_can_command_t c{};
  c.opcode = static_cast<uint8_t>(op);
  c.layout = D6_CAN_LAYOUT_CLASSIC;
  return c;
}
}  // namespace

CommandResult SensorClient::tare(int t) {
  return command(simple(D6_CAN_OP_TARE), t);
}
CommandResult SensorClient::clear_tare(int t) {
  return command(simple(D6_CAN_OP_CLEAR_TARE), t);
}
CommandResult SensorClient::zero(int t) {
  return command(simple(D6_CAN_OP_ZERO), t);
}
CommandResult SensorClient::start(int t) {
  return command(simple(D6_CAN_OP_START), t);
}
CommandResult SensorClient::stop(int t) {
  return command(simple(D6_CAN_OP_STOP), t);
}
CommandResult SensorClient::reboot(int t) {
  return command(simple(D6_CAN_OP_REBOOT), t);
}

CommandResult SensorClient::set_stream(uint16_t rate_hz, uint8_t content, d6_can_layout_t layout,
                                       int t) {
  d6_can_command_t c = simple(D6_CAN_OP_SET_STREAM);
  c.rate_hz = rate_hz;
  c.content = content;
  c.layout = layout;
  return command(c, t);
}

CommandResult SensorClient::set_node_id(uint8_t new_node, int t) {
  d6_can_command_t c = simple(D6_CAN_OP_SET_NODE_ID);
  c.node_id = new_node;
  return command(c, t);
}

CommandResult SensorClient::query(int timeout_ms) {
  const int64_t deadline = monotonic_ns() + static_cast<int64_t>(timeout_ms) * 1000000LL;
  CommandResult r = command(simple(D6_CAN_OP_QUERY), timeout_ms);
  if (!r.ok()) return r;
  while (hb_.status_t_ns < ack_t_ns_ || hb_.info_t_ns < ack_t_ns_) {
    const int64_t left = deadline - monotonic_ns();
    if (left <= 0) {
      r.error = CommandError::Timeout;  // ACK came, STATUS/INFO after it did not
      return r;
    }
    TimedFrame tf;
    const IoResult io = port_.receive(tf, to_ms(left));
    if (io == IoResult::Ok) {
      handle(tf);
    } else if (io == IoResult::Closed || io == IoResult::Error) {
      r.error = io == IoResult::Closed ? CommandError::Closed : CommandError::SendFailed;
      return r;
    }
  }
  return r;
}

}  // namespace d6::can
