#pragma once
// A minimal Franka Hand (gripper protocol v3) for the fr3 tests, on 127.0.0.1
// (ephemeral TCP port; the state goes to the UDP port the client announces).
// Commands run one at a time and are answered when done, as the real hand
// does: a move or grasp takes `command_ms`; the fingers move at once.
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

#include "arm/fr3/hand.hpp"

namespace fr3_test {
using namespace d6::fr3;

class HandPeer {
 public:
  uint16_t version = kHandVersion;
  double object_width_m = 0.02;  ///< a grasp closing past this stops on the object
  int command_ms = 30;
  std::atomic<int> fail_next{0};          ///< answer the next command with this status (0: normal)
  std::atomic<bool> bad_state{false};     ///< send one state with width NaN
  std::atomic<bool> short_state{false};   ///< send one 22-byte state
  std::mutex mu;
  struct Got {
    uint16_t command;
    double width, force;
  };
  std::vector<Got> got;  ///< every command received (under mu)
  uint16_t port = 0;
  std::atomic<bool> stop{false};

  HandPeer() {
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
    udp_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  }
  ~HandPeer() {
    stop = true;
    if (th_.joinable()) th_.join();
    close(lfd_);
    close(udp_);
    if (cfd_ >= 0) close(cfd_);
  }
  void start() { th_ = std::thread([this] { run(); }); }
  double width() {
    std::lock_guard<std::mutex> g(mu);
    return width_;
  }
  size_t total() {
    std::lock_guard<std::mutex> g(mu);
    return got.size();
  }
  size_t count(HandCommand c) {
    std::lock_guard<std::mutex> g(mu);
    size_t n = 0;
    for (const auto &x : got) n += x.command == static_cast<uint16_t>(c);
    return n;
  }

 private:
  void reply(uint16_t cmd, uint32_t id, std::vector<uint8_t> payload) {
    uint8_t h[kHandHeaderBytes];
    encode_hand_header(HandHeader{cmd, id, static_cast<uint32_t>(kHandHeaderBytes + payload.size())}, h);
    std::vector<uint8_t> m(h, h + kHandHeaderBytes);
    m.insert(m.end(), payload.begin(), payload.end());
    send(cfd_, m.data(), m.size(), MSG_NOSIGNAL);
  }
  void send_state() {
    HandState s;
    {
      std::lock_guard<std::mutex> g(mu);
      s.message_id = ++msg_id_;
      s.width_m = width_;
      s.max_width_m = kHandMaxWidthM;
      s.is_grasped = grasped_;
      s.temperature_c = 31;
    }
    uint8_t b[kHandStateBytes];
    encode_hand_state(s, b);
    size_t n = sizeof b;
    if (bad_state.exchange(false)) {
      double nan = std::numeric_limits<double>::quiet_NaN();
      std::memcpy(b + 4, &nan, 8);
    }
    if (short_state.exchange(false)) n -= 1;
    sendto(udp_, b, n, 0, reinterpret_cast<sockaddr *>(&client_), sizeof client_);
  }
  void handle(const HandHeader &h, const std::vector<uint8_t> &p) {
    const uint16_t c = h.command;
    Got rec{c, 0, 0};
    if (c == 0) {
      const uint16_t cv = static_cast<uint16_t>(p[0] | (p[1] << 8));
      client_.sin_family = AF_INET;
      client_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      client_.sin_port = htons(static_cast<uint16_t>(p[2] | (p[3] << 8)));
      const uint16_t st = cv == version ? 0 : 1;
      reply(0, h.command_id, {static_cast<uint8_t>(st), 0, static_cast<uint8_t>(version), 0});
      streaming_ = st == 0;
      return;
    }
    uint16_t status = kHandSuccess;
    double w = -1;
    bool grasp = false;
    if (c == 1) {
      w = kHandMaxWidthM;
    } else if (c == 3) {
      double sp;
      assert_true(decode_hand_move(p.data(), p.size(), w, sp).ok);
      rec.width = w;
    } else if (c == 2) {
      HandGrasp g;
      assert_true(decode_hand_grasp(p.data(), p.size(), g).ok);
      rec.width = g.width_m;
      rec.force = g.force_n;
      w = std::max(g.width_m, object_width_m);
      grasp = true;
      const bool in = w >= g.width_m - g.epsilon_inner_m && w <= g.width_m + g.epsilon_outer_m;
      status = in && g.width_m < object_width_m ? kHandSuccess : kHandUnsuccessful;
    }
    {
      std::lock_guard<std::mutex> g(mu);
      got.push_back(rec);
    }
    if (c != 4) std::this_thread::sleep_for(std::chrono::milliseconds(command_ms));
    const int f = fail_next.exchange(0);
    if (f) {
      status = static_cast<uint16_t>(f);
    } else if (w >= 0) {
      std::lock_guard<std::mutex> g(mu);
      width_ = w;
      grasped_ = grasp && status == kHandSuccess;
    }
    reply(c, h.command_id, {static_cast<uint8_t>(status), 0});
  }
  void run() {
    pollfd pf{lfd_, POLLIN, 0};
    if (poll(&pf, 1, 3000) != 1) return;
    cfd_ = accept(lfd_, nullptr, nullptr);
    auto next = std::chrono::steady_clock::now();
    while (!stop) {
      uint8_t buf[256];
      ssize_t k = recv(cfd_, buf, sizeof buf, MSG_DONTWAIT);
      if (k > 0) rx_.insert(rx_.end(), buf, buf + k);
      HandHeader h;
      while (rx_.size() >= kHandHeaderBytes && decode_hand_header(rx_.data(), rx_.size(), h).ok &&
             rx_.size() >= h.size) {
        std::vector<uint8_t> payload(rx_.begin() + kHandHeaderBytes, rx_.begin() + h.size);
        rx_.erase(rx_.begin(), rx_.begin() + h.size);
        handle(h, payload);
      }
      if (streaming_) send_state();
      next += std::chrono::milliseconds(10);
      std::this_thread::sleep_until(next);
    }
  }
  int lfd_ = -1, cfd_ = -1, udp_ = -1;
  std::thread th_;
  std::vector<uint8_t> rx_;
  sockaddr_in client_{};
  bool streaming_ = false;
  uint32_t msg_id_ = 0;
  double width_ = 0.05;  // before homing: unknown opening
  bool grasped_ = false;
};

}  // namespace fr3_test
