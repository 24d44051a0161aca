/// Unit tests of the Delta6 CAN codec: round trips of every frame type over
/// seeded random fields, the sample packer with saturation flags, malformed
/// frames (wrong DLC, unknown id, wrong format, truncated, reserved bits),
/// command validation → NACK codes, the bit budget, and random garbage.
// clang-format off
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
// clang-format on
#include <math.h>
#include <string.h>

#include "can/d6_can.h"
#include "can/d6_can_phys.h"

#define N_RANDOM 2000

static uint64_t rng_state;
static void rng_seed(uint64_t s) {
  rng_state = s ? s : 1U;
}
static uint32_t rng_u32(void) {
  // xorshift64*
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return (uint32_t)((rng_state * 2685821657736338717ULL) >> 32);
}
static int16_t rng_i16(void) {
  return (int16_t)(int32_t)(rng_u32() % 65536U) - 0;
}
static uint8_t rng_u8(void) {
  return (uint8_t)rng_u32();
}
static uint8_t rng_node(void) {
  return (uint8_t)(rng_u32() % 16U);
}
static uint8_t rng_status(void) {
  return (uint8_t)(rng_u32() & 0x1FU);
}
static uint16_t rng_count(void) {
  return (uint16_t)(rng_u32() % 16384U);
}

static int16_t to_i16(uint32_t u) {
  u &= 0xFFFFU;
  return u >= 32768U ? (int16_t)((int32_t)u - 65536) : (int16_t)u;
}

static const d6_can_msg_type_t all_types[] = {
    D6_CAN_MSG_COMMAND,   D6_CAN_MSG_ACK,         D6_CAN_MSG_FORCE,  D6_CAN_MSG_MOMENT,
    D6_CAN_MSG_POSITION,  D6_CAN_MSG_ORIENTATION, D6_CAN_MSG_RAW_A,  D6_CAN_MSG_RAW_B,
    D6_CAN_MSG_FD_SAMPLE, D6_CAN_MSG_FD_RAW,      D6_CAN_MSG_STATUS, D6_CAN_MSG_INFO};
#define N_TYPES (sizeof all_types / sizeof all_types[0])

// A random valid message of a type.
static void random_msg(d6_can_msg_type_t t, d6_can_msg_t *m) {
  memset(m, 0, sizeof *m);
  m->type = t;
  m->node = rng_node();
  switch (t) {
    case D6_CAN_MSG_COMMAND: {
      d6_can_command_t *c = &m->u.command;
      c->opcode = (uint8_t)(1U + rng_u32() % 9U);
      c->token = rng_u8();
      if (c->opcode == D6_CAN_OP_SET_STREAM) {
        c->rate_hz = (uint16_t)(1U + rng_u32() % D6_CAN_RATE_MAX_HZ);
        c->content = (uint8_t)(1U + rng_u32() % 7U);
        c->layout = (d6_can_layout_t)(rng_u32() % 2U);
      } else if (c->opcode == D6_CAN_OP_SET_NODE_ID) {
        c->node_id = rng_node();
      }
      break;
    }
    case D6_CAN_MSG_ACK:
      m->u.ack.opcode = rng_u8();
      m->u.ack.token = rng_u8();
      m->u.ack.result = (uint8_t)(rng_u32() % 8U);
      m->u.ack.detail = rng_u32();
      break;
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION:
      for (int i = 0; i < 3; ++i) m->u.vec3.v[i] = to_i16(rng_u32());
      m->u.vec3.seq = rng_u8();
      m->u.vec3.status = rng_status();
      break;
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      for (int i = 0; i < 3; ++i) m->u.raw3.count[i] = rng_count();
      m->u.raw3.err_mask = (uint8_t)(rng_u32() & 7U);
      m->u.raw3.seq = rng_u8();
      m->u.raw3.status = rng_status();
      break;
    case D6_CAN_MSG_FD_SAMPLE: {
      d6_can_fd_sample_t *s = &m->u.fd_sample;
      s->content = (uint8_t)(1U + rng_u32() % 3U);
      const bool w = (s->content & 1U) != 0U, p = (s->content & 2U) != 0U;
      for (int i = 0; i < 6; ++i) {
        s->wrench[i] = w ? to_i16(rng_u32()) : 0;
        s->pose[i] = p ? to_i16(rng_u32()) : 0;
      }
      s->seq = rng_u32();
      s->status = rng_status();
      s->sat_mask = (uint16_t)(rng_u32() & ((w ? 0x3FU : 0U) | (p ? 0xFC0U : 0U)));
      break;
    }
    case D6_CAN_MSG_FD_RAW:
      for (int i = 0; i < 6; ++i) m->u.fd_raw.count[i] = rng_count();
      m->u.fd_raw.err_mask = (uint8_t)(rng_u32() & 0x3FU);
      m->u.fd_raw.seq = rng_u32();
      m->u.fd_raw.status = rng_status();
      break;
    case D6_CAN_MSG_STATUS:
      m->u.status.faults = (uint16_t)(rng_u32() & 0x3FFU);
      m->u.status.streaming = (rng_u32() & 1U) != 0U;
      m->u.status.content = (uint8_t)(rng_u32() % 8U);
      m->u.status.layout = (d6_can_layout_t)(rng_u32() % 2U);
      m->u.status.rate_hz = (uint16_t)rng_u32();
      m->u.status.uptime_s = rng_u32() & 0xFFFFFFU;
      break;
    case D6_CAN_MSG_INFO:
      m->u.info.fw_major = rng_u8();
      m->u.info.fw_minor = rng_u8();
      m->u.info.fw_patch = rng_u8();
      m->u.info.protocol = rng_u8();
      m->u.info.config_crc = rng_u32();
      break;
  }
}

static void assert_msg_equal(const d6_can_msg_t *a, const d6_can_msg_t *b) {
  assert_int_equal(a->type, b->type);
  assert_int_equal(a->node, b->node);
  switch (a->type) {
    case D6_CAN_MSG_COMMAND:
      assert_int_equal(a->u.command.opcode, b->u.command.opcode);
      assert_int_equal(a->u.command.token, b->u.command.token);
      assert_int_equal(a->u.command.rate_hz, b->u.command.rate_hz);
      assert_int_equal(a->u.command.content, b->u.command.content);
      assert_int_equal(a->u.command.layout, b->u.command.layout);
      assert_int_equal(a->u.command.node_id, b->u.command.node_id);
      break;
    case D6_CAN_MSG_ACK:
      assert_memory_equal(&a->u.ack.opcode, &b->u.ack.opcode, 3);
      assert_int_equal(a->u.ack.detail, b->u.ack.detail);
      break;
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION:
      for (int i = 0; i < 3; ++i) assert_int_equal(a->u.vec3.v[i], b->u.vec3.v[i]);
      assert_int_equal(a->u.vec3.seq, b->u.vec3.seq);
      assert_int_equal(a->u.vec3.status, b->u.vec3.status);
      break;
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      for (int i = 0; i < 3; ++i) assert_int_equal(a->u.raw3.count[i], b->u.raw3.count[i]);
      assert_int_equal(a->u.raw3.err_mask, b->u.raw3.err_mask);
      assert_int_equal(a->u.raw3.seq, b->u.raw3.seq);
      assert_int_equal(a->u.raw3.status, b->u.raw3.status);
      break;
    case D6_CAN_MSG_FD_SAMPLE:
      for (int i = 0; i < 6; ++i) {
        assert_int_equal(a->u.fd_sample.wrench[i], b->u.fd_sample.wrench[i]);
        assert_int_equal(a->u.fd_sample.pose[i], b->u.fd_sample.pose[i]);
      }
      assert_int_equal(a->u.fd_sample.seq, b->u.fd_sample.seq);
      assert_int_equal(a->u.fd_sample.status, b->u.fd_sample.status);
      assert_int_equal(a->u.fd_sample.content, b->u.fd_sample.content);
      assert_int_equal(a->u.fd_sample.sat_mask, b->u.fd_sample.sat_mask);
      break;
    case D6_CAN_MSG_FD_RAW:
      for (int i = 0; i < 6; ++i) assert_int_equal(a->u.fd_raw.count[i], b->u.fd_raw.count[i]);
      assert_int_equal(a->u.fd_raw.err_mask, b->u.fd_raw.err_mask);
      assert_int_equal(a->u.fd_raw.seq, b->u.fd_raw.seq);
      assert_int_equal(a->u.fd_raw.status, b->u.fd_raw.status);
      break;
    case D6_CAN_MSG_STATUS:
      assert_int_equal(a->u.status.faults, b->u.status.faults);
      assert_int_equal(a->u.status.streaming, b->u.status.streaming);
      assert_int_equal(a->u.status.content, b->u.status.content);
      assert_int_equal(a->u.status.layout, b->u.status.layout);
      assert_int_equal(a->u.status.rate_hz, b->u.status.rate_hz);
      assert_int_equal(a->u.status.uptime_s, b->u.status.uptime_s);
      break;
    case D6_CAN_MSG_INFO:
      assert_int_equal(a->u.info.fw_major, b->u.info.fw_major);
      assert_int_equal(a->u.info.fw_minor, b->u.info.fw_minor);
      assert_int_equal(a->u.info.fw_patch, b->u.info.fw_patch);
      assert_int_equal(a->u.info.protocol, b->u.info.protocol);
      assert_int_equal(a->u.info.config_crc, b->u.info.config_crc);
      break;
  }
}

// Every type: random message → pack → frame checks → unpack → equal.
static void test_round_trip_every_type(void **state) {
  (void)state;
  rng_seed(0xD6CA01);
  for (size_t k = 0; k < N_TYPES; ++k) {
    for (int r = 0; r < N_RANDOM; ++r) {
      d6_can_msg_t m, back;
      d6_can_frame_t f;
      random_msg(all_types[k], &m);
      assert_int_equal(d6_can_pack(&m, &f), D6_CAN_OK);
      assert_int_equal(f.id, ((uint32_t)all_types[k] << 4) | m.node);
      assert_int_equal(f.len, d6_can_msg_len(all_types[k]));
      assert_int_equal(f.fd, d6_can_msg_is_fd(all_types[k]));
      assert_int_equal(f.brs, f.fd);
      for (unsigned i = f.len; i < 64U; ++i) assert_int_equal(f.data[i], 0);
      assert_int_equal(d6_can_unpack(&f, &back), D6_CAN_OK);
      assert_msg_equal(&m, &back);
      // And again through the typed functions.
      d6_can_frame_t f2;
      uint8_t node = 0xFF;
      d6_can_msg_type_t t = D6_CAN_MSG_INFO;
      d6_can_msg_t typed;
      memset(&typed, 0, sizeof typed);
      typed.type = all_types[k];
      switch (all_types[k]) {
        case D6_CAN_MSG_COMMAND:
          assert_int_equal(d6_can_pack_command(m.node, &m.u.command, &f2), D6_CAN_OK);
          assert_int_equal(d6_can_unpack_command(&f2, &node, &typed.u.command), D6_CAN_OK);
          break;
        case D6_CAN_MSG_ACK:
          assert_int_equal(d6_can_pack_ack(m.node, &m.u.ack, &f2), D6_CAN_OK);
          assert_int_equal(d6_can_unpack_ack(&f2, &node, &typed.u.ack), D6_CAN_OK);
          break;
        case D6_CAN_MSG_FORCE:
        case D6_CAN_MSG_MOMENT:
        case D6_CAN_MSG_POSITION:
        case D6_CAN_MSG_ORIENTATION:
          assert_int_equal(d6_can_pack_vec3(m.type, m.node, &m.u.vec3, &f2), D6_CAN_OK);
          assert_int_equal(d6_can_unpack_vec3(&f2, &t, &node, &typed.u.vec3), D6_CAN_OK);
          assert_int_equal(t, m.type);
          break;
        case D6_CAN_MSG_RAW_A:
        case D6_CAN_MSG_RAW_B:
          assert_int_equal(d6_can_pack_raw3(m.type, m.node, &m.u.raw3, &f2), D6_CAN_OK);
          assert_int_equal(d6_can_unpack_raw3(&f2, &t, &node, &typed.u.raw3), D6_CAN_OK);
          assert_int_equal(t, m.type);
          break;
        case D6_CAN_MSG_FD_SAMPLE:
          assert_int_equal(d6_can_pack_fd_sample(m.node, &m.u.fd_sample, &f2), D6_CAN_OK);
          assert_int_equal(d6_can_unpack_fd_sample(&f2, &node, &typed.u.fd_sample), D6_CAN_OK);
          break;
        case D6_CAN_MSG_FD_RAW:
          assert_int_equal(d6_can_pack_fd_raw(m.node, &m.u.fd_raw, &f2), D6_CAN_OK);
          assert_int_equal(d6_can_unpack_fd_raw(&f2, &node, &typed.u.fd_raw), D6_CAN_OK);
          break;
        case D6_CAN_MSG_STATUS:
          assert_int_equal(d6_can_pack_status(m.node, &m.u.status, &f2), D6_CAN_OK);
          assert_int_equal(d6_can_unpack_status(&f2, &node, &typed.u.status), D6_CAN_OK);
          break;
        case D6_CAN_MSG_INFO:
          assert_int_equal(d6_can_pack_info(m.node, &m.u.info, &f2), D6_CAN_OK);
          assert_int_equal(d6_can_unpack_info(&f2, &node, &typed.u.info), D6_CAN_OK);
          break;
      }
      typed.node = node;
      assert_memory_equal(&f, &f2, sizeof f);
      assert_msg_equal(&m, &typed);
    }
  }
}

// Known bytes: the layout is what the header and the DBC say.
static void test_known_layout(void **state) {
  (void)state;
  d6_can_frame_t f;
  d6_can_vec3_t v = {{1000, -1, -32768}, 0x7E, D6_CAN_ST_TARED};
  assert_int_equal(d6_can_pack_vec3(D6_CAN_MSG_FORCE, 3, &v, &f), D6_CAN_OK);
  const uint8_t want[8] = {0xE8, 0x03, 0xFF, 0xFF, 0x00, 0x80, 0x7E, 0x08};
  assert_int_equal(f.id, 0x103);
  assert_memory_equal(f.data, want, 8);

  d6_can_command_t c = {D6_CAN_OP_SET_STREAM, 0x42, 2000, D6_CAN_CONTENT_ALL, D6_CAN_LAYOUT_FD, 0};
  assert_int_equal(d6_can_pack_command(15, &c, &f), D6_CAN_OK);
  const uint8_t wantc[8] = {0x04, 0x42, 0xD0, 0x07, 0x07, 0x01, 0, 0};
  assert_int_equal(f.id, 0x01F);
  assert_memory_equal(f.data, wantc, 8);

  d6_can_status_t s = {0x0201, true, 3, D6_CAN_LAYOUT_FD, 1000, 0x123456};
  assert_int_equal(d6_can_pack_status(1, &s, &f), D6_CAN_OK);
  const uint8_t wants[8] = {0x01, 0x02, 0x17, 0xE8, 0x03, 0x56, 0x34, 0x12};
  assert_int_equal(f.id, 0x701);
  assert_memory_equal(f.data, wants, 8);
  s.uptime_s = 0x7FFFFFFF;  // saturates, does not wrap
  assert_int_equal(d6_can_pack_status(1, &s, &f), D6_CAN_OK);
  assert_int_equal(f.data[5] & f.data[6] & f.data[7], 0xFF);

  d6_can_raw3_t r = {{16383, 0, 1}, 0x02, 9, 0};
  assert_int_equal(d6_can_pack_raw3(D6_CAN_MSG_RAW_B, 0, &r, &f), D6_CAN_OK);
  const uint8_t wantr[8] = {0xFF, 0x3F, 0x00, 0x40, 0x01, 0x00, 9, 0};
  assert_int_equal(f.id, 0x150);
  assert_memory_equal(f.data, wantr, 8);
}

// The sample packer's frames are those of the typed packers (unpack, repack
// with d6_can_pack: same header and data[0..len-1]), and it leaves the
// payload bytes beyond len untouched.
static void test_pack_sample_matches_typed(void **state) {
  (void)state;
  rng_seed(0xD6CA07);
  for (int r = 0; r < N_RANDOM; ++r) {
    d6_can_sample_t s;
    memset(&s, 0, sizeof s);
    s.seq = rng_u32();
    s.status = rng_status();
    int32_t *vals[4] = {s.force, s.moment, s.position, s.orientation};
    for (int q = 0; q < 4; ++q) {
      for (int i = 0; i < 3; ++i) {
        vals[q][i] = (rng_u32() % 4U) == 0U ? (int32_t)rng_u32() : (int32_t)rng_i16();
      }
    }
    for (int i = 0; i < 6; ++i) s.raw[i] = rng_count();
    s.raw_err = (uint8_t)(rng_u32() & 0x3FU);
    const uint8_t node = rng_node();
    for (int layout = 0; layout < 2; ++layout) {
      for (uint8_t content = 1; content <= 7; ++content) {
        d6_can_frame_t fr[D6_CAN_MAX_FRAMES_PER_SAMPLE];
        memset(fr, 0xA5, sizeof fr);
        const size_t n = d6_can_pack_sample(node, &s, content, (d6_can_layout_t)layout, fr, 6);
        assert_true(n > 0U);
        for (size_t k = 0; k < n; ++k) {
          d6_can_msg_t m;
          assert_int_equal(d6_can_unpack(&fr[k], &m), D6_CAN_OK);
          d6_can_frame_t g;
          assert_int_equal(d6_can_pack(&m, &g), D6_CAN_OK);
          assert_int_equal(g.id, fr[k].id);
          assert_int_equal(g.len, fr[k].len);
          assert_int_equal(g.fd, fr[k].fd);
          assert_int_equal(g.brs, fr[k].brs);
          assert_memory_equal(g.data, fr[k].data, g.len);
          for (size_t b = g.len; b < sizeof g.data; ++b) assert_int_equal(fr[k].data[b], 0xA5);
        }
      }
    }
  }
}

// Sample packer: values within int16 pass unchanged, others clip and flag.
static void test_pack_sample_saturation(void **state) {
  (void)state;
  rng_seed(0xD6CA02);
  for (int r = 0; r < N_RANDOM; ++r) {
    d6_can_sample_t s;
    memset(&s, 0, sizeof s);
    s.seq = rng_u32();
    s.status = (uint8_t)(rng_status() | (rng_u32() & 1U));  // SAT from caller is ignored
    int32_t *vals[4] = {s.force, s.moment, s.position, s.orientation};
    for (int q = 0; q < 4; ++q) {
      for (int i = 0; i < 3; ++i) {
        // Mostly in range, sometimes far out (both signs), sometimes at the edge.
        const uint32_t pick = rng_u32() % 8U;
        vals[q][i] = pick == 0U   ? (int32_t)(rng_u32() | 0x8000U)
                     : pick == 1U ? 32768
                     : pick == 2U ? -32769
                     : pick == 3U ? 32767
                                  : (int32_t)rng_i16();
      }
    }
    for (int i = 0; i < 6; ++i) s.raw[i] = rng_count();
    s.raw_err = (uint8_t)(rng_u32() & 0x3FU);
    const uint8_t node = rng_node();
    for (int layout = 0; layout < 2; ++layout) {
      for (uint8_t content = 1; content <= 7; ++content) {
        d6_can_frame_t fr[D6_CAN_MAX_FRAMES_PER_SAMPLE];
        const size_t n = d6_can_pack_sample(node, &s, content, (d6_can_layout_t)layout, fr, 6);
        size_t expect_n;
        if (layout == 0) {
          expect_n =
              2U * (((content & 1U) != 0U) + ((content & 2U) != 0U) + ((content & 4U) != 0U));
        } else {
          expect_n = ((content & 3U) != 0U) + ((content & 4U) != 0U);
        }
        assert_int_equal(n, expect_n);
        for (size_t k = 0; k < n; ++k) {
          d6_can_msg_t m;
          assert_int_equal(d6_can_unpack(&fr[k], &m), D6_CAN_OK);
          assert_int_equal(m.node, node);
          if (m.type == D6_CAN_MSG_FD_SAMPLE) {
            const d6_can_fd_sample_t *fs = &m.u.fd_sample;
            assert_int_equal(fs->seq, s.seq);
            uint16_t mask = 0;
            for (int q = 0; q < 4; ++q) {
              const bool on = q < 2 ? (content & 1U) != 0U : (content & 2U) != 0U;
              for (int i = 0; i < 3; ++i) {
                const int16_t got = q < 2 ? fs->wrench[3 * q + i] : fs->pose[3 * (q - 2) + i];
                if (!on) {
                  assert_int_equal(got, 0);
                  continue;
                }
                const int32_t v = vals[q][i];
                const int32_t clipped = v > 32767 ? 32767 : v < -32768 ? -32768 : v;
                assert_int_equal(got, clipped);
                if (clipped != v) mask = (uint16_t)(mask | (1U << (3 * q + i)));
              }
            }
            assert_int_equal(fs->sat_mask, mask);
            assert_int_equal((fs->status & D6_CAN_ST_SATURATED) != 0U, mask != 0U);
            assert_int_equal(fs->status & ~D6_CAN_ST_SATURATED, s.status & ~D6_CAN_ST_SATURATED);
          } else if (m.type == D6_CAN_MSG_FD_RAW) {
            assert_int_equal(m.u.fd_raw.seq, s.seq);
            assert_memory_equal(m.u.fd_raw.count, s.raw, sizeof s.raw);
            assert_int_equal(m.u.fd_raw.err_mask, s.raw_err);
          } else if (m.type == D6_CAN_MSG_RAW_A || m.type == D6_CAN_MSG_RAW_B) {
            const int h = m.type == D6_CAN_MSG_RAW_B;
            assert_int_equal(m.u.raw3.seq, s.seq & 0xFFU);
            for (int i = 0; i < 3; ++i) assert_int_equal(m.u.raw3.count[i], s.raw[3 * h + i]);
            assert_int_equal(m.u.raw3.err_mask, (s.raw_err >> (3 * h)) & 7U);
            assert_int_equal(m.u.raw3.status & D6_CAN_ST_SATURATED, 0);
          } else {
            const int q = (int)m.type - (int)D6_CAN_MSG_FORCE;
            assert_true(q >= 0 && q < 4);
            bool sat = false;
            for (int i = 0; i < 3; ++i) {
              const int32_t v = vals[q][i];
              const int32_t clipped = v > 32767 ? 32767 : v < -32768 ? -32768 : v;
              assert_int_equal(m.u.vec3.v[i], clipped);
              sat = sat || clipped != v;
            }
            assert_int_equal(m.u.vec3.seq, s.seq & 0xFFU);
            assert_int_equal((m.u.vec3.status & D6_CAN_ST_SATURATED) != 0U, sat);
            assert_int_equal(m.u.vec3.status & ~D6_CAN_ST_SATURATED,
                             s.status & ~D6_CAN_ST_SATURATED);
          }
        }
      }
    }
  }
  // Bad arguments write nothing useful and return 0.
  d6_can_sample_t s;
  memset(&s, 0, sizeof s);
  d6_can_frame_t fr[6];
  assert_int_equal(d6_can_pack_sample(0, &s, 0, D6_CAN_LAYOUT_CLASSIC, fr, 6), 0);
  assert_int_equal(d6_can_pack_sample(0, &s, 8, D6_CAN_LAYOUT_CLASSIC, fr, 6), 0);
  assert_int_equal(d6_can_pack_sample(16, &s, 1, D6_CAN_LAYOUT_CLASSIC, fr, 6), 0);
  assert_int_equal(d6_can_pack_sample(0, &s, 3, D6_CAN_LAYOUT_CLASSIC, fr, 3), 0);
  assert_int_equal(d6_can_pack_sample(0, &s, 3, (d6_can_layout_t)2, fr, 6), 0);
  assert_int_equal(d6_can_pack_sample(0, NULL, 3, D6_CAN_LAYOUT_CLASSIC, fr, 6), 0);
  s.raw[5] = 16384;
  assert_int_equal(d6_can_pack_sample(0, &s, 4, D6_CAN_LAYOUT_FD, fr, 6), 0);
  assert_int_equal(d6_can_sat16(INT32_MIN, NULL), INT16_MIN);
  bool sat = false;
  assert_int_equal(d6_can_sat16(-32768, &sat), -32768);
  assert_false(sat);
}

// Wrong DLC, wrong format, unknown and extended ids, truncated frames.
static void test_malformed_frames(void **state) {
  (void)state;
  rng_seed(0xD6CA03);
  d6_can_msg_t m;
  for (size_t k = 0; k < N_TYPES; ++k) {
    d6_can_msg_t ok;
    d6_can_frame_t f;
    random_msg(all_types[k], &ok);
    assert_int_equal(d6_can_pack(&ok, &f), D6_CAN_OK);
    for (unsigned len = 0; len <= 64U; ++len) {  // every wrong length, incl. truncated
      if (len == f.len) continue;
      d6_can_frame_t g = f;
      g.len = (uint8_t)len;
      assert_int_equal(d6_can_unpack(&g, &m), D6_CAN_ERR_LENGTH);
    }
    d6_can_frame_t g = f;
    g.len = 200;  // beyond the buffer: rejected, never read
    assert_int_not_equal(d6_can_unpack(&g, &m), D6_CAN_OK);
    g = f;
    g.fd = !g.fd;
    g.brs = g.fd;
    assert_int_equal(d6_can_unpack(&g, &m),
                     all_types[k] == D6_CAN_MSG_COMMAND ? D6_CAN_ERR_FORMAT : D6_CAN_ERR_FORMAT);
    g = f;
    if (!g.fd) {
      g.brs = true;  // BRS without FDF is not a frame
      assert_int_equal(d6_can_unpack(&g, &m), D6_CAN_ERR_FORMAT);
    }
    g = f;
    g.id |= 0x800U;  // extended / out of range
    assert_int_equal(d6_can_unpack(&g, &m), D6_CAN_ERR_ID);
    g.id = f.id | 0x80000000U;
    assert_int_equal(d6_can_unpack(&g, &m), D6_CAN_ERR_ID);
  }
  // Every id that is not a Delta6 type is rejected.
  int valid_ids = 0;
  for (uint32_t id = 0; id <= 0x7FFU; ++id) {
    d6_can_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = 8;
    d6_can_msg_type_t t;
    uint8_t node;
    const d6_can_err_t e = d6_can_classify(&f, &t, &node);
    bool known = false;
    for (size_t k = 0; k < N_TYPES; ++k) known = known || (id >> 4) == (uint32_t)all_types[k];
    if (!known) {
      assert_int_equal(e, D6_CAN_ERR_ID);
    } else {
      ++valid_ids;
      assert_int_not_equal(e, D6_CAN_ERR_ID);
    }
  }
  assert_int_equal(valid_ids, (int)N_TYPES * 16);
  // Typed unpack of the wrong type.
  d6_can_status_t st = {0, false, 0, D6_CAN_LAYOUT_CLASSIC, 0, 0};
  d6_can_frame_t f;
  assert_int_equal(d6_can_pack_status(2, &st, &f), D6_CAN_OK);
  d6_can_info_t info;
  d6_can_vec3_t v;
  d6_can_msg_type_t t;
  assert_int_equal(d6_can_unpack_info(&f, NULL, &info), D6_CAN_ERR_TYPE);
  assert_int_equal(d6_can_unpack_vec3(&f, &t, NULL, &v), D6_CAN_ERR_TYPE);
  assert_int_equal(d6_can_unpack(NULL, &m), D6_CAN_ERR_ARG);
  assert_int_equal(d6_can_unpack(&f, NULL), D6_CAN_ERR_ARG);
  assert_int_equal(d6_can_id(D6_CAN_MSG_FORCE, 16), 0);
  assert_int_equal(d6_can_id((d6_can_msg_type_t)0x7F, 0), 0);
}

// Reserved bits are refused on both sides.
static void test_reserved_bits(void **state) {
  (void)state;
  d6_can_frame_t f;
  d6_can_msg_t m;
  d6_can_vec3_t v = {{0, 0, 0}, 0, 0};
  assert_int_equal(d6_can_pack_vec3(D6_CAN_MSG_MOMENT, 0, &v, &f), D6_CAN_OK);
  f.data[7] = 0x20;
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_ERR_RESERVED);
  v.status = 0x80;
  assert_int_equal(d6_can_pack_vec3(D6_CAN_MSG_MOMENT, 0, &v, &f), D6_CAN_ERR_ARG);
  assert_int_equal(d6_can_pack_vec3(D6_CAN_MSG_RAW_A, 0, &v, &f), D6_CAN_ERR_ARG);

  d6_can_raw3_t r = {{0, 0, 0}, 0, 0, 0};
  assert_int_equal(d6_can_pack_raw3(D6_CAN_MSG_RAW_A, 0, &r, &f), D6_CAN_OK);
  f.data[3] = 0x80;
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_ERR_RESERVED);
  r.count[1] = 16384;
  assert_int_equal(d6_can_pack_raw3(D6_CAN_MSG_RAW_A, 0, &r, &f), D6_CAN_ERR_ARG);

  d6_can_fd_sample_t s;
  memset(&s, 0, sizeof s);
  s.content = D6_CAN_CONTENT_WRENCH;
  s.pose[0] = 5;  // not selected: sent as zero
  assert_int_equal(d6_can_pack_fd_sample(0, &s, &f), D6_CAN_OK);
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_OK);
  assert_int_equal(m.u.fd_sample.pose[0], 0);
  f.data[12] = 1;  // pose half nonzero while content says wrench only
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_ERR_RESERVED);
  f.data[12] = 0;
  f.data[29] = 0;  // empty content
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_ERR_VALUE);
  f.data[29] = 4;  // raw is not an FD_SAMPLE content
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_ERR_VALUE);
  f.data[29] = 1;
  f.data[31] = 0x10;  // sat mask bit 12
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_ERR_RESERVED);
  s.content = 0;
  assert_int_equal(d6_can_pack_fd_sample(0, &s, &f), D6_CAN_ERR_ARG);

  d6_can_fd_raw_t fr;
  memset(&fr, 0, sizeof fr);
  assert_int_equal(d6_can_pack_fd_raw(0, &fr, &f), D6_CAN_OK);
  f.data[19] = 1;
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_ERR_RESERVED);
  fr.err_mask = 0x40;
  assert_int_equal(d6_can_pack_fd_raw(0, &fr, &f), D6_CAN_ERR_ARG);

  d6_can_status_t st = {0, false, 0, D6_CAN_LAYOUT_CLASSIC, 0, 0};
  assert_int_equal(d6_can_pack_status(0, &st, &f), D6_CAN_OK);
  f.data[2] = 0x20;
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_ERR_RESERVED);
  f.data[2] = 0;
  f.data[1] = 0x04;  // fault bit 10
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_ERR_RESERVED);
  st.faults = 0x8000;
  assert_int_equal(d6_can_pack_status(0, &st, &f), D6_CAN_ERR_ARG);

  d6_can_ack_t a = {1, 2, 0, 0};
  assert_int_equal(d6_can_pack_ack(0, &a, &f), D6_CAN_OK);
  f.data[3] = 1;
  assert_int_equal(d6_can_unpack(&f, &m), D6_CAN_ERR_RESERVED);
}

// Commands: what the sensor sees for malformed commands, and the NACK it sends.
static void test_command_validation(void **state) {
  (void)state;
  d6_can_frame_t f;
  d6_can_command_t c;
  uint8_t node = 0xFF;
  memset(&f, 0, sizeof f);
  f.id = d6_can_id(D6_CAN_MSG_COMMAND, 7);
  f.len = 8;
  f.data[0] = 0x55;  // unknown opcode
  f.data[1] = 0x99;
  assert_int_equal(d6_can_unpack_command(&f, &node, &c), D6_CAN_ERR_OPCODE);
  assert_int_equal(node, 7);
  assert_int_equal(c.opcode, 0x55);
  assert_int_equal(c.token, 0x99);
  assert_int_equal(d6_can_nack_for(D6_CAN_ERR_OPCODE), D6_CAN_NACK_OPCODE);
  f.data[0] = 0;
  assert_int_equal(d6_can_unpack_command(&f, &node, &c), D6_CAN_ERR_OPCODE);

  // Wrong length: every length but 8, opcode/token echoed when present.
  f.data[0] = D6_CAN_OP_TARE;
  for (uint8_t len = 0; len <= 64; ++len) {
    if (len == 8) continue;
    f.len = len;
    assert_int_equal(d6_can_unpack_command(&f, &node, &c), D6_CAN_ERR_LENGTH);
    assert_int_equal(c.opcode, len >= 1 ? D6_CAN_OP_TARE : 0);
    assert_int_equal(c.token, len >= 2 ? 0x99 : 0);
  }
  f.len = 255;
  assert_int_equal(d6_can_unpack_command(&f, &node, &c), D6_CAN_ERR_LENGTH);
  f.len = 8;
  f.fd = true;
  assert_int_equal(d6_can_unpack_command(&f, &node, &c), D6_CAN_ERR_LENGTH);
  assert_int_equal(d6_can_nack_for(D6_CAN_ERR_LENGTH), D6_CAN_NACK_LENGTH);
  f.fd = false;
  assert_int_equal(d6_can_unpack_command(&f, &node, &c), D6_CAN_OK);
  f.data[7] = 1;  // reserved argument byte
  assert_int_equal(d6_can_unpack_command(&f, &node, &c), D6_CAN_ERR_RESERVED);
  assert_int_equal(d6_can_nack_for(D6_CAN_ERR_RESERVED), D6_CAN_NACK_ARGUMENT);
  f.data[7] = 0;

  // SET_STREAM argument ranges.
  f.data[0] = D6_CAN_OP_SET_STREAM;
  const struct {
    uint16_t rate;
    uint8_t content, layout;
    d6_can_err_t want;
  } cases[] = {{1000, 3, 0, D6_CAN_OK},        {0, 3, 0, D6_CAN_ERR_VALUE},
               {D6_CAN_RATE_MAX_HZ, 7, 1, D6_CAN_OK},       {D6_CAN_RATE_MAX_HZ + 1, 3, 0, D6_CAN_ERR_VALUE},
               {1000, 0, 0, D6_CAN_ERR_VALUE}, {1000, 8, 0, D6_CAN_ERR_VALUE},
               {1000, 1, 2, D6_CAN_ERR_VALUE}, {1, 4, 1, D6_CAN_OK}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    f.data[2] = (uint8_t)(cases[i].rate & 0xFF);
    f.data[3] = (uint8_t)(cases[i].rate >> 8);
    f.data[4] = cases[i].content;
    f.data[5] = cases[i].layout;
    assert_int_equal(d6_can_unpack_command(&f, &node, &c), cases[i].want);
    if (cases[i].want == D6_CAN_OK) {
      assert_int_equal(c.rate_hz, cases[i].rate);
      assert_int_equal(c.content, cases[i].content);
      assert_int_equal(c.layout, cases[i].layout);
    } else {
      assert_int_equal(d6_can_nack_for(cases[i].want), D6_CAN_NACK_ARGUMENT);
    }
  }
  memset(f.data, 0, 8);
  f.data[0] = D6_CAN_OP_SET_NODE_ID;
  f.data[2] = 16;
  assert_int_equal(d6_can_unpack_command(&f, &node, &c), D6_CAN_ERR_VALUE);
  f.data[2] = 15;
  assert_int_equal(d6_can_unpack_command(&f, &node, &c), D6_CAN_OK);
  assert_int_equal(c.node_id, 15);
  // An ACK frame is not a command.
  f.id = d6_can_id(D6_CAN_MSG_ACK, 7);
  assert_int_equal(d6_can_unpack_command(&f, &node, &c), D6_CAN_ERR_TYPE);

  // Pack refuses what unpack would refuse.
  d6_can_command_t bad = {D6_CAN_OP_TARE, 1, 5, 0, D6_CAN_LAYOUT_CLASSIC, 0};
  assert_int_equal(d6_can_pack_command(0, &bad, &f), D6_CAN_ERR_ARG);
  bad = (d6_can_command_t){0x0B, 1, 0, 0, D6_CAN_LAYOUT_CLASSIC, 0};
  assert_int_equal(d6_can_pack_command(0, &bad, &f), D6_CAN_ERR_ARG);
  bad = (d6_can_command_t){D6_CAN_OP_SET_STREAM, 1, 0, 1, D6_CAN_LAYOUT_CLASSIC, 0};
  assert_int_equal(d6_can_pack_command(0, &bad, &f), D6_CAN_ERR_ARG);
  bad = (d6_can_command_t){D6_CAN_OP_START, 1, 0, 0, D6_CAN_LAYOUT_CLASSIC, 0};
  assert_int_equal(d6_can_pack_command(16, &bad, &f), D6_CAN_ERR_ARG);
}

// Random garbage frames never crash and are consistent with classify().
static void test_random_garbage(void **state) {
  (void)state;
  rng_seed(0xD6CA04);
  int accepted = 0;
  for (int r = 0; r < 200000; ++r) {
    d6_can_frame_t f;
    f.id = (rng_u32() & 1U) ? rng_u32() % 0x800U : rng_u32();
    if (rng_u32() & 1U) f.id = (f.id & 0x7F0U) | ((uint32_t)all_types[rng_u32() % N_TYPES] << 4);
    f.id &= (rng_u32() & 3U) ? 0x7FFU : 0xFFFFFFFFU;
    f.fd = (rng_u32() % 8U) ? d6_can_msg_is_fd((d6_can_msg_type_t)(f.id >> 4)) : (rng_u32() & 1U);
    f.brs = (rng_u32() % 8U) ? f.fd : (rng_u32() & 1U);
    f.len = (rng_u32() & 1U) ? d6_can_msg_len((d6_can_msg_type_t)(f.id >> 4)) : rng_u8();
    for (int i = 0; i < 64; ++i) f.data[i] = (rng_u32() % 4U) ? 0 : rng_u8();
    d6_can_msg_t m;
    const d6_can_err_t e = d6_can_unpack(&f, &m);
    if (e == D6_CAN_OK) {
      ++accepted;
      d6_can_frame_t g;
      assert_int_equal(d6_can_pack(&m, &g), D6_CAN_OK);  // canonical re-encoding
      assert_int_equal(g.id, f.id);
      assert_int_equal(g.len, f.len);
      assert_memory_equal(g.data, f.data, f.len);
    } else {
      d6_can_msg_type_t t;
      uint8_t n;
      const d6_can_err_t c = d6_can_classify(&f, &t, &n);
      assert_true(c != D6_CAN_OK || e == D6_CAN_ERR_RESERVED || e == D6_CAN_ERR_VALUE ||
                  e == D6_CAN_ERR_OPCODE);
    }
  }
  assert_true(accepted > 1000);
}

// Bit budget: textbook figures and the published load numbers.
static void test_bit_budget(void **state) {
  (void)state;
  uint32_t nb, db;
  assert_true(d6_can_frame_bits(8, false, false, &nb, &db));
  assert_int_equal(nb, 135);  // 47 + 64 + 24
  assert_int_equal(db, 0);
  assert_true(d6_can_frame_bits(0, false, false, &nb, &db));
  assert_int_equal(nb, 55);  // 47 + 0 + 8
  assert_false(d6_can_frame_bits(9, false, false, &nb, &db));
  assert_false(d6_can_frame_bits(8, false, true, &nb, &db));
  assert_false(d6_can_frame_bits(13, true, true, &nb, &db));
  assert_true(d6_can_frame_bits(32, true, true, &nb, &db));
  assert_int_equal(nb, 34);
  assert_int_equal(db, 358);
  assert_true(d6_can_frame_bits(32, true, false, &nb, &db));
  assert_int_equal(nb, 392);
  assert_true(d6_can_frame_bits(16, true, true, &nb, &db));
  assert_int_equal(db, 5 + 128 + ((22 + 128 - 1) / 4 - 4) + 4 + 17 + 6);
  assert_int_equal(d6_can_frame_time_ns(8, false, false, 1000000, 0), 135000);
  assert_int_equal(d6_can_frame_time_ns(32, true, true, 1000000, 5000000), 34000 + 71600);
  assert_int_equal(d6_can_frame_time_ns(32, true, true, 1000000, 0), 0);
  // Default stream: 4 classic frames per sample at 1 kHz + 20 heartbeat frames/s.
  assert_int_equal(d6_can_bus_load_ppm(1000, D6_CAN_CONTENT_DEFAULT, D6_CAN_LAYOUT_CLASSIC),
                   540000 + 2700);
  assert_true(d6_can_bus_load_ppm(1000, D6_CAN_CONTENT_DEFAULT, D6_CAN_LAYOUT_CLASSIC) <= 600000);
  const uint32_t max100 =
      d6_can_max_rate_hz(D6_CAN_CONTENT_DEFAULT, D6_CAN_LAYOUT_CLASSIC, 1000000);
  assert_int_equal(max100, 1846);
  assert_true(d6_can_bus_load_ppm(max100 + 1, D6_CAN_CONTENT_DEFAULT, D6_CAN_LAYOUT_CLASSIC) >
              1000000);
  const uint32_t fd = d6_can_max_rate_hz(D6_CAN_CONTENT_DEFAULT, D6_CAN_LAYOUT_FD, 600000);
  assert_true(fd >= 4000);
  assert_true(d6_can_bus_load_ppm(4000, D6_CAN_CONTENT_ALL, D6_CAN_LAYOUT_FD) <= 1000000);
  assert_int_equal(d6_can_bus_load_ppm(1000, 0, D6_CAN_LAYOUT_FD), 0);
}

// Physical layer: scales and offsets as in the DBC; inverse rounds and clips.
static void test_phys(void **state) {
  (void)state;
  // 1 LSB is the integer constant of d6_can.h in µN, nN·m, nm, nrad.
  assert_true(fabs(d6_can_force_n(1000) - 1000 * D6_CAN_FORCE_LSB_UN * 1e-6) < 1e-12);
  assert_true(d6_can_position_m(2, 0) == 0.167);
  assert_true(fabs(d6_can_position_m(0, -5) + 5 * D6_CAN_POSITION_LSB_NM * 1e-9) < 1e-18);
  assert_true(fabs(d6_can_moment_nm(4) - 4 * D6_CAN_MOMENT_LSB_NNM * 1e-9) < 1e-15);
  assert_true(fabs(d6_can_orientation_rad(-7) + 7 * D6_CAN_ORIENTATION_LSB_NRAD * 1e-9) < 1e-15);
  bool sat = false;
  // −1.2344 N, 1 mm above the offset, 0.5 rad, on the wire.
  assert_int_equal(d6_can_force_wire(-1.2344, &sat),
                   (int32_t)floor(-1.2344e6 / D6_CAN_FORCE_LSB_UN + 0.5));
  assert_int_equal(d6_can_position_wire(2, 0.167 + 0.001, &sat), 1000000 / D6_CAN_POSITION_LSB_NM);
  assert_int_equal(d6_can_orientation_wire(0.5, &sat), 500000000 / D6_CAN_ORIENTATION_LSB_NRAD);
  assert_false(sat);
  assert_int_equal(d6_can_force_wire(1e300, &sat), INT32_MAX);
  assert_true(sat);
  rng_seed(0xD6CA05);
  for (int r = 0; r < N_RANDOM; ++r) {
    const int16_t w = to_i16(rng_u32());
    sat = false;
    assert_int_equal(d6_can_moment_wire(d6_can_moment_nm(w), &sat), w);
    assert_int_equal(d6_can_position_wire(2, d6_can_position_m(2, w), &sat), w);
    assert_int_equal(d6_can_orientation_wire(d6_can_orientation_rad(w), &sat), w);
    assert_false(sat);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip_every_type),
      cmocka_unit_test(test_known_layout),
      cmocka_unit_test(test_pack_sample_saturation),
      cmocka_unit_test(test_pack_sample_matches_typed),
      cmocka_unit_test(test_malformed_frames),
      cmocka_unit_test(test_reserved_bits),
      cmocka_unit_test(test_command_validation),
      cmocka_unit_test(test_random_garbage),
      cmocka_unit_test(test_bit_budget),
      cmocka_unit_test(test_phys),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
