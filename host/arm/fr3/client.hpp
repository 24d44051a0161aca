#pragma once
/// @file client.hpp
/// The FCI v10 client: the TCP command connection (Connect handshake, Move,
/// StopMove, AutomaticErrorRecovery) and the UDP state/command exchange, and
/// Fr3Motion, the 1 kHz Cartesian pose loop on top of it (one cycle = take the
/// newest state, check it, step the interpolator, answer). All waits are
/// bounded; nothing here owns a thread.
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

#include "arm/fr3/fci.hpp"
#include "arm/fr3/interp.hpp"

namespace d6::fr3 {

struct ClientParams {
  std::string host = "127.0.0.1";  ///< IPv4 address of the robot (FCI)
  uint16_t port = kCommandPort;
  int timeout_ms = 2000;           ///< connect and each TCP response
  uint16_t version = kFciVersion;  ///< the version announced (tests use others)
};

struct Response {
  uint32_t command = 0;
  uint32_t command_id = 0;
  uint8_t status = 0;
};

class FciClient {
 public:
  FciClient() = default;
  ~FciClient();
  FciClient(const FciClient &) = delete;
  FciClient &operator=(const FciClient &) = delete;

  /// TCP connect, UDP bind (same local address, ephemeral port), Connect
  /// handshake. An incompatible version is refused naming both versions.
  Status connect(const ClientParams &p);
  void close();
  bool connected() const { return tcp_ >= 0; }
  uint16_t robot_version() const { return robot_version_; }
  uint16_t udp_port() const { return udp_port_; }

  /// Waits up to timeout_us for a state; of several waiting, the newest.
  /// 1: got one, 0: none in time, -1: a malformed state (why in `err`) or socket error.
  int receive_state(int timeout_us, RobotState &s, Status &err);
  /// Answers the robot (to the address the last state came from).
  Status send_command(const RobotCommand &c);

  /// Sends a request without payload (StopMove, AutomaticErrorRecovery) or
  /// the Cartesian Move request; returns its command_id in `id`.
  Status send_move(uint32_t &id);
  Status send_request(Command c, uint32_t &id);
  /// Reads the TCP responses that have arrived (waits up to timeout_ms for the first).
  Status poll_responses(int timeout_ms, std::vector<Response> &out);
  /// Sends `c` and waits (bounded) for its response; other responses go to `others`.
  Status call(Command c, uint8_t &status, std::vector<Response> *others = nullptr);

 private:
  Status read_tcp_message(int timeout_ms, Header &h, std::vector<uint8_t> &payload);
  int tcp_ = -1, udp_ = -1;
  uint16_t udp_port_ = 0, robot_version_ = 0;
  uint32_t next_id_ = 1;
  bool have_peer_ = false;
  uint8_t peer_[16] = {};  ///< sockaddr_in of the robot's state sender
  std::vector<uint8_t> rx_;  ///< TCP bytes received, not yet a full message
  int timeout_ms_ = 2000;
};

struct MotionStats {
  uint64_t cycles = 0;        ///< commands sent
  uint64_t lost = 0;          ///< states never seen (message_id gaps)
  uint64_t overruns = 0;      ///< cycles whose computation exceeded the budget
  std::vector<float> compute_us;  ///< per-cycle computation time (receipt -> sent), if recording
  double peak_v[2] = {0, 0}, peak_a[2] = {0, 0}, peak_j[2] = {0, 0};  ///< [trans, rot]
};

/// The 1 kHz Cartesian pose loop. begin() starts a Move and takes the pose
/// to start from; cycle() runs one exchange. Any error or reflex in the
/// state, a malformed (e.g. NaN) state, or a Move abort latches a fault: no
/// further command is sent (the robot stops), fault() names it.
class Fr3Motion {
 public:
  Fr3Motion(FciClient &c, const MotionLimits &limits, double budget_us = 300.0);
  /// Sends Move and waits (bounded) for the motion to start.
  Status begin(int timeout_ms);
  /// The newest target (base frame); ignored when not finite/orthonormal (returns false).
  bool set_target(const Eigen::Isometry3d &T) { return interp_.set_target(T); }
  /// One exchange: waits up to timeout_us for a state. 1: answered, 0: no
  /// state in time, -1: faulted (now or before).
  int cycle(int timeout_us);
  /// Ends the motion cleanly (motion_generation_finished), waits for the Move's success.
  Status finish(int timeout_ms);
  bool active() const { return active_; }
  bool faulted() const { return !fault_.empty(); }
  const std::string &fault() const { return fault_; }
  /// The error bits of the state that faulted (communication_constraints_violation etc.).
  const std::bitset<kErrorCount> &fault_errors() const { return fault_errors_; }
  /// Clears a fault: AutomaticErrorRecovery, then a motion can begin() again.
  Status recover(int timeout_ms);
  const RobotState &state() const { return state_; }
  bool has_state() const { return has_state_; }
  const PoseInterpolator &interp() const { return interp_; }
  MotionStats &stats() { return stats_; }
  bool record_compute = false;

 private:
  void latch(const std::string &why, const std::bitset<kErrorCount> &bits = {});
  void handle_responses(const std::vector<Response> &rs);
  FciClient &c_;
  PoseInterpolator interp_;
  double budget_us_;
  RobotState state_;
  bool has_state_ = false, active_ = false, finishing_ = false;
  uint32_t move_id_ = 0;
  uint64_t last_id_ = 0;
  std::string fault_;
  std::bitset<kErrorCount> fault_errors_;
  MotionStats stats_;
};

Eigen::Isometry3d pose_from_column_major(const std::array<double, 16> &m);
std::array<double, 16> column_major_from_pose(const Eigen::Isometry3d &T);

}  // namespace d6::fr3
