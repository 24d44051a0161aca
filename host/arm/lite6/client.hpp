#pragma once
/// @file client.hpp
/// Native client of the Lite6 controller: the command socket (port 502, one
/// request in flight, bounded waits) and the report stream (30003 by default,
/// framed by its size field and validated). Single-threaded: the caller owns
/// time and calls poll() and servo_cartesian() from its f_c loop.
///
/// Faults latch: a bad report packet, a lost report stream, a controller
/// error, a refused or unanswered command. While a fault is latched no motion
/// command is sent (the controller holds the last servo target, so the arm
/// stops within one clamped step); recover() clears it (clean error ->
/// enable -> servo mode -> ready state) and motion resumes from the pose the
/// arm reports then, never from a stale target.
#include "lite6/protocol.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace d6::lite6 {

/// Limits applied to every servo target before it is sent.
struct Limits {
  double f_c_hz = 250.0;          ///< send rate; steps are sized for it (100..250 Hz)
  double max_step_mm = 8.0;       ///< distance of a target from the reported pose (the controller errs at 10 mm: margin)
  double v_max_mm_s = 500.0;      ///< Lite6 TCP speed limit: target-to-target step <= v_max / f_c
  double max_rot_step_rad = 0.1;  ///< per Euler component, from the reported pose
  double w_max_rad_s = 3.14;      ///< per Euler component, target to target
};

struct Options {
  std::string host = "127.0.0.1";
  uint16_t cmd_port = kCommandPort;
  ReportKind report_kind = ReportKind::kReal;
  uint16_t report_port = 0;        ///< 0: the kind's standard port
  int connect_timeout_ms = 1000;
  int cmd_timeout_ms = 200;        ///< per request
  int report_timeout_ms = 200;     ///< no report packet for this long: fault kReportLost
  int ready_timeout_ms = 2000;     ///< start_servo()/recover(): wait for a ready report
  int reconnect_interval_ms = 200; ///< report socket reconnection attempts
  double keepalive_s = 30.0;       ///< an idle command socket gets a get_state after this
  float servo_speed = 100.0f;      ///< sent with each target, ignored by the controller (the SDK's default)
  float servo_acc = 2000.0f;       ///< same
  Limits limits;
};

enum class Fault {
  kNone,
  kConnect,         ///< a socket could not be opened / was closed
  kVersion,         ///< the controller is not a Lite6 or its version is unreadable
  kCommandTimeout,  ///< no response within cmd_timeout_ms
  kProtocol,        ///< malformed response
  kReport,          ///< a report packet failed validation (size, state, mode, ...), or was truncated
  kReportLost,      ///< no report within report_timeout_ms
  kController,      ///< the controller reports an error code (fault_code())
  kNotReady,        ///< the controller refused a motion command (state 4/5)
  kEstop,           ///< e-stop requested
};
const char *fault_name(Fault f);

struct StepResult {
  bool sent = false;
  bool clamped_step = false;   ///< limited to max_step_mm / max_rot_step_rad from the reported pose
  bool clamped_speed = false;  ///< limited to v_max / w_max from the previous target
  std::array<double, 6> pose_mm_rad{};  ///< what was sent
};

class Client {
 public:
  explicit Client(Options o);
  ~Client();
  Client(const Client &) = delete;
  Client &operator=(const Client &) = delete;

  /// Opens the command socket, reads and checks the version (a Lite6: axis 6,
  /// type 9), switches to protocol id 3 for firmware >= 1.8.6 as the SDK does,
  /// and opens the report stream. false: fault() says why.
  bool connect();
  void close();
  bool connected() const { return cmd_fd_ >= 0; }
  const Version &version() const { return version_; }

  /// One request/response. false on a timeout, a malformed or mismatched
  /// response (fault set). *resp gets the response (status bits included).
  bool request(uint8_t reg, const std::vector<uint8_t> &params, Response *resp);

  bool clean_error();
  bool clean_warn();
  bool motion_enable(bool on);
  bool set_mode(uint8_t mode);
  bool set_state(uint8_t state);
  bool get_state(uint8_t *state);
  bool get_err_warn(uint8_t *error, uint8_t *warn);
  bool get_position(std::array<float, 6> *pose_mm_rad);

  /// clean warn (and error if set) -> motion enable -> servo mode -> state 0,
  /// then waits for a report in servo mode and a ready state.
  bool start_servo();
  /// Clears a latched fault and runs start_servo() (clean error first).
  bool recover();

  /// Reads the report stream for up to timeout_ms (0: what is there), sends a
  /// keepalive when the command socket is idle, reconnects a closed report
  /// socket. Returns true if at least one valid packet arrived.
  bool poll(int timeout_ms = 0);
  bool has_report() const { return have_report_; }
  const Report &report() const { return report_; }
  int64_t report_t_ns() const { return report_t_ns_; }

  /// Sends one servo-Cartesian target (base frame, mm and rad) after the
  /// Limits. Refused (false, nothing sent) while a fault is latched or without
  /// a fresh report in servo mode.
  bool servo_cartesian(const std::array<double, 6> &target_mm_rad, StepResult *out = nullptr);

  /// E-stop: set_state(4), repeated until the state reads 4 (bounded); latches kEstop.
  bool estop();

  /// The Lite6 gripper on the tool outputs (open: DO0=1 DO1=0; close: DO0=0 DO1=1; stop: both 0).
  bool gripper_open();
  bool gripper_close();
  bool gripper_stop();

  Fault fault() const { return fault_; }
  int fault_code() const { return fault_code_; }
  const std::string &fault_text() const { return fault_text_; }
  uint64_t report_packets() const { return report_packets_; }
  uint64_t report_reconnects() const { return report_reconnects_; }
  uint64_t clamped_steps() const { return clamped_; }

 private:
  void set_fault(Fault f, int code, const std::string &text);
  bool open_report();
  void close_report();
  bool read_report_bytes(int timeout_ms);
  bool tool_output(int ionum, bool on);
  bool wait_ready();
  bool check_controller_error(const Response &r);

  Options opt_;
  int cmd_fd_ = -1, rep_fd_ = -1;
  uint16_t tid_ = 1;
  uint16_t protocol_ = kProtocolPrivate;
  std::vector<uint8_t> cmd_rx_;
  ReportFramer framer_;
  Version version_;
  Report report_;
  bool have_report_ = false;
  int64_t report_t_ns_ = 0;
  int64_t last_cmd_ns_ = 0;
  int64_t next_reconnect_ns_ = 0;
  bool have_last_target_ = false;
  std::array<double, 6> last_target_{};
  Fault fault_ = Fault::kNone;
  int fault_code_ = 0;
  std::string fault_text_;
  uint64_t report_packets_ = 0, report_reconnects_ = 0, clamped_ = 0;
};

}  // namespace d6::lite6
