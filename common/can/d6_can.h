#ifndef D6_CAN_H
#define D6_CAN_H
/// @file d6_can.h
/// The Delta6 sensor's CAN protocol: frame layout constants and the one codec
/// that packs and unpacks every frame, in portable C99 (no heap, no globals,
/// no floating point, no OS calls). Used by the sensor firmware, the POSIX
/// virtual sensor and the host client. proto/delta6.dbc is the one
/// definition of the layout: the build generates d6_can_dbc.h from it
/// (common/can/gen_dbc.py: ids, lengths, every field's bit position and
/// width, scales, ranges, value tables), and the constants below and the
/// codec take theirs from there. common/can/README.md has the bit budget.
///
/// Wire conventions
/// - 11-bit identifiers: id = (message type << 4) | node id. Node ids 0..15
///   let several sensors (a leader and a follower) share one bus.
/// - All multi-byte fields are little-endian (DBC `@1`). Signed values are
///   two's complement. Unused (reserved) bytes are sent as zero.
/// - Stream values are int16 at fixed scales (D6_CAN_*_LSB_* below). Values
///   beyond the int16 range are clipped to INT16_MIN/INT16_MAX and flagged
///   with D6_CAN_ST_SATURATED in the frame's status byte, never wrapped.
/// - Every streamed frame carries the sample counter (classic frames: its low
///   8 bits) and the status byte; all frames of one sample carry the same
///   counter, so a receiver can pair them and count lost samples.
/// - Classic CAN (1 Mbit/s): the wrench takes two 8-byte frames (force,
///   moment), the pose two (position, orientation), raw counts two.
///   CAN FD (1 Mbit/s arbitration, 5 Mbit/s data, BRS): one 32-byte frame per
///   sample carries wrench and pose, one 20-byte frame the raw counts.
/// - Commands, acknowledgements and the heartbeat (STATUS + INFO, every
///   100 ms) are classic 8-byte frames on both kinds of bus.
///
/// Functions never read or write outside the objects they are given, accept
/// any bit pattern in a received frame, and report malformed frames with a
/// d6_can_err_t instead of undefined behaviour.

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "can/d6_can_dbc.h"  // generated from proto/delta6.dbc at build time

#ifdef __cplusplus
extern "C" {
#endif

// ---------------------------------------------------------------------------
// Protocol constants

/// Version of this frame layout, sent in the INFO frame (2: wire scales of
/// 2 mN, 50 µN·m, 2 µm, 50 µrad; 1 had 1 mN, 25 µN·m, 1 µm, 25 µrad).
#define D6_CAN_PROTOCOL_VERSION D6DBC_PROTOCOL_VERSION

/// Node ids 0..D6_CAN_NODE_MAX (low 4 bits of the CAN id).
#define D6_CAN_NODE_MAX ((unsigned)D6DBC_COMMAND_NEW_NODE_ID_MAX)
/// Node id of a sensor whose configuration does not say otherwise.
#define D6_CAN_NODE_DEFAULT 0U
/// Largest standard (11-bit) identifier.
#define D6_CAN_ID_MAX 0x7FFU
/// Bits of the id that hold the node id.
#define D6_CAN_NODE_MASK 0x00FU

/// Nominal (arbitration) bit rate, bit/s, and CAN FD data-phase bit rate.
#define D6_CAN_NOMINAL_BITRATE_BPS 1000000U
#define D6_CAN_FD_DATA_BITRATE_BPS 5000000U

/// Default stream after boot: 1 kHz, wrench + pose, classic frames.
#define D6_CAN_DEFAULT_RATE_HZ 1000U
/// Stream rates accepted by SET_STREAM (the firmware may refuse rates its
/// loop or the bus cannot sustain with D6_CAN_NACK_RATE).
#define D6_CAN_RATE_MIN_HZ ((unsigned)D6DBC_COMMAND_RATE_HZ_MIN)
#define D6_CAN_RATE_MAX_HZ ((unsigned)D6DBC_COMMAND_RATE_HZ_MAX)
/// Heartbeat period (STATUS and INFO frames), ms.
#define D6_CAN_HEARTBEAT_PERIOD_MS 100U

// Fixed wire scales (integers; the physical value is LSB × raw [+ offset]),
// from the DBC's factors and offsets: d6fix_to_wire, the physical-units
// layer (d6_can_phys.h) and the tests derive theirs from these. Chosen so that the whole joint
// range (|θ_i| ≤ 0.6 rad, both spring variants) uses at most 2/3 of the int16
// window while half an LSB stays ≤ 1/5 of the error budget (README.md).
/// Force: 1 LSB = 2 mN = 2000 µN (int16: ±65.534 N).
#define D6_CAN_FORCE_LSB_UN ((int32_t)(D6DBC_FORCE_FX_FACTOR_E9 / 1000))
/// Moment: 1 LSB = 50 µN·m = 50000 nN·m (int16: ±1.638 N·m).
#define D6_CAN_MOMENT_LSB_NNM ((int32_t)D6DBC_MOMENT_MX_FACTOR_E9)
/// Position: 1 LSB = 2 µm = 2000 nm (int16: ±65.534 mm around the offset).
#define D6_CAN_POSITION_LSB_NM ((int32_t)D6DBC_POSITION_X_FACTOR_E9)
/// Position z offset: wire z = (z − 0.167 m) / LSB; x and y have none.
#define D6_CAN_POSITION_Z_OFFSET_UM ((int32_t)(D6DBC_POSITION_Z_OFFSET_E9 / 1000))
/// Orientation (roll, pitch, yaw): 1 LSB = 50 µrad = 50000 nrad (±1.638 rad).
#define D6_CAN_ORIENTATION_LSB_NRAD ((int32_t)D6DBC_ORIENTATION_ROLL_FACTOR_E9)
/// Raw encoder counts: 14 bits, 0..16383 for one turn.
#define D6_CAN_RAW_COUNT_MAX ((unsigned)D6DBC_RAW_A_ENC1_COUNT_MAX)

/// Lengths (bytes) of each frame kind.
#define D6_CAN_CLASSIC_LEN 8U
#define D6_CAN_FD_SAMPLE_LEN D6DBC_FD_SAMPLE_LEN
#define D6_CAN_FD_RAW_LEN D6DBC_FD_RAW_LEN
/// Largest number of frames d6_can_pack_sample() writes for one sample.
#define D6_CAN_MAX_FRAMES_PER_SAMPLE 6U

// ---------------------------------------------------------------------------
// Frames and identifiers

/// A CAN or CAN FD frame as the codec sees it (transport independent).
typedef struct {
  uint32_t id;       ///< 11-bit identifier (0..D6_CAN_ID_MAX)
  uint8_t len;       ///< data length, bytes: classic 0..8; FD 0..8,12,16,20,24,32,48,64
  bool fd;           ///< CAN FD format (FDF)
  bool brs;          ///< bit-rate switch (FD only)
  uint8_t data[64];  ///< payload; bytes beyond len are ignored
} d6_can_frame_t;

/// Message type: the high 7 bits of the id (id = type << 4 | node).
typedef enum {
  D6_CAN_MSG_COMMAND = (D6DBC_COMMAND_ID >> 4),      ///< host → sensor, 8 bytes, classic
  D6_CAN_MSG_ACK = (D6DBC_ACK_ID >> 4),          ///< sensor → host, 8 bytes, classic
  D6_CAN_MSG_FORCE = (D6DBC_FORCE_ID >> 4),        ///< Fx Fy Fz, seq, status; 8 bytes, classic
  D6_CAN_MSG_MOMENT = (D6DBC_MOMENT_ID >> 4),       ///< Mx My Mz, seq, status; 8 bytes, classic
  D6_CAN_MSG_POSITION = (D6DBC_POSITION_ID >> 4),     ///< x y z−0.167 m, seq, status; 8 bytes, classic
  D6_CAN_MSG_ORIENTATION = (D6DBC_ORIENTATION_ID >> 4),  ///< roll pitch yaw, seq, status; 8 bytes, classic
  D6_CAN_MSG_RAW_A = (D6DBC_RAW_A_ID >> 4),        ///< encoders 1..3, seq, status; 8 bytes, classic
  D6_CAN_MSG_RAW_B = (D6DBC_RAW_B_ID >> 4),        ///< encoders 4..6, seq, status; 8 bytes, classic
  D6_CAN_MSG_FD_SAMPLE = (D6DBC_FD_SAMPLE_ID >> 4),    ///< wrench + pose, seq32, status; 32 bytes, FD
  D6_CAN_MSG_FD_RAW = (D6DBC_FD_RAW_ID >> 4),       ///< six encoders, seq32, status; 20 bytes, FD
  D6_CAN_MSG_STATUS = (D6DBC_STATUS_ID >> 4),       ///< heartbeat: faults, mode, rate, uptime; 8 bytes
  D6_CAN_MSG_INFO = (D6DBC_INFO_ID >> 4)          ///< heartbeat: firmware version, config CRC; 8 bytes
} d6_can_msg_type_t;

/// Result of the codec functions.
typedef enum {
  D6_CAN_OK = 0,
  D6_CAN_ERR_ARG = 1,       ///< NULL pointer, node id > 15, or a field out of its range (pack)
  D6_CAN_ERR_ID = 2,        ///< extended / out-of-range id, or not a Delta6 message type
  D6_CAN_ERR_FORMAT = 3,    ///< classic frame where FD is expected or the reverse
  D6_CAN_ERR_LENGTH = 4,    ///< wrong length (DLC) for the message type
  D6_CAN_ERR_TYPE = 5,      ///< frame is a valid message, but not the type asked for
  D6_CAN_ERR_OPCODE = 6,    ///< command with an unknown opcode
  D6_CAN_ERR_RESERVED = 7,  ///< a reserved bit or byte is not zero
  D6_CAN_ERR_VALUE = 8  ///< a field is out of range (raw count > 16383, bad content, rate 0, ...)
} d6_can_err_t;

/// Short English name of an error (static string, never NULL).
const char *d6_can_err_str(d6_can_err_t err);

/// CAN id of a message type for a node. Returns 0 (not a valid Delta6 id)
/// when the type is unknown or node > D6_CAN_NODE_MAX.
uint32_t d6_can_id(d6_can_msg_type_t type, uint8_t node);

/// Splits an id into type and node and checks the frame's format and length
/// for that type. Outputs are written only on D6_CAN_OK (either may be NULL).
d6_can_err_t d6_can_classify(const d6_can_frame_t *frame, d6_can_msg_type_t *type, uint8_t *node);

/// Expected length (bytes) and format of a message type; 0 for an unknown type.
uint8_t d6_can_msg_len(d6_can_msg_type_t type);
bool d6_can_msg_is_fd(d6_can_msg_type_t type);

// ---------------------------------------------------------------------------
// Status bits

/// Status byte of every streamed frame (byte 7 of classic stream frames).
/// The bits Saturated..StatusReserved of the DBC, relative to Saturated
/// (the codec moves the status as one byte; gen_dbc.py and d6_can.c check
/// that it is one).
#define D6_CAN_ST_BIT_(sig) (1U << (D6DBC_FORCE_##sig##_START - D6DBC_FORCE_SATURATED_START))
#define D6_CAN_ST_SATURATED D6_CAN_ST_BIT_(SATURATED)    ///< a value of this frame was clipped at the int16 limit
#define D6_CAN_ST_ENC_FAULT D6_CAN_ST_BIT_(ENC_FAULT)    ///< an encoder reading is invalid; values are held
#define D6_CAN_ST_KIN_FAULT D6_CAN_ST_BIT_(KIN_FAULT)    ///< kinematics/wrench model failed; values are held
#define D6_CAN_ST_TARED D6_CAN_ST_BIT_(TARED)            ///< wrench bias (tare) is applied
#define D6_CAN_ST_NOT_ZEROED D6_CAN_ST_BIT_(NOT_ZEROED)  ///< no stored encoder zero offsets (factory state)
#define D6_CAN_ST_RESERVED                                                                  \
  ((((1U << D6DBC_FORCE_STATUS_RESERVED_BITS) - 1U) << (D6DBC_FORCE_STATUS_RESERVED_START - \
                                                         D6DBC_FORCE_SATURATED_START)))  ///< must be zero

/// Fault flags of the STATUS frame (uint16).
/// (bits FaultEncoder..FaultReserved of the DBC's D6_Status, relative to FaultEncoder)
#define D6_CAN_FAULT_BIT_(sig) (1U << (D6DBC_STATUS_FAULT_##sig##_START - D6DBC_STATUS_FAULT_ENCODER_START))
#define D6_CAN_FAULT_ENCODER D6_CAN_FAULT_BIT_(ENCODER)                ///< an encoder reading is invalid now
#define D6_CAN_FAULT_MAGNET D6_CAN_FAULT_BIT_(MAGNET)                  ///< an encoder reports magnet too weak/strong
#define D6_CAN_FAULT_KINEMATICS D6_CAN_FAULT_BIT_(KINEMATICS)          ///< the model failed on the last sample
#define D6_CAN_FAULT_SATURATED D6_CAN_FAULT_BIT_(SATURATED)            ///< a value saturated since the last STATUS
#define D6_CAN_FAULT_CONFIG_DEFAULT D6_CAN_FAULT_BIT_(CONFIG_DEFAULT)  ///< stored configuration invalid; defaults used
#define D6_CAN_FAULT_NOT_ZEROED D6_CAN_FAULT_BIT_(NOT_ZEROED)          ///< no encoder zero offsets stored
#define D6_CAN_FAULT_TX_OVERRUN D6_CAN_FAULT_BIT_(TX_OVERRUN)          ///< stream frames dropped (bus/tx queue full)
#define D6_CAN_FAULT_DEADLINE D6_CAN_FAULT_BIT_(DEADLINE)              ///< the sample loop missed its period
#define D6_CAN_FAULT_WATCHDOG D6_CAN_FAULT_BIT_(WATCHDOG)              ///< last reset was by the watchdog
#define D6_CAN_FAULT_BUS_ERROR D6_CAN_FAULT_BIT_(BUS_ERROR)            ///< CAN error passive or bus-off seen
#define D6_CAN_FAULT_RESERVED                                                                 \
  ((((1U << D6DBC_STATUS_FAULT_RESERVED_BITS) - 1U) << (D6DBC_STATUS_FAULT_RESERVED_START - \
                                                         D6DBC_STATUS_FAULT_ENCODER_START)))  ///< must be zero

/// Stream content bits (SET_STREAM argument, STATUS mode, FD_SAMPLE content).
#define D6_CAN_CONTENT_WRENCH 0x01U  ///< FORCE + MOMENT frames (FD: FD_SAMPLE)
#define D6_CAN_CONTENT_POSE 0x02U    ///< POSITION + ORIENTATION frames (FD: FD_SAMPLE)
#define D6_CAN_CONTENT_RAW 0x04U     ///< RAW_A + RAW_B frames (FD: FD_RAW)
#define D6_CAN_CONTENT_ALL 0x07U
#define D6_CAN_CONTENT_DEFAULT (D6_CAN_CONTENT_WRENCH | D6_CAN_CONTENT_POSE)

/// Frame layout of the stream.
typedef enum {
  D6_CAN_LAYOUT_CLASSIC = D6DBC_COMMAND_LAYOUT_V_CLASSIC,  ///< classic 8-byte frames (two per quantity)
  D6_CAN_LAYOUT_FD = D6DBC_COMMAND_LAYOUT_V_FD        ///< CAN FD frames with BRS (one per sample and kind)
} d6_can_layout_t;

// ---------------------------------------------------------------------------
// Stream frames

/// FORCE, MOMENT, POSITION, ORIENTATION (classic, 8 bytes):
/// bytes 0-1, 2-3, 4-5: v[0..2] int16 LE; byte 6: seq (low 8 bits of the
/// sample counter); byte 7: status (D6_CAN_ST_*).
typedef struct {
  int16_t v[3];  ///< wire units of the type (see the scales above)
  uint8_t seq;
  uint8_t status;
} d6_can_vec3_t;

/// One encoder in a raw frame: uint16 LE, bits 0-13 count, bit 14 error
/// (reading invalid: diagnostic word or failed inverse check), bit 15 reserved.
typedef struct {
  uint16_t count[3];  ///< 0..16383
  uint8_t err_mask;   ///< bit i: encoder (first + i) invalid
  uint8_t seq;
  uint8_t status;
} d6_can_raw3_t;
/// RAW_A carries encoders 1..3, RAW_B 4..6 (classic, 8 bytes): bytes 0-5 three
/// encoders as above; byte 6 seq; byte 7 status.

/// FD_SAMPLE (FD, 32 bytes): bytes 0-11 Fx Fy Fz Mx My Mz int16; bytes 12-23
/// x y z roll pitch yaw int16; bytes 24-27 seq uint32; byte 28 status;
/// byte 29 content (D6_CAN_CONTENT_WRENCH/POSE: which halves are valid, the
/// others are zero); bytes 30-31 saturation mask uint16 (bit i: value i of
/// wrench[0..5], pose[0..5] order clipped; bits 12-15 zero).
typedef struct {
  int16_t wrench[6];  ///< Fx Fy Fz (mN), Mx My Mz (25 µN·m)
  int16_t pose[6];    ///< x y z−0.167 m (µm), roll pitch yaw (25 µrad)
  uint32_t seq;
  uint8_t status;
  uint8_t content;    ///< D6_CAN_CONTENT_WRENCH | D6_CAN_CONTENT_POSE, nonzero
  uint16_t sat_mask;  ///< bits 0..11
} d6_can_fd_sample_t;

/// FD_RAW (FD, 20 bytes): bytes 0-11 six encoders (uint16 as in raw frames),
/// bytes 12-15 seq uint32, byte 16 status, bytes 17-19 reserved.
typedef struct {
  uint16_t count[6];  ///< 0..16383
  uint8_t err_mask;   ///< bit i: encoder i+1 invalid (bits 0..5)
  uint32_t seq;
  uint8_t status;
} d6_can_fd_raw_t;

// ---------------------------------------------------------------------------
// Heartbeat (every D6_CAN_HEARTBEAT_PERIOD_MS, and in reply to QUERY)

/// STATUS (classic, 8 bytes): bytes 0-1 fault flags uint16; byte 2 mode
/// (bit 0 streaming, bits 1-3 content, bit 4 FD layout, bits 5-7 reserved);
/// bytes 3-4 stream rate Hz uint16; bytes 5-7 uptime s uint24.
typedef struct {
  uint16_t faults;  ///< D6_CAN_FAULT_*
  bool streaming;
  uint8_t content;  ///< D6_CAN_CONTENT_* bits
  d6_can_layout_t layout;
  uint16_t rate_hz;
  uint32_t uptime_s;  ///< 0..16777215 (saturates, does not wrap)
} d6_can_status_t;

/// INFO (classic, 8 bytes): bytes 0-2 firmware version major, minor, patch;
/// byte 3 protocol version; bytes 4-7 CRC-32 of the active configuration
/// (the CRC field of its flash record, d6cfg_record_crc).
typedef struct {
  uint8_t fw_major, fw_minor, fw_patch;
  uint8_t protocol;  ///< D6_CAN_PROTOCOL_VERSION
  uint32_t config_crc;
} d6_can_info_t;

// ---------------------------------------------------------------------------
// Commands and acknowledgements

/// Command opcodes. Every command is a classic 8-byte frame to the sensor's
/// COMMAND id: byte 0 opcode; byte 1 token (chosen by the host, echoed in
/// the ACK); bytes 2-7 arguments, reserved bytes zero.
typedef enum {
  D6_CAN_OP_TARE = D6DBC_COMMAND_OPCODE_V_TARE,        ///< bias the wrench: following samples read zero here
  D6_CAN_OP_CLEAR_TARE = D6DBC_COMMAND_OPCODE_V_CLEAR_TARE,  ///< remove the bias
  D6_CAN_OP_ZERO = D6DBC_COMMAND_OPCODE_V_ZERO,        ///< store the current encoder angles as the neutral pose
  D6_CAN_OP_SET_STREAM = D6DBC_COMMAND_OPCODE_V_SET_STREAM,  ///< bytes 2-3 rate Hz uint16, byte 4 content, byte 5 layout
  D6_CAN_OP_START = D6DBC_COMMAND_OPCODE_V_START,       ///< start streaming
  D6_CAN_OP_STOP = D6DBC_COMMAND_OPCODE_V_STOP,        ///< stop streaming (heartbeat continues)
  D6_CAN_OP_REBOOT = D6DBC_COMMAND_OPCODE_V_REBOOT,      ///< ACK first, then reset
  D6_CAN_OP_QUERY = D6DBC_COMMAND_OPCODE_V_QUERY,       ///< ACK, then one STATUS and one INFO frame at once
  D6_CAN_OP_SET_NODE_ID = D6DBC_COMMAND_OPCODE_V_SET_NODE_ID,  ///< byte 2 new node id (stored; used after reboot)
  D6_CAN_OP_SAVE = D6DBC_COMMAND_OPCODE_V_SAVE  ///< store the stream settings in effect (rate, content, layout) as the boot values
} d6_can_opcode_t;

/// A decoded command.
typedef struct {
  uint8_t opcode;  ///< d6_can_opcode_t
  uint8_t token;
  uint16_t rate_hz;        ///< SET_STREAM: D6_CAN_RATE_MIN_HZ..D6_CAN_RATE_MAX_HZ
  uint8_t content;         ///< SET_STREAM: nonzero subset of D6_CAN_CONTENT_ALL
  d6_can_layout_t layout;  ///< SET_STREAM
  uint8_t node_id;         ///< SET_NODE_ID: 0..15
} d6_can_command_t;

/// Result code of an ACK frame: 0 = done, otherwise a negative acknowledgement.
typedef enum {
  D6_CAN_ACK_OK = D6DBC_ACK_RESULT_V_OK,
  D6_CAN_NACK_OPCODE = D6DBC_ACK_RESULT_V_NACK_OPCODE,    ///< unknown opcode
  D6_CAN_NACK_LENGTH = D6DBC_ACK_RESULT_V_NACK_LENGTH,    ///< command frame length is not 8 (or not classic)
  D6_CAN_NACK_ARGUMENT = D6DBC_ACK_RESULT_V_NACK_ARGUMENT,  ///< argument out of range or reserved bytes not zero
  D6_CAN_NACK_RATE = D6DBC_ACK_RESULT_V_NACK_RATE,  ///< rate not sustainable for that content/layout here; detail: the highest that is
  D6_CAN_NACK_STATE = D6DBC_ACK_RESULT_V_NACK_STATE,     ///< not possible in the current state
  D6_CAN_NACK_FAULT = D6DBC_ACK_RESULT_V_NACK_FAULT,     ///< refused because of an active fault (e.g. encoder)
  D6_CAN_NACK_STORAGE = D6DBC_ACK_RESULT_V_NACK_STORAGE    ///< writing the configuration failed
} d6_can_ack_result_t;

/// ACK (classic, 8 bytes): byte 0 opcode and byte 1 token of the command
/// (0, 0 when the command frame was too short to hold them); byte 2 result
/// (d6_can_ack_result_t); byte 3 reserved; bytes 4-7 detail uint32
/// (SET_STREAM: the rate in effect, or with NACK_RATE the highest rate
/// accepted for the asked content and layout; QUERY and SAVE: the config
/// CRC of the record in effect; else 0).
typedef struct {
  uint8_t opcode;
  uint8_t token;
  uint8_t result;  ///< d6_can_ack_result_t
  uint32_t detail;
} d6_can_ack_t;

/// NACK code for a d6_can_err_t from d6_can_unpack_command(): OPCODE →
/// NACK_OPCODE, LENGTH/FORMAT → NACK_LENGTH, VALUE/RESERVED → NACK_ARGUMENT,
/// OK → ACK_OK, anything else → NACK_ARGUMENT.
d6_can_ack_result_t d6_can_nack_for(d6_can_err_t err);

// ---------------------------------------------------------------------------
// Pack / unpack, one pair per frame type
//
// pack: fills every byte of frame->data[0..len), sets id, len, fd, brs
// (brs = fd); returns D6_CAN_ERR_ARG for NULL pointers, node > 15, a type
// that does not match the function, or an out-of-range field (raw count >
// 16383, reserved bits set, invalid content/layout); the frame is then
// left unspecified.
// unpack: checks id (type and node range), format and length, then the
// fields; writes *node and *out only on D6_CAN_OK. node may be NULL.

/// FORCE / MOMENT / POSITION / ORIENTATION.
d6_can_err_t d6_can_pack_vec3(d6_can_msg_type_t type, uint8_t node, const d6_can_vec3_t *in,
                              d6_can_frame_t *frame);
/// On success *type is the frame's type (one of the four vec3 types).
d6_can_err_t d6_can_unpack_vec3(const d6_can_frame_t *frame, d6_can_msg_type_t *type, uint8_t *node,
                                d6_can_vec3_t *out);

/// RAW_A / RAW_B.
d6_can_err_t d6_can_pack_raw3(d6_can_msg_type_t type, uint8_t node, const d6_can_raw3_t *in,
                              d6_can_frame_t *frame);
d6_can_err_t d6_can_unpack_raw3(const d6_can_frame_t *frame, d6_can_msg_type_t *type, uint8_t *node,
                                d6_can_raw3_t *out);

d6_can_err_t d6_can_pack_fd_sample(uint8_t node, const d6_can_fd_sample_t *in,
                                   d6_can_frame_t *frame);
d6_can_err_t d6_can_unpack_fd_sample(const d6_can_frame_t *frame, uint8_t *node,
                                     d6_can_fd_sample_t *out);

d6_can_err_t d6_can_pack_fd_raw(uint8_t node, const d6_can_fd_raw_t *in, d6_can_frame_t *frame);
d6_can_err_t d6_can_unpack_fd_raw(const d6_can_frame_t *frame, uint8_t *node, d6_can_fd_raw_t *out);

d6_can_err_t d6_can_pack_status(uint8_t node, const d6_can_status_t *in, d6_can_frame_t *frame);
d6_can_err_t d6_can_unpack_status(const d6_can_frame_t *frame, uint8_t *node, d6_can_status_t *out);

d6_can_err_t d6_can_pack_info(uint8_t node, const d6_can_info_t *in, d6_can_frame_t *frame);
d6_can_err_t d6_can_unpack_info(const d6_can_frame_t *frame, uint8_t *node, d6_can_info_t *out);

/// Packs a command to `node` (the sensor's node id). Arguments that the
/// opcode does not use must be zero.
d6_can_err_t d6_can_pack_command(uint8_t node, const d6_can_command_t *in, d6_can_frame_t *frame);
/// Unpacks a command. On an error after the id check, out->opcode and
/// out->token are still filled from the bytes present (0 if absent) so that
/// the sensor can NACK: D6_CAN_ERR_LENGTH (len != 8 or FD), D6_CAN_ERR_OPCODE,
/// D6_CAN_ERR_VALUE (argument out of range), D6_CAN_ERR_RESERVED.
/// *node (if given) is written whenever the id is a COMMAND id.
d6_can_err_t d6_can_unpack_command(const d6_can_frame_t *frame, uint8_t *node,
                                   d6_can_command_t *out);

d6_can_err_t d6_can_pack_ack(uint8_t node, const d6_can_ack_t *in, d6_can_frame_t *frame);
d6_can_err_t d6_can_unpack_ack(const d6_can_frame_t *frame, uint8_t *node, d6_can_ack_t *out);

// ---------------------------------------------------------------------------
// Any frame (host receive path)

/// A decoded frame of any type.
typedef struct {
  d6_can_msg_type_t type;
  uint8_t node;
  union {
    d6_can_vec3_t vec3;  ///< FORCE, MOMENT, POSITION, ORIENTATION
    d6_can_raw3_t raw3;  ///< RAW_A, RAW_B
    d6_can_fd_sample_t fd_sample;
    d6_can_fd_raw_t fd_raw;
    d6_can_status_t status;
    d6_can_info_t info;
    d6_can_command_t command;
    d6_can_ack_t ack;
  } u;
} d6_can_msg_t;

/// Packs any message (dispatches on msg->type).
d6_can_err_t d6_can_pack(const d6_can_msg_t *msg, d6_can_frame_t *frame);
/// Unpacks any Delta6 frame; *out is written only on D6_CAN_OK.
d6_can_err_t d6_can_unpack(const d6_can_frame_t *frame, d6_can_msg_t *out);

// ---------------------------------------------------------------------------
// Sample → frames (sensor transmit path)

/// One sensor sample at the wire scales, as the firmware computes it. The
/// values are int32 so that the codec, not the caller, clips them to int16
/// and sets D6_CAN_ST_SATURATED (and the FD saturation mask).
typedef struct {
  uint32_t seq;            ///< sample counter, +1 per sample
  uint8_t status;          ///< D6_CAN_ST_* except SATURATED (set per frame by the codec)
  int32_t force[3];        ///< Fx Fy Fz, 1 LSB = D6_CAN_FORCE_LSB_UN µN
  int32_t moment[3];       ///< Mx My Mz, 1 LSB = D6_CAN_MOMENT_LSB_NNM nN·m
  int32_t position[3];     ///< x, y, z − 0.167 m, 1 LSB = D6_CAN_POSITION_LSB_NM nm
  int32_t orientation[3];  ///< roll pitch yaw, 1 LSB = D6_CAN_ORIENTATION_LSB_NRAD nrad
  uint16_t raw[6];         ///< encoder counts 0..16383
  uint8_t raw_err;         ///< bit i: encoder i+1 invalid
} d6_can_sample_t;

/// Clips v to int16; sets *saturated (if not NULL) to true when clipped,
/// leaves it unchanged otherwise.
int16_t d6_can_sat16(int32_t v, bool *saturated);

/// Writes the frames of one sample for `content` (nonzero subset of
/// D6_CAN_CONTENT_ALL) and `layout`, in this order: classic FORCE, MOMENT,
/// POSITION, ORIENTATION, RAW_A, RAW_B (those selected); FD: FD_SAMPLE (if
/// wrench or pose), FD_RAW (if raw). Returns the number of frames written,
/// or 0 on a bad argument (NULL, node > 15, bad content/layout, raw count
/// > 16383, max_frames too small). Each frame's id, len, fd, brs and
/// data[0..len−1] are written (equal to what the typed packers produce);
/// data beyond len is not touched (receivers never read it). This is the
/// sensor's per-sample hot path: one validation, no payload clearing.
size_t d6_can_pack_sample(uint8_t node, const d6_can_sample_t *sample, uint8_t content,
                          d6_can_layout_t layout, d6_can_frame_t *frames, size_t max_frames);

// ---------------------------------------------------------------------------
// Bit budget (integers only)

/// Worst-case length of one frame in bits, including bit stuffing and the
/// 3-bit intermission, split into bits sent at the nominal rate and bits sent
/// at the data rate (FD with BRS only; 0 otherwise). Classic, 11-bit id:
/// 47 + 8n + ⌊(34 + 8n − 1)/4⌋ bits. FD: see common/can/README.md.
/// Returns false for an invalid length.
bool d6_can_frame_bits(uint8_t len, bool fd, bool brs, uint32_t *nominal_bits, uint32_t *data_bits);

/// Worst-case time on the bus of one frame, ns, at the given bit rates
/// (data_bps used only for FD with BRS). 0 for an invalid length or rate.
uint32_t d6_can_frame_time_ns(uint8_t len, bool fd, bool brs, uint32_t nominal_bps,
                              uint32_t data_bps);

/// Worst-case bus time per second of one sensor's stream of `content` at
/// `rate_hz` in `layout`, plus its heartbeat (STATUS + INFO every 100 ms),
/// in parts per million of the bus (1e6 = 100 % load), at the default bit
/// rates. 0 for a bad argument.
uint32_t d6_can_bus_load_ppm(uint32_t rate_hz, uint8_t content, d6_can_layout_t layout);

/// Largest stream rate, Hz, whose d6_can_bus_load_ppm() is ≤ max_load_ppm.
uint32_t d6_can_max_rate_hz(uint8_t content, d6_can_layout_t layout, uint32_t max_load_ppm);

#ifdef __cplusplus
}
#endif
#endif  // D6_CAN_H
