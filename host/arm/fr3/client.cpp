#include "arm/fr3/client.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace d6::fr3 {

namespace {
int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
std::string sys_error(const char *what) { return std::string(what) + ": " + std::strerror(errno); }

bool send_all(int fd, const uint8_t *p, size_t n) {
  while (n > 0) {
    ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}
}  // namespace

Eigen::Isometry3d pose_from_column_major(const std::array<double, 16> &m) {
  Eigen::Isometry3d T;
  T.matrix() = Eigen::Map<const Eigen::Matrix4d>(m.data());
  return T;
}

std::array<double, 16> column_major_from_pose(const Eigen::Isometry3d &T) {
  std::array<double, 16> m;
  Eigen::Map<Eigen::Matrix4d>(m.data()) = T.matrix();
  m[3] = m[7] = m[11] = 0.0;
  m[15] = 1.0;
  return m;
}

FciClient::~FciClient() { close(); }

void FciClient::close() {
  if (tcp_ >= 0) ::close(tcp_);
  if (udp_ >= 0) ::close(udp_);
  tcp_ = udp_ = -1;
  have_peer_ = false;
  rx_.clear();
}

Status FciClient::connect(const ClientParams &p) {
  close();
  timeout_ms_ = p.timeout_ms;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(p.port);
  if (inet_pton(AF_INET, p.host.c_str(), &addr.sin_addr) != 1)
    return Status::fail("FCI host '" + p.host + "' is not an IPv4 address");
  tcp_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (tcp_ < 0) return Status::fail(sys_error("socket"));
  if (::connect(tcp_, reinterpret_cast<sockaddr *>(&addr), sizeof addr) != 0 && errno != EINPROGRESS) {
    Status s = Status::fail(sys_error(("connect " + p.host + ":" + std::to_string(p.port)).c_str()));
    close();
    return s;
  }
  pollfd pf{tcp_, POLLOUT, 0};
  int soerr = 0;
  socklen_t sl = sizeof soerr;
  if (::poll(&pf, 1, p.timeout_ms) != 1 || getsockopt(tcp_, SOL_SOCKET, SO_ERROR, &soerr, &sl) != 0 || soerr != 0) {
    close();
    return Status::fail("FCI " + p.host + ":" + std::to_string(p.port) + ": " +
                        (soerr ? std::strerror(soerr) : "connect timed out"));
  }
  int one = 1;
  setsockopt(tcp_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  // UDP on the local address of the TCP connection, ephemeral port.
  sockaddr_in local{};
  socklen_t ll = sizeof local;
  getsockname(tcp_, reinterpret_cast<sockaddr *>(&local), &ll);
  local.sin_port = 0;
  udp_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (udp_ < 0 || ::bind(udp_, reinterpret_cast<sockaddr *>(&local), sizeof local) != 0) {
    Status s = Status::fail(sys_error("UDP bind"));
    close();
    return s;
  }
  getsockname(udp_, reinterpret_cast<sockaddr *>(&local), &ll);
  udp_port_ = ntohs(local.sin_port);

  uint8_t req[kConnectRequestBytes];
  uint32_t id = next_id_++;
  encode_connect_request(id, p.version, udp_port_, req);
  if (!send_all(tcp_, req, sizeof req)) {
    close();
    return Status::fail(sys_error("FCI Connect send"));
  }
  Header h;
  std::vector<uint8_t> payload;
  Status s = read_tcp_message(p.timeout_ms, h, payload);
  if (!s.ok) {
    close();
    return Status::fail("FCI Connect: " + s.error);
  }
  if (h.command != static_cast<uint32_t>(Command::kConnect) || h.command_id != id) {
    close();
    return Status::fail("FCI Connect: unexpected response (command " + std::to_string(h.command) + ")");
  }
  uint8_t status = 0;
  s = decode_connect_response(payload.data(), payload.size(), status, robot_version_);
  if (!s.ok) {
    close();
    return Status::fail("FCI Connect: " + s.error);
  }
  if (status != 0 || robot_version_ != p.version) {
    uint16_t rv = robot_version_;
    close();
    return Status::fail("incompatible FCI protocol version: the robot speaks version " + std::to_string(rv) +
                        ", this client version " + std::to_string(p.version));
  }
  return {};
}

Status FciClient::read_tcp_message(int timeout_ms, Header &h, std::vector<uint8_t> &payload) {
  int64_t deadline = now_ns() + int64_t(timeout_ms) * 1000000;
  // At least one poll (timeout 0: only that one). The wait is rounded up to
  // whole ms, and it ends at the deadline: a timeout of 0 once spun here for
  // a whole millisecond (the integer ms left truncated to 0), every cycle.
  for (bool first = true;; first = false) {
    if (rx_.size() >= kHeaderBytes) {
      Status s = decode_header(rx_.data(), rx_.size(), h);
      if (!s.ok) return s;
      if (rx_.size() >= h.size) {
        payload.assign(rx_.begin() + kHeaderBytes, rx_.begin() + h.size);
        rx_.erase(rx_.begin(), rx_.begin() + h.size);
        return {};
      }
    }
    const int64_t left_ns = deadline - now_ns();
    if (left_ns <= 0 && !first) return Status::fail("no response in " + std::to_string(timeout_ms) + " ms");
    pollfd pf{tcp_, POLLIN, 0};
    int r = ::poll(&pf, 1, left_ns > 0 ? static_cast<int>((left_ns + 999999) / 1000000) : 0);
    if (r < 0 && errno != EINTR) return Status::fail(sys_error("poll"));
    if (r <= 0) continue;
    uint8_t buf[4096];
    ssize_t k = ::recv(tcp_, buf, sizeof buf, 0);
    if (k == 0) return Status::fail("the robot closed the command connection");
    if (k < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      return Status::fail(sys_error("recv"));
    }
    rx_.insert(rx_.end(), buf, buf + k);
  }
}

int FciClient::receive_state(int timeout_us, RobotState &s, Status &err) {
  if (udp_ < 0) {
    err = Status::fail("not connected");
    return -1;
  }
  int got = 0;
  for (;;) {
    uint8_t buf[kRobotStateBytes + 64];
    sockaddr_in from{};
    socklen_t fl = sizeof from;
    ssize_t k = ::recvfrom(udp_, buf, sizeof buf, 0, reinterpret_cast<sockaddr *>(&from), &fl);
    if (k < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) {
        err = Status::fail(sys_error("UDP recv"));
        return -1;
      }
      if (got) return 1;
      if (timeout_us <= 0) return 0;
      pollfd pf{udp_, POLLIN, 0};
      timespec ts{timeout_us / 1000000, (timeout_us % 1000000) * 1000L};
      int r = ::ppoll(&pf, 1, &ts, nullptr);
      if (r <= 0) return 0;
      timeout_us = 0;
      continue;
    }
    RobotState t;
    Status st = decode_state(buf, static_cast<size_t>(k), t);
    if (!st.ok) {
      err = st;
      return -1;
    }
    if (got && t.message_id <= s.message_id) continue;  // reordered: keep the newest
    s = t;
    std::memcpy(peer_, &from, sizeof from);
    have_peer_ = true;
    got = 1;
  }
}

Status FciClient::send_command(const RobotCommand &c) {
  if (!have_peer_) return Status::fail("no robot state received yet");
  uint8_t buf[kRobotCommandBytes];
  encode_command(c, buf);
  ssize_t k = ::sendto(udp_, buf, sizeof buf, 0, reinterpret_cast<const sockaddr *>(peer_), sizeof(sockaddr_in));
  if (k != static_cast<ssize_t>(sizeof buf)) return Status::fail(sys_error("UDP send"));
  return {};
}

Status FciClient::send_move(uint32_t &id) {
  if (tcp_ < 0) return Status::fail("not connected");
  uint8_t req[kMoveRequestBytes];
  id = next_id_++;
  encode_move_cartesian(id, req);
  if (!send_all(tcp_, req, sizeof req)) return Status::fail(sys_error("FCI Move send"));
  return {};
}

Status FciClient::send_request(Command c, uint32_t &id) {
  if (tcp_ < 0) return Status::fail("not connected");
  uint8_t req[kHeaderBytes];
  id = next_id_++;
  encode_header(Header{static_cast<uint32_t>(c), id, kHeaderBytes}, req);
  if (!send_all(tcp_, req, sizeof req)) return Status::fail(sys_error("FCI send"));
  return {};
}

Status FciClient::poll_responses(int timeout_ms, std::vector<Response> &out) {
  if (tcp_ < 0) return Status::fail("not connected");
  for (int wait = timeout_ms;; wait = 0) {
    Header h;
    std::vector<uint8_t> payload;
    Status s = read_tcp_message(wait, h, payload);
    if (!s.ok) {
      if (s.error.rfind("no response", 0) == 0) return {};
      return s;
    }
    out.push_back(Response{h.command, h.command_id, payload.empty() ? uint8_t(0) : payload[0]});
  }
}

Status FciClient::call(Command c, uint8_t &status, std::vector<Response> *others) {
  uint32_t id = 0;
  Status s = send_request(c, id);
  if (!s.ok) return s;
  int64_t deadline = now_ns() + int64_t(timeout_ms_) * 1000000;
  for (;;) {
    Header h;
    std::vector<uint8_t> payload;
    int left = static_cast<int>((deadline - now_ns()) / 1000000);
    s = read_tcp_message(left < 0 ? 0 : left, h, payload);
    if (!s.ok) return s;
    Response r{h.command, h.command_id, payload.empty() ? uint8_t(0) : payload[0]};
    if (r.command == static_cast<uint32_t>(c) && r.command_id == id) {
      status = r.status;
      return {};
    }
    if (others) others->push_back(r);
  }
}

Fr3Motion::Fr3Motion(FciClient &c, const MotionLimits &limits, double budget_us)
    : c_(c), interp_(limits), budget_us_(budget_us) {}

void Fr3Motion::latch(const std::string &why, const std::bitset<kErrorCount> &bits) {
  if (fault_.empty()) {
    fault_ = why;
    fault_errors_ = bits;
  }
  active_ = false;
}

void Fr3Motion::handle_responses(const std::vector<Response> &rs) {
  for (const Response &r : rs) {
    if (r.command != static_cast<uint32_t>(Command::kMove) || r.command_id != move_id_) continue;
    if (r.status == kMoveMotionStarted) continue;
    if (r.status == kMoveSuccess && finishing_) {
      active_ = false;
      continue;
    }
    std::string why = std::string("motion ended: ") + move_status_name(r.status);
    if (has_state_ && state_.errors.any()) why += " (" + error_names(state_.errors) + ")";
    latch(why, has_state_ ? state_.errors : std::bitset<kErrorCount>{});
  }
}

Status Fr3Motion::begin(int timeout_ms) {
  if (faulted()) return Status::fail("faulted: " + fault_ + " (recover first)");
  finishing_ = false;
  Status s = c_.send_move(move_id_);
  if (!s.ok) return s;
  int64_t deadline = now_ns() + int64_t(timeout_ms) * 1000000;
  bool started = false;
  while (now_ns() < deadline) {
    std::vector<Response> rs;
    s = c_.poll_responses(started ? 0 : 1, rs);
    if (!s.ok) return s;
    for (const Response &r : rs)
      if (r.command == static_cast<uint32_t>(Command::kMove) && r.command_id == move_id_) {
        if (r.status == kMoveMotionStarted)
          started = true;
        else
          return Status::fail(std::string("Move refused: ") + move_status_name(r.status));
      }
    RobotState st;
    Status err;
    int got = c_.receive_state(2000, st, err);
    if (got < 0) {
      latch(err.error);
      return err;
    }
    if (got == 0) continue;
    state_ = st;
    has_state_ = true;
    if (st.errors.any()) {
      latch("robot error: " + error_names(st.errors), st.errors);
      return Status::fail(fault_);
    }
    // Answer every state from the start: the robot counts silence as loss.
    RobotCommand cmd;
    cmd.message_id = st.message_id;
    bool ready = started && st.motion_generator_mode == 3;  // kCartesianPosition
    cmd.O_T_EE_c = st.motion_generator_mode == 3 ? st.O_T_EE_c : st.O_T_EE;
    c_.send_command(cmd);
    if (ready) {
      interp_.reset(pose_from_column_major(st.O_T_EE_c));
      last_id_ = st.message_id;
      active_ = true;
      return {};
    }
  }
  return Status::fail("the motion did not start in " + std::to_string(timeout_ms) + " ms");
}

int Fr3Motion::cycle(int timeout_us) {
  if (faulted()) return -1;
  RobotState st;
  Status err;
  int got = c_.receive_state(timeout_us, st, err);
  int64_t t0 = now_ns();
  if (got < 0) {
    latch(err.error);
    return -1;
  }
  std::vector<Response> rs;
  Status ps = c_.poll_responses(0, rs);
  if (!ps.ok) {
    latch(ps.error);
    return -1;
  }
  if (got == 0) {
    handle_responses(rs);
    return faulted() ? -1 : 0;
  }
  state_ = st;
  has_state_ = true;
  if (st.errors.any() || st.robot_mode == kModeReflex) {
    latch("robot reflex: " + (st.errors.any() ? error_names(st.errors) : error_names(st.reflex_reason)),
          st.errors.any() ? st.errors : st.reflex_reason);
    return -1;
  }
  handle_responses(rs);
  if (faulted()) return -1;
  if (!active_) return 0;
  if (st.message_id > last_id_ + 1) stats_.lost += st.message_id - last_id_ - 1;
  if (st.message_id <= last_id_) return 0;
  // The trajectory runs on the robot's clock: after states we never saw
  // (the robot extrapolated those cycles), advance by as many 1 ms steps, so
  // the robot's backward-Euler derivatives see no slowdown-and-catch-up.
  // Bounded: 20 lost cycles abort the motion anyway.
  const uint64_t steps = last_id_ ? std::min<uint64_t>(st.message_id - last_id_, 20) : 1;
  last_id_ = st.message_id;
  Eigen::Isometry3d T = interp_.step();
  for (uint64_t k = 1; k < steps; ++k) T = interp_.step();
  RobotCommand cmd;
  cmd.message_id = st.message_id;
  cmd.O_T_EE_c = column_major_from_pose(T);
  auto tw = interp_.twist();
  for (int i = 0; i < 6; ++i) cmd.O_dP_EE_c[static_cast<size_t>(i)] = tw[i];
  cmd.motion_generation_finished = finishing_;
  Status s = c_.send_command(cmd);
  if (!s.ok) {
    latch(s.error);
    return -1;
  }
  double us = double(now_ns() - t0) / 1000.0;
  ++stats_.cycles;
  if (us > budget_us_) ++stats_.overruns;
  if (record_compute) stats_.compute_us.push_back(static_cast<float>(us));
  const Vec3Tracker *tr[2] = {&interp_.trans(), &interp_.rot()};
  for (int k = 0; k < 2; ++k) {
    stats_.peak_v[k] = std::max(stats_.peak_v[k], tr[k]->v().norm());
    stats_.peak_a[k] = std::max(stats_.peak_a[k], tr[k]->a().norm());
    stats_.peak_j[k] = std::max(stats_.peak_j[k], tr[k]->j().norm());
  }
  return 1;
}

Status Fr3Motion::finish(int timeout_ms) {
  if (!active_) return faulted() ? Status::fail(fault_) : Status{};
  interp_.set_target(interp_.pose());
  int64_t deadline = now_ns() + int64_t(timeout_ms) * 1000000;
  // Come to rest first, then say finished on a command at rest.
  while (now_ns() < deadline && active_) {
    if (!finishing_ && interp_.trans().v().norm() < 1e-6 && interp_.rot().v().norm() < 1e-6 &&
        interp_.trans().a().norm() < 1e-4 && interp_.rot().a().norm() < 1e-4)
      finishing_ = true;
    if (cycle(5000) < 0) return Status::fail(fault_);
  }
  if (active_) return Status::fail("the motion did not finish in " + std::to_string(timeout_ms) + " ms");
  return {};
}

Status Fr3Motion::recover(int timeout_ms) {
  (void)timeout_ms;
  uint8_t status = 0;
  std::vector<Response> others;
  Status s = c_.call(Command::kAutomaticErrorRecovery, status, &others);
  if (!s.ok) return Status::fail("automatic error recovery: " + s.error);
  if (status != 0) return Status::fail("automatic error recovery refused (status " + std::to_string(status) + ")");
  // States queued before the recovery still carry the old error: drop them.
  RobotState stale;
  Status ignored;
  for (int i = 0; i < 4096 && c_.receive_state(0, stale, ignored) != 0; ++i) {
  }
  fault_.clear();
  fault_errors_.reset();
  active_ = false;
  finishing_ = false;
  return {};
}

}  // namespace d6::fr3
