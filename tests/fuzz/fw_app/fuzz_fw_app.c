/// @file fuzz_fw_app.c
/// Fuzz target: the firmware application (firmware/app) fed a boot record
/// and then any sequence of encoder samples, received frames (commands or
/// anything else, for any node), store failures and heartbeat times.
/// Byte 0 bit 0: the boot record is the next 40 input bytes as they are;
/// else a valid record built from the next bytes (so boots are mostly good).
/// Invariants: every frame the sensor sends unpacks with the codec and names
/// its node; stream frames carry the sample counter, +1 per sample; a sample
/// with any faulty encoder is flagged ENC_FAULT and its wrench and pose are
/// the held last good values (no wrench from an invalid frame); a stored
/// image is a valid record; the stream settings stay inside their ranges.
#include "app.h"
#include "fuzz.h"

static void check_frame(const d6_app_t *app, const d6_can_frame_t *f, uint8_t node) {
  d6_can_msg_t m;
  D6_FUZZ_CHECK(d6_can_unpack(f, &m) == D6_CAN_OK);
  D6_FUZZ_CHECK(m.node == node);
  if (m.type == D6_CAN_MSG_STATUS) {
    D6_FUZZ_CHECK(m.u.status.rate_hz == app->rate_hz && m.u.status.content == app->content);
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  d6_fuzz_in_t in = {data, size};
  const uint8_t mode = d6_fuzz_u8(&in);
  uint8_t image[D6CFG_IMAGE_BYTES];
  if (mode & 1u) {
    d6_fuzz_take(&in, image, sizeof image);
  } else {
    d6cfg_t c;
    d6cfg_default(&c);
    for (int i = 0; i < D6CFG_JOINTS; ++i) {
      c.zero_counts[i] = (uint16_t)(d6_fuzz_u16(&in) & 0x3FFFu);
      c.joint_sign[i] = (d6_fuzz_u8(&in) & 1u) ? 1 : -1;
    }
    c.variant = d6_fuzz_u8(&in) & 1u;
    c.stream_mask = (uint8_t)(1u + d6_fuzz_u8(&in) % 7u);
    c.rate_hz = (uint16_t)(1u + d6_fuzz_u16(&in) % D6CFG_RATE_MAX_HZ);
    c.node_id = d6_fuzz_u8(&in) & 0x0Fu;
    c.can_fd = d6_fuzz_u8(&in) & 1u;
    c.zeroed = d6_fuzz_u8(&in) & 1u;
    D6_FUZZ_CHECK(d6cfg_encode(&c, image, sizeof image) == D6CFG_OK);
  }
  static d6_app_t app; /* large; one at a time */
  int64_t now = 1000;
  d6_app_init(&app, (mode & 2u) ? NULL : image, sizeof image, (mode & 4u) != 0, now);
  D6_FUZZ_CHECK(app.cfg.node_id <= D6_CAN_NODE_MAX);
  uint32_t next_seq = app.seq;
  while (in.n > 0) {
    const uint8_t op = d6_fuzz_u8(&in);
    now += (int64_t)d6_fuzz_u16(&in) * 1000;
    const uint8_t node = app.cfg.node_id;
    if ((op & 3u) == 0) { /* one sample */
      uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];
      if (op & 4u) {
        d6_fuzz_take(&in, frames, sizeof frames);
      } else {
        for (int i = 0; i < D6_ERCK_ENCODERS; ++i)
          d6_erck_encode_angle((uint16_t)(app.cfg.zero_counts[i] + (int8_t)d6_fuzz_u8(&in) * 8),
                               frames[i]);
      }
      uint8_t bus[D6_ERCK_ENCODERS] = {0};
      if (op & 8u) bus[d6_fuzz_u8(&in) % D6_ERCK_ENCODERS] = D6_ERCK_F_BUS;
      const d6fix_wire_t held = app.wire;
      const uint16_t held_sat = app.wire.sat_mask;
      d6_can_frame_t out[D6_CAN_MAX_FRAMES_PER_SAMPLE];
      const size_t n = d6_app_update(&app, frames, bus, out, D6_CAN_MAX_FRAMES_PER_SAMPLE);
      if (app.streaming) {
        D6_FUZZ_CHECK(n > 0);
        D6_FUZZ_CHECK(app.seq == next_seq + 1u);
      } else {
        D6_FUZZ_CHECK(n == 0 && app.seq == next_seq);
      }
      next_seq = app.seq;
      for (size_t k = 0; k < n; ++k) {
        check_frame(&app, &out[k], node);
        d6_can_msg_t m;
        (void)d6_can_unpack(&out[k], &m);
        if (!app.sample.valid && m.type >= D6_CAN_MSG_FORCE && m.type <= D6_CAN_MSG_ORIENTATION) {
          D6_FUZZ_CHECK(m.u.vec3.status & D6_CAN_ST_ENC_FAULT);
          const int16_t *h = m.type == D6_CAN_MSG_FORCE    ? held.force_lsb
                             : m.type == D6_CAN_MSG_MOMENT ? held.moment_lsb
                             : m.type == D6_CAN_MSG_POSITION ? held.pos_lsb
                                                              : held.rpy_lsb;
          if (held_sat == 0) {
            for (int i = 0; i < 3; ++i) D6_FUZZ_CHECK(m.u.vec3.v[i] == h[i]);
          }
        }
        if (!app.sample.valid && m.type == D6_CAN_MSG_FD_SAMPLE) {
          D6_FUZZ_CHECK(m.u.fd_sample.status & D6_CAN_ST_ENC_FAULT);
        }
      }
      if (!app.sample.valid) D6_FUZZ_CHECK(!app.have_state);
    } else if ((op & 3u) == 1) { /* a received frame */
      d6_can_frame_t f;
      memset(&f, 0, sizeof f);
      if (op & 4u) {
        f.id = d6_fuzz_u16(&in) & D6_CAN_ID_MAX;
      } else {
        f.id = d6_can_id(D6_CAN_MSG_COMMAND, (op & 8u) ? (uint8_t)(node ^ 1u) : node);
      }
      f.len = (op & 16u) ? (uint8_t)(d6_fuzz_u8(&in) % 65u) : 8u;
      f.fd = (op & 32u) != 0;
      d6_fuzz_take(&in, f.data, f.len);
      d6_app_reply_t r;
      d6_app_command(&app, &f, &r);
      if (r.respond) {
        d6_can_frame_t ack;
        D6_FUZZ_CHECK(d6_can_pack_ack(node, &r.ack, &ack) == D6_CAN_OK);
        if (r.effects & D6_APP_FX_STORE) {
          d6cfg_t c;
          D6_FUZZ_CHECK(d6cfg_decode(app.image, sizeof app.image, &c) == D6CFG_OK);
          if (op & 64u) d6_app_store_failed(&app, &r);
        }
        if (r.status_info) {
          d6_can_frame_t hb[2];
          D6_FUZZ_CHECK(d6_app_status_info(&app, now, hb) == 2);
          for (int k = 0; k < 2; ++k) check_frame(&app, &hb[k], app.cfg.node_id);
        }
      }
      D6_FUZZ_CHECK(app.rate_hz >= 1u && app.rate_hz <= app.max_rate_hz);
      D6_FUZZ_CHECK(app.content != 0 && (app.content & ~D6_CAN_CONTENT_ALL) == 0);
      D6_FUZZ_CHECK(app.cfg.node_id <= D6_CAN_NODE_MAX);
    } else { /* heartbeat time */
      d6_can_frame_t hb[2];
      const size_t n = d6_app_heartbeat(&app, now, hb);
      D6_FUZZ_CHECK(n == 0 || n == 2);
      for (size_t k = 0; k < n; ++k) check_frame(&app, &hb[k], app.cfg.node_id);
    }
  }
  return 0;
}

void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  uint8_t b[256];
  size_t n = 0;
  memset(b, 0, sizeof b);
  b[n++] = 0; /* built record */
  for (int i = 0; i < 6; ++i) {
    b[n++] = 0x40;
    b[n++] = 0x1F; /* zero 8000 */
    b[n++] = (uint8_t)(i < 3);
  }
  b[n++] = 0;    /* variant */
  b[n++] = 2;    /* mask wrench + pose */
  b[n++] = 0xE7; /* rate 1000 */
  b[n++] = 0x03;
  b[n++] = 3; /* node */
  b[n++] = 0; /* classic */
  b[n++] = 1; /* zeroed */
  /* heartbeat, three samples (one with a faulty encoder), commands. */
  const uint8_t ops[] = {2, 0, 0,   0, 0xE8, 0x03, 1, 2, 3, 4, 5, 6,   0, 0xE8, 0x03, 9, 9, 9, 9, 9, 9};
  memcpy(b + n, ops, sizeof ops);
  n += sizeof ops;
  /* a raw-frames sample with a disconnected encoder */
  b[n++] = 4;
  b[n++] = 0xE8;
  b[n++] = 0x03;
  for (int i = 0; i < 6; ++i) {
    d6_erck_encode_angle(8000, b + n);
    if (i == 2) memset(b + n, 0, 4);
    n += 4;
  }
  const uint8_t cmds[][6] = {{D6_CAN_OP_TARE, 1, 0, 0, 0, 0},       {D6_CAN_OP_QUERY, 2, 0, 0, 0, 0},
                             {D6_CAN_OP_SET_STREAM, 3, 0xD0, 0x07, 7, 1},
                             {D6_CAN_OP_ZERO, 4, 0, 0, 0, 0},        {D6_CAN_OP_SET_NODE_ID, 5, 9, 0, 0, 0},
                             {D6_CAN_OP_STOP, 6, 0, 0, 0, 0},        {D6_CAN_OP_START, 7, 0, 0, 0, 0}};
  for (size_t c = 0; c < sizeof cmds / sizeof cmds[0]; ++c) {
    b[n++] = 1;
    b[n++] = 0x10;
    b[n++] = 0x00;
    memcpy(b + n, cmds[c], 6);
    n += 8;
    b[n++] = 0; /* and a sample after each */
    b[n++] = 0xE8;
    b[n++] = 0x03;
    n += 6;
  }
  d6_fuzz_emit(sd, b, n);
  b[0] = 1; /* the same ops after a raw (here: mostly invalid) record */
  d6_fuzz_emit(sd, b, n);
  b[0] = 2; /* no record at all */
  d6_fuzz_emit(sd, b, n);
}
