#pragma once
/// @file sim_driver.hpp
/// `armd --driver sim`: the UDP client of the simulated arm's controller
/// (d6sim world --arm-port PORT, on 127.0.0.1). Every cycle sends one
/// LCM-encoded sim_arm_request_t datagram (the guarded target, or
/// has_target=false) and waits up to reply_wait_ms for its sim_arm_reply_t;
/// replies that arrive later are taken the next cycle when they are newer.
/// No reply for link_timeout_ms: kFaultLinkTimeout (armd stops commanding;
/// requests without a target keep probing, and the first reply reconnects).
#include <cstdint>
#include <string>

#include "arm/driver.hpp"

namespace d6::arm {

struct SimDriverParams {
  std::string host = "127.0.0.1";  ///< must be a loopback address (127.0.0.0/8)
  int port = 7700;
  int reply_wait_ms = 2;
  int link_timeout_ms = 20;
};

class SimDriver : public ArmDriver {
 public:
  /// Throws std::invalid_argument for a bad host (not IPv4 loopback) or port.
  explicit SimDriver(const SimDriverParams &p);
  ~SimDriver() override;
  SimDriver(const SimDriver &) = delete;
  SimDriver &operator=(const SimDriver &) = delete;

  std::string name() const override { return "sim"; }
  bool connect() override;
  bool cycle(int64_t now_ns, const ArmTarget *arm, const GripperTarget *gripper, ArmReading &out) override;
  void estop() override { estopped_ = true; }
  bool reset() override {
    estopped_ = false;
    return true;
  }
  DriverStatus status() const override { return status_; }

  uint64_t replies() const { return replies_; }
  uint64_t bad_replies() const { return bad_replies_; }
  uint64_t stale_replies() const { return stale_replies_; }

 private:
  /// Reads every waiting datagram (waits up to wait_ms for request_seq `want`).
  void receive(int64_t want, int wait_ms);
  void set_fault(int32_t code, const std::string &text);

  SimDriverParams p_;
  int fd_ = -1;
  int64_t req_seq_ = 0;
  int64_t newest_seq_ = 0;  ///< request_seq of the newest reply taken
  bool fresh_ = false;      ///< a reply newer than the last cycle's arrived
  int64_t last_reply_ns_ = 0;
  ArmReading newest_;
  bool estopped_ = false;
  DriverStatus status_;
  uint64_t replies_ = 0, bad_replies_ = 0, stale_replies_ = 0;
};

}  // namespace d6::arm
