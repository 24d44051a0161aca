#pragma once
/// A small Delta6 protocol peer for the host tests: a thread with its own
/// port that answers commands through the codec (ACK/NACK exactly as the
/// protocol says), streams samples packed by d6_can_pack_sample() and sends
/// the heartbeat. Sample values are a known function of the sample counter
/// (expected_sample()) so tests can check what the client decodes. It is a
/// protocol peer, not the firmware: the firmware's POSIX build is tested
/// end to end in tests/integration.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "can/d6_can.h"
#include "can/port.hpp"

namespace d6test {

struct ResponderConfig {
  uint8_t node = 1;
  uint16_t rate_hz = 1000;
  uint8_t content = D6_CAN_CONTENT_DEFAULT;
  d6_can_layout_t layout = D6_CAN_LAYOUT_CLASSIC;
  bool streaming = true;
  bool classic_bus_only = false;  ///< NACK_RATE for FD layout
  /// Samples for which this returns true are counted but not sent (loss).
  std::function<bool(uint32_t seq)> drop_sample;
  /// Frames (index within the sample) for which this returns true are not sent.
  std::function<bool(uint32_t seq, size_t frame_index)> drop_frame;
  /// Protocol version in INFO (another one plays a sensor on other wire scales).
  uint8_t protocol = D6_CAN_PROTOCOL_VERSION;
  /// Opcodes that get no ACK at all (to test timeouts).
  uint32_t mute_opcodes_mask = 0;
};

/// Wire values of sample `seq` before tare (force[0] saturates every 97th sample).
d6_can_sample_t expected_sample(uint32_t seq);

class Responder {
 public:
  Responder(std::unique_ptr<d6::can::Port> port, ResponderConfig cfg);
  ~Responder();
  void stop();
  uint32_t samples_made() const { return seq_.load(); }
  uint32_t commands_seen() const { return commands_.load(); }
  bool tared() const { return tared_.load(); }

 private:
  void run();
  void on_frame(const d6_can_frame_t &f);
  void send_heartbeat();
  void ack(uint8_t opcode, uint8_t token, d6_can_ack_result_t result, uint32_t detail);

  std::unique_ptr<d6::can::Port> port_;
  ResponderConfig cfg_;
  std::atomic<bool> stop_{false};
  std::atomic<uint32_t> seq_{0};
  std::atomic<uint32_t> commands_{0};
  std::atomic<bool> tared_{false};
  int32_t bias_[3] = {0, 0, 0};
  int64_t boot_ns_ = 0;
  std::thread thread_;
};

}  // namespace d6test
