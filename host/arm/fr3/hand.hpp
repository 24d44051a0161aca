#pragma once
/// @file hand.hpp
/// The Franka Hand's own protocol (libfranka's gripper interface, version 3):
/// TCP port 1338 carries commands, each a packed little-endian 10-byte header
/// (u16 command, u32 command_id, u32 size = header + payload) and a payload,
/// answered by one response (header + u16 status; Connect: u16 status,
/// u16 version). Commands: Connect {u16 version, u16 udp_port}, Homing {},
/// Grasp {f64 width, f64 epsilon_inner, f64 epsilon_outer, f64 speed,
/// f64 force}, Move {f64 width, f64 speed}, Stop {}. The hand streams a
/// 23-byte state over UDP to the announced port: {u32 message_id, f64 width,
/// f64 max_width, u8 is_grasped, u16 temperature}.
///
/// The hand runs one command at a time and answers when it has finished (a
/// homing takes seconds), so HandClient never waits for a command: send(),
/// then poll() for the answer. Every wait is bounded; no thread.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "arm/fr3/fci.hpp"  // Status

namespace d6::fr3 {

constexpr uint16_t kHandVersion = 3;
constexpr uint16_t kHandPort = 1338;
constexpr size_t kHandHeaderBytes = 10;
constexpr size_t kHandStateBytes = 23;
constexpr double kHandMaxWidthM = 0.08;  ///< the Franka Hand's stroke
constexpr double kHandMaxForceN = 70.0;  ///< continuous grasp force

enum class HandCommand : uint16_t { kConnect = 0, kHoming = 1, kGrasp = 2, kMove = 3, kStop = 4 };
constexpr uint16_t kHandCommandMax = 4;
const char *hand_command_name(uint16_t c);

/// Status of Homing/Grasp/Move/Stop. kUnsuccessful: ran, but did not reach
/// its goal (a grasp that closed on nothing); kFail / kAborted: could not run.
enum HandStatus : uint16_t { kHandSuccess = 0, kHandFail = 1, kHandUnsuccessful = 2, kHandAborted = 3 };
const char *hand_status_name(uint16_t s);

struct HandHeader {
  uint16_t command = 0;
  uint32_t command_id = 0;
  uint32_t size = 0;
};

struct HandState {
  uint32_t message_id = 0;
  double width_m = 0.0;
  double max_width_m = 0.0;
  bool is_grasped = false;
  uint16_t temperature_c = 0;
};

struct HandGrasp {
  double width_m = 0.0, epsilon_inner_m = 0.005, epsilon_outer_m = 0.005, speed_mps = 0.1, force_n = 20.0;
};

void encode_hand_header(const HandHeader &h, uint8_t out[kHandHeaderBytes]);
/// Needs n >= 10; the command in range and size >= 10.
Status decode_hand_header(const uint8_t *buf, size_t n, HandHeader &h);
/// Whole messages (header + payload) for each command.
std::vector<uint8_t> encode_hand_connect(uint32_t id, uint16_t version, uint16_t udp_port);
std::vector<uint8_t> encode_hand_homing(uint32_t id);
std::vector<uint8_t> encode_hand_move(uint32_t id, double width_m, double speed_mps);
std::vector<uint8_t> encode_hand_grasp(uint32_t id, const HandGrasp &g);
std::vector<uint8_t> encode_hand_stop(uint32_t id);
/// Decodes the payload of a command message (the peer side and the tests).
Status decode_hand_move(const uint8_t *p, size_t n, double &width_m, double &speed_mps);
Status decode_hand_grasp(const uint8_t *p, size_t n, HandGrasp &g);
void encode_hand_state(const HandState &s, uint8_t out[kHandStateBytes]);
/// n must be exactly 23; widths finite, 0 < max_width <= 0.2 m,
/// -1 mm <= width <= max_width + 1 mm; is_grasped 0 or 1.
Status decode_hand_state(const uint8_t *buf, size_t n, HandState &s);

struct HandResponse {
  uint16_t command = 0;
  uint32_t command_id = 0;
  uint16_t status = 0;
};

class HandClient {
 public:
  HandClient() = default;
  ~HandClient();
  HandClient(const HandClient &) = delete;
  HandClient &operator=(const HandClient &) = delete;

  /// TCP connect (bounded), UDP bind on the same local address, Connect
  /// handshake. A hand of another version is refused naming both versions.
  Status connect(const std::string &host, uint16_t port, int timeout_ms, uint16_t version = kHandVersion);
  void close();
  bool connected() const { return tcp_ >= 0; }

  /// Sends one command message (from encode_hand_*); its id in `id`.
  Status send_homing(uint32_t &id);
  Status send_move(double width_m, double speed_mps, uint32_t &id);
  Status send_grasp(const HandGrasp &g, uint32_t &id);
  Status send_stop(uint32_t &id);
  /// Reads the responses that have arrived (waits up to timeout_ms for the
  /// first; 0: none). A malformed response or a closed connection fails.
  Status poll(int timeout_ms, std::vector<HandResponse> &out);
  /// The newest state waiting (1), none (0), or a malformed one (-1, `err`).
  int receive_state(HandState &s, Status &err);

 private:
  Status send_message(const std::vector<uint8_t> &m);
  uint32_t next_id() { return next_id_++; }
  int tcp_ = -1, udp_ = -1;
  uint32_t next_id_ = 0;  ///< as libfranka: Connect is 0, then 1, 2, ... (the bytes equal pylibfranka's)
  std::vector<uint8_t> rx_;
};

}  // namespace d6::fr3
