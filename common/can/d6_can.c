/// @file d6_can.c
/// The Delta6 CAN codec (see d6_can.h for the contract and the layout).
#include "can/d6_can.h"

#include <string.h>

// ---------------------------------------------------------------------------
// Little-endian field access

static void put_u16(uint8_t *p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFU);
  p[1] = (uint8_t)(v >> 8);
}

static void put_u32(uint8_t *p, uint32_t v) {
  p[0] = (uint8_t)(v & 0xFFU);
  p[1] = (uint8_t)((v >> 8) & 0xFFU);
  p[2] = (uint8_t)((v >> 16) & 0xFFU);
  p[3] = (uint8_t)(v >> 24);
}

static uint16_t get_u16(const uint8_t *p) {
  return (uint16_t)(p[0] | ((uint16_t)p[1] << 8));
}

static uint32_t get_u32(const uint8_t *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

// Two's complement without implementation-defined conversions.
static uint16_t u16_of_i16(int16_t v) {
  return v < 0 ? (uint16_t)(65536L + (long)v) : (uint16_t)v;
}

static int16_t i16_of_u16(uint16_t u) {
  return u >= 32768U ? (int16_t)((long)u - 65536L) : (int16_t)u;
}

static void put_i16(uint8_t *p, int16_t v) {
  put_u16(p, u16_of_i16(v));
}
static int16_t get_i16(const uint8_t *p) {
  return i16_of_u16(get_u16(p));
}

static bool all_zero(const uint8_t *p, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (p[i] != 0U) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------
// Identifiers and formats

const char *d6_can_err_str(d6_can_err_t err) {
  switch (err) {
    case D6_CAN_OK:
      return "ok";
    case D6_CAN_ERR_ARG:
      return "bad argument";
    case D6_CAN_ERR_ID:
      return "unknown or invalid CAN id";
    case D6_CAN_ERR_FORMAT:
      return "wrong frame format (classic/FD)";
    case D6_CAN_ERR_LENGTH:
      return "wrong frame length";
    case D6_CAN_ERR_TYPE:
      return "unexpected message type";
    case D6_CAN_ERR_OPCODE:
      return "unknown command opcode";
    case D6_CAN_ERR_RESERVED:
      return "reserved bits not zero";
    case D6_CAN_ERR_VALUE:
      return "field out of range";
  }
  return "unknown error";
}

uint8_t d6_can_msg_len(d6_can_msg_type_t type) {
  switch (type) {
    case D6_CAN_MSG_COMMAND:
    case D6_CAN_MSG_ACK:
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION:
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
    case D6_CAN_MSG_STATUS:
    case D6_CAN_MSG_INFO:
      return (uint8_t)D6_CAN_CLASSIC_LEN;
    case D6_CAN_MSG_FD_SAMPLE:
      return (uint8_t)D6_CAN_FD_SAMPLE_LEN;
    case D6_CAN_MSG_FD_RAW:
      return (uint8_t)D6_CAN_FD_RAW_LEN;
  }
  return 0U;
}

bool d6_can_msg_is_fd(d6_can_msg_type_t type) {
  return type == D6_CAN_MSG_FD_SAMPLE || type == D6_CAN_MSG_FD_RAW;
}

uint32_t d6_can_id(d6_can_msg_type_t type, uint8_t node) {
  if (node > D6_CAN_NODE_MAX || d6_can_msg_len(type) == 0U) return 0U;
  return ((uint32_t)type << 4) | (uint32_t)node;
}

// Type and node of an id, without format checks.
static d6_can_err_t split_id(uint32_t id, d6_can_msg_type_t *type, uint8_t *node) {
  if (id > D6_CAN_ID_MAX) return D6_CAN_ERR_ID;
  const d6_can_msg_type_t t = (d6_can_msg_type_t)(id >> 4);
  if (d6_can_msg_len(t) == 0U) return D6_CAN_ERR_ID;
  *type = t;
  *node = (uint8_t)(id & D6_CAN_NODE_MASK);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_classify(const d6_can_frame_t *frame, d6_can_msg_type_t *type, uint8_t *node) {
  if (frame == NULL) return D6_CAN_ERR_ARG;
  d6_can_msg_type_t t;
  uint8_t n;
  const d6_can_err_t e = split_id(frame->id, &t, &n);
  if (e != D6_CAN_OK) return e;
  if (frame->fd != d6_can_msg_is_fd(t) || (frame->brs && !frame->fd)) return D6_CAN_ERR_FORMAT;
  if (frame->len != d6_can_msg_len(t)) return D6_CAN_ERR_LENGTH;
  if (type != NULL) *type = t;
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

// Checks that the frame is exactly of type `want` (classify + type match).
static d6_can_err_t expect(const d6_can_frame_t *frame, d6_can_msg_type_t want, uint8_t *node) {
  d6_can_msg_type_t t;
  uint8_t n;
  const d6_can_err_t e = d6_can_classify(frame, &t, &n);
  if (e != D6_CAN_OK) return e;
  if (t != want) return D6_CAN_ERR_TYPE;
  *node = n;
  return D6_CAN_OK;
}

// Sets id/len/format and clears the payload.
static d6_can_err_t begin(d6_can_msg_type_t type, uint8_t node, d6_can_frame_t *frame) {
  if (frame == NULL || node > D6_CAN_NODE_MAX) return D6_CAN_ERR_ARG;
  const uint32_t id = d6_can_id(type, node);
  if (id == 0U) return D6_CAN_ERR_ARG;
  memset(frame, 0, sizeof *frame);
  frame->id = id;
  frame->len = d6_can_msg_len(type);
  frame->fd = d6_can_msg_is_fd(type);
  frame->brs = frame->fd;
  return D6_CAN_OK;
}

// Sets id/len/format of a frame the caller fills completely (data[0..len−1]);
// the stream packer's path (no payload clearing, no id lookup).
static void head(d6_can_frame_t *frame, uint32_t id, uint8_t len, bool fd) {
  frame->id = id;
  frame->len = len;
  frame->fd = fd;
  frame->brs = fd;
}

#if defined(__GNUC__)
#define D6_CAN_INLINE static inline __attribute__((always_inline))
#else
#define D6_CAN_INLINE static inline
#endif

// Three values clipped to int16, as 16-bit two's complement words: w[0] =
// v0 | v1 << 16, w[1] = v2. Returns bit i set when value i was clipped. One
// unsigned compare in the usual case (all in range).
D6_CAN_INLINE uint32_t clip3(const int32_t v[3], uint32_t w[2]) {
  const uint32_t off = 0x8000U;  // (uint32)v + 2^15 ≤ 0xFFFF  ⇔  v ∈ int16
  const uint32_t u0 = (uint32_t)v[0], u1 = (uint32_t)v[1], u2 = (uint32_t)v[2];
  if ((((u0 + off) | (u1 + off) | (u2 + off)) <= 0xFFFFU)) {
    w[0] = (u0 & 0xFFFFU) | (u1 << 16);
    w[1] = u2 & 0xFFFFU;
    return 0U;
  }
  uint32_t sat = 0U;
  uint32_t u[3];
  for (int i = 0; i < 3; ++i) {
    const int32_t x = v[i];
    const int32_t c = x < INT16_MIN ? INT16_MIN : x > INT16_MAX ? INT16_MAX : x;
    sat |= (uint32_t)(c != x) << i;
    u[i] = (uint32_t)c & 0xFFFFU;  // modulo 2^32, low 16 bits
  }
  w[0] = u[0] | (u[1] << 16);
  w[1] = u[2];
  return sat;
}

// Three values clipped to int16 into d[0..5] (little-endian). Returns the clip bits.
D6_CAN_INLINE uint32_t put_clip3(uint8_t *d, const int32_t v[3]) {
  uint32_t w[2];
  const uint32_t sat = clip3(v, w);
  put_u32(d, w[0]);
  put_u16(&d[4], (uint16_t)w[1]);
  return sat;
}

// Layout of FORCE/MOMENT/POSITION/ORIENTATION: three int16, seq, status (with
// SATURATED set when a value was clipped). Returns the clip bits.
D6_CAN_INLINE uint32_t put_vec3(uint8_t *d, const int32_t v[3], uint8_t seq, uint8_t status) {
  uint32_t w[2];
  const uint32_t sat = clip3(v, w);
  const uint32_t st = (uint32_t)status | (sat != 0U ? D6_CAN_ST_SATURATED : 0U);
  put_u32(d, w[0]);
  put_u32(&d[4], w[1] | ((uint32_t)seq << 16) | (st << 24));
  return sat;
}

#define RAW_ERR_BIT 0x4000U
#define RAW_RESERVED_BIT 0x8000U

// n raw words (count | error bit) into d[0..2n−1].
static void put_raw(uint8_t *d, const uint16_t *count, uint32_t err_mask, int n) {
  for (int i = 0; i < n; ++i) {
    put_u16(&d[2 * i], (uint16_t)(count[i] | (((err_mask >> i) & 1U) != 0U ? RAW_ERR_BIT : 0U)));
  }
}

// ---------------------------------------------------------------------------
// Stream frames

static bool is_vec3_type(d6_can_msg_type_t t) {
  return t == D6_CAN_MSG_FORCE || t == D6_CAN_MSG_MOMENT || t == D6_CAN_MSG_POSITION ||
         t == D6_CAN_MSG_ORIENTATION;
}

d6_can_err_t d6_can_pack_vec3(d6_can_msg_type_t type, uint8_t node, const d6_can_vec3_t *in,
                              d6_can_frame_t *frame) {
  if (in == NULL || !is_vec3_type(type) || (in->status & D6_CAN_ST_RESERVED) != 0U) {
    return D6_CAN_ERR_ARG;
  }
  const d6_can_err_t e = begin(type, node, frame);
  if (e != D6_CAN_OK) return e;
  const int32_t v[3] = {in->v[0], in->v[1], in->v[2]};  // int16: never clipped
  (void)put_vec3(frame->data, v, in->seq, in->status);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_vec3(const d6_can_frame_t *frame, d6_can_msg_type_t *type, uint8_t *node,
                                d6_can_vec3_t *out) {
  if (frame == NULL || type == NULL || out == NULL) return D6_CAN_ERR_ARG;
  d6_can_msg_type_t t;
  uint8_t n;
  const d6_can_err_t e = d6_can_classify(frame, &t, &n);
  if (e != D6_CAN_OK) return e;
  if (!is_vec3_type(t)) return D6_CAN_ERR_TYPE;
  if ((frame->data[7] & D6_CAN_ST_RESERVED) != 0U) return D6_CAN_ERR_RESERVED;
  for (int i = 0; i < 3; ++i) out->v[i] = get_i16(&frame->data[2 * i]);
  out->seq = frame->data[6];
  out->status = frame->data[7];
  *type = t;
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

d6_can_err_t d6_can_pack_raw3(d6_can_msg_type_t type, uint8_t node, const d6_can_raw3_t *in,
                              d6_can_frame_t *frame) {
  if (in == NULL || (type != D6_CAN_MSG_RAW_A && type != D6_CAN_MSG_RAW_B) ||
      (in->status & D6_CAN_ST_RESERVED) != 0U || (in->err_mask & ~0x07U) != 0U) {
    return D6_CAN_ERR_ARG;
  }
  for (int i = 0; i < 3; ++i) {
    if (in->count[i] > D6_CAN_RAW_COUNT_MAX) return D6_CAN_ERR_ARG;
  }
  const d6_can_err_t e = begin(type, node, frame);
  if (e != D6_CAN_OK) return e;
  put_raw(frame->data, in->count, in->err_mask, 3);
  frame->data[6] = in->seq;
  frame->data[7] = in->status;
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_raw3(const d6_can_frame_t *frame, d6_can_msg_type_t *type, uint8_t *node,
                                d6_can_raw3_t *out) {
  if (frame == NULL || type == NULL || out == NULL) return D6_CAN_ERR_ARG;
  d6_can_msg_type_t t;
  uint8_t n;
  const d6_can_err_t e = d6_can_classify(frame, &t, &n);
  if (e != D6_CAN_OK) return e;
  if (t != D6_CAN_MSG_RAW_A && t != D6_CAN_MSG_RAW_B) return D6_CAN_ERR_TYPE;
  if ((frame->data[7] & D6_CAN_ST_RESERVED) != 0U) return D6_CAN_ERR_RESERVED;
  d6_can_raw3_t r;
  r.err_mask = 0U;
  for (int i = 0; i < 3; ++i) {
    const uint16_t w = get_u16(&frame->data[2 * i]);
    if ((w & RAW_RESERVED_BIT) != 0U) return D6_CAN_ERR_RESERVED;
    r.count[i] = (uint16_t)(w & D6_CAN_RAW_COUNT_MAX);
    if ((w & RAW_ERR_BIT) != 0U) r.err_mask = (uint8_t)(r.err_mask | (1U << i));
  }
  r.seq = frame->data[6];
  r.status = frame->data[7];
  *out = r;
  *type = t;
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

#define FD_CONTENT_MASK (D6_CAN_CONTENT_WRENCH | D6_CAN_CONTENT_POSE)
#define FD_SAT_MASK 0x0FFFU

d6_can_err_t d6_can_pack_fd_sample(uint8_t node, const d6_can_fd_sample_t *in,
                                   d6_can_frame_t *frame) {
  if (in == NULL || (in->status & D6_CAN_ST_RESERVED) != 0U || in->content == 0U ||
      (in->content & ~FD_CONTENT_MASK) != 0U || (in->sat_mask & ~FD_SAT_MASK) != 0U) {
    return D6_CAN_ERR_ARG;
  }
  const d6_can_err_t e = begin(D6_CAN_MSG_FD_SAMPLE, node, frame);
  if (e != D6_CAN_OK) return e;
  // Halves that the content does not select are sent as zero.
  const bool w = (in->content & D6_CAN_CONTENT_WRENCH) != 0U;
  const bool p = (in->content & D6_CAN_CONTENT_POSE) != 0U;
  uint16_t sat = in->sat_mask;
  if (!w) sat &= (uint16_t)~0x003FU;
  if (!p) sat &= (uint16_t)~0x0FC0U;
  for (int i = 0; i < 6; ++i) {
    put_i16(&frame->data[2 * i], w ? in->wrench[i] : 0);
    put_i16(&frame->data[12 + 2 * i], p ? in->pose[i] : 0);
  }
  put_u32(&frame->data[24], in->seq);
  frame->data[28] = in->status;
  frame->data[29] = in->content;
  put_u16(&frame->data[30], sat);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_fd_sample(const d6_can_frame_t *frame, uint8_t *node,
                                     d6_can_fd_sample_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  uint8_t n;
  const d6_can_err_t e = expect(frame, D6_CAN_MSG_FD_SAMPLE, &n);
  if (e != D6_CAN_OK) return e;
  const uint8_t *d = frame->data;
  const uint8_t content = d[29];
  const uint16_t sat = get_u16(&d[30]);
  if ((d[28] & D6_CAN_ST_RESERVED) != 0U || (sat & ~FD_SAT_MASK) != 0U) {
    return D6_CAN_ERR_RESERVED;
  }
  if (content == 0U || (content & ~FD_CONTENT_MASK) != 0U) return D6_CAN_ERR_VALUE;
  if ((content & D6_CAN_CONTENT_WRENCH) == 0U && (!all_zero(&d[0], 12) || (sat & 0x003FU) != 0U)) {
    return D6_CAN_ERR_RESERVED;
  }
  if ((content & D6_CAN_CONTENT_POSE) == 0U && (!all_zero(&d[12], 12) || (sat & 0x0FC0U) != 0U)) {
    return D6_CAN_ERR_RESERVED;
  }
  for (int i = 0; i < 6; ++i) {
    out->wrench[i] = get_i16(&d[2 * i]);
    out->pose[i] = get_i16(&d[12 + 2 * i]);
  }
  out->seq = get_u32(&d[24]);
  out->status = d[28];
  out->content = content;
  out->sat_mask = sat;
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

d6_can_err_t d6_can_pack_fd_raw(uint8_t node, const d6_can_fd_raw_t *in, d6_can_frame_t *frame) {
  if (in == NULL || (in->status & D6_CAN_ST_RESERVED) != 0U || (in->err_mask & ~0x3FU) != 0U) {
    return D6_CAN_ERR_ARG;
  }
  for (int i = 0; i < 6; ++i) {
    if (in->count[i] > D6_CAN_RAW_COUNT_MAX) return D6_CAN_ERR_ARG;
  }
  const d6_can_err_t e = begin(D6_CAN_MSG_FD_RAW, node, frame);
  if (e != D6_CAN_OK) return e;
  put_raw(frame->data, in->count, in->err_mask, 6);
  put_u32(&frame->data[12], in->seq);
  frame->data[16] = in->status;
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_fd_raw(const d6_can_frame_t *frame, uint8_t *node,
                                  d6_can_fd_raw_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  uint8_t n;
  const d6_can_err_t e = expect(frame, D6_CAN_MSG_FD_RAW, &n);
  if (e != D6_CAN_OK) return e;
  const uint8_t *d = frame->data;
  if ((d[16] & D6_CAN_ST_RESERVED) != 0U || !all_zero(&d[17], 3)) return D6_CAN_ERR_RESERVED;
  d6_can_fd_raw_t r;
  r.err_mask = 0U;
  for (int i = 0; i < 6; ++i) {
    const uint16_t w = get_u16(&d[2 * i]);
    if ((w & RAW_RESERVED_BIT) != 0U) return D6_CAN_ERR_RESERVED;
    r.count[i] = (uint16_t)(w & D6_CAN_RAW_COUNT_MAX);
    if ((w & RAW_ERR_BIT) != 0U) r.err_mask = (uint8_t)(r.err_mask | (1U << i));
  }
  r.seq = get_u32(&d[12]);
  r.status = d[16];
  *out = r;
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

// ---------------------------------------------------------------------------
// Heartbeat

#define MODE_STREAMING 0x01U
#define MODE_CONTENT_SHIFT 1U
#define MODE_FD 0x10U
#define MODE_RESERVED 0xE0U
#define UPTIME_MAX_S 0xFFFFFFUL

d6_can_err_t d6_can_pack_status(uint8_t node, const d6_can_status_t *in, d6_can_frame_t *frame) {
  if (in == NULL || (in->faults & D6_CAN_FAULT_RESERVED) != 0U ||
      (in->content & ~D6_CAN_CONTENT_ALL) != 0U ||
      (in->layout != D6_CAN_LAYOUT_CLASSIC && in->layout != D6_CAN_LAYOUT_FD)) {
    return D6_CAN_ERR_ARG;
  }
  const d6_can_err_t e = begin(D6_CAN_MSG_STATUS, node, frame);
  if (e != D6_CAN_OK) return e;
  uint8_t *d = frame->data;
  put_u16(&d[0], in->faults);
  d[2] = (uint8_t)((in->streaming ? MODE_STREAMING : 0U) | (in->content << MODE_CONTENT_SHIFT) |
                   (in->layout == D6_CAN_LAYOUT_FD ? MODE_FD : 0U));
  put_u16(&d[3], in->rate_hz);
  const uint32_t up = in->uptime_s > UPTIME_MAX_S ? (uint32_t)UPTIME_MAX_S : in->uptime_s;
  d[5] = (uint8_t)(up & 0xFFU);
  d[6] = (uint8_t)((up >> 8) & 0xFFU);
  d[7] = (uint8_t)((up >> 16) & 0xFFU);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_status(const d6_can_frame_t *frame, uint8_t *node,
                                  d6_can_status_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  uint8_t n;
  const d6_can_err_t e = expect(frame, D6_CAN_MSG_STATUS, &n);
  if (e != D6_CAN_OK) return e;
  const uint8_t *d = frame->data;
  const uint16_t faults = get_u16(&d[0]);
  if ((faults & D6_CAN_FAULT_RESERVED) != 0U || (d[2] & MODE_RESERVED) != 0U) {
    return D6_CAN_ERR_RESERVED;
  }
  out->faults = faults;
  out->streaming = (d[2] & MODE_STREAMING) != 0U;
  out->content = (uint8_t)((d[2] >> MODE_CONTENT_SHIFT) & D6_CAN_CONTENT_ALL);
  out->layout = (d[2] & MODE_FD) != 0U ? D6_CAN_LAYOUT_FD : D6_CAN_LAYOUT_CLASSIC;
  out->rate_hz = get_u16(&d[3]);
  out->uptime_s = (uint32_t)d[5] | ((uint32_t)d[6] << 8) | ((uint32_t)d[7] << 16);
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

d6_can_err_t d6_can_pack_info(uint8_t node, const d6_can_info_t *in, d6_can_frame_t *frame) {
  if (in == NULL) return D6_CAN_ERR_ARG;
  const d6_can_err_t e = begin(D6_CAN_MSG_INFO, node, frame);
  if (e != D6_CAN_OK) return e;
  frame->data[0] = in->fw_major;
  frame->data[1] = in->fw_minor;
  frame->data[2] = in->fw_patch;
  frame->data[3] = in->protocol;
  put_u32(&frame->data[4], in->config_crc);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_info(const d6_can_frame_t *frame, uint8_t *node, d6_can_info_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  uint8_t n;
  const d6_can_err_t e = expect(frame, D6_CAN_MSG_INFO, &n);
  if (e != D6_CAN_OK) return e;
  out->fw_major = frame->data[0];
  out->fw_minor = frame->data[1];
  out->fw_patch = frame->data[2];
  out->protocol = frame->data[3];
  out->config_crc = get_u32(&frame->data[4]);
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

// ---------------------------------------------------------------------------
// Commands

static bool content_valid(uint8_t c) {
  return c != 0U && (c & ~D6_CAN_CONTENT_ALL) == 0U;
}

static bool opcode_known(uint8_t op) {
  return op >= (uint8_t)D6_CAN_OP_TARE && op <= (uint8_t)D6_CAN_OP_SET_NODE_ID;
}

d6_can_err_t d6_can_pack_command(uint8_t node, const d6_can_command_t *in, d6_can_frame_t *frame) {
  if (in == NULL || !opcode_known(in->opcode)) return D6_CAN_ERR_ARG;
  const bool stream = in->opcode == (uint8_t)D6_CAN_OP_SET_STREAM;
  const bool set_node = in->opcode == (uint8_t)D6_CAN_OP_SET_NODE_ID;
  if (stream) {
    if (in->rate_hz < D6_CAN_RATE_MIN_HZ || in->rate_hz > D6_CAN_RATE_MAX_HZ ||
        !content_valid(in->content) ||
        (in->layout != D6_CAN_LAYOUT_CLASSIC && in->layout != D6_CAN_LAYOUT_FD)) {
      return D6_CAN_ERR_ARG;
    }
  } else if (in->rate_hz != 0U || in->content != 0U || in->layout != D6_CAN_LAYOUT_CLASSIC) {
    return D6_CAN_ERR_ARG;
  }
  if (set_node ? in->node_id > D6_CAN_NODE_MAX : in->node_id != 0U) return D6_CAN_ERR_ARG;
  const d6_can_err_t e = begin(D6_CAN_MSG_COMMAND, node, frame);
  if (e != D6_CAN_OK) return e;
  uint8_t *d = frame->data;
  d[0] = in->opcode;
  d[1] = in->token;
  if (stream) {
    put_u16(&d[2], in->rate_hz);
    d[4] = in->content;
    d[5] = (uint8_t)in->layout;
  } else if (set_node) {
    d[2] = in->node_id;
  }
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_command(const d6_can_frame_t *frame, uint8_t *node,
                                   d6_can_command_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  d6_can_msg_type_t t;
  uint8_t n;
  d6_can_err_t e = split_id(frame->id, &t, &n);
  if (e != D6_CAN_OK) return e;
  if (t != D6_CAN_MSG_COMMAND) return D6_CAN_ERR_TYPE;
  if (node != NULL) *node = n;
  memset(out, 0, sizeof *out);
  const uint8_t len = frame->len <= 64U ? frame->len : 64U;
  const uint8_t *d = frame->data;
  if (len >= 1U) out->opcode = d[0];
  if (len >= 2U) out->token = d[1];
  if (frame->fd || frame->brs || frame->len != D6_CAN_CLASSIC_LEN) return D6_CAN_ERR_LENGTH;
  if (!opcode_known(d[0])) return D6_CAN_ERR_OPCODE;
  switch ((d6_can_opcode_t)d[0]) {
    case D6_CAN_OP_SET_STREAM: {
      if (!all_zero(&d[6], 2)) return D6_CAN_ERR_RESERVED;
      const uint16_t rate = get_u16(&d[2]);
      if (rate < D6_CAN_RATE_MIN_HZ || rate > D6_CAN_RATE_MAX_HZ || !content_valid(d[4]) ||
          d[5] > (uint8_t)D6_CAN_LAYOUT_FD) {
        return D6_CAN_ERR_VALUE;
      }
      out->rate_hz = rate;
      out->content = d[4];
      out->layout = (d6_can_layout_t)d[5];
      break;
    }
    case D6_CAN_OP_SET_NODE_ID:
      if (!all_zero(&d[3], 5)) return D6_CAN_ERR_RESERVED;
      if (d[2] > D6_CAN_NODE_MAX) return D6_CAN_ERR_VALUE;
      out->node_id = d[2];
      break;
    default:
      if (!all_zero(&d[2], 6)) return D6_CAN_ERR_RESERVED;
      break;
  }
  return D6_CAN_OK;
}

d6_can_ack_result_t d6_can_nack_for(d6_can_err_t err) {
  switch (err) {
    case D6_CAN_OK:
      return D6_CAN_ACK_OK;
    case D6_CAN_ERR_OPCODE:
      return D6_CAN_NACK_OPCODE;
    case D6_CAN_ERR_LENGTH:
    case D6_CAN_ERR_FORMAT:
      return D6_CAN_NACK_LENGTH;
    default:
      return D6_CAN_NACK_ARGUMENT;
  }
}

d6_can_err_t d6_can_pack_ack(uint8_t node, const d6_can_ack_t *in, d6_can_frame_t *frame) {
  if (in == NULL) return D6_CAN_ERR_ARG;
  const d6_can_err_t e = begin(D6_CAN_MSG_ACK, node, frame);
  if (e != D6_CAN_OK) return e;
  frame->data[0] = in->opcode;
  frame->data[1] = in->token;
  frame->data[2] = in->result;
  put_u32(&frame->data[4], in->detail);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_ack(const d6_can_frame_t *frame, uint8_t *node, d6_can_ack_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  uint8_t n;
  const d6_can_err_t e = expect(frame, D6_CAN_MSG_ACK, &n);
  if (e != D6_CAN_OK) return e;
  if (frame->data[3] != 0U) return D6_CAN_ERR_RESERVED;
  out->opcode = frame->data[0];
  out->token = frame->data[1];
  out->result = frame->data[2];
  out->detail = get_u32(&frame->data[4]);
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

// ---------------------------------------------------------------------------
// Any frame

d6_can_err_t d6_can_pack(const d6_can_msg_t *msg, d6_can_frame_t *frame) {
  if (msg == NULL) return D6_CAN_ERR_ARG;
  switch (msg->type) {
    case D6_CAN_MSG_COMMAND:
      return d6_can_pack_command(msg->node, &msg->u.command, frame);
    case D6_CAN_MSG_ACK:
      return d6_can_pack_ack(msg->node, &msg->u.ack, frame);
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION:
      return d6_can_pack_vec3(msg->type, msg->node, &msg->u.vec3, frame);
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      return d6_can_pack_raw3(msg->type, msg->node, &msg->u.raw3, frame);
    case D6_CAN_MSG_FD_SAMPLE:
      return d6_can_pack_fd_sample(msg->node, &msg->u.fd_sample, frame);
    case D6_CAN_MSG_FD_RAW:
      return d6_can_pack_fd_raw(msg->node, &msg->u.fd_raw, frame);
    case D6_CAN_MSG_STATUS:
      return d6_can_pack_status(msg->node, &msg->u.status, frame);
    case D6_CAN_MSG_INFO:
      return d6_can_pack_info(msg->node, &msg->u.info, frame);
  }
  return D6_CAN_ERR_ARG;
}

d6_can_err_t d6_can_unpack(const d6_can_frame_t *frame, d6_can_msg_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  d6_can_msg_type_t t;
  uint8_t n;
  d6_can_err_t e = d6_can_classify(frame, &t, &n);
  if (e != D6_CAN_OK) return e;
  d6_can_msg_t m;
  memset(&m, 0, sizeof m);
  m.type = t;
  switch (t) {
    case D6_CAN_MSG_COMMAND:
      e = d6_can_unpack_command(frame, &m.node, &m.u.command);
      break;
    case D6_CAN_MSG_ACK:
      e = d6_can_unpack_ack(frame, &m.node, &m.u.ack);
      break;
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION:
      e = d6_can_unpack_vec3(frame, &m.type, &m.node, &m.u.vec3);
      break;
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      e = d6_can_unpack_raw3(frame, &m.type, &m.node, &m.u.raw3);
      break;
    case D6_CAN_MSG_FD_SAMPLE:
      e = d6_can_unpack_fd_sample(frame, &m.node, &m.u.fd_sample);
      break;
    case D6_CAN_MSG_FD_RAW:
      e = d6_can_unpack_fd_raw(frame, &m.node, &m.u.fd_raw);
      break;
    case D6_CAN_MSG_STATUS:
      e = d6_can_unpack_status(frame, &m.node, &m.u.status);
      break;
    case D6_CAN_MSG_INFO:
      e = d6_can_unpack_info(frame, &m.node, &m.u.info);
      break;
    default:
      e = D6_CAN_ERR_ID;
      break;
  }
  if (e != D6_CAN_OK) return e;
  m.node = n;
  *out = m;
  return D6_CAN_OK;
}

// ---------------------------------------------------------------------------
// Sample → frames

int16_t d6_can_sat16(int32_t v, bool *saturated) {
  if (v > INT16_MAX) {
    if (saturated != NULL) *saturated = true;
    return INT16_MAX;
  }
  if (v < INT16_MIN) {
    if (saturated != NULL) *saturated = true;
    return INT16_MIN;
  }
  return (int16_t)v;
}

// The sensor's per-sample path: validates once, then writes every byte of
// each frame with the same field writers as the typed packers (put_vec3,
// put_raw, put_u32), without clearing the 64-byte payload buffers or looking
// ids up: the frames equal those of d6_can_pack_vec3/raw3/fd_sample/fd_raw
// on data[0..len−1] (bytes beyond len are left as they were).
size_t d6_can_pack_sample(uint8_t node, const d6_can_sample_t *sample, uint8_t content,
                          d6_can_layout_t layout, d6_can_frame_t *frames, size_t max_frames) {
  if (sample == NULL || frames == NULL || node > D6_CAN_NODE_MAX || !content_valid(content) ||
      (sample->raw_err & ~0x3FU) != 0U || (sample->status & D6_CAN_ST_RESERVED) != 0U) {
    return 0U;
  }
  uint32_t raw_or = 0U;
  for (int i = 0; i < 6; ++i) raw_or |= sample->raw[i];
  if (raw_or > D6_CAN_RAW_COUNT_MAX) return 0U;
  const bool want_w = (content & D6_CAN_CONTENT_WRENCH) != 0U;
  const bool want_p = (content & D6_CAN_CONTENT_POSE) != 0U;
  const bool want_r = (content & D6_CAN_CONTENT_RAW) != 0U;
  const uint8_t base = (uint8_t)(sample->status & (uint8_t)~D6_CAN_ST_SATURATED);
  size_t k = 0U;
  if (layout == D6_CAN_LAYOUT_CLASSIC) {
    const size_t need = (want_w ? 2U : 0U) + (want_p ? 2U : 0U) + (want_r ? 2U : 0U);
    if (max_frames < need) return 0U;
    const uint8_t seq = (uint8_t)(sample->seq & 0xFFU);
    if (want_w) {
      head(&frames[k], ((uint32_t)D6_CAN_MSG_FORCE << 4) | node, 8U, false);
      (void)put_vec3(frames[k++].data, sample->force, seq, base);
      head(&frames[k], ((uint32_t)D6_CAN_MSG_MOMENT << 4) | node, 8U, false);
      (void)put_vec3(frames[k++].data, sample->moment, seq, base);
    }
    if (want_p) {
      head(&frames[k], ((uint32_t)D6_CAN_MSG_POSITION << 4) | node, 8U, false);
      (void)put_vec3(frames[k++].data, sample->position, seq, base);
      head(&frames[k], ((uint32_t)D6_CAN_MSG_ORIENTATION << 4) | node, 8U, false);
      (void)put_vec3(frames[k++].data, sample->orientation, seq, base);
    }
    if (want_r) {
      for (int h = 0; h < 2; ++h) {
        d6_can_frame_t *f = &frames[k++];
        head(f, ((uint32_t)(h == 0 ? D6_CAN_MSG_RAW_A : D6_CAN_MSG_RAW_B) << 4) | node, 8U, false);
        put_raw(f->data, &sample->raw[3 * h], (uint32_t)sample->raw_err >> (3 * h), 3);
        f->data[6] = seq;
        f->data[7] = base;
      }
    }
    return k;
  }
  if (layout != D6_CAN_LAYOUT_FD) return 0U;
  const size_t need = ((want_w || want_p) ? 1U : 0U) + (want_r ? 1U : 0U);
  if (max_frames < need) return 0U;
  if (want_w || want_p) {
    d6_can_frame_t *f = &frames[k++];
    uint8_t *d = f->data;
    head(f, ((uint32_t)D6_CAN_MSG_FD_SAMPLE << 4) | node, (uint8_t)D6_CAN_FD_SAMPLE_LEN, true);
    uint32_t sat = 0U;
    if (want_w) {
      sat |= put_clip3(&d[0], sample->force);
      sat |= put_clip3(&d[6], sample->moment) << 3;
    } else {
      memset(&d[0], 0, 12U);
    }
    if (want_p) {
      sat |= put_clip3(&d[12], sample->position) << 6;
      sat |= put_clip3(&d[18], sample->orientation) << 9;
    } else {
      memset(&d[12], 0, 12U);
    }
    put_u32(&d[24], sample->seq);
    d[28] = (uint8_t)(base | (sat != 0U ? D6_CAN_ST_SATURATED : 0U));
    d[29] = (uint8_t)(content & FD_CONTENT_MASK);
    put_u16(&d[30], (uint16_t)sat);
  }
  if (want_r) {
    d6_can_frame_t *f = &frames[k++];
    head(f, ((uint32_t)D6_CAN_MSG_FD_RAW << 4) | node, (uint8_t)D6_CAN_FD_RAW_LEN, true);
    put_raw(f->data, sample->raw, sample->raw_err, 6);
    put_u32(&f->data[12], sample->seq);
    f->data[16] = base;
    f->data[17] = 0U;
    f->data[18] = 0U;
    f->data[19] = 0U;
  }
  return k;
}

// ---------------------------------------------------------------------------
// Bit budget

static bool fd_len_valid(uint8_t len) {
  return len <= 8U || len == 12U || len == 16U || len == 20U || len == 24U || len == 32U ||
         len == 48U || len == 64U;
}

bool d6_can_frame_bits(uint8_t len, bool fd, bool brs, uint32_t *nominal_bits,
                       uint32_t *data_bits) {
  if (nominal_bits == NULL || data_bits == NULL) return false;
  if (!fd) {
    if (brs || len > 8U) return false;
    // SOF, id 11, RTR, IDE, r0, DLC 4, data, CRC 15: stuffed (34 + 8n bits);
    // CRC delimiter, ACK 2, EOF 7, intermission 3: not stuffed (13 bits).
    const uint32_t stuffed = 34U + 8U * len;
    *nominal_bits = stuffed + (stuffed - 1U) / 4U + 13U;
    *data_bits = 0U;
    return true;
  }
  if (!fd_len_valid(len)) return false;
  // Arbitration: SOF, id 11, RRS, IDE, FDF, res, BRS = 17 bits (nominal).
  // Dynamic stuffing covers SOF..end of data: 22 + 8n bits; of its worst-case
  // stuff bits at most ⌊(17 − 1)/4⌋ = 4 fall in the arbitration phase.
  // Data phase: ESI, DLC 4, data, stuff count 4, CRC 17 (n ≤ 16) or 21, and
  // the fixed stuff bits of the CRC field (one per 4 bits: 6 or 7).
  // CRC delimiter, ACK 2, EOF 7, intermission 3 at nominal rate (13 bits).
  const uint32_t dyn = 22U + 8U * len;
  const uint32_t dyn_stuff = (dyn - 1U) / 4U;
  const uint32_t arb_stuff = 4U;
  const uint32_t crc = len <= 16U ? 17U : 21U;
  const uint32_t fixed_stuff = 1U + (4U + crc - 1U) / 4U;
  const uint32_t nominal = 17U + arb_stuff + 13U;
  const uint32_t data = 5U + 8U * len + (dyn_stuff - arb_stuff) + 4U + crc + fixed_stuff;
  if (brs) {
    *nominal_bits = nominal;
    *data_bits = data;
  } else {
    *nominal_bits = nominal + data;
    *data_bits = 0U;
  }
  return true;
}

uint32_t d6_can_frame_time_ns(uint8_t len, bool fd, bool brs, uint32_t nominal_bps,
                              uint32_t data_bps) {
  uint32_t nb, db;
  if (!d6_can_frame_bits(len, fd, brs, &nb, &db) || nominal_bps == 0U ||
      (db != 0U && data_bps == 0U)) {
    return 0U;
  }
  // Round up: a budget must not be optimistic.
  uint64_t t = ((uint64_t)nb * 1000000000ULL + nominal_bps - 1U) / nominal_bps;
  if (db != 0U) t += ((uint64_t)db * 1000000000ULL + data_bps - 1U) / data_bps;
  return t > UINT32_MAX ? UINT32_MAX : (uint32_t)t;
}

// Worst-case bus time of one sample's frames, and of one second of heartbeat, ns.
static bool stream_cost_ns(uint8_t content, d6_can_layout_t layout, uint64_t *per_sample_ns,
                           uint64_t *heartbeat_ns_per_s) {
  if (!content_valid(content)) return false;
  const uint64_t classic8 = d6_can_frame_time_ns(8U, false, false, D6_CAN_NOMINAL_BITRATE_BPS, 0U);
  uint64_t s = 0U;
  const bool w = (content & D6_CAN_CONTENT_WRENCH) != 0U;
  const bool p = (content & D6_CAN_CONTENT_POSE) != 0U;
  const bool r = (content & D6_CAN_CONTENT_RAW) != 0U;
  if (layout == D6_CAN_LAYOUT_CLASSIC) {
    s = classic8 * ((w ? 2U : 0U) + (p ? 2U : 0U) + (r ? 2U : 0U));
  } else if (layout == D6_CAN_LAYOUT_FD) {
    if (w || p) {
      s += d6_can_frame_time_ns((uint8_t)D6_CAN_FD_SAMPLE_LEN, true, true,
                                D6_CAN_NOMINAL_BITRATE_BPS, D6_CAN_FD_DATA_BITRATE_BPS);
    }
    if (r) {
      s += d6_can_frame_time_ns((uint8_t)D6_CAN_FD_RAW_LEN, true, true, D6_CAN_NOMINAL_BITRATE_BPS,
                                D6_CAN_FD_DATA_BITRATE_BPS);
    }
  } else {
    return false;
  }
  *per_sample_ns = s;
  *heartbeat_ns_per_s = 2U * classic8 * (1000U / D6_CAN_HEARTBEAT_PERIOD_MS);
  return true;
}

uint32_t d6_can_bus_load_ppm(uint32_t rate_hz, uint8_t content, d6_can_layout_t layout) {
  uint64_t per, hb;
  if (!stream_cost_ns(content, layout, &per, &hb)) return 0U;
  const uint64_t ns = per * rate_hz + hb;  // bus time per second
  const uint64_t ppm = (ns + 999U) / 1000U;
  return ppm > UINT32_MAX ? UINT32_MAX : (uint32_t)ppm;
}

uint32_t d6_can_max_rate_hz(uint8_t content, d6_can_layout_t layout, uint32_t max_load_ppm) {
  uint64_t per, hb;
  if (!stream_cost_ns(content, layout, &per, &hb) || per == 0U) return 0U;
  const uint64_t budget = (uint64_t)max_load_ppm * 1000U;
  if (budget <= hb) return 0U;
  uint64_t rate = (budget - hb) / per;
  // The ppm figure rounds up; step down until the published function agrees.
  while (rate > 0U && d6_can_bus_load_ppm((uint32_t)rate, content, layout) > max_load_ppm) --rate;
  return rate > UINT32_MAX ? UINT32_MAX : (uint32_t)rate;
}
