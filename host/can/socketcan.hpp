#pragma once
/// @file socketcan.hpp
/// SocketCAN backend: a CAN_RAW socket bound to one interface, with
/// CAN_RAW_FD_FRAMES when the interface MTU is CANFD_MTU, kernel acceptance
/// filters (CAN_RAW_FILTER, standard data frames only), receive timestamps
/// (SO_TIMESTAMPNS, converted to the monotonic clock), non-blocking I/O with
/// poll() timeouts. Kernels without AF_CAN make the constructor throw a
/// PortError whose error_number() is EAFNOSUPPORT.
///
/// An interface that goes down (`ip link set IF down`) makes the next
/// receive() return Error once, last_error() "socketcan: IF is down
/// (ENETDOWN)"; send() fails with ENETDOWN while it is down. The port stays
/// usable: once the interface is up again frames flow on it without
/// reopening. FD frames on a classic interface (MTU 16) are refused by send()
/// (Error, counted in tx_dropped), never truncated.
#include <atomic>
#include <string>
#include <vector>

#include "can/port.hpp"

namespace d6::can {

class SocketCanPort final : public Port {
 public:
  /// Opens IFNAME; throws PortError with the reason.
  explicit SocketCanPort(const std::string &ifname);
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort &) = delete;
  SocketCanPort &operator=(const SocketCanPort &) = delete;

  IoResult send(const d6_can_frame_t &frame) override;
  IoResult receive(TimedFrame &out, int timeout_ms) override;
  void close() override;
  bool is_open() const override { return !closed_.load(); }
  bool fd_capable() const override { return fd_capable_; }
  void set_filters(const std::vector<Filter> &filters) override;
  PortStats stats() const override { return stats_; }
  std::string uri() const override { return "socketcan:" + ifname_; }
  std::string last_error() const override { return last_error_; }

 private:
  std::string ifname_;
  int fd_ = -1;
  int wake_fd_ = -1;
  std::atomic<bool> closed_{false};
  bool fd_capable_ = false;
  PortStats stats_;
  std::string last_error_;
};

}  // namespace d6::can
