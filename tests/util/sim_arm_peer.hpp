#pragma once
// A stand-in for the world's end of the sim arm link (armd --driver sim <->
// d6sim world): a UDP socket on 127.0.0.1 (ephemeral port) answering every
// sim_arm_request_t with a sim_arm_reply_t, as the protocol in proto/lcm
// defines it. The arm is ideal: it reports the last target it got. Switches
// make it mute (world gone), send garbage first, replay an older reply, or
// report an arm fault. Needs the d6lcm generated headers (d6_lcm_types).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "d6lcm/sim_arm_reply_t.hpp"
#include "d6lcm/sim_arm_request_t.hpp"

namespace d6test {

/// The world's side of the link: answers every request with the last target as pose.
class SimArmPeer {
 public:
  SimArmPeer() {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || bind(fd_, reinterpret_cast<sockaddr *>(&a), sizeof a) != 0) throw std::runtime_error("bind");
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr *>(&a), &len);
    port_ = ntohs(a.sin_port);
    th_ = std::thread([this] { run(); });
  }
  ~SimArmPeer() {
    stop_ = true;
    th_.join();
    close(fd_);
  }
  int port() const { return port_; }
  std::atomic<bool> mute{false}, garbage{false}, fault{false}, replay_old{false};
  std::vector<d6lcm::sim_arm_request_t> requests() {
    std::lock_guard<std::mutex> l(m_);
    return reqs_;
  }
  void clear() {
    std::lock_guard<std::mutex> l(m_);
    reqs_.clear();
  }
  /// Moves the simulated arm (e.g. while the link is down).
  void set_pose(const double p[6]) {
    std::lock_guard<std::mutex> l(m_);
    for (int i = 0; i < 6; ++i) pose_[i] = p[i];
  }
  std::array<double, 6> pose() {
    std::lock_guard<std::mutex> l(m_);
    std::array<double, 6> a{};
    for (int i = 0; i < 6; ++i) a[static_cast<size_t>(i)] = pose_[i];
    return a;
  }

 private:
  void run() {
    std::vector<uint8_t> buf(65536);
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 10) <= 0) continue;
      sockaddr_in from{};
      socklen_t fl = sizeof from;
      const ssize_t n = recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr *>(&from), &fl);
      if (n <= 0) continue;
      d6lcm::sim_arm_request_t q{};
      if (q.decode(buf.data(), 0, static_cast<int>(n)) != n) continue;
      double pose[6];
      {
        std::lock_guard<std::mutex> l(m_);
        reqs_.push_back(q);
        if (mute) continue;
        if (q.has_target)  // an ideal arm that reports the pose it was commanded
          for (int i = 0; i < 6; ++i) pose_[i] = q.arm.flange_pose_target_m_rad[i];
        for (int i = 0; i < 6; ++i) pose[i] = pose_[i];
      }
      auto send = [&](const d6lcm::sim_arm_reply_t &r) {
        std::vector<uint8_t> out(static_cast<size_t>(r.getEncodedSize()));
        r.encode(out.data(), 0, static_cast<int>(out.size()));
        sendto(fd_, out.data(), out.size(), 0, reinterpret_cast<sockaddr *>(&from), fl);
      };
      if (garbage) {
        const uint8_t junk[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
        sendto(fd_, junk, sizeof junk, 0, reinterpret_cast<sockaddr *>(&from), fl);
      }
      d6lcm::sim_arm_reply_t r{};
      r.request_seq = q.request_seq;
      timespec ts{};
      clock_gettime(CLOCK_MONOTONIC, &ts);
      r.arm.t_ns = static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
      for (int i = 0; i < 6; ++i) r.arm.flange_pose_m_rad[i] = pose[i];
      r.arm.command_seq_applied = q.has_target ? q.arm.seq : 0;
      r.gripper.position_m = q.has_gripper ? q.gripper.position_target_m : 0.0;
      r.gripper.force_n = 1.5;
      if (fault) {
        r.arm.fault_code = 31;
        r.arm.fault_text = "collision";
      }
      if (replay_old && q.request_seq > 1) {
        d6lcm::sim_arm_reply_t old = r;
        old.request_seq = q.request_seq - 1;
        old.arm.flange_pose_m_rad[0] = 99.0;
        send(r);
        send(old);  // late, older than the newest: dropped
      } else {
        send(r);
      }
    }
  }
  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::mutex m_;
  double pose_[6] = {0.1, 0.2, 0.3, 0.0, 0.1, 0.2};
  std::vector<d6lcm::sim_arm_request_t> reqs_;
  std::thread th_;
};

}  // namespace d6test
