#include "arm/sim_driver.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "d6lcm/sim_arm_reply_t.hpp"
#include "d6lcm/sim_arm_request_t.hpp"
#include "runtime/clock.hpp"
#include "runtime/lcm_decode.hpp"

namespace d6::arm {

SimDriver::SimDriver(const SimDriverParams &p) : p_(p) {
  in_addr a{};
  if (inet_pton(AF_INET, p.host.c_str(), &a) != 1 || (ntohl(a.s_addr) >> 24) != 127)
    throw std::invalid_argument("host '" + p.host + "' is not an IPv4 loopback address (127.0.0.0/8)");
  if (p.port < 1 || p.port > 65535) throw std::invalid_argument("port must be 1..65535");
  if (p.reply_wait_ms < 0 || p.link_timeout_ms <= 0) throw std::invalid_argument("timeouts must be > 0");
  status_.fault_text = "no reply yet from the sim world at " + p.host + ":" + std::to_string(p.port);
}

SimDriver::~SimDriver() {
  if (fd_ >= 0) ::close(fd_);
}

void SimDriver::set_fault(int32_t code, const std::string &text) {
  status_.fault_code = code;
  status_.fault_text = text;
}

bool SimDriver::connect() {
  if (fd_ >= 0) return true;
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    set_fault(kFaultLinkError, std::string("socket: ") + std::strerror(errno));
    return false;
  }
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<uint16_t>(p_.port));
  inet_pton(AF_INET, p_.host.c_str(), &sa.sin_addr);
  if (::connect(fd_, reinterpret_cast<sockaddr *>(&sa), sizeof sa) != 0) {
    set_fault(kFaultLinkError, std::string("connect: ") + std::strerror(errno));
    ::close(fd_);
    fd_ = -1;
    return false;
  }
  return true;
}

void SimDriver::receive(int64_t want, int wait_ms) {
  std::vector<uint8_t> buf(65536);
  const int64_t deadline = rt::now_ns() + static_cast<int64_t>(wait_ms) * 1000000LL;
  for (;;) {
    const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) {
        // ECONNREFUSED: the world is gone (ICMP port unreachable); the timeout reports it.
        if (errno != ECONNREFUSED) set_fault(kFaultLinkError, std::string("recv: ") + std::strerror(errno));
      }
      if (newest_seq_ >= want) return;
      const int64_t left = deadline - rt::now_ns();
      if (left <= 0) return;
      pollfd pf{fd_, POLLIN, 0};
      const int ms = static_cast<int>((left + 999999) / 1000000);
      if (::poll(&pf, 1, ms) <= 0) return;
      continue;
    }
    d6lcm::sim_arm_reply_t r;
    if (!rt::decode_exact(r, buf.data(), static_cast<size_t>(n))) {
      ++bad_replies_;
      continue;
    }
    Vec6 pose, twist;
    for (int i = 0; i < 6; ++i) {
      pose[i] = r.arm.flange_pose_m_rad[i];
      twist[i] = r.arm.flange_twist_mps_radps[i];
    }
    if (!pose.allFinite() || !twist.allFinite() || !std::isfinite(r.gripper.position_m) ||
        !std::isfinite(r.gripper.force_n) || r.request_seq <= 0 || r.request_seq > req_seq_) {
      ++bad_replies_;
      continue;
    }
    if (r.request_seq <= newest_seq_) {
      ++stale_replies_;
      continue;
    }
    ++replies_;
    newest_seq_ = r.request_seq;
    fresh_ = true;
    last_reply_ns_ = rt::now_ns();
    newest_.t_ns = r.arm.t_ns > 0 ? r.arm.t_ns : last_reply_ns_;
    newest_.flange_pose = pose;
    newest_.flange_twist = twist;
    newest_.command_seq_applied = r.arm.command_seq_applied;
    newest_.has_gripper = true;
    newest_.gripper_position_m = r.gripper.position_m;
    newest_.gripper_force_n = r.gripper.force_n;
    newest_.gripper_fault = r.gripper.fault_code;
    status_.connected = true;
    if (r.arm.fault_code != 0)
      set_fault(kFaultArm, "arm error " + std::to_string(r.arm.fault_code) +
                               (r.arm.fault_text.empty() ? std::string() : ": " + r.arm.fault_text));
    else
      set_fault(kFaultNone, "");
  }
}

bool SimDriver::cycle(int64_t now_ns, const ArmTarget *arm, const GripperTarget *gripper, ArmReading &out) {
  if (fd_ < 0 && !connect()) return false;
  d6lcm::sim_arm_request_t q{};
  q.t_ns = now_ns;
  q.request_seq = ++req_seq_;
  q.has_target = arm != nullptr && !estopped_;
  q.arm.t_ns = now_ns;
  q.arm.request = 0;
  if (q.has_target) {
    q.arm.seq = arm->seq;
    for (int i = 0; i < 6; ++i) q.arm.flange_pose_target_m_rad[i] = arm->flange_pose[i];
  }
  q.has_gripper = gripper != nullptr && !estopped_;
  if (q.has_gripper) {
    q.gripper.t_ns = now_ns;
    q.gripper.seq = gripper->seq;
    q.gripper.mode = gripper->mode;
    q.gripper.position_target_m = gripper->position_m;
    q.gripper.force_target_n = gripper->force_n;
    q.gripper.force_limit_n = gripper->force_limit_n;
  }
  std::vector<uint8_t> buf(static_cast<size_t>(q.getEncodedSize()));
  q.encode(buf.data(), 0, static_cast<int>(buf.size()));
  if (::send(fd_, buf.data(), buf.size(), 0) < 0 && errno != ECONNREFUSED && errno != EAGAIN)
    set_fault(kFaultLinkError, std::string("send: ") + std::strerror(errno));
  fresh_ = false;
  receive(req_seq_, p_.reply_wait_ms);
  const int64_t now = rt::now_ns();
  if (last_reply_ns_ == 0 || now - last_reply_ns_ > static_cast<int64_t>(p_.link_timeout_ms) * 1000000LL) {
    const std::string where = p_.host + ":" + std::to_string(p_.port);
    if (last_reply_ns_ == 0)
      set_fault(kFaultNotConnected, "no reply yet from the sim world at " + where);
    else
      set_fault(kFaultLinkTimeout, "no reply from the sim world at " + where + " for " +
                                       std::to_string((now - last_reply_ns_) / 1000000) + " ms");
    status_.connected = false;
    return false;
  }
  if (!fresh_) return status_.fault_code == kFaultNone;  // within the timeout: the newest state still holds
  out = newest_;
  return status_.fault_code == kFaultNone;
}

}  // namespace d6::arm
