#include "responder.hpp"

#include <chrono>

namespace d6test {

d6_can_sample_t expected_sample(uint32_t seq) {
  d6_can_sample_t s{};
  s.seq = seq;
  for (int i = 0; i < 3; ++i) {
    s.force[i] =
        static_cast<int32_t>((seq * 37U + 1000U * static_cast<uint32_t>(i)) % 20001U) - 10000;
    s.moment[i] =
        static_cast<int32_t>((seq * 11U + 77U * static_cast<uint32_t>(i)) % 30001U) - 15000;
    s.position[i] =
        static_cast<int32_t>((seq * 5U + 300U * static_cast<uint32_t>(i)) % 40001U) - 20000;
    s.orientation[i] =
        static_cast<int32_t>((seq * 3U + 9U * static_cast<uint32_t>(i)) % 60001U) - 30000;
  }
  if (seq % 97U == 0U) s.force[0] = 40000;  // beyond int16: must be clipped and flagged
  for (int i = 0; i < 6; ++i)
    s.raw[i] = static_cast<uint16_t>((seq * 13U + 2000U * static_cast<uint32_t>(i)) % 16384U);
  s.raw_err = static_cast<uint8_t>(seq % 5U == 0U ? 0x04U : 0U);
  return s;
}

Responder::Responder(std::unique_ptr<d6::can::Port> port, ResponderConfig cfg)
    : port_(std::move(port)), cfg_(std::move(cfg)) {
  port_->set_filters({d6::can::Filter{d6_can_id(D6_CAN_MSG_COMMAND, cfg_.node), 0x7FF}});
  boot_ns_ = d6::can::monotonic_ns();
  thread_ = std::thread([this] { run(); });
}

Responder::~Responder() {
  stop();
}

void Responder::stop() {
  if (stop_.exchange(true)) return;
  if (thread_.joinable()) thread_.join();
}

void Responder::ack(uint8_t opcode, uint8_t token, d6_can_ack_result_t result, uint32_t detail) {
  d6_can_ack_t a{opcode, token, static_cast<uint8_t>(result), detail};
  d6_can_frame_t f;
  if (d6_can_pack_ack(cfg_.node, &a, &f) == D6_CAN_OK) port_->send(f);
}

void Responder::send_heartbeat() {
  d6_can_status_t s{};
  s.streaming = cfg_.streaming;
  s.content = cfg_.content;
  s.layout = cfg_.layout;
  s.rate_hz = cfg_.rate_hz;
  s.uptime_s = static_cast<uint32_t>((d6::can::monotonic_ns() - boot_ns_) / 1000000000LL);
  d6_can_info_t info{0, 1, 0, cfg_.protocol, 0xC0FFEE11U};
  d6_can_frame_t f;
  if (d6_can_pack_status(cfg_.node, &s, &f) == D6_CAN_OK) port_->send(f);
  if (d6_can_pack_info(cfg_.node, &info, &f) == D6_CAN_OK) port_->send(f);
}

void Responder::on_frame(const d6_can_frame_t &f) {
  d6_can_command_t c;
  uint8_t node = 0;
  const d6_can_err_t e = d6_can_unpack_command(&f, &node, &c);
  if (e == D6_CAN_ERR_TYPE || e == D6_CAN_ERR_ID || node != cfg_.node) return;
  ++commands_;
  if (e != D6_CAN_OK) {
    ack(c.opcode, c.token, d6_can_nack_for(e), 0);
    return;
  }
  if (cfg_.mute_opcodes_mask & (1U << c.opcode)) return;
  switch (static_cast<d6_can_opcode_t>(c.opcode)) {
    case D6_CAN_OP_TARE: {
      const d6_can_sample_t s = expected_sample(seq_.load());
      for (int i = 0; i < 3; ++i) bias_[i] = s.force[i];
      tared_ = true;
      ack(c.opcode, c.token, D6_CAN_ACK_OK, 0);
      break;
    }
    case D6_CAN_OP_CLEAR_TARE:
      for (int32_t &b : bias_) b = 0;
      tared_ = false;
      ack(c.opcode, c.token, D6_CAN_ACK_OK, 0);
      break;
    case D6_CAN_OP_SET_STREAM: {
      if (c.layout == D6_CAN_LAYOUT_FD && cfg_.classic_bus_only) {
        ack(c.opcode, c.token, D6_CAN_NACK_RATE, 0);
        break;
      }
      // Refuse what the bus cannot carry (worst-case stuffing, ≤ 100 % load).
      if (c.rate_hz > d6_can_max_rate_hz(c.content, c.layout, 1000000U)) {
        ack(c.opcode, c.token, D6_CAN_NACK_RATE, 0);
        break;
      }
      cfg_.rate_hz = c.rate_hz;
      cfg_.content = c.content;
      cfg_.layout = c.layout;
      ack(c.opcode, c.token, D6_CAN_ACK_OK, c.rate_hz);
      break;
    }
    case D6_CAN_OP_START:
      cfg_.streaming = true;
      ack(c.opcode, c.token, D6_CAN_ACK_OK, 0);
      break;
    case D6_CAN_OP_STOP:
      cfg_.streaming = false;
      ack(c.opcode, c.token, D6_CAN_ACK_OK, 0);
      break;
    case D6_CAN_OP_QUERY:
      ack(c.opcode, c.token, D6_CAN_ACK_OK, 0xC0FFEE11U);
      send_heartbeat();
      break;
    case D6_CAN_OP_ZERO:
      ack(c.opcode, c.token, cfg_.streaming ? D6_CAN_ACK_OK : D6_CAN_NACK_STATE, 0);
      break;
    case D6_CAN_OP_REBOOT:
      ack(c.opcode, c.token, D6_CAN_ACK_OK, 0);
      boot_ns_ = d6::can::monotonic_ns();
      seq_ = 0;
      break;
    case D6_CAN_OP_SET_NODE_ID:
    case D6_CAN_OP_SAVE:
      ack(c.opcode, c.token, D6_CAN_NACK_STORAGE, 0);  // this peer has no storage
      break;
  }
}

void Responder::run() {
  using clock = std::chrono::steady_clock;
  auto next_sample = clock::now();
  auto next_hb = clock::now();
  while (!stop_.load()) {
    const auto now = clock::now();
    if (now >= next_hb) {
      send_heartbeat();
      next_hb += std::chrono::milliseconds(D6_CAN_HEARTBEAT_PERIOD_MS);
    }
    if (cfg_.streaming && now >= next_sample) {
      const uint32_t seq = seq_.load();
      d6_can_sample_t s = expected_sample(seq);
      for (int i = 0; i < 3; ++i) s.force[i] -= bias_[i];
      if (tared_) s.status |= D6_CAN_ST_TARED;
      if (!(cfg_.drop_sample && cfg_.drop_sample(seq))) {
        d6_can_frame_t fr[D6_CAN_MAX_FRAMES_PER_SAMPLE];
        const size_t n = d6_can_pack_sample(cfg_.node, &s, cfg_.content, cfg_.layout, fr,
                                            D6_CAN_MAX_FRAMES_PER_SAMPLE);
        for (size_t k = 0; k < n; ++k) {
          if (!(cfg_.drop_frame && cfg_.drop_frame(seq, k))) port_->send(fr[k]);
        }
      }
      seq_ = seq + 1;
      next_sample += std::chrono::nanoseconds(1000000000LL / cfg_.rate_hz);
      if (clock::now() - next_sample > std::chrono::milliseconds(50)) next_sample = clock::now();
    }
    if (!cfg_.streaming) next_sample = clock::now();
    // Wait for a command until the next sample or heartbeat is due.
    const auto due = cfg_.streaming ? std::min(next_sample, next_hb) : next_hb;
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(due - clock::now());
    d6::can::TimedFrame tf;
    const int wait_ms = static_cast<int>(std::max<int64_t>(0, wait.count()));
    if (wait_ms == 0) std::this_thread::sleep_until(due);  // sub-millisecond: do not spin
    if (port_->receive(tf, wait_ms) == d6::can::IoResult::Ok) {
      on_frame(tf.frame);
      while (port_->receive(tf, 0) == d6::can::IoResult::Ok) on_frame(tf.frame);
    }
  }
}

}  // namespace d6test
