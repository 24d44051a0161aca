#pragma once
// A minimal FCI v10 robot for the fr3 tests, on 127.0.0.1 (ephemeral TCP
// port; the state stream goes to the UDP port the client announces).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "arm/fr3/fci.hpp"

namespace fr3_test {
using namespace d6::fr3;

/// A minimal FCI v10 robot: answers Connect (with `version`, refusing others
/// when `refuse`), Move (motion started; Cartesian generator mode), StopMove,
/// AutomaticErrorRecovery (clears errors); streams a state every ~1 ms and
/// records every command. Mutations (errors, NaN) through the flags.
class Peer {
 public:
  uint16_t version = kFciVersion;
  std::atomic<int> set_error_bit{-1};
  std::atomic<bool> send_nan{false};
  std::atomic<uint64_t> nan_id{0};
  std::atomic<int> recoveries{0};
  std::mutex mu;
  std::vector<RobotCommand> commands;

  Peer() {
    lfd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    int one = 1;
    setsockopt(lfd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    assert_int_equal(bind(lfd_, reinterpret_cast<sockaddr *>(&a), sizeof a), 0);
    socklen_t l = sizeof a;
    getsockname(lfd_, reinterpret_cast<sockaddr *>(&a), &l);
    port = ntohs(a.sin_port);
    listen(lfd_, 1);
    udp_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    a.sin_port = 0;
    bind(udp_, reinterpret_cast<sockaddr *>(&a), sizeof a);
    state_.O_T_EE = {1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0.3, 0.0, 0.5, 1};
    state_.O_T_EE_c = state_.O_T_EE;
    state_.robot_mode = kModeIdle;
  }
  ~Peer() {
    stop = true;
    if (th_.joinable()) th_.join();
    close(lfd_);
    close(udp_);
    if (cfd_ >= 0) close(cfd_);
  }
  void start() { th_ = std::thread([this] { run(); }); }
  uint16_t port = 0;
  std::atomic<bool> stop{false};

 private:
  void reply(uint32_t cmd, uint32_t id, const std::vector<uint8_t> &payload) {
    uint8_t h[kHeaderBytes];
    encode_header(Header{cmd, id, static_cast<uint32_t>(kHeaderBytes + payload.size())}, h);
    std::vector<uint8_t> m(h, h + kHeaderBytes);
    m.insert(m.end(), payload.begin(), payload.end());
    send(cfd_, m.data(), m.size(), MSG_NOSIGNAL);
  }
  void handle_tcp() {
    uint8_t buf[512];
    ssize_t k = recv(cfd_, buf, sizeof buf, MSG_DONTWAIT);
    if (k <= 0) return;
    rx_.insert(rx_.end(), buf, buf + k);
    Header h;
    while (rx_.size() >= kHeaderBytes && decode_header(rx_.data(), rx_.size(), h).ok && rx_.size() >= h.size) {
      std::vector<uint8_t> payload(rx_.begin() + kHeaderBytes, rx_.begin() + h.size);
      rx_.erase(rx_.begin(), rx_.begin() + h.size);
      if (h.command == 0) {
        uint16_t cv = static_cast<uint16_t>(payload[0] | (payload[1] << 8));
        client_.sin_family = AF_INET;
        client_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        client_.sin_port = htons(static_cast<uint16_t>(payload[2] | (payload[3] << 8)));
        uint8_t status = cv == version ? 0 : 1;
        reply(0, h.command_id, {status, static_cast<uint8_t>(version), static_cast<uint8_t>(version >> 8)});
        streaming_ = status == 0;
      } else if (h.command == 1) {
        assert_int_equal(h.size, kMoveRequestBytes);
        move_id_ = h.command_id;
        state_.motion_generator_mode = 3;
        state_.robot_mode = kModeMove;
        reply(1, h.command_id, {kMoveMotionStarted, 0, 0, 0});
      } else if (h.command == 10) {
        state_.errors.reset();
        state_.robot_mode = kModeIdle;
        state_.motion_generator_mode = 0;
        ++recoveries;
        reply(10, h.command_id, {0, 0, 0, 0});
      } else {
        reply(h.command, h.command_id, {0, 0, 0, 0});
      }
    }
  }
  void run() {
    pollfd pf{lfd_, POLLIN, 0};
    if (poll(&pf, 1, 3000) != 1) return;
    cfd_ = accept(lfd_, nullptr, nullptr);
    auto next = std::chrono::steady_clock::now();
    while (!stop) {
      handle_tcp();
      uint8_t cb[kRobotCommandBytes + 8];
      ssize_t k;
      while ((k = recv(udp_, cb, sizeof cb, 0)) > 0) {
        RobotCommand c;
        assert_true(decode_command(cb, static_cast<size_t>(k), c).ok);
        std::lock_guard<std::mutex> g(mu);
        commands.push_back(c);
        if (state_.motion_generator_mode == 3) state_.O_T_EE_c = c.O_T_EE_c, state_.O_T_EE = c.O_T_EE_c;
        if (c.motion_generation_finished && move_id_) {
          reply(1, move_id_, {kMoveSuccess, 0, 0, 0});
          move_id_ = 0;
          state_.motion_generator_mode = 0;
          state_.robot_mode = kModeIdle;
        }
      }
      if (streaming_) {
        ++state_.message_id;
        int bit = set_error_bit.exchange(-1);
        if (bit >= 0) {
          state_.errors[static_cast<size_t>(bit)] = true;
          state_.robot_mode = kModeReflex;
        }
        uint8_t sb[kRobotStateBytes];
        encode_state(state_, sb);
        if (send_nan.exchange(false)) {
          float nan = std::numeric_limits<float>::quiet_NaN();
          std::memcpy(sb + 8 + 4 * 12, &nan, 4);
          nan_id = state_.message_id;
        }
        sendto(udp_, sb, sizeof sb, 0, reinterpret_cast<sockaddr *>(&client_), sizeof client_);
      }
      next += std::chrono::microseconds(1000);
      std::this_thread::sleep_until(next);
    }
  }
  int lfd_ = -1, cfd_ = -1, udp_ = -1;
  std::thread th_;
  std::vector<uint8_t> rx_;
  sockaddr_in client_{};
  bool streaming_ = false;
  uint32_t move_id_ = 0;
  RobotState state_;
};

}  // namespace fr3_test
