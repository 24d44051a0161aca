// The FCI client and the 1 kHz Cartesian loop (host/arm/fr3/client.hpp)
// against an in-test robot on 127.0.0.1 (ephemeral TCP port; the state
// stream goes to the UDP port the client announces): the version handshake
// (an incompatible version refused naming both), a Move tracked with
// commands the peer differentiates within the limits, an error bit in the
// state surfaced by name and no further command, a NaN state -> clear error
// and no further command, automatic error recovery then a new motion.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "arm/fr3/client.hpp"
extern "C" {
#include <cmocka.h>
}

using namespace d6::fr3;

namespace {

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

ClientParams params(const Peer &p) {
  ClientParams c;
  c.port = p.port;
  c.timeout_ms = 2000;
  return c;
}

void run_cycles(Fr3Motion &m, int n) {
  for (int i = 0; i < n && m.cycle(20000) >= 0; ++i) {
  }
}

void test_version_refused(void **) {
  Peer p;
  p.version = 9;
  p.start();
  FciClient c;
  Status s = c.connect(params(p));
  assert_false(s.ok);
  assert_non_null(std::strstr(s.error.c_str(), "version 9"));
  assert_non_null(std::strstr(s.error.c_str(), "version 10"));
  assert_false(c.connected());
}

void test_refused_connection(void **) {
  FciClient c;
  ClientParams cp;
  cp.port = 1;  // nothing listens on tcpmux on loopback
  cp.timeout_ms = 500;
  assert_false(c.connect(cp).ok);
  cp.host = "not-an-address";
  Status s = c.connect(cp);
  assert_false(s.ok);
  assert_non_null(std::strstr(s.error.c_str(), "IPv4"));
}

void test_move_tracked_within_limits(void **) {
  Peer p;
  p.start();
  FciClient c;
  Status s = c.connect(params(p));
  assert_true(s.ok);
  assert_int_equal(c.robot_version(), 10);
  MotionLimits lim = scaled(fr3_cartesian_limits(), 0.5);
  Fr3Motion m(c, lim);
  s = m.begin(2000);
  if (!s.ok) fail_msg("begin: %s", s.error.c_str());
  Eigen::Isometry3d start = pose_from_column_major(m.state().O_T_EE_c);
  Eigen::Isometry3d target = start;
  target.translation() += Eigen::Vector3d(0.05, 0, 0);  // a 5 cm step
  assert_true(m.set_target(target));
  run_cycles(m, 1500);
  assert_false(m.faulted());
  s = m.finish(3000);
  if (!s.ok) fail_msg("finish: %s", s.error.c_str());
  std::lock_guard<std::mutex> g(p.mu);
  assert_true(p.commands.size() > 500);
  // The peer differentiates what it received, as the robot does.
  // (Only over runs of consecutive message ids: a state the client never
  // answered in time has no command to differentiate.)
  double v_prev = 0, peak_v = 0, peak_a = 0;
  bool have_v = false;
  for (size_t i = 1; i < p.commands.size(); ++i) {
    if (p.commands[i].message_id != p.commands[i - 1].message_id + 1) {
      have_v = false;
      continue;
    }
    double v = (p.commands[i].O_T_EE_c[12] - p.commands[i - 1].O_T_EE_c[12]) / 0.001;
    peak_v = std::max(peak_v, std::fabs(v));
    if (have_v) peak_a = std::max(peak_a, std::fabs(v - v_prev) / 0.001);
    v_prev = v;
    have_v = true;
  }
  assert_true(peak_v <= lim.trans.v);
  assert_true(peak_a <= lim.trans.a * 1.001);
  assert_true(std::fabs(p.commands.back().O_T_EE_c[12] - 0.35) < 1e-6);
  assert_true(p.commands.back().motion_generation_finished);
}

void test_error_bit_named_then_recovered(void **) {
  Peer p;
  p.start();
  FciClient c;
  assert_true(c.connect(params(p)).ok);
  Fr3Motion m(c, scaled(fr3_cartesian_limits(), 0.5));
  assert_true(m.begin(2000).ok);
  run_cycles(m, 50);
  p.set_error_bit = 25;
  int r = 0;
  for (int i = 0; i < 200 && (r = m.cycle(20000)) >= 0; ++i) {
  }
  assert_int_equal(r, -1);
  assert_true(m.faulted());
  assert_non_null(std::strstr(m.fault().c_str(), "communication_constraints_violation"));
  assert_true(m.fault_errors()[25]);
  size_t n_then;
  {
    std::lock_guard<std::mutex> g(p.mu);
    n_then = p.commands.size();
  }
  for (int i = 0; i < 50; ++i) assert_int_equal(m.cycle(2000), -1);
  {
    std::lock_guard<std::mutex> g(p.mu);
    assert_int_equal(p.commands.size(), n_then);  // no further command
  }
  assert_false(m.begin(100).ok);  // refused until recovered
  Status s = m.recover(2000);
  if (!s.ok) fail_msg("recover: %s", s.error.c_str());
  assert_int_equal(p.recoveries.load(), 1);
  assert_true(m.begin(2000).ok);
  run_cycles(m, 50);
  assert_false(m.faulted());
}

void test_nan_state_stops(void **) {
  Peer p;
  p.start();
  FciClient c;
  assert_true(c.connect(params(p)).ok);
  Fr3Motion m(c, scaled(fr3_cartesian_limits(), 0.5));
  assert_true(m.begin(2000).ok);
  run_cycles(m, 50);
  p.send_nan = true;
  int r = 0;
  for (int i = 0; i < 200 && (r = m.cycle(20000)) >= 0; ++i) {
  }
  assert_int_equal(r, -1);
  assert_non_null(std::strstr(m.fault().c_str(), "non-finite value in robot state field O_T_EE[12]"));
  for (int i = 0; i < 30; ++i) m.cycle(2000);
  std::lock_guard<std::mutex> g(p.mu);
  for (const RobotCommand &cmd : p.commands) assert_true(cmd.message_id < p.nan_id.load());
}
}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_version_refused),
      cmocka_unit_test(test_refused_connection),
      cmocka_unit_test(test_move_tracked_within_limits),
      cmocka_unit_test(test_error_bit_named_then_recovered),
      cmocka_unit_test(test_nan_state_stops),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
