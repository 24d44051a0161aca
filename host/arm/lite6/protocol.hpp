#pragma once
/// @file protocol.hpp
/// The UFactory Lite6 (xArm) controller protocol: the command frames of TCP
/// port 502 and the report packets of ports 30001-30003. Pure codec: no I/O,
/// no allocation beyond the returned vectors. The client (client.hpp) and the
/// emulator (sim/lite6-emu) both use it, so there is one encoding of each thing.
///
/// Command request:  u16 BE tid, u16 BE protocol id, u16 BE length (1 + params),
///                   u8 register, params.
/// Command response: u16 BE tid, u16 BE protocol id, u16 BE length (2 + data),
///                   u8 register, u8 status, data.
/// Parameters are little-endian f32 / i32; integers in headers big-endian.
/// Report packet:    u32 BE total size, then the fields of report_layout below,
///                   f32 little-endian.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace d6::lite6 {

constexpr uint16_t kCommandPort = 502;
constexpr uint16_t kReportNormalPort = 30001;  ///< 145 B at 5 Hz
constexpr uint16_t kReportRichPort = 30002;    ///< >= 245 B at 5 Hz (the SDK's default)
constexpr uint16_t kReportRealPort = 30003;    ///< 87 B (135 with F/T) at 100 Hz

constexpr uint16_t kProtocolPrivate = 2;   ///< private protocol, before the version is known
constexpr uint16_t kProtocolHeartbeat = 3; ///< what clients switch to for firmware >= 1.8.6

/// Registers used here (the first byte after the 6-byte header).
enum Reg : uint8_t {
  kRegGetVersion = 1,
  kRegMotionEnable = 11,
  kRegSetState = 12,
  kRegGetState = 13,
  kRegGetCmdNum = 14,
  kRegGetErrWarn = 15,
  kRegCleanErr = 16,
  kRegCleanWarn = 17,
  kRegSetMode = 19,
  kRegServoCartesian = 30,
  kRegGetPosition = 41,
  kRegGetJoints = 42,
  kRegToolGpioWrite16 = 127,
};

/// Response status bits.
constexpr uint8_t kStatusInvalid = 0x08;   ///< result invalid
constexpr uint8_t kStatusNotReady = 0x10;  ///< cannot move (state 4/5)
constexpr uint8_t kStatusWarning = 0x20;   ///< a warning is set
constexpr uint8_t kStatusError = 0x40;     ///< an uncleared error

/// Arm states (report and register 13).
enum State : uint8_t {
  kStateMoving = 1,
  kStateReady = 2,     ///< enabled, not moving
  kStatePaused = 3,
  kStateStopped = 4,   ///< stopped / error
  kStateConfigChanged = 5,  ///< mode changed: needs set_state(0)
  kStateDecelerating = 6,
};
constexpr uint8_t kStateMax = 9;   ///< the SDK rejects report states above this
constexpr uint8_t kModeMax = 11;   ///< ... and modes above this
constexpr uint8_t kModeServo = 1;

constexpr uint8_t kMotionEnableAll = 8;
constexpr uint8_t kToolGpioHostId = 9;
constexpr uint16_t kToolGpioDigitalOut = 0x0A15;  ///< the tool's digital outputs (Lite6 gripper)

constexpr size_t kRequestHeader = 7;   ///< tid, proto, length, register
constexpr size_t kResponseHeader = 8;  ///< ... + status
constexpr size_t kMaxFrame = 6 + 0xFFFF;

// ---- little helpers (exposed for tests and the emulator) --------------------
void put_u16_be(std::vector<uint8_t> &out, uint16_t v);
void put_u32_be(std::vector<uint8_t> &out, uint32_t v);
void put_f32_le(std::vector<uint8_t> &out, float v);
uint16_t get_u16_be(const uint8_t *p);
uint32_t get_u32_be(const uint8_t *p);
float get_f32_le(const uint8_t *p);

// ---- command frames ---------------------------------------------------------
struct Request {
  uint16_t tid = 0;
  uint16_t protocol = kProtocolPrivate;
  uint8_t reg = 0;
  std::vector<uint8_t> params;
};
struct Response {
  uint16_t tid = 0;
  uint16_t protocol = kProtocolPrivate;
  uint8_t reg = 0;
  uint8_t status = 0;
  std::vector<uint8_t> data;
};

/// Next transaction id after tid: 1, 2, ..., 65535, 1, ... (the SDK's rule).
constexpr uint16_t next_tid(uint16_t tid) { return static_cast<uint16_t>(tid % 65535u + 1u); }

std::vector<uint8_t> encode_request(const Request &r);
std::vector<uint8_t> encode_response(const Response &r);

/// Result of looking for one frame at the start of a byte buffer.
enum class FrameStatus { kOk, kIncomplete, kMalformed };
/// Splits one request off buf[0..len): on kOk *used is its length. kMalformed:
/// a length field of 0 (no register byte), with *error saying why.
FrameStatus decode_request(const uint8_t *buf, size_t len, Request *out, size_t *used, std::string *error);
/// Same for a response; kMalformed for a length field < 2 (no status byte).
FrameStatus decode_response(const uint8_t *buf, size_t len, Response *out, size_t *used, std::string *error);

/// Parameter builders of the requests this project sends.
std::vector<uint8_t> params_servo_cartesian(const std::array<float, 6> &pose_mm_rad, float speed, float acc,
                                            float tool_frame);
std::vector<uint8_t> params_tool_gpio_write16(uint16_t addr, float value, bool with_sync, uint8_t sync);
/// The tool digital-output word the SDK writes for tool output `ionum` (0 or 1) := on.
uint16_t tool_digital_word(int ionum, bool on);

/// Text of an error code (the ones this project names; others "controller error N").
std::string error_text(int code);

// ---- version ----------------------------------------------------------------
struct Version {
  int axis = 0, type = 0;
  std::string arm_sn, box_sn;
  int major = 0, minor = 0, patch = 0;
  std::string raw;
  bool ge(int ma, int mi, int pa) const;
};
constexpr int kLite6Type = 9;
constexpr int kLite6Axis = 6;
/// Parses register 1's 40-byte reply "axis,type,armSN,boxSN,vX.Y.Z" (NUL-padded).
bool parse_version(const uint8_t *data, size_t len, Version *out, std::string *error);
std::vector<uint8_t> encode_version(const std::string &text);  ///< NUL-padded to 40 bytes

// ---- report packets ---------------------------------------------------------
enum class ReportKind { kReal, kNormal, kRich };
uint16_t report_port(ReportKind k);
/// Packet sizes: real 87 (135 with F/T), normal 145, rich 245 (the minimum the SDK takes).
constexpr size_t kReportRealSize = 87;
constexpr size_t kReportRealFtSize = 135;
constexpr size_t kReportNormalSize = 145;
constexpr size_t kReportRichSize = 245;

struct Report {
  uint8_t state = 0, mode = 0;
  uint16_t cmd_num = 0;
  std::array<float, 7> joints_rad{};
  std::array<float, 6> pose_mm_rad{};  ///< x y z (mm), roll pitch yaw (rad)
  std::array<float, 7> torques_nm{};
  // normal / rich only
  uint8_t brake_bits = 0, enable_bits = 0, error_code = 0, warn_code = 0;
  std::array<float, 6> tcp_offset{};
  std::array<float, 4> payload{};
  uint8_t collision_sens = 0, teach_sens = 0;
  std::array<float, 3> gravity{};
  // rich only
  uint8_t device_type = 0, axis_count = 0;
};

/// Encodes r as a packet of `kind` (size field = its length).
std::vector<uint8_t> encode_report(const Report &r, ReportKind kind);

/// Why a report packet was rejected.
enum class ReportError { kNone, kSize, kState, kMode, kSensitivity, kNonFinite };
const char *report_error_name(ReportError e);
/// Validates and decodes one whole packet (buf holds exactly `len` bytes, the
/// framed packet). `expected_size` 0: any size valid for `kind`; else the size
/// every packet of this connection must have (the first packet's).
ReportError decode_report(const uint8_t *buf, size_t len, ReportKind kind, size_t expected_size, Report *out,
                          std::string *error);
/// Sizes a first packet of `kind` may announce.
bool report_size_valid(ReportKind kind, size_t size);

/// Accumulates a report stream and splits it into packets by the size field.
class ReportFramer {
 public:
  explicit ReportFramer(ReportKind kind) : kind_(kind) {}
  void push(const uint8_t *data, size_t len);
  /// Next packet: kOk (decoded into *out), kIncomplete (need more bytes), or
  /// kMalformed (*error says why; the stream cannot be trusted any more).
  FrameStatus next(Report *out, ReportError *why, std::string *error);
  /// Bytes held that are not yet a whole packet (non-zero at EOF = truncation).
  size_t pending() const { return buf_.size() - head_; }
  void reset();
  size_t packet_size() const { return size_; }

 private:
  ReportKind kind_;
  std::vector<uint8_t> buf_;
  size_t head_ = 0;
  size_t size_ = 0;  ///< the connection's packet size (set by the first packet)
};

}  // namespace d6::lite6
