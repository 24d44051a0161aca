/// @file fuzz_can.c
/// Fuzz target: the CAN codec (common/can), classic and FD layouts.
/// Byte 0 picks the path:
///   even: the bytes are one received frame (flags, id, len, data). Whatever
///         the frame, unpack never reads past len; an accepted frame is a
///         Delta6 message whose classify() agrees, and packing the decoded
///         message gives the same id, format, length and data bytes.
///   odd:  the bytes are one sensor sample (any values, content, layout);
///         pack_sample's frames all unpack, carry the sample's sequence,
///         and clip (with the saturation flag) exactly the values out of int16.
#include <math.h>

#include "can/d6_can.h"
#include "can/d6_can_phys.h"
#include "fuzz.h"

static void frame_path(d6_fuzz_in_t *in) {
  d6_can_frame_t f;
  memset(&f, 0, sizeof f);
  const uint8_t flags = d6_fuzz_u8(in);
  f.fd = (flags & 1u) != 0;
  f.brs = (flags & 2u) != 0;
  f.id = d6_fuzz_u16(in);
  if (flags & 4u) f.id &= D6_CAN_ID_MAX;
  f.len = d6_fuzz_u8(in);
  if (flags & 8u) f.len = (uint8_t)(f.len % 65u);
  d6_fuzz_take(in, f.data, sizeof f.data);
  /* Bytes beyond len must not matter: poison them and compare. */
  d6_can_frame_t g = f;
  for (unsigned i = g.len; i < sizeof g.data; ++i) g.data[i] ^= 0xA5u;
  d6_can_msg_t m, m2;
  const d6_can_err_t e = d6_can_unpack(&f, &m);
  const d6_can_err_t e2 = d6_can_unpack(&g, &m2);
  D6_FUZZ_CHECK(e == e2);
  if (e != D6_CAN_OK) return;
  D6_FUZZ_CHECK(f.id <= D6_CAN_ID_MAX && f.len <= 64u);
  d6_can_msg_type_t type;
  uint8_t node;
  D6_FUZZ_CHECK(d6_can_classify(&f, &type, &node) == D6_CAN_OK);
  D6_FUZZ_CHECK(type == m.type && node == m.node && node <= D6_CAN_NODE_MAX);
  D6_FUZZ_CHECK(d6_can_msg_is_fd(type) == f.fd && d6_can_msg_len(type) == f.len);
  d6_can_frame_t r;
  memset(&r, 0, sizeof r);
  D6_FUZZ_CHECK(d6_can_pack(&m, &r) == D6_CAN_OK);
  D6_FUZZ_CHECK(r.id == f.id && r.len == f.len && r.fd == f.fd);
  D6_FUZZ_CHECK(memcmp(r.data, f.data, f.len) == 0);
  if (type >= D6_CAN_MSG_FORCE && type <= D6_CAN_MSG_ORIENTATION) {
    for (int i = 0; i < 3; ++i) D6_FUZZ_CHECK(isfinite(d6_can_phys_vec3(type, i, m.u.vec3.v[i])));
  } else if (type == D6_CAN_MSG_FD_SAMPLE) {
    d6_can_phys_t p;
    d6_can_phys_from_fd_sample(&m.u.fd_sample, &p);
    for (int i = 0; i < 6; ++i) D6_FUZZ_CHECK(isfinite(p.wrench[i]) && isfinite(p.pose[i]));
  } else if (type == D6_CAN_MSG_COMMAND) {
    d6_can_command_t c;
    D6_FUZZ_CHECK(d6_can_unpack_command(&f, NULL, &c) == D6_CAN_OK);
    D6_FUZZ_CHECK(d6_can_nack_for(D6_CAN_OK) == D6_CAN_ACK_OK);
  }
}

static void sample_path(d6_fuzz_in_t *in) {
  d6_can_sample_t s;
  memset(&s, 0, sizeof s);
  const uint8_t node = d6_fuzz_u8(in);
  const uint8_t content = d6_fuzz_u8(in);
  const d6_can_layout_t layout = (d6_fuzz_u8(in) & 1u) ? D6_CAN_LAYOUT_FD : D6_CAN_LAYOUT_CLASSIC;
  s.seq = d6_fuzz_u32(in);
  s.status = d6_fuzz_u8(in);
  int32_t *vals[4] = {s.force, s.moment, s.position, s.orientation};
  for (int q = 0; q < 4; ++q)
    for (int i = 0; i < 3; ++i) vals[q][i] = (int32_t)d6_fuzz_u32(in);
  for (int i = 0; i < 6; ++i) s.raw[i] = d6_fuzz_u16(in);
  s.raw_err = d6_fuzz_u8(in);
  d6_can_frame_t fr[D6_CAN_MAX_FRAMES_PER_SAMPLE];
  const size_t n = d6_can_pack_sample(node, &s, content, layout, fr, D6_CAN_MAX_FRAMES_PER_SAMPLE);
  if (n == 0) return;
  D6_FUZZ_CHECK(node <= D6_CAN_NODE_MAX && n <= D6_CAN_MAX_FRAMES_PER_SAMPLE);
  for (size_t k = 0; k < n; ++k) {
    d6_can_msg_t m;
    D6_FUZZ_CHECK(d6_can_unpack(&fr[k], &m) == D6_CAN_OK);
    D6_FUZZ_CHECK(m.node == node);
    if (m.type >= D6_CAN_MSG_FORCE && m.type <= D6_CAN_MSG_ORIENTATION) {
      D6_FUZZ_CHECK(m.u.vec3.seq == (uint8_t)s.seq);
      const int32_t *v = vals[m.type - D6_CAN_MSG_FORCE];
      int clipped = 0;
      for (int i = 0; i < 3; ++i) {
        if (v[i] > INT16_MAX || v[i] < INT16_MIN) {
          clipped = 1;
          D6_FUZZ_CHECK(m.u.vec3.v[i] == (v[i] > 0 ? INT16_MAX : INT16_MIN));
        } else {
          D6_FUZZ_CHECK(m.u.vec3.v[i] == v[i]);
        }
      }
      D6_FUZZ_CHECK(((m.u.vec3.status & D6_CAN_ST_SATURATED) != 0) == clipped);
    } else if (m.type == D6_CAN_MSG_FD_SAMPLE) {
      D6_FUZZ_CHECK(m.u.fd_sample.seq == s.seq);
    } else if (m.type == D6_CAN_MSG_FD_RAW) {
      D6_FUZZ_CHECK(m.u.fd_raw.seq == s.seq);
      for (int i = 0; i < 6; ++i) D6_FUZZ_CHECK(m.u.fd_raw.count[i] == s.raw[i]);
    } else {
      D6_FUZZ_CHECK(m.type == D6_CAN_MSG_RAW_A || m.type == D6_CAN_MSG_RAW_B);
      D6_FUZZ_CHECK(m.u.raw3.seq == (uint8_t)s.seq);
    }
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  d6_fuzz_in_t in = {data, size};
  if (d6_fuzz_u8(&in) & 1u)
    sample_path(&in);
  else
    frame_path(&in);
  return 0;
}

void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  /* Every message type as the sensor and the host send it. */
  d6_can_sample_t s;
  memset(&s, 0, sizeof s);
  s.seq = 0x12345678u;
  s.force[0] = 1500;
  s.moment[1] = -700;
  s.position[2] = 40000; /* clipped */
  s.orientation[0] = 123;
  for (int i = 0; i < 6; ++i) s.raw[i] = (uint16_t)(8191 + 100 * i);
  d6_can_frame_t fr[D6_CAN_MAX_FRAMES_PER_SAMPLE];
  for (int layout = 0; layout < 2; ++layout) {
    const size_t n = d6_can_pack_sample(3, &s, D6_CAN_CONTENT_ALL, (d6_can_layout_t)layout, fr,
                                        D6_CAN_MAX_FRAMES_PER_SAMPLE);
    for (size_t k = 0; k < n; ++k) {
      uint8_t b[70];
      b[0] = 0;
      b[1] = (uint8_t)((fr[k].fd ? 1u : 0u) | (fr[k].brs ? 2u : 0u));
      b[2] = (uint8_t)fr[k].id;
      b[3] = (uint8_t)(fr[k].id >> 8);
      b[4] = fr[k].len;
      memcpy(b + 5, fr[k].data, fr[k].len);
      d6_fuzz_emit(sd, b, 5u + fr[k].len);
    }
  }
  d6_can_msg_t m;
  memset(&m, 0, sizeof m);
  m.node = 5;
  m.type = D6_CAN_MSG_COMMAND;
  m.u.command.opcode = D6_CAN_OP_SET_STREAM;
  m.u.command.token = 7;
  m.u.command.rate_hz = 1000;
  m.u.command.content = D6_CAN_CONTENT_WRENCH;
  m.u.command.layout = D6_CAN_LAYOUT_CLASSIC;
  const d6_can_msg_type_t types[] = {D6_CAN_MSG_COMMAND, D6_CAN_MSG_ACK, D6_CAN_MSG_STATUS,
                                     D6_CAN_MSG_INFO};
  for (size_t t = 0; t < sizeof types / sizeof types[0]; ++t) {
    d6_can_msg_t mm;
    memset(&mm, 0, sizeof mm);
    mm.node = 5;
    mm.type = types[t];
    if (types[t] == D6_CAN_MSG_COMMAND) mm = m;
    if (types[t] == D6_CAN_MSG_STATUS) mm.u.status.rate_hz = 1000;
    if (types[t] == D6_CAN_MSG_INFO) mm.u.info.protocol = D6_CAN_PROTOCOL_VERSION;
    d6_can_frame_t f;
    if (d6_can_pack(&mm, &f) != D6_CAN_OK) continue;
    uint8_t b[70];
    b[0] = 0;
    b[1] = 0;
    b[2] = (uint8_t)f.id;
    b[3] = (uint8_t)(f.id >> 8);
    b[4] = f.len;
    memcpy(b + 5, f.data, f.len);
    d6_fuzz_emit(sd, b, 5u + f.len);
  }
  /* The sample path: one classic and one FD sample with clipped values. */
  uint8_t b[1 + 3 + 4 + 1 + 48 + 12 + 1];
  memset(b, 0, sizeof b);
  b[0] = 1;
  b[1] = 2;
  b[2] = D6_CAN_CONTENT_ALL;
  for (size_t i = 9; i < sizeof b; ++i) b[i] = (uint8_t)(i * 37u);
  d6_fuzz_emit(sd, b, sizeof b);
  b[3] = 1;
  d6_fuzz_emit(sd, b, sizeof b);
}
