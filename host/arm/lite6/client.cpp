#include "lite6/client.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

namespace d6::lite6 {

namespace {

int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1000000000 + ts.tv_nsec;
}

std::string errno_text(int e) { return std::string(std::strerror(e)); }

/// Non-blocking TCP connect with a bounded wait. Returns the fd or -1 (*err).
int tcp_connect(const std::string &host, uint16_t port, int timeout_ms, std::string *err) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    *err = "bad IPv4 address '" + host + "'";
    return -1;
  }
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    *err = "socket: " + errno_text(errno);
    return -1;
  }
  int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  if (::connect(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) != 0) {
    if (errno != EINPROGRESS) {
      *err = "connect " + host + ":" + std::to_string(port) + ": " + errno_text(errno);
      ::close(fd);
      return -1;
    }
    pollfd p{fd, POLLOUT, 0};
    int r;
    do r = ::poll(&p, 1, timeout_ms);
    while (r < 0 && errno == EINTR);
    int soerr = 0;
    socklen_t sl = sizeof soerr;
    if (r <= 0 || getsockopt(fd, SOL_SOCKET, SO_ERROR, &soerr, &sl) != 0 || soerr != 0) {
      *err = "connect " + host + ":" + std::to_string(port) + ": " +
             (r == 0 ? std::string("timed out after ") + std::to_string(timeout_ms) + " ms" : errno_text(soerr ? soerr : errno));
      ::close(fd);
      return -1;
    }
  }
  return fd;
}

/// Writes all of buf within timeout_ms.
bool send_all(int fd, const std::vector<uint8_t> &buf, int timeout_ms, std::string *err) {
  size_t off = 0;
  const int64_t deadline = now_ns() + int64_t{timeout_ms} * 1000000;
  while (off < buf.size()) {
    const ssize_t n = ::send(fd, buf.data() + off, buf.size() - off, MSG_NOSIGNAL);
    if (n > 0) {
      off += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      *err = "send: " + errno_text(errno);
      return false;
    }
    const int64_t left = deadline - now_ns();
    if (left <= 0) {
      *err = "send: timed out";
      return false;
    }
    pollfd p{fd, POLLOUT, 0};
    ::poll(&p, 1, static_cast<int>(left / 1000000) + 1);
  }
  return true;
}

double wrap_pi(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  return a - M_PI;
}

}  // namespace

const char *fault_name(Fault f) {
  switch (f) {
    case Fault::kNone: return "none";
    case Fault::kConnect: return "connect";
    case Fault::kVersion: return "version";
    case Fault::kCommandTimeout: return "command-timeout";
    case Fault::kProtocol: return "protocol";
    case Fault::kReport: return "report";
    case Fault::kReportLost: return "report-lost";
    case Fault::kController: return "controller";
    case Fault::kNotReady: return "not-ready";
    case Fault::kEstop: return "estop";
  }
  return "?";
}

Client::Client(Options o) : opt_(std::move(o)), framer_(opt_.report_kind) {
  if (!opt_.report_port) opt_.report_port = report_port(opt_.report_kind);
}

Client::~Client() { close(); }

void Client::set_fault(Fault f, int code, const std::string &text) {
  if (fault_ != Fault::kNone) return;  // the first fault is the one that matters
  fault_ = f;
  fault_code_ = code;
  fault_text_ = text;
  have_last_target_ = false;
}

void Client::close() {
  close_report();
  if (cmd_fd_ >= 0) ::close(cmd_fd_);
  cmd_fd_ = -1;
  cmd_rx_.clear();
}

void Client::close_report() {
  if (rep_fd_ >= 0) ::close(rep_fd_);
  rep_fd_ = -1;
  framer_.reset();
}

bool Client::connect() {
  close();
  fault_ = Fault::kNone;
  fault_code_ = 0;
  fault_text_.clear();
  std::string err;
  cmd_fd_ = tcp_connect(opt_.host, opt_.cmd_port, opt_.connect_timeout_ms, &err);
  if (cmd_fd_ < 0) {
    set_fault(Fault::kConnect, 0, "command socket: " + err);
    return false;
  }
  tid_ = 1;
  protocol_ = kProtocolPrivate;
  Response r;
  if (!request(kRegGetVersion, {}, &r)) return false;
  std::string why;
  if (!parse_version(r.data.data(), r.data.size(), &version_, &why)) {
    set_fault(Fault::kVersion, 0, why);
    return false;
  }
  if (version_.axis != kLite6Axis || version_.type != kLite6Type) {
    set_fault(Fault::kVersion, 0,
              "controller is axis " + std::to_string(version_.axis) + " type " + std::to_string(version_.type) +
                  " ('" + version_.raw + "'), expected a Lite6 (axis 6, type 9)");
    return false;
  }
  if (version_.ge(1, 8, 6)) protocol_ = kProtocolHeartbeat;
  if (!open_report()) {
    set_fault(Fault::kConnect, 0, "report socket: port " + std::to_string(opt_.report_port) + " unreachable");
    return false;
  }
  return true;
}

bool Client::open_report() {
  close_report();
  std::string err;
  rep_fd_ = tcp_connect(opt_.host, opt_.report_port, opt_.connect_timeout_ms, &err);
  next_reconnect_ns_ = now_ns() + int64_t{opt_.reconnect_interval_ms} * 1000000;
  if (rep_fd_ < 0) return false;
  report_t_ns_ = now_ns();  // the report timeout runs from the (re)connection
  return true;
}

bool Client::request(uint8_t reg, const std::vector<uint8_t> &params, Response *resp) {
  if (cmd_fd_ < 0) {
    set_fault(Fault::kConnect, 0, "command socket not connected");
    return false;
  }
  Request q;
  q.tid = tid_;
  q.protocol = protocol_;
  q.reg = reg;
  q.params = params;
  tid_ = next_tid(tid_);
  std::string err;
  // Bytes left from an earlier, abandoned exchange are not this answer.
  cmd_rx_.clear();
  if (!send_all(cmd_fd_, encode_request(q), opt_.cmd_timeout_ms, &err)) {
    set_fault(Fault::kConnect, 0, "register " + std::to_string(reg) + ": " + err);
    close();
    return false;
  }
  last_cmd_ns_ = now_ns();
  const int64_t deadline = last_cmd_ns_ + int64_t{opt_.cmd_timeout_ms} * 1000000;
  for (;;) {
    // Frames already buffered first.
    while (!cmd_rx_.empty()) {
      Response r;
      size_t used = 0;
      const FrameStatus s = decode_response(cmd_rx_.data(), cmd_rx_.size(), &r, &used, &err);
      if (s == FrameStatus::kIncomplete) break;
      if (s == FrameStatus::kMalformed) {
        set_fault(Fault::kProtocol, 0, "register " + std::to_string(reg) + ": malformed response: " + err);
        close();
        return false;
      }
      cmd_rx_.erase(cmd_rx_.begin(), cmd_rx_.begin() + static_cast<std::ptrdiff_t>(used));
      if (r.reg == 0xFF || r.tid != q.tid) continue;  // task feedback / an older answer
      if (r.protocol != q.protocol || r.reg != q.reg) {
        set_fault(Fault::kProtocol, 0,
                  "register " + std::to_string(reg) + ": response names protocol " + std::to_string(r.protocol) +
                      " register " + std::to_string(r.reg));
        close();
        return false;
      }
      *resp = std::move(r);
      return true;
    }
    const int64_t left = deadline - now_ns();
    if (left <= 0) {
      set_fault(Fault::kCommandTimeout, 0,
                "register " + std::to_string(reg) + ": no response within " + std::to_string(opt_.cmd_timeout_ms) + " ms");
      return false;
    }
    pollfd p{cmd_fd_, POLLIN, 0};
    const int pr = ::poll(&p, 1, static_cast<int>((left + 999999) / 1000000));
    if (pr < 0 && errno != EINTR) {
      set_fault(Fault::kConnect, 0, "poll: " + errno_text(errno));
      return false;
    }
    if (pr <= 0) continue;
    uint8_t buf[2048];
    const ssize_t n = ::recv(cmd_fd_, buf, sizeof buf, 0);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
      set_fault(Fault::kConnect, 0, "register " + std::to_string(reg) + ": command socket closed by the controller");
      close();
      return false;
    }
    if (n > 0) cmd_rx_.insert(cmd_rx_.end(), buf, buf + n);
  }
}

bool Client::check_controller_error(const Response &r) {
  if (!(r.status & kStatusError)) return true;
  uint8_t e = 0, w = 0;
  const Fault before = fault_;
  if (before == Fault::kNone && get_err_warn(&e, &w) && e != 0) {
    set_fault(Fault::kController, e, error_text(e));
  } else {
    set_fault(Fault::kController, 0, "controller reports an uncleared error");
  }
  return false;
}

bool Client::clean_error() {
  Response r;
  return request(kRegCleanErr, {}, &r);
}
bool Client::clean_warn() {
  Response r;
  return request(kRegCleanWarn, {}, &r);
}
bool Client::motion_enable(bool on) {
  Response r;
  return request(kRegMotionEnable, {kMotionEnableAll, static_cast<uint8_t>(on ? 1 : 0)}, &r) &&
         check_controller_error(r);
}
bool Client::set_mode(uint8_t mode) {
  Response r;
  std::vector<uint8_t> p{mode};
  if (version_.ge(1, 10, 0)) p.push_back(0);  // detection parameter
  return request(kRegSetMode, p, &r) && check_controller_error(r);
}
bool Client::set_state(uint8_t state) {
  Response r;
  return request(kRegSetState, {state}, &r) && check_controller_error(r);
}
bool Client::get_state(uint8_t *state) {
  Response r;
  if (!request(kRegGetState, {}, &r)) return false;
  if (r.data.empty()) {
    set_fault(Fault::kProtocol, 0, "get_state: empty response");
    return false;
  }
  *state = r.data[0];
  return true;
}
bool Client::get_err_warn(uint8_t *error, uint8_t *warn) {
  Response r;
  if (!request(kRegGetErrWarn, {}, &r)) return false;
  if (r.data.size() < 2) {
    set_fault(Fault::kProtocol, 0, "get_err_warn: response of " + std::to_string(r.data.size()) + " bytes");
    return false;
  }
  *error = r.data[0];
  *warn = r.data[1];
  return true;
}
bool Client::get_position(std::array<float, 6> *pose) {
  Response r;
  if (!request(kRegGetPosition, {}, &r)) return false;
  if (r.data.size() < 24) {
    set_fault(Fault::kProtocol, 0, "get_position: response of " + std::to_string(r.data.size()) + " bytes");
    return false;
  }
  for (size_t i = 0; i < 6; ++i) (*pose)[i] = get_f32_le(r.data.data() + 4 * i);
  return true;
}

bool Client::wait_ready() {
  const int64_t deadline = now_ns() + int64_t{opt_.ready_timeout_ms} * 1000000;
  const int64_t since = now_ns();
  while (now_ns() < deadline) {
    poll(10);
    if (fault_ != Fault::kNone) return false;
    if (have_report_ && report_t_ns_ >= since && report_.mode == kModeServo &&
        (report_.state == kStateReady || report_.state == kStateMoving))
      return true;
  }
  set_fault(Fault::kNotReady, 0,
            "no ready report in servo mode within " + std::to_string(opt_.ready_timeout_ms) + " ms (state " +
                std::to_string(report_.state) + ", mode " + std::to_string(report_.mode) + ")");
  return false;
}

bool Client::start_servo() {
  if (fault_ != Fault::kNone) return false;
  uint8_t e = 0, w = 0;
  if (!get_err_warn(&e, &w)) return false;
  if (w && !clean_warn()) return false;
  if (e && !clean_error()) return false;
  if (!motion_enable(true) || !set_mode(kModeServo) || !set_state(0)) return false;
  have_last_target_ = false;
  return wait_ready();
}

bool Client::recover() {
  if (cmd_fd_ < 0) return connect() && start_servo();
  fault_ = Fault::kNone;
  fault_code_ = 0;
  fault_text_.clear();
  if (rep_fd_ < 0) open_report();
  if (!clean_error()) return false;
  return start_servo();
}

bool Client::read_report_bytes(int timeout_ms) {
  if (rep_fd_ < 0) return false;
  pollfd p{rep_fd_, POLLIN, 0};
  const int pr = ::poll(&p, 1, timeout_ms);
  if (pr <= 0) return false;
  uint8_t buf[4096];
  const ssize_t n = ::recv(rep_fd_, buf, sizeof buf, 0);
  if (n > 0) {
    framer_.push(buf, static_cast<size_t>(n));
    return true;
  }
  if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
    if (framer_.pending() > 0)
      set_fault(Fault::kReport, 0,
                "report stream truncated: closed " + std::to_string(framer_.pending()) + " bytes into a packet");
    close_report();
    ++report_reconnects_;
  }
  return false;
}

bool Client::poll(int timeout_ms) {
  bool fresh = false;
  const int64_t until = now_ns() + int64_t{timeout_ms} * 1000000;
  for (;;) {
    const int64_t left = until - now_ns();
    const int left_ms = left > 0 ? static_cast<int>((left + 999999) / 1000000) : 0;
    if (rep_fd_ < 0) {
      // No report socket: reconnect when due, else wait out the caller's time.
      if (cmd_fd_ >= 0 && now_ns() >= next_reconnect_ns_) open_report();
      if (rep_fd_ < 0) {
        const int64_t to_retry = (next_reconnect_ns_ - now_ns()) / 1000000;
        const int w = static_cast<int>(std::max<int64_t>(0, std::min<int64_t>(left_ms, to_retry)));
        if (w > 0) ::poll(nullptr, 0, w);
        if (now_ns() >= until) break;
        continue;
      }
    }
    const bool got = read_report_bytes(left_ms);
    Report r;
    ReportError why = ReportError::kNone;
    std::string err;
    for (;;) {
      const FrameStatus s = framer_.next(&r, &why, &err);
      if (s == FrameStatus::kIncomplete) break;
      if (s == FrameStatus::kMalformed) {
        // The stream is out of step or lying: stop trusting it, stop moving.
        set_fault(Fault::kReport, static_cast<int>(why), err);
        close_report();
        ++report_reconnects_;
        break;
      }
      report_ = r;
      have_report_ = true;
      report_t_ns_ = now_ns();
      ++report_packets_;
      fresh = true;
      if (r.error_code && fault_ == Fault::kNone && opt_.report_kind != ReportKind::kReal)
        set_fault(Fault::kController, r.error_code, error_text(r.error_code));
    }
    if ((!got && rep_fd_ >= 0) || now_ns() >= until) break;
  }
  const int64_t t = now_ns();
  if (cmd_fd_ >= 0 && t - report_t_ns_ > int64_t{opt_.report_timeout_ms} * 1000000 && fault_ == Fault::kNone)
    set_fault(Fault::kReportLost, 0, "no report packet within " + std::to_string(opt_.report_timeout_ms) + " ms");
  if (cmd_fd_ >= 0 && t - last_cmd_ns_ > static_cast<int64_t>(opt_.keepalive_s * 1e9)) {
    uint8_t s = 0;
    get_state(&s);
  }
  return fresh;
}

bool Client::servo_cartesian(const std::array<double, 6> &target, StepResult *out) {
  StepResult res;
  if (out) *out = res;
  if (fault_ != Fault::kNone || cmd_fd_ < 0) return false;
  const int64_t t = now_ns();
  if (!have_report_ || t - report_t_ns_ > int64_t{opt_.report_timeout_ms} * 1000000) {
    set_fault(Fault::kReportLost, 0, "no fresh report to step from");
    return false;
  }
  for (double v : target)
    if (!std::isfinite(v)) return false;  // refused, nothing sent; not a controller fault
  if (report_.mode != kModeServo || (report_.state != kStateReady && report_.state != kStateMoving)) {
    set_fault(Fault::kNotReady, 0,
              "arm not in servo mode and ready (state " + std::to_string(report_.state) + ", mode " +
                  std::to_string(report_.mode) + ")");
    return false;
  }
  const Limits &L = opt_.limits;
  std::array<double, 6> cur{};
  for (size_t i = 0; i < 6; ++i) cur[i] = report_.pose_mm_rad[i];
  std::array<double, 6> ref = have_last_target_ ? last_target_ : cur;
  std::array<double, 6> p = target;  // sent as given unless a limit acts
  auto clamp_trans = [&](const std::array<double, 6> &from, double max_mm) {
    const double d[3] = {p[0] - from[0], p[1] - from[1], p[2] - from[2]};
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (n <= max_mm) return false;
    for (int i = 0; i < 3; ++i) p[i] = from[i] + d[i] * (max_mm / n);
    return true;
  };
  // Rotations compare as the nearest equivalent angle, so a wrap is never a long way round.
  auto clamp_rot = [&](const std::array<double, 6> &from, double max_rad) {
    bool c = false;
    for (size_t i = 3; i < 6; ++i) {
      const double d = wrap_pi(p[i] - from[i]);
      if (std::fabs(d) > max_rad) {
        p[i] = wrap_pi(from[i] + std::copysign(max_rad, d));
        c = true;
      }
    }
    return c;
  };
  // (1) speed: from the previous target by at most v_max/f_c (w_max/f_c).
  // Both clamps run (translation and rotation), hence no || here.
  const bool speed_t = clamp_trans(ref, L.v_max_mm_s / L.f_c_hz);
  const bool speed_r = clamp_rot(ref, L.w_max_rad_s / L.f_c_hz);
  res.clamped_speed = speed_t || speed_r;
  // (2) distance from the reported pose (the controller's servo step limit).
  const bool step_t = clamp_trans(cur, L.max_step_mm);
  const bool step_r = clamp_rot(cur, L.max_rot_step_rad);
  res.clamped_step = step_t || step_r;
  std::array<float, 6> f{};
  for (size_t i = 0; i < 6; ++i) f[i] = static_cast<float>(p[i]);
  Response r;
  if (!request(kRegServoCartesian, params_servo_cartesian(f, opt_.servo_speed, opt_.servo_acc, 0.0f), &r))
    return false;
  res.sent = true;
  res.pose_mm_rad = p;
  if (res.clamped_speed || res.clamped_step) ++clamped_;
  if (out) *out = res;
  if (!check_controller_error(r)) return false;
  if (r.status & kStatusNotReady) {
    set_fault(Fault::kNotReady, 0, "controller refused the servo target (not ready)");
    return false;
  }
  last_target_ = p;
  have_last_target_ = true;
  return true;
}

bool Client::estop() {
  bool ok = false;
  for (int i = 0; i < 10 && cmd_fd_ >= 0; ++i) {
    Response r;
    if (!request(kRegSetState, {kStateStopped}, &r)) continue;
    uint8_t s = 0;
    if (get_state(&s) && s == kStateStopped) {
      ok = true;
      break;
    }
  }
  // The e-stop outranks whatever fault was latched before.
  fault_ = Fault::kNone;
  set_fault(Fault::kEstop, 0, ok ? "e-stop: arm stopped (state 4)" : "e-stop: state 4 not confirmed");
  return ok;
}

bool Client::tool_output(int ionum, bool on) {
  Response r;
  const bool sync = version_.ge(2, 4, 101);
  return request(kRegToolGpioWrite16,
                 params_tool_gpio_write16(kToolGpioDigitalOut, static_cast<float>(tool_digital_word(ionum, on)), sync, 1),
                 &r) &&
         !(r.status & kStatusInvalid);
}
bool Client::gripper_open() { return tool_output(0, true) && tool_output(1, false); }
bool Client::gripper_close() { return tool_output(0, false) && tool_output(1, true); }
bool Client::gripper_stop() { return tool_output(0, false) && tool_output(1, false); }

}  // namespace d6::lite6
