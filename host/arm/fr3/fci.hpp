#pragma once
/// @file fci.hpp
/// The Franka Control Interface (FCI) wire format, protocol version 10
/// (libfranka >= 0.18, robot system >= 5.9): packed little-endian structs.
/// TCP 1337 carries commands (12-byte header + payload); UDP carries the
/// robot's 1 kHz RobotState (1377 bytes, floats) and the client's answer to
/// each, a RobotCommand (371 bytes, doubles). Encoders write exactly the
/// sizes below; decoders check the size, every float for finiteness and every
/// enum/bool for its range, and say what is wrong.
#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <string>

namespace d6::fr3 {

constexpr uint16_t kFciVersion = 10;
constexpr uint16_t kCommandPort = 1337;
constexpr size_t kHeaderBytes = 12;
constexpr size_t kConnectRequestBytes = kHeaderBytes + 4;
constexpr size_t kConnectResponseBytes = kHeaderBytes + 3;
constexpr size_t kMoveRequestBytes = kHeaderBytes + 113;
constexpr size_t kRobotStateBytes = 1377;
constexpr size_t kRobotCommandBytes = 371;
constexpr int kErrorCount = 41;

enum class Command : uint32_t {
  kConnect = 0,
  kMove = 1,
  kStopMove = 2,
  kSetCollisionBehavior = 3,
  kSetJointImpedance = 4,
  kSetCartesianImpedance = 5,
  kSetGuidingMode = 6,
  kSetEEToK = 7,
  kSetNEToEE = 8,
  kSetLoad = 9,
  kAutomaticErrorRecovery = 10,
  kGetRobotModel = 11,
};
constexpr uint32_t kCommandMax = 11;

/// Move::Status (the first payload byte of a Move response).
enum MoveStatus : uint8_t {
  kMoveSuccess = 0,
  kMoveMotionStarted = 1,
  kMovePreempted = 2,
  kMoveReflexAborted = 8,
  kMoveAborted = 11,
};
const char *move_status_name(uint8_t status);

/// RobotState::robot_mode.
enum RobotMode : uint8_t {
  kModeOther = 0,
  kModeIdle = 1,
  kModeMove = 2,
  kModeGuiding = 3,
  kModeReflex = 4,
  kModeUserStopped = 5,
  kModeAutomaticErrorRecovery = 6,
};
const char *robot_mode_name(uint8_t mode);

/// The name libfranka gives error/reflex bit i (0..40), e.g. 25 ->
/// "communication_constraints_violation"; "unknown" outside the range.
const char *error_name(int bit);
/// Comma-separated names of the set bits ("" when none).
std::string error_names(const std::bitset<kErrorCount> &bits);

struct Header {
  uint32_t command = 0;
  uint32_t command_id = 0;
  uint32_t size = 0;  ///< header + payload bytes
};

/// The RobotState fields the driver uses (all others are checked, not kept).
/// Matrices are 4x4 column-major, as on the wire.
struct RobotState {
  uint64_t message_id = 0;
  std::array<double, 16> O_T_EE{};    ///< measured end-effector pose in base
  std::array<double, 16> O_T_EE_c{};  ///< last commanded pose
  std::array<double, 6> O_dP_EE_c{};  ///< commanded twist
  std::array<double, 7> q{};
  std::array<double, 7> dq{};
  uint8_t motion_generator_mode = 0;  ///< 0 idle .. 5 none
  uint8_t controller_mode = 0;        ///< 0 .. 3
  std::bitset<kErrorCount> errors;
  std::bitset<kErrorCount> reflex_reason;
  uint8_t robot_mode = kModeOther;
  double control_command_success_rate = 0.0;
};

struct RobotCommand {
  uint64_t message_id = 0;  ///< the message_id of the state it answers
  std::array<double, 7> q_c{};
  std::array<double, 7> dq_c{};
  std::array<double, 16> O_T_EE_c{};
  std::array<double, 6> O_dP_EE_c{};
  std::array<double, 2> elbow_c{};
  bool valid_elbow = false;
  bool motion_generation_finished = false;
  std::array<double, 7> tau_J_d{};
  bool torque_command_finished = false;
};

/// Decode result: ok, or the reason (names the field).
struct Status {
  bool ok = true;
  std::string error;
  static Status fail(std::string why) { return Status{false, std::move(why)}; }
};

void encode_header(const Header &h, uint8_t out[kHeaderBytes]);
/// Needs n >= kHeaderBytes; checks command <= kCommandMax and size >= 12.
Status decode_header(const uint8_t *buf, size_t n, Header &h);

void encode_connect_request(uint32_t command_id, uint16_t version, uint16_t udp_port,
                            uint8_t out[kConnectRequestBytes]);
/// Payload of a Connect response: status (0 success, 1 incompatible version), version.
Status decode_connect_response(const uint8_t *payload, size_t n, uint8_t &status, uint16_t &version);

/// A Move request for the Cartesian pose generator under joint impedance,
/// with libfranka's default deviations, no async generator.
void encode_move_cartesian(uint32_t command_id, uint8_t out[kMoveRequestBytes]);

/// Full state (every field, for the test peer and round trips): values not
/// in RobotState are written as zero except the identity frames.
void encode_state(const RobotState &s, uint8_t out[kRobotStateBytes]);
/// n must be exactly kRobotStateBytes; floats finite; modes and bools in range.
Status decode_state(const uint8_t *buf, size_t n, RobotState &s);

void encode_command(const RobotCommand &c, uint8_t out[kRobotCommandBytes]);
Status decode_command(const uint8_t *buf, size_t n, RobotCommand &c);

}  // namespace d6::fr3
