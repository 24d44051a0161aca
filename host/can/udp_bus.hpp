#pragma once
/// @file udp_bus.hpp
/// A user-space CAN bus on loopback: UDP multicast (IP_MULTICAST_LOOP, TTL 0,
/// interface 127.0.0.1; needs `ip route add 239.0.0.0/8 dev lo`, which
/// scripts/setup adds). Every port joined to GROUP:PORT receives the frames
/// of every other port there, never its own: each port draws a random
/// 32-bit sender id and drops datagrams carrying it.
///
/// Datagram (little-endian), 20 + len bytes, one CAN frame each:
///   0-3   magic "D6CB"
///   4     version (1)
///   5     flags: bit 0 FD, bit 1 BRS, bits 2-7 zero
///   6     len: data bytes (classic 0..8, FD 0..8,12,16,20,24,32,48,64)
///   7     reserved, zero
///   8-11  sender id
///   12-15 sender sequence number (+1 per datagram; gaps are counted, per
///         sender, for the kMaxSenders senders heard from most recently)
///   16-19 CAN id (11-bit, ≤ 0x7FF)
///   20-   data
/// Anything else (short, long, bad magic/version/flags/len/id) is dropped and
/// counted in PortStats::rx_malformed.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "can/port.hpp"

namespace d6::can {

class UdpBusPort final : public Port {
 public:
  struct Address {
    std::string group = "239.255.6.6";
    uint16_t port = 7606;
  };
  /// Parses "GROUP:PORT", "GROUP", ":PORT", "PORT" or "" (defaults); throws PortError.
  static Address parse_address(const std::string &text);

  /// Joins the bus; throws PortError with the reason.
  explicit UdpBusPort(const Address &addr);
  ~UdpBusPort() override;
  UdpBusPort(const UdpBusPort &) = delete;
  UdpBusPort &operator=(const UdpBusPort &) = delete;

  IoResult send(const d6_can_frame_t &frame) override;
  IoResult receive(TimedFrame &out, int timeout_ms) override;
  void close() override;
  bool is_open() const override { return !closed_.load(); }
  bool fd_capable() const override { return true; }
  void set_filters(const std::vector<Filter> &filters) override { filters_ = filters; }
  PortStats stats() const override { return stats_; }
  std::string uri() const override;
  std::string last_error() const override { return last_error_; }
  uint32_t sender_id() const { return sender_id_; }

  static constexpr size_t kHeaderBytes = 20;
  /// Senders whose sequence is tracked (PortStats::rx_gaps); beyond that the
  /// one heard from least recently is forgotten, so the table stays bounded
  /// whatever sender ids arrive.
  static constexpr size_t kMaxSenders = 64;
  size_t tracked_senders() const { return rx_seq_.size(); }
  /// Encodes a frame as a datagram; returns its size (0 for an invalid frame).
  static size_t encode(const d6_can_frame_t &frame, uint32_t sender, uint32_t seq, uint8_t *buf,
                       size_t cap);
  /// Decodes a datagram; false if malformed.
  static bool decode(const uint8_t *buf, size_t n, d6_can_frame_t &frame, uint32_t &sender,
                     uint32_t &seq);

 private:
  Address addr_;
  int fd_ = -1;
  int wake_fd_ = -1;  // eventfd: close() wakes a blocked receive()
  std::atomic<bool> closed_{false};
  uint32_t sender_id_ = 0;
  uint32_t tx_seq_ = 0;
  std::vector<Filter> filters_;
  struct SenderState {
    uint32_t next;        // next expected sequence
    uint64_t last_heard;  // rx_clock_ when last heard
  };
  void track_sender(uint32_t sender, uint32_t seq);
  std::unordered_map<uint32_t, SenderState> rx_seq_;  // at most kMaxSenders
  uint64_t rx_clock_ = 0;
  PortStats stats_;
  std::string last_error_;
  std::vector<uint8_t> dest_;  // sockaddr_in of the group
  /// Datagrams read by one recvmmsg() and not yet returned: the sensor's
  /// frames of one sample come together, and one system call for all of
  /// them instead of one each is most of what a 1 kHz reader spends.
  struct RxBatch;
  std::unique_ptr<RxBatch> rx_;
};

}  // namespace d6::can
