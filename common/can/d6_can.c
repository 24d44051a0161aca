/// @file d6_can.c
/// The Delta6 CAN codec (see d6_can.h for the contract and the layout).
#include "can/d6_can.h"

#include <string.h>

#if defined(__GNUC__)
#define D6_CAN_INLINE static inline __attribute__((always_inline))
#else
#define D6_CAN_INLINE static inline
#endif

// ---------------------------------------------------------------------------
// Fields, as the generated tables (d6_can_dbc.h, from proto/delta6.dbc) place
// them: Intel order, bit b of a frame is bit b % 8 of byte b / 8. With
// constant positions these inline to plain loads and stores.

// The unsigned value of bits [start, start + bits) of d (bits 1..32).
D6_CAN_INLINE uint32_t get_bits(const uint8_t *d, uint32_t start, uint32_t bits) {
  const uint32_t first = start >> 3, last = (start + bits - 1U) >> 3;
  uint64_t acc = 0U;
  for (uint32_t i = first; i <= last; ++i) acc |= (uint64_t)d[i] << (8U * (i - first));
  acc >>= (start & 7U);
  return (uint32_t)(bits >= 32U ? acc : acc & ((1ULL << bits) - 1U));
}

// Writes the low `bits` bits of v at [start, start + bits) of d; the other
// bits of partly covered bytes are kept, whole bytes are stored.
D6_CAN_INLINE void put_bits(uint8_t *d, uint32_t start, uint32_t bits, uint32_t v) {
  const uint32_t sh = start & 7U, first = start >> 3, last = (start + bits - 1U) >> 3;
  const uint64_t mask = (bits >= 32U ? 0xFFFFFFFFULL : ((1ULL << bits) - 1U)) << sh;
  const uint64_t val = ((uint64_t)v << sh) & mask;
  for (uint32_t i = first; i <= last; ++i) {
    const uint32_t k = 8U * (i - first);
    const uint8_t m = (uint8_t)(mask >> k);
    d[i] = (uint8_t)((m == 0xFFU ? 0U : ((uint32_t)d[i] & ~(uint32_t)m)) | (uint32_t)(uint8_t)(val >> k));
  }
}

// The signed value of a `bits`-wide two's complement field (bits < 32)
// without implementation-defined conversions.
D6_CAN_INLINE int32_t sext(uint32_t u, uint32_t bits) {
  const uint32_t sign = 1U << (bits - 1U);
  return (u & sign) != 0U ? (int32_t)((int64_t)u - ((int64_t)1 << bits)) : (int32_t)u;
}

// F names a signal of the generated tables: D6DBC_<F>_START, D6DBC_<F>_BITS.
#define GET(d, F) get_bits((d), D6DBC_##F##_START, D6DBC_##F##_BITS)
#define PUT(d, F, v) put_bits((d), D6DBC_##F##_START, D6DBC_##F##_BITS, (uint32_t)(v))
#define GET_S(d, F) sext(GET(d, F), D6DBC_##F##_BITS)
// The status byte of a stream frame: bits Saturated..StatusReserved of M.
#define GET_ST(d, M) get_bits((d), D6DBC_##M##_SATURATED_START, 8U)
#define PUT_ST(d, M, v) put_bits((d), D6DBC_##M##_SATURATED_START, 8U, (uint32_t)(v))

// What the codec assumes of the DBC, checked when it is compiled (C99: an
// array of negative size is an error that names the check).
#define D6_CAN_CHECK(name, cond) typedef char d6_can_check_##name[(cond) ? 1 : -1]
#define STATUS_BYTE_CHECK(M)                                                                     \
  D6_CAN_CHECK(M##_status_byte, D6DBC_##M##_STATUS_RESERVED_START + D6DBC_##M##_STATUS_RESERVED_BITS == \
                                    D6DBC_##M##_SATURATED_START + 8U &&                            \
                                D6DBC_##M##_NOT_ZEROED_START < D6DBC_##M##_STATUS_RESERVED_START)
STATUS_BYTE_CHECK(FORCE);
STATUS_BYTE_CHECK(RAW_A);
STATUS_BYTE_CHECK(FD_SAMPLE);
STATUS_BYTE_CHECK(FD_RAW);
D6_CAN_CHECK(stream_status_bits_alike, D6DBC_FORCE_NOT_ZEROED_START - D6DBC_FORCE_SATURATED_START ==
                                           D6DBC_FD_SAMPLE_NOT_ZEROED_START - D6DBC_FD_SAMPLE_SATURATED_START &&
                                       D6DBC_RAW_A_NOT_ZEROED_START - D6DBC_RAW_A_SATURATED_START ==
                                           D6DBC_FD_RAW_NOT_ZEROED_START - D6DBC_FD_RAW_SATURATED_START);
D6_CAN_CHECK(fault_word, D6DBC_STATUS_FAULT_RESERVED_START + D6DBC_STATUS_FAULT_RESERVED_BITS ==
                             D6DBC_STATUS_FAULT_ENCODER_START + 16U);
D6_CAN_CHECK(vec3_int16, D6DBC_FORCE_FX_BITS == 16U && D6DBC_FORCE_FX_SIGNED && D6DBC_FD_SAMPLE_FX_BITS == 16U);
D6_CAN_CHECK(classic_len, D6DBC_COMMAND_LEN == D6_CAN_CLASSIC_LEN && D6DBC_FORCE_LEN == D6_CAN_CLASSIC_LEN);
D6_CAN_CHECK(rate_fits, D6DBC_COMMAND_RATE_HZ_MAX <= 65535L && D6DBC_STATUS_RATE_HZ_BITS == 16U);

// One raw encoder word: count, error bit, reserved bit (checked to be
// contiguous: the codec moves count | err << BITS as one field).
#define RAW_WORD_CHECK(M, E)                                                                    \
  D6_CAN_CHECK(M##_##E##_word, D6DBC_##M##_##E##_ERR_START == D6DBC_##M##_##E##_COUNT_START + D6DBC_##M##_##E##_COUNT_BITS && \
                                   D6DBC_##M##_##E##_RESERVED_START == D6DBC_##M##_##E##_ERR_START + 1U)
RAW_WORD_CHECK(RAW_A, ENC1);
RAW_WORD_CHECK(RAW_A, ENC2);
RAW_WORD_CHECK(RAW_A, ENC3);
RAW_WORD_CHECK(RAW_B, ENC4);
RAW_WORD_CHECK(FD_RAW, ENC1);
RAW_WORD_CHECK(FD_RAW, ENC6);

// The first n ≤ 8 bytes as a little-endian 64-bit word.
static uint64_t get_u64_le(const uint8_t *p, size_t n) {
  uint64_t v = 0U;
  for (size_t i = 0; i < n; ++i) v |= (uint64_t)p[i] << (8U * i);
  return v;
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
      return (uint8_t)D6DBC_COMMAND_LEN;
    case D6_CAN_MSG_ACK:
      return (uint8_t)D6DBC_ACK_LEN;
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION:
      return (uint8_t)D6DBC_FORCE_LEN;  // one layout (gen_dbc.py checks)
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      return (uint8_t)D6DBC_RAW_A_LEN;
    case D6_CAN_MSG_STATUS:
      return (uint8_t)D6DBC_STATUS_LEN;
    case D6_CAN_MSG_INFO:
      return (uint8_t)D6DBC_INFO_LEN;
    case D6_CAN_MSG_FD_SAMPLE:
      return (uint8_t)D6DBC_FD_SAMPLE_LEN;
    case D6_CAN_MSG_FD_RAW:
      return (uint8_t)D6DBC_FD_RAW_LEN;
  }
  return 0U;
}

bool d6_can_msg_is_fd(d6_can_msg_type_t type) {
  switch (type) {
    case D6_CAN_MSG_COMMAND:
      return D6DBC_COMMAND_FD != 0;
    case D6_CAN_MSG_ACK:
      return D6DBC_ACK_FD != 0;
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION:
      return D6DBC_FORCE_FD != 0;
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      return D6DBC_RAW_A_FD != 0;
    case D6_CAN_MSG_STATUS:
      return D6DBC_STATUS_FD != 0;
    case D6_CAN_MSG_INFO:
      return D6DBC_INFO_FD != 0;
    case D6_CAN_MSG_FD_SAMPLE:
      return D6DBC_FD_SAMPLE_FD != 0;
    case D6_CAN_MSG_FD_RAW:
      return D6DBC_FD_RAW_FD != 0;
  }
  return false;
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

// Three values clipped to int16, as 16-bit two's complement words u[0..2].
// Returns bit i set when value i was clipped. One unsigned compare in the
// usual case (all in range).
D6_CAN_INLINE uint32_t clip3(const int32_t v[3], uint32_t u[3]) {
  const uint32_t off = 0x8000U;  // (uint32)v + 2^15 ≤ 0xFFFF  ⇔  v ∈ int16
  const uint32_t u0 = (uint32_t)v[0], u1 = (uint32_t)v[1], u2 = (uint32_t)v[2];
  if ((((u0 + off) | (u1 + off) | (u2 + off)) <= 0xFFFFU)) {
    u[0] = u0 & 0xFFFFU;
    u[1] = u1 & 0xFFFFU;
    u[2] = u2 & 0xFFFFU;
    return 0U;
  }
  uint32_t sat = 0U;
  for (int i = 0; i < 3; ++i) {
    const int32_t x = v[i];
    const int32_t c = x < INT16_MIN ? INT16_MIN : x > INT16_MAX ? INT16_MAX : x;
    sat |= (uint32_t)(c != x) << i;
    u[i] = (uint32_t)c & 0xFFFFU;  // modulo 2^32, low 16 bits
  }
  return sat;
}

// The vec3 frames (FORCE layout for all four: gen_dbc.py checks they agree):
// three int16 clipped, seq, status (with SATURATED set when a value was
// clipped). Returns the clip bits.
D6_CAN_INLINE uint32_t put_vec3(uint8_t *d, const int32_t v[3], uint8_t seq, uint8_t status) {
  uint32_t u[3];
  const uint32_t sat = clip3(v, u);
  PUT(d, FORCE_FX, u[0]);
  PUT(d, FORCE_FY, u[1]);
  PUT(d, FORCE_FZ, u[2]);
  PUT(d, FORCE_SEQ, seq);
  PUT_ST(d, FORCE, (uint32_t)status | (sat != 0U ? D6_CAN_ST_SATURATED : 0U));
  return sat;
}

// Wrench (i = 0) or pose (i = 1) half of FD_SAMPLE: six int16.
D6_CAN_INLINE uint32_t put_fd_half(uint8_t *d, int half, const int32_t a[3], const int32_t b[3]) {
  uint32_t u[3], w[3];
  const uint32_t sat = clip3(a, u) | (clip3(b, w) << 3);
  if (half == 0) {
    PUT(d, FD_SAMPLE_FX, u[0]);
    PUT(d, FD_SAMPLE_FY, u[1]);
    PUT(d, FD_SAMPLE_FZ, u[2]);
    PUT(d, FD_SAMPLE_MX, w[0]);
    PUT(d, FD_SAMPLE_MY, w[1]);
    PUT(d, FD_SAMPLE_MZ, w[2]);
  } else {
    PUT(d, FD_SAMPLE_X, u[0]);
    PUT(d, FD_SAMPLE_Y, u[1]);
    PUT(d, FD_SAMPLE_Z, u[2]);
    PUT(d, FD_SAMPLE_ROLL, w[0]);
    PUT(d, FD_SAMPLE_PITCH, w[1]);
    PUT(d, FD_SAMPLE_YAW, w[2]);
  }
  return sat;
}

#define RAW_ERR_BIT(M, E) (1U << D6DBC_##M##_##E##_COUNT_BITS)
#define RAW_RESERVED_BIT(M, E) (2U << D6DBC_##M##_##E##_COUNT_BITS)
#define RAW_COUNT_MASK(M, E) ((1U << D6DBC_##M##_##E##_COUNT_BITS) - 1U)
// Encoder E of message M: count | error bit (bit i of err_mask), reserved 0.
#define PUT_RAW(d, M, E, count, err_mask, i)                                                       \
  put_bits((d), D6DBC_##M##_##E##_COUNT_START, D6DBC_##M##_##E##_COUNT_BITS + 2U,               \
           (uint32_t)(count) | ((((uint32_t)(err_mask) >> (i)) & 1U) != 0U ? RAW_ERR_BIT(M, E) : 0U))
// Reads encoder E into count[i] / bit i of *err; false when its reserved bit is set.
#define GET_RAW(d, M, E, count, err, i)                                                             \
  get_raw(get_bits((d), D6DBC_##M##_##E##_COUNT_START, D6DBC_##M##_##E##_COUNT_BITS + 2U),       \
          D6DBC_##M##_##E##_COUNT_BITS, &(count)[i], (err), (i))

static bool get_raw(uint32_t w, uint32_t count_bits, uint16_t *count, uint8_t *err, int i) {
  if ((w & (2U << count_bits)) != 0U) return false;
  *count = (uint16_t)(w & ((1U << count_bits) - 1U));
  if ((w & (1U << count_bits)) != 0U) *err = (uint8_t)(*err | (1U << i));
  return true;
}

// RAW_A (encoders 1..3; RAW_B has the same layout: gen_dbc.py checks).
static void put_raw3(uint8_t *d, const uint16_t *count, uint32_t err_mask) {
  PUT_RAW(d, RAW_A, ENC1, count[0], err_mask, 0);
  PUT_RAW(d, RAW_A, ENC2, count[1], err_mask, 1);
  PUT_RAW(d, RAW_A, ENC3, count[2], err_mask, 2);
}

static void put_raw6(uint8_t *d, const uint16_t *count, uint32_t err_mask) {
  PUT_RAW(d, FD_RAW, ENC1, count[0], err_mask, 0);
  PUT_RAW(d, FD_RAW, ENC2, count[1], err_mask, 1);
  PUT_RAW(d, FD_RAW, ENC3, count[2], err_mask, 2);
  PUT_RAW(d, FD_RAW, ENC4, count[3], err_mask, 3);
  PUT_RAW(d, FD_RAW, ENC5, count[4], err_mask, 4);
  PUT_RAW(d, FD_RAW, ENC6, count[5], err_mask, 5);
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
  const uint8_t *d = frame->data;
  const uint32_t st = GET_ST(d, FORCE);
  if ((st & D6_CAN_ST_RESERVED) != 0U) return D6_CAN_ERR_RESERVED;
  out->v[0] = (int16_t)GET_S(d, FORCE_FX);
  out->v[1] = (int16_t)GET_S(d, FORCE_FY);
  out->v[2] = (int16_t)GET_S(d, FORCE_FZ);
  out->seq = (uint8_t)GET(d, FORCE_SEQ);
  out->status = (uint8_t)st;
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
  put_raw3(frame->data, in->count, in->err_mask);
  PUT(frame->data, RAW_A_SEQ, in->seq);
  PUT_ST(frame->data, RAW_A, in->status);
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
  const uint8_t *d = frame->data;
  const uint32_t st = GET_ST(d, RAW_A);
  if ((st & D6_CAN_ST_RESERVED) != 0U) return D6_CAN_ERR_RESERVED;
  d6_can_raw3_t r;
  r.err_mask = 0U;
  if (!GET_RAW(d, RAW_A, ENC1, r.count, &r.err_mask, 0) || !GET_RAW(d, RAW_A, ENC2, r.count, &r.err_mask, 1) ||
      !GET_RAW(d, RAW_A, ENC3, r.count, &r.err_mask, 2)) {
    return D6_CAN_ERR_RESERVED;
  }
  r.seq = (uint8_t)GET(d, RAW_A_SEQ);
  r.status = (uint8_t)st;
  *out = r;
  *type = t;
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

#define FD_CONTENT_MASK (D6_CAN_CONTENT_WRENCH | D6_CAN_CONTENT_POSE)
#define FD_SAT_MASK 0x0FFFU
D6_CAN_CHECK(fd_sat_mask, D6DBC_FD_SAMPLE_SAT_MASK_MAX == (long)FD_SAT_MASK);

// The wrench (FD_SAMPLE bits of Fx..Mz) and pose (X..Yaw) halves, for the
// all-zero checks of a half the content does not select.
static bool fd_half_zero(const uint8_t *d, int half) {
  if (half == 0) {
    return (GET(d, FD_SAMPLE_FX) | GET(d, FD_SAMPLE_FY) | GET(d, FD_SAMPLE_FZ) | GET(d, FD_SAMPLE_MX) |
            GET(d, FD_SAMPLE_MY) | GET(d, FD_SAMPLE_MZ)) == 0U;
  }
  return (GET(d, FD_SAMPLE_X) | GET(d, FD_SAMPLE_Y) | GET(d, FD_SAMPLE_Z) | GET(d, FD_SAMPLE_ROLL) |
          GET(d, FD_SAMPLE_PITCH) | GET(d, FD_SAMPLE_YAW)) == 0U;
}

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
  uint8_t *d = frame->data;
  if (w) {
    const int32_t f[3] = {in->wrench[0], in->wrench[1], in->wrench[2]};
    const int32_t m[3] = {in->wrench[3], in->wrench[4], in->wrench[5]};
    (void)put_fd_half(d, 0, f, m);
  }
  if (p) {
    const int32_t x[3] = {in->pose[0], in->pose[1], in->pose[2]};
    const int32_t r[3] = {in->pose[3], in->pose[4], in->pose[5]};
    (void)put_fd_half(d, 1, x, r);
  }
  PUT(d, FD_SAMPLE_SEQ, in->seq);
  PUT_ST(d, FD_SAMPLE, in->status);
  PUT(d, FD_SAMPLE_CONTENT, in->content);
  PUT(d, FD_SAMPLE_SAT_MASK, sat);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_fd_sample(const d6_can_frame_t *frame, uint8_t *node,
                                     d6_can_fd_sample_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  uint8_t n;
  const d6_can_err_t e = expect(frame, D6_CAN_MSG_FD_SAMPLE, &n);
  if (e != D6_CAN_OK) return e;
  const uint8_t *d = frame->data;
  const uint32_t content = GET(d, FD_SAMPLE_CONTENT);
  const uint32_t sat = GET(d, FD_SAMPLE_SAT_MASK);
  const uint32_t st = GET_ST(d, FD_SAMPLE);
  if ((st & D6_CAN_ST_RESERVED) != 0U || (sat & ~FD_SAT_MASK) != 0U) return D6_CAN_ERR_RESERVED;
  if (content == 0U || (content & ~FD_CONTENT_MASK) != 0U) return D6_CAN_ERR_VALUE;
  if ((content & D6_CAN_CONTENT_WRENCH) == 0U && (!fd_half_zero(d, 0) || (sat & 0x003FU) != 0U)) {
    return D6_CAN_ERR_RESERVED;
  }
  if ((content & D6_CAN_CONTENT_POSE) == 0U && (!fd_half_zero(d, 1) || (sat & 0x0FC0U) != 0U)) {
    return D6_CAN_ERR_RESERVED;
  }
  out->wrench[0] = (int16_t)GET_S(d, FD_SAMPLE_FX);
  out->wrench[1] = (int16_t)GET_S(d, FD_SAMPLE_FY);
  out->wrench[2] = (int16_t)GET_S(d, FD_SAMPLE_FZ);
  out->wrench[3] = (int16_t)GET_S(d, FD_SAMPLE_MX);
  out->wrench[4] = (int16_t)GET_S(d, FD_SAMPLE_MY);
  out->wrench[5] = (int16_t)GET_S(d, FD_SAMPLE_MZ);
  out->pose[0] = (int16_t)GET_S(d, FD_SAMPLE_X);
  out->pose[1] = (int16_t)GET_S(d, FD_SAMPLE_Y);
  out->pose[2] = (int16_t)GET_S(d, FD_SAMPLE_Z);
  out->pose[3] = (int16_t)GET_S(d, FD_SAMPLE_ROLL);
  out->pose[4] = (int16_t)GET_S(d, FD_SAMPLE_PITCH);
  out->pose[5] = (int16_t)GET_S(d, FD_SAMPLE_YAW);
  out->seq = GET(d, FD_SAMPLE_SEQ);
  out->status = (uint8_t)st;
  out->content = (uint8_t)content;
  out->sat_mask = (uint16_t)sat;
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
  put_raw6(frame->data, in->count, in->err_mask);
  PUT(frame->data, FD_RAW_SEQ, in->seq);
  PUT_ST(frame->data, FD_RAW, in->status);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_fd_raw(const d6_can_frame_t *frame, uint8_t *node,
                                  d6_can_fd_raw_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  uint8_t n;
  const d6_can_err_t e = expect(frame, D6_CAN_MSG_FD_RAW, &n);
  if (e != D6_CAN_OK) return e;
  const uint8_t *d = frame->data;
  const uint32_t st = GET_ST(d, FD_RAW);
  if ((st & D6_CAN_ST_RESERVED) != 0U || GET(d, FD_RAW_FD_RAW_RESERVED) != 0U) return D6_CAN_ERR_RESERVED;
  d6_can_fd_raw_t r;
  r.err_mask = 0U;
  if (!GET_RAW(d, FD_RAW, ENC1, r.count, &r.err_mask, 0) || !GET_RAW(d, FD_RAW, ENC2, r.count, &r.err_mask, 1) ||
      !GET_RAW(d, FD_RAW, ENC3, r.count, &r.err_mask, 2) || !GET_RAW(d, FD_RAW, ENC4, r.count, &r.err_mask, 3) ||
      !GET_RAW(d, FD_RAW, ENC5, r.count, &r.err_mask, 4) || !GET_RAW(d, FD_RAW, ENC6, r.count, &r.err_mask, 5)) {
    return D6_CAN_ERR_RESERVED;
  }
  r.seq = GET(d, FD_RAW_SEQ);
  r.status = (uint8_t)st;
  *out = r;
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

// ---------------------------------------------------------------------------
// Heartbeat

#define UPTIME_MAX_S ((1UL << D6DBC_STATUS_UPTIME_S_BITS) - 1UL)

d6_can_err_t d6_can_pack_status(uint8_t node, const d6_can_status_t *in, d6_can_frame_t *frame) {
  if (in == NULL || (in->faults & D6_CAN_FAULT_RESERVED) != 0U ||
      (in->content & ~D6_CAN_CONTENT_ALL) != 0U ||
      (in->layout != D6_CAN_LAYOUT_CLASSIC && in->layout != D6_CAN_LAYOUT_FD)) {
    return D6_CAN_ERR_ARG;
  }
  const d6_can_err_t e = begin(D6_CAN_MSG_STATUS, node, frame);
  if (e != D6_CAN_OK) return e;
  uint8_t *d = frame->data;
  put_bits(d, D6DBC_STATUS_FAULT_ENCODER_START, 16U, in->faults);
  PUT(d, STATUS_STREAMING, in->streaming ? 1U : 0U);
  PUT(d, STATUS_CONTENT, in->content);
  PUT(d, STATUS_LAYOUT_FD, in->layout == D6_CAN_LAYOUT_FD ? 1U : 0U);
  PUT(d, STATUS_RATE_HZ, in->rate_hz);
  PUT(d, STATUS_UPTIME_S, in->uptime_s > UPTIME_MAX_S ? (uint32_t)UPTIME_MAX_S : in->uptime_s);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_status(const d6_can_frame_t *frame, uint8_t *node,
                                  d6_can_status_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  uint8_t n;
  const d6_can_err_t e = expect(frame, D6_CAN_MSG_STATUS, &n);
  if (e != D6_CAN_OK) return e;
  const uint8_t *d = frame->data;
  const uint32_t faults = get_bits(d, D6DBC_STATUS_FAULT_ENCODER_START, 16U);
  if ((faults & D6_CAN_FAULT_RESERVED) != 0U || GET(d, STATUS_MODE_RESERVED) != 0U) {
    return D6_CAN_ERR_RESERVED;
  }
  out->faults = (uint16_t)faults;
  out->streaming = GET(d, STATUS_STREAMING) != 0U;
  out->content = (uint8_t)GET(d, STATUS_CONTENT);
  out->layout = GET(d, STATUS_LAYOUT_FD) != 0U ? D6_CAN_LAYOUT_FD : D6_CAN_LAYOUT_CLASSIC;
  out->rate_hz = (uint16_t)GET(d, STATUS_RATE_HZ);
  out->uptime_s = GET(d, STATUS_UPTIME_S);
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

d6_can_err_t d6_can_pack_info(uint8_t node, const d6_can_info_t *in, d6_can_frame_t *frame) {
  if (in == NULL) return D6_CAN_ERR_ARG;
  const d6_can_err_t e = begin(D6_CAN_MSG_INFO, node, frame);
  if (e != D6_CAN_OK) return e;
  uint8_t *d = frame->data;
  PUT(d, INFO_FW_MAJOR, in->fw_major);
  PUT(d, INFO_FW_MINOR, in->fw_minor);
  PUT(d, INFO_FW_PATCH, in->fw_patch);
  PUT(d, INFO_PROTOCOL_VERSION, in->protocol);
  PUT(d, INFO_CONFIG_CRC, in->config_crc);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_info(const d6_can_frame_t *frame, uint8_t *node, d6_can_info_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  uint8_t n;
  const d6_can_err_t e = expect(frame, D6_CAN_MSG_INFO, &n);
  if (e != D6_CAN_OK) return e;
  const uint8_t *d = frame->data;
  out->fw_major = (uint8_t)GET(d, INFO_FW_MAJOR);
  out->fw_minor = (uint8_t)GET(d, INFO_FW_MINOR);
  out->fw_patch = (uint8_t)GET(d, INFO_FW_PATCH);
  out->protocol = (uint8_t)GET(d, INFO_PROTOCOL_VERSION);
  out->config_crc = GET(d, INFO_CONFIG_CRC);
  if (node != NULL) *node = n;
  return D6_CAN_OK;
}

// ---------------------------------------------------------------------------
// Commands

static bool content_valid(uint32_t c) {
  return c != 0U && (c & ~D6_CAN_CONTENT_ALL) == 0U;
}

static bool opcode_known(uint32_t op) {
  return op < 32U && ((D6DBC_COMMAND_OPCODE_VALID_MASK >> op) & 1U) != 0U;
}

// The bits an opcode's arguments use (the DBC's multiplexer branches).
static uint64_t command_used_bits(uint32_t op) {
  switch (op) {
    case D6_CAN_OP_SET_STREAM:
      return D6DBC_COMMAND_MUX_4_USED;
    case D6_CAN_OP_SET_NODE_ID:
      return D6DBC_COMMAND_MUX_9_USED;
    default:
      return D6DBC_COMMAND_MUX_NONE_USED;
  }
}
D6_CAN_CHECK(mux_set_stream, D6_CAN_OP_SET_STREAM == 4 && D6_CAN_OP_SET_NODE_ID == 9);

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
  PUT(d, COMMAND_OPCODE, in->opcode);
  PUT(d, COMMAND_TOKEN, in->token);
  if (stream) {
    PUT(d, COMMAND_RATE_HZ, in->rate_hz);
    PUT(d, COMMAND_CONTENT, in->content);
    PUT(d, COMMAND_LAYOUT, (uint32_t)in->layout);
  } else if (set_node) {
    PUT(d, COMMAND_NEW_NODE_ID, in->node_id);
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
  // Opcode and token from the bytes present, for the NACK of a short frame.
  if (len * 8U >= D6DBC_COMMAND_OPCODE_START + D6DBC_COMMAND_OPCODE_BITS) out->opcode = (uint8_t)GET(d, COMMAND_OPCODE);
  if (len * 8U >= D6DBC_COMMAND_TOKEN_START + D6DBC_COMMAND_TOKEN_BITS) out->token = (uint8_t)GET(d, COMMAND_TOKEN);
  if (frame->fd || frame->brs || frame->len != D6_CAN_CLASSIC_LEN) return D6_CAN_ERR_LENGTH;
  const uint32_t op = GET(d, COMMAND_OPCODE);
  if (!opcode_known(op)) return D6_CAN_ERR_OPCODE;
  if ((get_u64_le(d, D6_CAN_CLASSIC_LEN) & ~command_used_bits(op)) != 0U) return D6_CAN_ERR_RESERVED;
  switch ((d6_can_opcode_t)op) {
    case D6_CAN_OP_SET_STREAM: {
      const uint32_t rate = GET(d, COMMAND_RATE_HZ), content = GET(d, COMMAND_CONTENT);
      const uint32_t layout = GET(d, COMMAND_LAYOUT);
      if (rate < D6_CAN_RATE_MIN_HZ || rate > D6_CAN_RATE_MAX_HZ || !content_valid(content) ||
          layout > (uint32_t)D6_CAN_LAYOUT_FD) {
        return D6_CAN_ERR_VALUE;
      }
      out->rate_hz = (uint16_t)rate;
      out->content = (uint8_t)content;
      out->layout = (d6_can_layout_t)layout;
      break;
    }
    case D6_CAN_OP_SET_NODE_ID: {
      const uint32_t id = GET(d, COMMAND_NEW_NODE_ID);
      if (id > D6_CAN_NODE_MAX) return D6_CAN_ERR_VALUE;
      out->node_id = (uint8_t)id;
      break;
    }
    default:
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
  uint8_t *d = frame->data;
  PUT(d, ACK_ACK_OPCODE, in->opcode);
  PUT(d, ACK_ACK_TOKEN, in->token);
  PUT(d, ACK_RESULT, in->result);
  PUT(d, ACK_DETAIL, in->detail);
  return D6_CAN_OK;
}

d6_can_err_t d6_can_unpack_ack(const d6_can_frame_t *frame, uint8_t *node, d6_can_ack_t *out) {
  if (frame == NULL || out == NULL) return D6_CAN_ERR_ARG;
  uint8_t n;
  const d6_can_err_t e = expect(frame, D6_CAN_MSG_ACK, &n);
  if (e != D6_CAN_OK) return e;
  const uint8_t *d = frame->data;
  if (GET(d, ACK_ACK_RESERVED) != 0U) return D6_CAN_ERR_RESERVED;
  out->opcode = (uint8_t)GET(d, ACK_ACK_OPCODE);
  out->token = (uint8_t)GET(d, ACK_ACK_TOKEN);
  out->result = (uint8_t)GET(d, ACK_RESULT);
  out->detail = GET(d, ACK_DETAIL);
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
// put_fd_half, put_raw3/6, PUT at the DBC's positions), without clearing the 64-byte payload buffers or looking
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
      head(&frames[k], ((uint32_t)D6_CAN_MSG_FORCE << 4) | node, (uint8_t)D6DBC_FORCE_LEN, false);
      (void)put_vec3(frames[k++].data, sample->force, seq, base);
      head(&frames[k], ((uint32_t)D6_CAN_MSG_MOMENT << 4) | node, (uint8_t)D6DBC_FORCE_LEN, false);
      (void)put_vec3(frames[k++].data, sample->moment, seq, base);
    }
    if (want_p) {
      head(&frames[k], ((uint32_t)D6_CAN_MSG_POSITION << 4) | node, (uint8_t)D6DBC_FORCE_LEN, false);
      (void)put_vec3(frames[k++].data, sample->position, seq, base);
      head(&frames[k], ((uint32_t)D6_CAN_MSG_ORIENTATION << 4) | node, (uint8_t)D6DBC_FORCE_LEN, false);
      (void)put_vec3(frames[k++].data, sample->orientation, seq, base);
    }
    if (want_r) {
      for (int h = 0; h < 2; ++h) {
        d6_can_frame_t *f = &frames[k++];
        head(f, ((uint32_t)(h == 0 ? D6_CAN_MSG_RAW_A : D6_CAN_MSG_RAW_B) << 4) | node, (uint8_t)D6DBC_RAW_A_LEN,
             false);
        put_raw3(f->data, &sample->raw[3 * h], (uint32_t)sample->raw_err >> (3 * h));
        PUT(f->data, RAW_A_SEQ, seq);
        PUT_ST(f->data, RAW_A, base);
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
    // Every bit of the frame is a signal: the unselected half is written as zero.
    static const int32_t zero3[3] = {0, 0, 0};
    const uint32_t sat = (want_w ? put_fd_half(d, 0, sample->force, sample->moment) : put_fd_half(d, 0, zero3, zero3)) |
                         ((want_p ? put_fd_half(d, 1, sample->position, sample->orientation)
                                  : put_fd_half(d, 1, zero3, zero3))
                          << 6);
    PUT(d, FD_SAMPLE_SEQ, sample->seq);
    PUT_ST(d, FD_SAMPLE, base | (sat != 0U ? D6_CAN_ST_SATURATED : 0U));
    PUT(d, FD_SAMPLE_CONTENT, content & FD_CONTENT_MASK);
    PUT(d, FD_SAMPLE_SAT_MASK, sat);
  }
  if (want_r) {
    d6_can_frame_t *f = &frames[k++];
    head(f, ((uint32_t)D6_CAN_MSG_FD_RAW << 4) | node, (uint8_t)D6_CAN_FD_RAW_LEN, true);
    put_raw6(f->data, sample->raw, sample->raw_err);
    PUT(f->data, FD_RAW_SEQ, sample->seq);
    PUT_ST(f->data, FD_RAW, base);
    PUT(f->data, FD_RAW_FD_RAW_RESERVED, 0U);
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
