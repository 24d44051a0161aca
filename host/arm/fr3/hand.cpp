#include "arm/fr3/hand.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace d6::fr3 {

namespace {
void put_u16(uint8_t *p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void put_u32(uint8_t *p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
void put_f64(uint8_t *p, double v) {
  uint64_t u;
  std::memcpy(&u, &v, 8);
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(u >> (8 * i));
}
uint16_t get_u16(const uint8_t *p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t get_u32(const uint8_t *p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
  return v;
}
double get_f64(const uint8_t *p) {
  uint64_t u = 0;
  for (int i = 0; i < 8; ++i) u |= static_cast<uint64_t>(p[i]) << (8 * i);
  double v;
  std::memcpy(&v, &u, 8);
  return v;
}
std::vector<uint8_t> message(HandCommand c, uint32_t id, size_t payload) {
  std::vector<uint8_t> m(kHandHeaderBytes + payload, 0);
  encode_hand_header(HandHeader{static_cast<uint16_t>(c), id, static_cast<uint32_t>(m.size())}, m.data());
  return m;
}
std::string sys_error(const std::string &what) { return what + ": " + std::strerror(errno); }
int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

const char *hand_command_name(uint16_t c) {
  switch (c) {
    case 0: return "connect";
    case 1: return "homing";
    case 2: return "grasp";
    case 3: return "move";
    case 4: return "stop";
    default: return "unknown";
  }
}

const char *hand_status_name(uint16_t s) {
  switch (s) {
    case kHandSuccess: return "success";
    case kHandFail: return "fail";
    case kHandUnsuccessful: return "unsuccessful";
    case kHandAborted: return "aborted";
    default: return "unknown";
  }
}

void encode_hand_header(const HandHeader &h, uint8_t out[kHandHeaderBytes]) {
  put_u16(out, h.command);
  put_u32(out + 2, h.command_id);
  put_u32(out + 6, h.size);
}

Status decode_hand_header(const uint8_t *buf, size_t n, HandHeader &h) {
  if (n < kHandHeaderBytes) return Status::fail("hand message header truncated (" + std::to_string(n) + " bytes)");
  h.command = get_u16(buf);
  h.command_id = get_u32(buf + 2);
  h.size = get_u32(buf + 6);
  if (h.command > kHandCommandMax) return Status::fail("hand message: unknown command " + std::to_string(h.command));
  if (h.size < kHandHeaderBytes || h.size > 256)
    return Status::fail("hand message: size field " + std::to_string(h.size) + " out of range");
  return {};
}

std::vector<uint8_t> encode_hand_connect(uint32_t id, uint16_t version, uint16_t udp_port) {
  auto m = message(HandCommand::kConnect, id, 4);
  put_u16(m.data() + kHandHeaderBytes, version);
  put_u16(m.data() + kHandHeaderBytes + 2, udp_port);
  return m;
}
std::vector<uint8_t> encode_hand_homing(uint32_t id) { return message(HandCommand::kHoming, id, 0); }
std::vector<uint8_t> encode_hand_stop(uint32_t id) { return message(HandCommand::kStop, id, 0); }
std::vector<uint8_t> encode_hand_move(uint32_t id, double width_m, double speed_mps) {
  auto m = message(HandCommand::kMove, id, 16);
  put_f64(m.data() + kHandHeaderBytes, width_m);
  put_f64(m.data() + kHandHeaderBytes + 8, speed_mps);
  return m;
}
std::vector<uint8_t> encode_hand_grasp(uint32_t id, const HandGrasp &g) {
  auto m = message(HandCommand::kGrasp, id, 40);
  const double v[5] = {g.width_m, g.epsilon_inner_m, g.epsilon_outer_m, g.speed_mps, g.force_n};
  for (int i = 0; i < 5; ++i) put_f64(m.data() + kHandHeaderBytes + 8 * i, v[i]);
  return m;
}

Status decode_hand_move(const uint8_t *p, size_t n, double &width_m, double &speed_mps) {
  if (n != 16) return Status::fail("hand move: payload of " + std::to_string(n) + " bytes (expected 16)");
  width_m = get_f64(p);
  speed_mps = get_f64(p + 8);
  if (!std::isfinite(width_m) || !std::isfinite(speed_mps)) return Status::fail("hand move: non-finite value");
  return {};
}

Status decode_hand_grasp(const uint8_t *p, size_t n, HandGrasp &g) {
  if (n != 40) return Status::fail("hand grasp: payload of " + std::to_string(n) + " bytes (expected 40)");
  double *v[5] = {&g.width_m, &g.epsilon_inner_m, &g.epsilon_outer_m, &g.speed_mps, &g.force_n};
  for (int i = 0; i < 5; ++i) {
    *v[i] = get_f64(p + 8 * i);
    if (!std::isfinite(*v[i])) return Status::fail("hand grasp: non-finite value");
  }
  return {};
}

void encode_hand_state(const HandState &s, uint8_t out[kHandStateBytes]) {
  put_u32(out, s.message_id);
  put_f64(out + 4, s.width_m);
  put_f64(out + 12, s.max_width_m);
  out[20] = s.is_grasped ? 1 : 0;
  put_u16(out + 21, s.temperature_c);
}

Status decode_hand_state(const uint8_t *buf, size_t n, HandState &s) {
  if (n != kHandStateBytes)
    return Status::fail("hand state of " + std::to_string(n) + " bytes (expected " + std::to_string(kHandStateBytes) +
                        ")");
  HandState t;
  t.message_id = get_u32(buf);
  t.width_m = get_f64(buf + 4);
  t.max_width_m = get_f64(buf + 12);
  if (!std::isfinite(t.width_m)) return Status::fail("hand state: width is not finite");
  if (!std::isfinite(t.max_width_m) || !(t.max_width_m > 0.0 && t.max_width_m <= 0.2))
    return Status::fail("hand state: max_width out of range");
  if (t.width_m < -0.001 || t.width_m > t.max_width_m + 0.001) return Status::fail("hand state: width out of range");
  if (buf[20] > 1) return Status::fail("hand state: is_grasped is " + std::to_string(buf[20]));
  t.is_grasped = buf[20] == 1;
  t.temperature_c = get_u16(buf + 21);
  s = t;
  return {};
}

HandClient::~HandClient() { close(); }

void HandClient::close() {
  if (tcp_ >= 0) ::close(tcp_);
  if (udp_ >= 0) ::close(udp_);
  tcp_ = udp_ = -1;
  rx_.clear();
}

Status HandClient::send_message(const std::vector<uint8_t> &m) {
  if (tcp_ < 0) return Status::fail("hand not connected");
  const uint8_t *p = m.data();
  size_t n = m.size();
  int64_t deadline = now_ms() + 100;  // a few dozen bytes: the socket buffer takes them
  while (n > 0) {
    ssize_t k = ::send(tcp_, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) && now_ms() < deadline) {
      pollfd pf{tcp_, POLLOUT, 0};
      ::poll(&pf, 1, 10);
      continue;
    }
    if (k <= 0) {
      Status s = Status::fail(sys_error("hand send"));
      close();
      return s;
    }
    p += k;
    n -= static_cast<size_t>(k);
  }
  return {};
}

Status HandClient::connect(const std::string &host, uint16_t port, int timeout_ms, uint16_t version) {
  close();
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1)
    return Status::fail("hand host '" + host + "' is not an IPv4 address");
  tcp_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (tcp_ < 0) return Status::fail(sys_error("socket"));
  const std::string where = "hand " + host + ":" + std::to_string(port);
  if (::connect(tcp_, reinterpret_cast<sockaddr *>(&addr), sizeof addr) != 0 && errno != EINPROGRESS) {
    Status s = Status::fail(sys_error(where));
    close();
    return s;
  }
  pollfd pf{tcp_, POLLOUT, 0};
  int soerr = 0;
  socklen_t sl = sizeof soerr;
  if (::poll(&pf, 1, timeout_ms) != 1 || getsockopt(tcp_, SOL_SOCKET, SO_ERROR, &soerr, &sl) != 0 || soerr != 0) {
    close();
    return Status::fail(where + ": " + (soerr ? std::strerror(soerr) : "connect timed out"));
  }
  int one = 1;
  setsockopt(tcp_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  sockaddr_in local{};
  socklen_t ll = sizeof local;
  getsockname(tcp_, reinterpret_cast<sockaddr *>(&local), &ll);
  local.sin_port = 0;
  udp_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (udp_ < 0 || ::bind(udp_, reinterpret_cast<sockaddr *>(&local), sizeof local) != 0) {
    Status s = Status::fail(sys_error("hand UDP bind"));
    close();
    return s;
  }
  getsockname(udp_, reinterpret_cast<sockaddr *>(&local), &ll);
  const uint32_t id = next_id();
  Status s = send_message(encode_hand_connect(id, version, ntohs(local.sin_port)));
  if (!s.ok) return s;
  // The Connect response: header + u16 status + u16 version.
  int64_t deadline = now_ms() + timeout_ms;
  while (rx_.size() < kHandHeaderBytes + 4) {
    int left = static_cast<int>(deadline - now_ms());
    pollfd rp{tcp_, POLLIN, 0};
    if (left <= 0 || ::poll(&rp, 1, left) != 1) {
      close();
      return Status::fail(where + ": no Connect response in " + std::to_string(timeout_ms) + " ms");
    }
    uint8_t b[64];
    ssize_t k = ::recv(tcp_, b, sizeof b, 0);
    if (k <= 0) {
      close();
      return Status::fail(where + ": connection closed during Connect");
    }
    rx_.insert(rx_.end(), b, b + k);
  }
  HandHeader h;
  s = decode_hand_header(rx_.data(), rx_.size(), h);
  if (!s.ok || h.command != 0 || h.command_id != id || h.size != kHandHeaderBytes + 4) {
    close();
    return Status::fail(where + ": unexpected Connect response" + (s.ok ? "" : " (" + s.error + ")"));
  }
  const uint16_t status = get_u16(rx_.data() + kHandHeaderBytes), hv = get_u16(rx_.data() + kHandHeaderBytes + 2);
  rx_.erase(rx_.begin(), rx_.begin() + kHandHeaderBytes + 4);
  if (status != 0 || hv != version) {
    close();
    return Status::fail("incompatible Franka Hand protocol version: the hand speaks version " + std::to_string(hv) +
                        ", this client version " + std::to_string(version));
  }
  return {};
}

Status HandClient::send_homing(uint32_t &id) { return send_message(encode_hand_homing(id = next_id())); }
Status HandClient::send_stop(uint32_t &id) { return send_message(encode_hand_stop(id = next_id())); }
Status HandClient::send_move(double width_m, double speed_mps, uint32_t &id) {
  return send_message(encode_hand_move(id = next_id(), width_m, speed_mps));
}
Status HandClient::send_grasp(const HandGrasp &g, uint32_t &id) {
  return send_message(encode_hand_grasp(id = next_id(), g));
}

Status HandClient::poll(int timeout_ms, std::vector<HandResponse> &out) {
  if (tcp_ < 0) return Status::fail("hand not connected");
  for (int wait = timeout_ms;; wait = 0) {
    pollfd pf{tcp_, POLLIN, 0};
    int r = ::poll(&pf, 1, wait);
    if (r <= 0) break;
    uint8_t b[256];
    ssize_t k = ::recv(tcp_, b, sizeof b, MSG_DONTWAIT);
    if (k == 0 || (k < 0 && errno != EAGAIN && errno != EINTR)) {
      close();
      return Status::fail("hand connection closed");
    }
    if (k > 0) rx_.insert(rx_.end(), b, b + k);
    if (k < static_cast<ssize_t>(sizeof b)) break;
  }
  while (rx_.size() >= kHandHeaderBytes) {
    HandHeader h;
    Status s = decode_hand_header(rx_.data(), rx_.size(), h);
    if (!s.ok || h.command == 0 || h.size != kHandHeaderBytes + 2) {
      close();
      return Status::fail(s.ok ? "hand response of " + std::to_string(h.size) + " bytes to " +
                                     hand_command_name(h.command) + " (expected 12)"
                               : s.error);
    }
    if (rx_.size() < h.size) break;
    out.push_back(HandResponse{h.command, h.command_id, get_u16(rx_.data() + kHandHeaderBytes)});
    rx_.erase(rx_.begin(), rx_.begin() + h.size);
  }
  return {};
}

int HandClient::receive_state(HandState &s, Status &err) {
  if (udp_ < 0) return 0;
  int got = 0;
  HandState newest;
  uint8_t b[64];
  ssize_t k;
  while ((k = ::recv(udp_, b, sizeof b, MSG_DONTWAIT)) >= 0) {
    HandState t;
    Status d = decode_hand_state(b, static_cast<size_t>(k), t);
    if (!d.ok) {
      err = d;
      return -1;
    }
    if (!got || t.message_id > newest.message_id) newest = t;
    got = 1;
  }
  if (got) s = newest;
  return got;
}

}  // namespace d6::fr3
