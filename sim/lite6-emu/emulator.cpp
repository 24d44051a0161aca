#include "lite6-emu/emulator.hpp"

#include "arm/sim_driver.hpp"
#include "lite6/frames.hpp"
#include "lite6/protocol.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

namespace d6sim {

namespace lp = d6::lite6;

namespace {

int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1000000000 + ts.tv_nsec;
}

double wrap_pi(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  return a - M_PI;
}

/// Listening TCP socket on addr:port (0: any free port). Returns fd, sets *bound.
int listen_on(const std::string &addr, int port, int *bound) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (inet_pton(AF_INET, addr.c_str(), &a.sin_addr) != 1) throw std::runtime_error("bad --bind address " + addr);
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (bind(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) != 0 || listen(fd, 8) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("bind " + addr + ":" + std::to_string(port) + ": " + std::strerror(e) +
                             (e == EACCES && port < 1024 ? " (a privileged port: run as root)" : ""));
  }
  socklen_t sl = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr *>(&a), &sl);
  *bound = ntohs(a.sin_port);
  return fd;
}

/// The emulated arm: the servo model, or the simulated world's arm through
/// its arm link (WorldArm below) when --world-arm is given.
class EmuArm {
 public:
  EmuArm(const ArmProfile &profile, const Vec6 &pose0, int world_port, double wait_s)
      : servo_(profile, pose0), pose_(pose0), rate_(Vec6::Zero()), cmd_(pose0) {
    if (world_port <= 0) return;
    d6::arm::SimDriverParams p;
    p.port = world_port;
    p.link_timeout_ms = 100;
    world_ = std::make_unique<d6::arm::SimDriver>(p);
    world_->connect();
    d6::arm::ArmReading r;
    for (int64_t end = now_ns() + static_cast<int64_t>(wait_s * 1e9); now_ns() < end;) {
      if (world_->cycle(now_ns(), nullptr, nullptr, r)) {
        pose_ = cmd_ = r.flange_pose;
        return;
      }
      struct timespec ts {0, 4000000};
      nanosleep(&ts, nullptr);
    }
    throw std::runtime_error("--world-arm " + std::to_string(world_port) + ": no reply from the world's arm link in " +
                             std::to_string(wait_s) + " s");
  }
  bool world() const { return world_ != nullptr; }
  const Vec6 &pose() const { return world_ ? pose_ : servo_.pose(); }
  const Vec6 &reported_pose() const { return world_ ? pose_ : servo_.reported_pose(); }
  const Vec6 &rate() const { return world_ ? rate_ : servo_.rate(); }
  void command(const Vec6 &m, uint64_t seq = 0) {
    if (!world_) {
      servo_.command(m, seq);
      return;
    }
    cmd_ = m;
    seq_ = static_cast<int64_t>(seq);
    has_cmd_ = true;
  }
  void step(int64_t t_ns, double dt_s) {
    if (!world_) {
      servo_.step(t_ns, dt_s);
      return;
    }
    d6::arm::ArmTarget t;
    t.flange_pose = cmd_;
    t.seq = seq_;
    d6::arm::ArmReading r;
    r.flange_pose = pose_;
    if (world_->cycle(now_ns(), has_cmd_ ? &t : nullptr, nullptr, r)) {
      pose_ = r.flange_pose;
      rate_ = r.flange_twist;
      link_ok_ = true;
    } else if (link_ok_) {
      link_ok_ = false;
      std::fprintf(stderr, "lite6-emu: the world's arm link: %s (the arm holds)\n", world_->status().fault_text.c_str());
      rate_ = Vec6::Zero();
    }
  }

 private:
  static int64_t now_ns() {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
  }
  ArmServo servo_;
  std::unique_ptr<d6::arm::SimDriver> world_;
  Vec6 pose_, rate_, cmd_;
  int64_t seq_ = 0;
  bool has_cmd_ = false, link_ok_ = true;
};

struct Conn {
  int fd = -1;
  std::vector<uint8_t> rx;
};

struct ReportPort {
  lp::ReportKind kind;
  const char *name;
  int listen_fd = -1;
  int port = 0;
  int64_t period_ns = 0;
  int64_t next_ns = 0;
  uint64_t sent = 0;
  std::vector<int> clients;
};

class Emu {
 public:
  Emu(const Lite6EmuOptions &o, const ArmProfile &arm)
      : o_(o), arm_(arm, pose0(), o.world_arm_port, o.world_wait_s) {
    if (o_.bind.rfind("127.", 0) != 0)
      throw std::runtime_error("--bind " + o_.bind + ": the emulator serves loopback (127.0.0.0/8) only");
    std::string why;
    lp::Version v;
    if (!lp::parse_version(reinterpret_cast<const uint8_t *>(o_.version.data()), o_.version.size(), &v, &why))
      throw std::runtime_error("--version: " + why);
    if (!o_.report_fault.empty() && o_.report_fault != "wrong-size" && o_.report_fault != "bad-state" &&
        o_.report_fault != "bad-mode" && o_.report_fault != "truncate" && o_.report_fault != "nan")
      throw std::runtime_error("--report-fault " + o_.report_fault +
                               ": expected wrong-size, bad-state, bad-mode, truncate or nan");
    if (o_.report_fault_port != "real" && o_.report_fault_port != "normal" && o_.report_fault_port != "rich")
      throw std::runtime_error("--report-fault-port " + o_.report_fault_port + ": expected real, normal or rich");
    if (!(o_.max_step_mm > 0)) throw std::runtime_error("--max-step-mm must be > 0");
    period_ns_ = static_cast<int64_t>(1e9 / arm.f_c_hz);
    if (o_.cmd_port >= 0) cmd_listen_ = listen_on(o_.bind, o_.cmd_port, &cmd_port_);
    add_port(lp::ReportKind::kReal, "real", o_.real_port, 100.0);
    add_port(lp::ReportKind::kNormal, "normal", o_.normal_port, 5.0);
    add_port(lp::ReportKind::kRich, "rich", o_.rich_port, 5.0);
    if (!o_.capture_file.empty()) {
      capture_ = std::fopen(o_.capture_file.c_str(), "w");
      if (!capture_) throw std::runtime_error("--capture " + o_.capture_file + ": " + std::strerror(errno));
    }
    if (!o_.ports_file.empty()) {
      const std::string tmp = o_.ports_file + ".tmp";
      {
        std::ofstream f(tmp);
        f << "cmd " << cmd_port_ << "\n";
        for (auto &p : ports_) f << p.name << " " << p.port << "\n";
        if (!f) throw std::runtime_error("--ports-file " + o_.ports_file + ": cannot write");
      }
      std::rename(tmp.c_str(), o_.ports_file.c_str());
    }
  }

  ~Emu() {
    for (auto &c : conns_) ::close(c.fd);
    for (auto &p : ports_) {
      for (int fd : p.clients) ::close(fd);
      if (p.listen_fd >= 0) ::close(p.listen_fd);
    }
    if (cmd_listen_ >= 0) ::close(cmd_listen_);
    if (capture_) std::fclose(capture_);
  }

  int run(bool (*stop)()) {
    const int64_t t0 = now_ns();
    t0_ns_ = t0;
    t_ns_ = t0;
    for (auto &p : ports_) p.next_ns = t0;
    while (!stop() && !(o_.duration_s > 0 && now_ns() - t0 > static_cast<int64_t>(o_.duration_s * 1e9))) {
      std::vector<pollfd> pf;
      if (cmd_listen_ >= 0) pf.push_back({cmd_listen_, POLLIN, 0});
      for (auto &p : ports_) pf.push_back({p.listen_fd, POLLIN, 0});
      const size_t first_conn = pf.size();
      for (auto &c : conns_) pf.push_back({c.fd, POLLIN, 0});
      const int64_t wait = std::max<int64_t>(0, t_ns_ + period_ns_ - now_ns());
      // Rounded up: waking early would spin; a tick up to 1 ms late is caught up in advance().
      const int r = ::poll(pf.data(), pf.size(), static_cast<int>((wait + 999999) / 1000000));
      if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
      advance(now_ns());
      if (r <= 0) continue;
      size_t i = 0;
      if (cmd_listen_ >= 0 && (pf[i++].revents & POLLIN)) accept_cmd();
      for (auto &p : ports_)
        if (pf[i++].revents & POLLIN) accept_report(p);
      // Connections: read in the order polled; closed ones are dropped after.
      std::vector<int> dead;
      for (size_t k = first_conn; k < pf.size(); ++k)
        if (pf[k].revents & (POLLIN | POLLHUP | POLLERR))
          if (!serve(pf[k].fd)) dead.push_back(pf[k].fd);
      for (int fd : dead) drop_conn(fd);
    }
    write_summary();
    return 0;
  }

 private:
  static Vec6 pose0() {
    Vec6 p;
    p << 0.25, 0.0, 0.20, M_PI, 0.0, 0.0;  // a Lite6 working pose: tool pointing down (roll π in either convention)
    return p;
  }

  void add_port(lp::ReportKind kind, const char *name, int port, double rate_hz) {
    if (port < 0) return;
    ReportPort p;
    p.kind = kind;
    p.name = name;
    p.listen_fd = listen_on(o_.bind, port, &p.port);
    p.period_ns = static_cast<int64_t>(1e9 / rate_hz);
    ports_.push_back(p);
  }

  void accept_cmd() {
    const int fd = accept4(cmd_listen_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    conns_.push_back(Conn{fd, {}});
  }

  void accept_report(ReportPort &p) {
    const int fd = accept4(p.listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    p.clients.push_back(fd);
  }

  void drop_conn(int fd) {
    for (size_t i = 0; i < conns_.size(); ++i)
      if (conns_[i].fd == fd) {
        ::close(fd);
        conns_.erase(conns_.begin() + static_cast<std::ptrdiff_t>(i));
        return;
      }
  }

  /// Reads a command connection; answers each whole request. false: closed.
  bool serve(int fd) {
    Conn *c = nullptr;
    for (auto &x : conns_)
      if (x.fd == fd) c = &x;
    if (!c) return true;
    uint8_t buf[4096];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) return false;
    if (n < 0) return true;
    c->rx.insert(c->rx.end(), buf, buf + n);
    for (;;) {
      lp::Request q;
      size_t used = 0;
      std::string err;
      const lp::FrameStatus s = lp::decode_request(c->rx.data(), c->rx.size(), &q, &used, &err);
      if (s == lp::FrameStatus::kIncomplete) return true;
      if (s == lp::FrameStatus::kMalformed) {
        std::fprintf(stderr, "lite6-emu: malformed request (%s): closing the connection\n", err.c_str());
        return false;
      }
      capture(c->rx.data(), used);
      c->rx.erase(c->rx.begin(), c->rx.begin() + static_cast<std::ptrdiff_t>(used));
      ++requests_;
      lp::Response r = handle(q);
      const std::vector<uint8_t> out = lp::encode_response(r);
      if (::send(fd, out.data(), out.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(out.size())) return false;
    }
  }

  void capture(const uint8_t *p, size_t n) {
    if (!capture_) return;
    for (size_t i = 0; i < n; ++i) std::fprintf(capture_, "%02x", p[i]);
    std::fputc('\n', capture_);
    std::fflush(capture_);
  }

  bool ready() const { return enabled_ && error_ == 0 && (state_ == lp::kStateReady || state_ == lp::kStateMoving); }

  uint8_t status() const {
    uint8_t s = 0;
    if (error_) s |= lp::kStatusError;
    if (warn_) s |= lp::kStatusWarning;
    if (state_ == lp::kStateStopped || state_ == lp::kStateConfigChanged) s |= lp::kStatusNotReady;
    return s;
  }

  /// Stops the arm where it is (error, stop request): it decelerates onto the
  /// current pose and holds.
  void hold() { arm_.command(arm_.pose()); }

  void raise_error(int code) {
    error_ = static_cast<uint8_t>(code);
    state_ = lp::kStateStopped;
    mode_ = 0;
    hold();
    std::fprintf(stderr, "lite6-emu: error %d (%s)\n", code, lp::error_text(code).c_str());
  }

  lp::Response handle(const lp::Request &q) {
    lp::Response r;
    r.tid = q.tid;
    r.protocol = q.protocol;
    r.reg = q.reg;
    const auto &p = q.params;
    switch (q.reg) {
      case lp::kRegGetVersion: r.data = lp::encode_version(o_.version); break;
      case lp::kRegMotionEnable:
        if (p.size() >= 2) {
          enabled_ = p[1] != 0;
          if (!enabled_) {
            state_ = lp::kStateStopped;
            hold();
          }
        } else {
          r.status |= lp::kStatusInvalid;
        }
        break;
      case lp::kRegSetState:
        if (p.empty()) {
          r.status |= lp::kStatusInvalid;
        } else if (p[0] == 0) {
          if (enabled_ && error_ == 0) state_ = lp::kStateReady;
        } else if (p[0] == lp::kStatePaused) {
          if (state_ == lp::kStateReady || state_ == lp::kStateMoving) state_ = lp::kStatePaused;
          hold();
        } else {
          state_ = lp::kStateStopped;
          hold();
        }
        break;
      case lp::kRegGetState: r.data = {reported_state()}; break;
      case lp::kRegGetCmdNum: r.data = {0, 0}; break;
      case lp::kRegGetErrWarn: r.data = {error_, warn_}; break;
      case lp::kRegCleanErr: error_ = 0; break;
      case lp::kRegCleanWarn: warn_ = 0; break;
      case lp::kRegSetMode:
        if (p.empty() || p[0] > lp::kModeMax) {
          r.status |= lp::kStatusInvalid;
        } else {
          mode_ = p[0];
          state_ = lp::kStateConfigChanged;
          hold();
        }
        break;
      case lp::kRegServoCartesian: servo(q, &r); break;
      case lp::kRegGetPosition:
        for (float v : pose_report()) lp::put_f32_le(r.data, v);
        break;
      case lp::kRegGetJoints:
        for (int i = 0; i < 7; ++i) lp::put_f32_le(r.data, 0.0f);
        break;
      case lp::kRegToolGpioWrite16:
        if (p.size() >= 7 && p[0] == lp::kToolGpioHostId && lp::get_u16_be(p.data() + 1) == lp::kToolGpioDigitalOut) {
          const float v = lp::get_f32_le(p.data() + 3);
          const uint32_t w = v >= 0 && v < 65536 ? static_cast<uint32_t>(v) : 0;
          // bits 8.. enable the write of the outputs in bits 0..
          for (unsigned b = 0; b < 8; ++b)
            if (w & (0x100u << b)) tool_do_ = static_cast<uint8_t>((tool_do_ & ~(1u << b)) | (w & (1u << b)));
        } else {
          r.status |= lp::kStatusInvalid;
        }
        break;
      default: r.status |= lp::kStatusInvalid; break;  // a register this emulator does not serve
    }
    r.status |= status();
    return r;
  }

  void servo(const lp::Request &q, lp::Response *r) {
    if (q.params.size() < 36) {
      r->status |= lp::kStatusInvalid;
      return;
    }
    if (!ready() || mode_ != lp::kModeServo) {
      ++servo_refused_;
      return;  // the not-ready / error bits say why
    }
    std::array<double, 6> lt{};  // the controller's units and angles
    for (size_t i = 0; i < 6; ++i) lt[i] = lp::get_f32_le(q.params.data() + 4 * i);
    const float tool_frame = lp::get_f32_le(q.params.data() + 32);
    for (double v : lt)
      if (!std::isfinite(v)) {
        r->status |= lp::kStatusInvalid;
        ++servo_refused_;
        return;
      }
    if (tool_frame != 0.0f) {
      // tool-frame targets are relative steps; this emulator serves the base frame only
      r->status |= lp::kStatusInvalid;
      ++servo_refused_;
      return;
    }
    const Vec6 &cur = arm_.pose();
    const Eigen::Vector3d t_mm(lt[0], lt[1], lt[2]);
    const double step = (t_mm - cur.head<3>() * 1000.0).norm();
    max_target_offset_mm_ = std::max(max_target_offset_mm_, step);
    if (step > o_.max_step_mm) {
      std::fprintf(stderr, "lite6-emu: servo target %.3f mm from the pose (limit %.3f mm)\n", step, o_.max_step_mm);
      raise_error(60);
      r->status |= lp::kStatusError;
      return;
    }
    // The model's pose: m, intrinsic XYZ angles taken nearest the current ones.
    const std::array<double, 6> pp = lp::project_pose(lt);
    Vec6 m;
    for (int i = 0; i < 6; ++i) m[i] = pp[static_cast<size_t>(i)];
    for (int i = 3; i < 6; ++i) m[i] = cur[i] + wrap_pi(m[i] - cur[i]);
    if (have_target_) max_target_step_mm_ = std::max(max_target_step_mm_, (t_mm - last_target_mm_).norm());
    last_target_mm_ = t_mm;
    have_target_ = true;
    arm_.command(m, ++servo_accepted_);
    if (o_.inject_error && servo_accepted_ == static_cast<uint64_t>(o_.inject_after)) raise_error(o_.inject_error);
  }

  uint8_t reported_state() const {
    if (state_ == lp::kStateReady || state_ == lp::kStateMoving)
      return arm_.rate().head<3>().norm() > 1e-4 || arm_.rate().tail<3>().norm() > 1e-4 ? lp::kStateMoving
                                                                                           : lp::kStateReady;
    return state_;
  }

  std::array<float, 6> pose_report() const {
    const Vec6 &p = arm_.reported_pose();
    const std::array<double, 6> l = lp::lite6_pose({p[0], p[1], p[2], p[3], p[4], p[5]});
    std::array<float, 6> f{};
    for (size_t i = 0; i < 6; ++i) f[i] = static_cast<float>(l[i]);
    return f;
  }

  lp::Report report() const {
    lp::Report r;
    r.state = reported_state();
    r.mode = mode_;
    r.pose_mm_rad = pose_report();
    r.enable_bits = enabled_ ? 0x3F : 0;
    r.error_code = error_;
    r.warn_code = warn_;
    r.collision_sens = 3;
    r.teach_sens = 3;
    r.gravity = {0.0f, 0.0f, -1.0f};
    r.device_type = lp::kLite6Type;
    r.axis_count = lp::kLite6Axis;
    return r;
  }

  /// Physics to time t in f_c steps; reports that are due.
  void advance(int64_t t) {
    while (t_ns_ + period_ns_ <= t) {
      // The model's clock starts at 0 with the emulator (it samples commands from t = 0).
      arm_.step(t_ns_ - t0_ns_, static_cast<double>(period_ns_) * 1e-9);
      t_ns_ += period_ns_;
      const double v = arm_.rate().head<3>().norm() * 1000.0;
      if (v > max_speed_mm_s_) max_speed_mm_s_ = v;
    }
    for (auto &p : ports_) {
      if (t < p.next_ns) continue;
      p.next_ns += p.period_ns;
      if (p.next_ns < t) p.next_ns = t + p.period_ns;
      send_report(p);
    }
  }

  void send_report(ReportPort &p) {
    if (p.clients.empty()) return;
    lp::Report r = report();
    const bool fault = !o_.report_fault.empty() && !fault_done_ && o_.report_fault_port == p.name &&
                       p.sent >= static_cast<uint64_t>(o_.report_fault_after);
    if (fault && o_.report_fault == "bad-state") r.state = 12;
    if (fault && o_.report_fault == "bad-mode") r.mode = 12;
    if (fault && o_.report_fault == "nan") r.pose_mm_rad[0] = std::nanf("");
    std::vector<uint8_t> pkt = lp::encode_report(r, p.kind);
    if (fault && o_.report_fault == "wrong-size") pkt[3] = static_cast<uint8_t>(pkt[3] + 1);
    size_t len = pkt.size();
    if (fault && o_.report_fault == "truncate") len /= 2;
    if (fault) {
      fault_done_ = true;
      std::fprintf(stderr, "lite6-emu: injected report fault %s on port %d\n", o_.report_fault.c_str(), p.port);
    }
    ++p.sent;
    std::vector<int> keep;
    for (int fd : p.clients) {
      const ssize_t n = ::send(fd, pkt.data(), len, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n != static_cast<ssize_t>(len) || (fault && o_.report_fault == "truncate")) {
        ::close(fd);  // a slow or gone reader; after a truncation the stream ends
      } else {
        keep.push_back(fd);
      }
    }
    p.clients = keep;
  }

  void write_summary() const {
    if (o_.summary_file.empty()) return;
    const size_t slash = o_.summary_file.rfind('/');
    if (slash != std::string::npos && slash > 0) ::mkdir(o_.summary_file.substr(0, slash).c_str(), 0755);  // one level
    std::ofstream f(o_.summary_file);
    const auto pr = pose_report();
    f << "requests " << requests_ << "\n"
      << "servo_accepted " << servo_accepted_ << "\n"
      << "servo_refused " << servo_refused_ << "\n"
      << "max_target_step_mm " << max_target_step_mm_ << "\n"
      << "max_target_offset_mm " << max_target_offset_mm_ << "\n"
      << "max_speed_mm_s " << max_speed_mm_s_ << "\n"
      << "state " << int{reported_state()} << "\n"
      << "mode " << int{mode_} << "\n"
      << "error " << int{error_} << "\n"
      << "tool_do " << int{tool_do_} << "\n"
      << "pose_mm_rad";
    for (float v : pr) f << " " << v;
    f << "\n";
  }

  Lite6EmuOptions o_;
  EmuArm arm_;
  int64_t period_ns_ = 4000000;
  int64_t t_ns_ = 0, t0_ns_ = 0;
  int cmd_listen_ = -1, cmd_port_ = -1;
  std::vector<ReportPort> ports_;
  std::vector<Conn> conns_;
  FILE *capture_ = nullptr;
  bool enabled_ = false;
  uint8_t state_ = lp::kStateStopped, mode_ = 0, error_ = 0, warn_ = 0, tool_do_ = 0;
  bool fault_done_ = false, have_target_ = false;
  Eigen::Vector3d last_target_mm_ = Eigen::Vector3d::Zero();
  uint64_t requests_ = 0, servo_accepted_ = 0, servo_refused_ = 0;
  double max_target_step_mm_ = 0.0, max_target_offset_mm_ = 0.0, max_speed_mm_s_ = 0.0;
};

}  // namespace

int run_lite6_emulator(const Lite6EmuOptions &o, const ArmProfile &arm, bool (*stop)()) {
  Emu e(o, arm);
  return e.run(stop);
}

}  // namespace d6sim
