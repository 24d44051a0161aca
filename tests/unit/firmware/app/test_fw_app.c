// The sensor application's pure core (firmware/app/app.h): samples through
// decode → d6fix → codec against the double model within the wire
// quantisation; invalid samples (held values, ENC_FAULT, unbroken sequence);
// tare; zero at neutral with storage (and its failure); stream settings and
// NACKs; query, reboot, node id; config faults; heartbeat timing.
// clang-format off
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
// clang-format on
#include <math.h>
#include <string.h>

#include "app.h"
#include "can/d6_can_phys.h"
#include "delta6/delta6.h"

typedef uint8_t frames_t[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];

static uint32_t rng_state = 0x2468ACE1u;
static uint32_t rnd(void) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 17;
  rng_state ^= rng_state << 5;
  return rng_state;
}

static void make_frames(const uint16_t raw[6], frames_t f) {
  for (int i = 0; i < 6; ++i) d6_erck_encode_angle(raw[i], f[i]);
}

static void stored_cfg(const uint16_t zero[6], uint8_t img[D6CFG_IMAGE_BYTES]) {
  d6cfg_t c;
  d6cfg_default(&c);
  for (int i = 0; i < 6; ++i) c.zero_counts[i] = zero[i];
  c.zeroed = 1;
  assert_int_equal(d6cfg_encode(&c, img, D6CFG_IMAGE_BYTES), D6CFG_OK);
}

static void boot_zeroed(d6_app_t *app, const uint16_t zero[6]) {
  uint8_t img[D6CFG_IMAGE_BYTES];
  stored_cfg(zero, img);
  d6_app_init(app, img, sizeof img, false, 0);
  assert_int_equal(app->cfg_status, D6CFG_OK);
}

/* Decodes the classic frames of one sample (FORCE, MOMENT, POSITION,
 * ORIENTATION) into SI units; returns the common status and seq. */
static void decode_classic(const d6_can_frame_t *f, size_t n, double wrench[6], double pose[6],
                           uint8_t *status, uint8_t *seq) {
  assert_int_equal(n, 4);
  for (size_t k = 0; k < n; ++k) {
    d6_can_msg_type_t type;
    uint8_t node;
    d6_can_vec3_t v;
    assert_int_equal(d6_can_unpack_vec3(&f[k], &type, &node, &v), D6_CAN_OK);
    for (int i = 0; i < 3; ++i) {
      const double x = d6_can_phys_vec3(type, i, v.v[i]);
      if (type == D6_CAN_MSG_FORCE) wrench[i] = x;
      if (type == D6_CAN_MSG_MOMENT) wrench[3 + i] = x;
      if (type == D6_CAN_MSG_POSITION) pose[i] = x;
      if (type == D6_CAN_MSG_ORIENTATION) pose[3 + i] = x;
    }
    if (k == 0) {
      *status = v.status;
      *seq = v.seq;
    } else {
      assert_int_equal(v.status & ~D6_CAN_ST_SATURATED, *status & ~D6_CAN_ST_SATURATED);
      assert_int_equal(v.seq, *seq);
    }
  }
}

static d6_can_frame_t command(uint8_t node, uint8_t opcode, uint8_t token) {
  d6_can_command_t c;
  memset(&c, 0, sizeof c);
  c.opcode = opcode;
  c.token = token;
  d6_can_frame_t f;
  assert_int_equal(d6_can_pack_command(node, &c, &f), D6_CAN_OK);
  return f;
}

/* Random raw counts around random zero offsets, deflections within ±dmax. */
static void random_sample(const uint16_t zero[6], int dmax, uint16_t raw[6], int32_t delta[6]) {
  for (int i = 0; i < 6; ++i) {
    delta[i] = (int32_t)(rnd() % (uint32_t)(2 * dmax + 1)) - dmax;
    raw[i] = (uint16_t)((zero[i] + delta[i] + 16384) % 16384);
  }
}

static void test_samples_match_double_model(void **state) {
  (void)state;
  uint16_t zero[6];
  for (int i = 0; i < 6; ++i) zero[i] = (uint16_t)(rnd() & 0x3FFF);
  d6_app_t app;
  boot_zeroed(&app, zero);
  d6_params_t p;
  d6_params_default(&p);
  for (int n = 0; n < 300; ++n) {
    uint16_t raw[6];
    int32_t delta[6];
    random_sample(zero, 120, raw, delta);
    frames_t fr;
    make_frames(raw, fr);
    d6_can_frame_t out[D6_CAN_MAX_FRAMES_PER_SAMPLE];
    const size_t nf = d6_app_update(&app, fr, NULL, out, D6_CAN_MAX_FRAMES_PER_SAMPLE);
    double w[6], x[6];
    uint8_t st = 0, seq = 0;
    decode_classic(out, nf, w, x, &st, &seq);
    assert_int_equal(seq, (uint8_t)n);
    if (st & D6_CAN_ST_SATURATED) continue;
    assert_int_equal(st, 0);
    double th[6], w_ref[6], x_ref[6];
    d6_theta_from_counts(&p, delta, th);
    assert_int_equal(d6_wrench(&p, th, w_ref, x_ref), D6_OK);
    /* Wire LSB/2 (d6_can.h) plus the fixed-point budget (d6fix.h): 5 µm, 0.1 mrad, 0.02 N, 0.5 mN·m. */
    for (int i = 0; i < 3; ++i) {
      assert_true(fabs(x[i] - x_ref[i]) <= 0.5 * D6_CAN_POSITION_M_PER_LSB + 5e-6);
      assert_true(fabs(x[3 + i] - x_ref[3 + i]) <= 0.5 * D6_CAN_ORIENTATION_RAD_PER_LSB + 1e-4);
      assert_true(fabs(w[i] - w_ref[i]) <= 0.5 * D6_CAN_FORCE_N_PER_LSB + 0.02);
      assert_true(fabs(w[3 + i] - w_ref[3 + i]) <= 0.5 * D6_CAN_MOMENT_NM_PER_LSB + 0.5e-3);
    }
  }
  assert_int_equal(app.enc.invalid_samples, 0);
}

static void test_wire_bit_exact_with_d6fix(void **state) {
  (void)state;
  uint16_t zero[6] = {100, 16300, 8000, 4000, 12, 9000};
  d6_app_t app;
  boot_zeroed(&app, zero);
  for (int n = 0; n < 200; ++n) {
    uint16_t raw[6];
    int32_t delta[6];
    random_sample(zero, 300, raw, delta);
    frames_t fr;
    make_frames(raw, fr);
    d6_can_frame_t out[D6_CAN_MAX_FRAMES_PER_SAMPLE];
    (void)d6_app_update(&app, fr, NULL, out, D6_CAN_MAX_FRAMES_PER_SAMPLE);
    d6fix_state_t s;
    d6fix_wire_t w;
    assert_int_equal(d6fix_update(&app.fix, raw, zero, &s), D6FIX_OK);
    (void)d6fix_to_wire(&s, &w);
    d6_can_vec3_t v;
    d6_can_msg_type_t ty;
    assert_int_equal(d6_can_unpack_vec3(&out[0], &ty, NULL, &v), D6_CAN_OK);
    assert_memory_equal(v.v, w.force_lsb, sizeof v.v);
    assert_int_equal(d6_can_unpack_vec3(&out[2], &ty, NULL, &v), D6_CAN_OK);
    assert_memory_equal(v.v, w.pos_lsb, sizeof v.v);
  }
}

static void test_invalid_sample_holds_values_and_flags(void **state) {
  (void)state;
  uint16_t zero[6] = {8000, 8000, 8000, 8000, 8000, 8000};
  d6_app_t app;
  boot_zeroed(&app, zero);
  uint16_t raw[6] = {8050, 7990, 8010, 8003, 7995, 8020};
  frames_t fr;
  make_frames(raw, fr);
  d6_can_frame_t good[6], bad[6];
  assert_int_equal(d6_app_update(&app, fr, NULL, good, 6), 4);
  /* Corrupt encoder 3's inverted word, then a different pose. */
  raw[0] = 8100;
  make_frames(raw, fr);
  fr[2][3] ^= 0x01;
  assert_int_equal(d6_app_update(&app, fr, NULL, bad, 6), 4);
  double w0[6], x0[6], w1[6], x1[6];
  uint8_t st0, seq0, st1, seq1;
  decode_classic(good, 4, w0, x0, &st0, &seq0);
  decode_classic(bad, 4, w1, x1, &st1, &seq1);
  assert_int_equal(st1 & D6_CAN_ST_ENC_FAULT, D6_CAN_ST_ENC_FAULT);
  assert_int_equal(st0 & D6_CAN_ST_ENC_FAULT, 0);
  assert_int_equal(seq1, (uint8_t)(seq0 + 1));
  assert_memory_equal(w0, w1, sizeof w0); /* held, not computed from the bad sample */
  assert_memory_equal(x0, x1, sizeof x0);
  assert_false(app.have_state);
  assert_int_equal(app.enc.enc[2].mismatch, 1);
  assert_true(d6_app_faults(&app) & D6_CAN_FAULT_ENCODER);
  /* Diagnostic field bits raise the MAGNET fault. */
  d6_erck_encode_diag(D6_ERCK_DIAG_FIELD_WEAK, fr[4]);
  (void)d6_app_update(&app, fr, NULL, bad, 6);
  assert_true(d6_app_faults(&app) & D6_CAN_FAULT_MAGNET);
  /* Bus failure flag from the driver. */
  make_frames(raw, fr);
  uint8_t busf[6] = {0, 0, 0, 0, 0, D6_ERCK_F_BUS};
  (void)d6_app_update(&app, fr, busf, bad, 6);
  assert_false(app.sample.valid);
  assert_int_equal(app.enc.enc[5].bus, 1);
  /* Recovery. */
  (void)d6_app_update(&app, fr, NULL, bad, 6);
  assert_true(app.sample.valid);
  assert_false(d6_app_faults(&app) & D6_CAN_FAULT_ENCODER);
}

static void test_raw_and_fd_layouts(void **state) {
  (void)state;
  uint16_t zero[6] = {0};
  d6_app_t app;
  boot_zeroed(&app, zero);
  d6_can_command_t c;
  memset(&c, 0, sizeof c);
  c.opcode = D6_CAN_OP_SET_STREAM;
  c.token = 9;
  c.rate_hz = 500;
  c.content = D6_CAN_CONTENT_ALL;
  c.layout = D6_CAN_LAYOUT_FD;
  d6_can_frame_t f;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
  d6_app_reply_t r;
  d6_app_command(&app, &f, &r);
  assert_true(r.respond);
  assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
  assert_int_equal(r.ack.detail, 500);
  assert_int_equal(r.effects, D6_APP_FX_RATE | D6_APP_FX_BUS);
  uint16_t raw[6] = {10, 20, 16380, 5, 0, 30};
  frames_t fr;
  make_frames(raw, fr);
  fr[1][0] ^= 0x40; /* encoder 2: a flipped bit */
  d6_can_frame_t out[6];
  assert_int_equal(d6_app_update(&app, fr, NULL, out, 6), 2);
  d6_can_fd_sample_t s;
  d6_can_fd_raw_t rw;
  assert_int_equal(d6_can_unpack_fd_sample(&out[0], NULL, &s), D6_CAN_OK);
  assert_int_equal(d6_can_unpack_fd_raw(&out[1], NULL, &rw), D6_CAN_OK);
  assert_true(out[0].fd && out[0].brs);
  assert_int_equal(rw.err_mask, 1 << 1);
  assert_int_equal(rw.count[0], 10);
  assert_int_equal(rw.count[2], 16380);
  assert_true(s.status & D6_CAN_ST_ENC_FAULT);
  assert_int_equal(rw.seq, s.seq);
}

static void test_tare(void **state) {
  (void)state;
  uint16_t zero[6] = {5000, 5000, 5000, 5000, 5000, 5000};
  d6_app_t app;
  boot_zeroed(&app, zero);
  uint16_t raw[6] = {5080, 5040, 4950, 5010, 4990, 5030};
  frames_t fr;
  make_frames(raw, fr);
  d6_can_frame_t out[6];
  /* TARE before any sample: refused. */
  d6_can_frame_t t = command(0, D6_CAN_OP_TARE, 1);
  d6_app_reply_t r;
  d6_app_command(&app, &t, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_FAULT);
  (void)d6_app_update(&app, fr, NULL, out, 6);
  d6_app_command(&app, &t, &r);
  assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
  assert_int_equal(r.ack.token, 1);
  (void)d6_app_update(&app, fr, NULL, out, 6);
  double w[6], x[6];
  uint8_t st, seq;
  decode_classic(out, 4, w, x, &st, &seq);
  assert_true(st & D6_CAN_ST_TARED);
  for (int i = 0; i < 6; ++i) assert_true(fabs(w[i]) < 1e-3);
  assert_true(fabs(x[2] - 0.1673) < 0.01); /* pose is not tared */
  t = command(0, D6_CAN_OP_CLEAR_TARE, 2);
  d6_app_command(&app, &t, &r);
  (void)d6_app_update(&app, fr, NULL, out, 6);
  decode_classic(out, 4, w, x, &st, &seq);
  assert_false(st & D6_CAN_ST_TARED);
  assert_true(fabs(w[0]) + fabs(w[1]) + fabs(w[2]) > 0.05);
}

static void test_zero_at_neutral_stores_config(void **state) {
  (void)state;
  d6_app_t app;
  d6_app_init(&app, NULL, 0, false, 0); /* no storage: defaults */
  assert_true(d6_app_faults(&app) & D6_CAN_FAULT_NOT_ZEROED);
  uint16_t neutral[6] = {1200, 15000, 333, 8191, 16383, 0};
  frames_t fr;
  make_frames(neutral, fr);
  d6_can_frame_t out[6];
  (void)d6_app_update(&app, fr, NULL, out, 6);
  d6_can_vec3_t v;
  d6_can_msg_type_t ty;
  assert_int_equal(d6_can_unpack_vec3(&out[0], &ty, NULL, &v), D6_CAN_OK);
  assert_true(v.status & D6_CAN_ST_NOT_ZEROED);
  d6_can_frame_t z = command(0, D6_CAN_OP_ZERO, 7);
  d6_app_reply_t r;
  d6_app_command(&app, &z, &r);
  assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
  assert_true(r.effects & D6_APP_FX_STORE);
  d6cfg_t stored;
  assert_int_equal(d6cfg_decode(app.image, sizeof app.image, &stored), D6CFG_OK);
  assert_memory_equal(stored.zero_counts, neutral, sizeof neutral);
  assert_int_equal(stored.zeroed, 1);
  /* After zeroing, the neutral pose reads as the rest pose with zero wrench. */
  (void)d6_app_update(&app, fr, NULL, out, 6);
  double w[6], x[6];
  uint8_t st, seq;
  decode_classic(out, 4, w, x, &st, &seq);
  assert_int_equal(st, 0);
  for (int i = 0; i < 6; ++i) assert_true(fabs(w[i]) < 1e-3);
  assert_true(fabs(x[0]) < 1e-6 && fabs(x[1]) < 1e-6 && fabs(x[2] - 0.167301) < 2e-6);
  /* A reboot from the stored image keeps it. */
  d6_app_t again;
  d6_app_init(&again, app.image, sizeof app.image, false, 0);
  assert_int_equal(again.cfg_status, D6CFG_OK);
  assert_false(d6_app_faults(&again) & (D6_CAN_FAULT_NOT_ZEROED | D6_CAN_FAULT_CONFIG_DEFAULT));
  assert_int_equal(again.cfg_crc, app.cfg_crc);
  assert_int_equal(app.cfg_crc, d6cfg_record_crc(&app.cfg));
  d6_app_t fresh; /* defaults: another record, another identity */
  d6_app_init(&fresh, NULL, 0, false, 0);
  assert_int_not_equal(fresh.cfg_crc, app.cfg_crc);
  /* ZERO with a faulty encoder is refused. */
  fr[0][0] ^= 0x80;
  (void)d6_app_update(&app, fr, NULL, out, 6);
  d6_app_command(&app, &z, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_FAULT);
  assert_int_equal(r.effects, 0);
}

static void test_store_failure_restores(void **state) {
  (void)state;
  uint16_t zero[6] = {1, 2, 3, 4, 5, 6};
  d6_app_t app;
  boot_zeroed(&app, zero);
  const uint32_t crc = app.cfg_crc;
  assert_int_not_equal(crc, 0);
  uint16_t raw[6] = {100, 200, 300, 400, 500, 600};
  frames_t fr;
  make_frames(raw, fr);
  d6_can_frame_t out[6];
  (void)d6_app_update(&app, fr, NULL, out, 6);
  d6_can_frame_t z = command(0, D6_CAN_OP_ZERO, 3);
  d6_app_reply_t r;
  d6_app_command(&app, &z, &r);
  assert_true(r.effects & D6_APP_FX_STORE);
  d6_app_store_failed(&app, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_STORAGE);
  assert_memory_equal(app.cfg.zero_counts, zero, sizeof zero);
  assert_int_equal(app.cfg_crc, crc);
}

static void test_config_faults(void **state) {
  (void)state;
  uint16_t zero[6] = {9, 9, 9, 9, 9, 9};
  uint8_t img[D6CFG_IMAGE_BYTES];
  stored_cfg(zero, img);
  img[10] ^= 0x40; /* corrupt a zero offset: CRC mismatch */
  d6_app_t app;
  d6_app_init(&app, img, sizeof img, false, 0);
  assert_int_equal(app.cfg_status, D6CFG_ERR_CRC);
  uint16_t f = d6_app_faults(&app);
  assert_true(f & D6_CAN_FAULT_CONFIG_DEFAULT);
  assert_true(f & D6_CAN_FAULT_NOT_ZEROED);
  assert_int_equal(app.cfg.zero_counts[0], 0); /* defaults */
  memset(img, 0xFF, sizeof img);               /* erased: factory state, not a fault */
  d6_app_init(&app, img, sizeof img, true, 0);
  f = d6_app_faults(&app);
  assert_false(f & D6_CAN_FAULT_CONFIG_DEFAULT);
  assert_true(f & D6_CAN_FAULT_NOT_ZEROED);
  assert_true(f & D6_CAN_FAULT_WATCHDOG);
  /* Variant from the record reaches the pipeline. */
  d6cfg_t c;
  d6cfg_default(&c);
  c.variant = 1;
  assert_int_equal(d6cfg_encode(&c, img, sizeof img), D6CFG_OK);
  d6_app_init(&app, img, sizeof img, false, 0);
  assert_int_equal(app.fix.k_turn[3], 2 * app.fix.k_turn[0]);
}

static void test_commands_and_nacks(void **state) {
  (void)state;
  uint16_t zero[6] = {0};
  d6_app_t app;
  boot_zeroed(&app, zero);
  d6_app_reply_t r;
  /* Not our id: ignored. */
  d6_can_frame_t f = command(3, D6_CAN_OP_STOP, 1);
  d6_app_command(&app, &f, &r);
  assert_false(r.respond);
  assert_true(app.streaming);
  f = command(0, D6_CAN_OP_STOP, 1);
  d6_app_command(&app, &f, &r);
  assert_true(r.respond);
  assert_false(app.streaming);
  frames_t fr;
  uint16_t raw[6] = {0};
  make_frames(raw, fr);
  d6_can_frame_t out[6];
  assert_int_equal(d6_app_update(&app, fr, NULL, out, 6), 0);
  f = command(0, D6_CAN_OP_START, 2);
  d6_app_command(&app, &f, &r);
  assert_int_equal(d6_app_update(&app, fr, NULL, out, 6), 4);
  /* Unknown opcode, short frame, reserved bytes. */
  f = command(0, D6_CAN_OP_START, 3);
  f.data[0] = 0x55;
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_OPCODE);
  assert_int_equal(r.ack.opcode, 0x55);
  f = command(0, D6_CAN_OP_START, 4);
  f.len = 3;
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_LENGTH);
  f = command(0, D6_CAN_OP_START, 5);
  f.data[6] = 1;
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_ARGUMENT);
  /* Rates: too fast for the loop, too much for the bus. */
  d6_can_command_t c;
  memset(&c, 0, sizeof c);
  c.opcode = D6_CAN_OP_SET_STREAM;
  c.rate_hz = 5000;
  c.content = D6_CAN_CONTENT_WRENCH;
  c.layout = D6_CAN_LAYOUT_CLASSIC;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_RATE);
  /* The NACK names the limit for that content and layout; the stream stays as it was. */
  assert_int_equal(r.ack.detail, d6_app_max_rate_hz(&app, D6_CAN_CONTENT_WRENCH, D6_CAN_LAYOUT_CLASSIC));
  assert_int_equal(r.ack.detail, d6_can_max_rate_hz(D6_CAN_CONTENT_WRENCH, D6_CAN_LAYOUT_CLASSIC,
                                                    D6_APP_BUS_LOAD_MAX_PPM));
  assert_true(r.ack.detail < 5000 && r.ack.detail > 1000);
  assert_int_equal(app.rate_hz, 1000);
  assert_int_equal(app.content, D6_CAN_CONTENT_DEFAULT);
  assert_int_equal(app.layout, D6_CAN_LAYOUT_CLASSIC);
  c.rate_hz = 2000;
  c.content = D6_CAN_CONTENT_ALL;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_RATE); /* 6 classic frames at 2 kHz > 80 % */
  assert_int_equal(app.rate_hz, 1000);
  /* CAN FD, one frame per sample: 4 kHz and the protocol's top rate fit the
   * bus; above it, or above the board's own limit, NACK_RATE. */
  c.content = D6_CAN_CONTENT_DEFAULT;
  c.layout = D6_CAN_LAYOUT_FD;
  const uint16_t fd_rates[] = {4000, D6_APP_RATE_MAX_HZ};
  for (int k = 0; k < 2; ++k) {
    c.rate_hz = fd_rates[k];
    assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
    d6_app_command(&app, &f, &r);
    assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
    assert_int_equal(r.ack.detail, fd_rates[k]);
    assert_true(r.effects & D6_APP_FX_RATE);
  }
  /* Above the protocol's range (the same as the record's: 1..5000): the
   * codec does not pack it, and a frame that carries it is an argument error. */
  c.rate_hz = D6_APP_RATE_MAX_HZ + 1;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_ERR_ARG);
  c.rate_hz = D6_APP_RATE_MAX_HZ;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
  f.data[2] = (uint8_t)((D6_APP_RATE_MAX_HZ + 1) & 0xFF);
  f.data[3] = (uint8_t)((D6_APP_RATE_MAX_HZ + 1) >> 8);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_ARGUMENT);
  app.max_rate_hz = 2000; /* a board that samples at most 2 kHz (the STM32G431's SPI) */
  c.rate_hz = 4000;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_RATE);
  assert_int_equal(r.ack.detail, 2000); /* the board's limit, below the bus's */
  assert_int_equal(app.rate_hz, D6_APP_RATE_MAX_HZ); /* unchanged */
  c.rate_hz = 1000;
  c.layout = D6_CAN_LAYOUT_CLASSIC;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
  app.max_rate_hz = D6_APP_RATE_MAX_HZ;
  /* SAVE: the stream in effect becomes the stored boot values. */
  c.rate_hz = 250;
  c.content = D6_CAN_CONTENT_ALL;
  c.layout = D6_CAN_LAYOUT_FD;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
  assert_true(app.cfg.rate_hz != 250);
  f = command(0, D6_CAN_OP_SAVE, 8);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
  assert_true(r.effects & D6_APP_FX_STORE);
  assert_int_equal(app.cfg.rate_hz, 250);
  assert_int_equal(app.cfg.stream_mask, D6_CAN_CONTENT_ALL);
  assert_int_equal(app.cfg.can_fd, 1);
  assert_int_equal(r.ack.detail, app.cfg_crc);
  {
    d6cfg_t back;
    assert_int_equal(d6cfg_decode(app.image, sizeof app.image, &back), D6CFG_OK);
    assert_int_equal(back.rate_hz, 250);
    assert_int_equal(back.can_fd, 1);
    assert_int_equal(d6cfg_record_crc(&back), app.cfg_crc);
  }
  /* A failed write restores the record in effect and NACKs. */
  const uint32_t crc_saved = app.cfg_crc;
  c.rate_hz = 500;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
  d6_app_command(&app, &f, &r);
  f = command(0, D6_CAN_OP_SAVE, 9);
  d6_app_command(&app, &f, &r);
  d6_app_store_failed(&app, &r);
  assert_int_equal(r.ack.result, D6_CAN_NACK_STORAGE);
  assert_int_equal(app.cfg.rate_hz, 250);
  assert_int_equal(app.cfg_crc, crc_saved);
  /* back to the stream the rest of this test expects */
  c.rate_hz = 1000;
  c.content = D6_CAN_CONTENT_DEFAULT;
  c.layout = D6_CAN_LAYOUT_CLASSIC;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
  /* Query: ACK with the config CRC, then STATUS + INFO. */
  f = command(0, D6_CAN_OP_QUERY, 6);
  d6_app_command(&app, &f, &r);
  assert_true(r.status_info);
  assert_int_equal(r.ack.detail, app.cfg_crc);
  d6_can_frame_t si[2];
  assert_int_equal(d6_app_status_info(&app, 2500000000, si), 2);
  d6_can_status_t st;
  d6_can_info_t in;
  assert_int_equal(d6_can_unpack_status(&si[0], NULL, &st), D6_CAN_OK);
  assert_int_equal(d6_can_unpack_info(&si[1], NULL, &in), D6_CAN_OK);
  assert_int_equal(st.uptime_s, 2);
  assert_int_equal(st.rate_hz, 1000);
  assert_true(st.streaming);
  assert_int_equal(in.config_crc, app.cfg_crc);
  assert_int_equal(in.protocol, D6_CAN_PROTOCOL_VERSION);
  /* Reboot: effect only. */
  f = command(0, D6_CAN_OP_REBOOT, 7);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.effects, D6_APP_FX_REBOOT);
  assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
  /* Node id: stored, the running id unchanged until reboot. */
  memset(&c, 0, sizeof c);
  c.opcode = D6_CAN_OP_SET_NODE_ID;
  c.node_id = 5;
  assert_int_equal(d6_can_pack_command(0, &c, &f), D6_CAN_OK);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
  assert_true(r.effects & D6_APP_FX_STORE);
  assert_int_equal(app.cfg.node_id, 0);
  d6_app_t next;
  d6_app_init(&next, app.image, sizeof app.image, false, 0);
  assert_int_equal(next.cfg.node_id, 5);
  /* A later ZERO in the same session keeps the new id in the record. */
  uint16_t nraw[6] = {7, 7, 7, 7, 7, 7};
  make_frames(nraw, fr);
  (void)d6_app_update(&app, fr, NULL, out, 6);
  f = command(0, D6_CAN_OP_ZERO, 8);
  d6_app_command(&app, &f, &r);
  assert_int_equal(r.ack.result, D6_CAN_ACK_OK);
  d6_app_init(&next, app.image, sizeof app.image, false, 0);
  assert_int_equal(next.cfg.node_id, 5);
  assert_int_equal(next.cfg.zero_counts[0], 7);
  assert_int_equal(app.cfg.node_id, 0);
  assert_true(app.bad_commands >= 5);
}

static void test_heartbeat_period(void **state) {
  (void)state;
  d6_app_t app;
  d6_app_init(&app, NULL, 0, false, 1000);
  d6_can_frame_t hb[2];
  int sent = 0;
  for (int64_t t = 1000; t < 1000 + 1000000000; t += 1000000) { /* 1 s at 1 kHz */
    sent += (int)d6_app_heartbeat(&app, t, hb);
  }
  assert_int_equal(sent, 2 * 10);
  app.latched |= D6_CAN_FAULT_DEADLINE;
  assert_true(d6_app_faults(&app) & D6_CAN_FAULT_DEADLINE);
  (void)d6_app_status_info(&app, 0, hb);
  assert_false(d6_app_faults(&app) & D6_CAN_FAULT_DEADLINE); /* latched until reported */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_samples_match_double_model),
      cmocka_unit_test(test_wire_bit_exact_with_d6fix),
      cmocka_unit_test(test_invalid_sample_holds_values_and_flags),
      cmocka_unit_test(test_raw_and_fd_layouts),
      cmocka_unit_test(test_tare),
      cmocka_unit_test(test_zero_at_neutral_stores_config),
      cmocka_unit_test(test_store_failure_restores),
      cmocka_unit_test(test_config_faults),
      cmocka_unit_test(test_commands_and_nacks),
      cmocka_unit_test(test_heartbeat_period),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
