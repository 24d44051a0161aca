/// @file d6fix_fil.c
/// Firmware-in-the-loop harness for d6fix: reads test vectors, runs the
/// pipeline, writes every output bit. Built for the host (host_io.c) and for
/// Cortex-M4 / Cortex-M0+ under QEMU (semihost.c); the test requires the
/// three output files to be byte-identical. Usage: d6fix-fil IN OUT.
/// Every pipeline update (d6fix_update + d6fix_to_wire) runs between the
/// d6_insn_start/d6_insn_stop markers; one empty marked region comes first
/// (the marker overhead, subtracted by the instruction-count bench).
#include <stdint.h>
#include <string.h>

#include "d6fix/d6fix.h"
#include "fil_format.h"
#include "fil_io.h"

#define FIL_CHUNK 16

static uint16_t get16(const uint8_t *b) { return (uint16_t)(b[0] | (b[1] << 8)); }
static uint32_t get32(const uint8_t *b) { return (uint32_t)get16(b) | ((uint32_t)get16(b + 2) << 16); }
static uint8_t *put16(uint8_t *b, uint32_t v) {
  b[0] = (uint8_t)v;
  b[1] = (uint8_t)(v >> 8);
  return b + 2;
}
static uint8_t *put32(uint8_t *b, uint32_t v) { return put16(put16(b, v & 0xFFFFu), v >> 16); }

static uint8_t *put_state(uint8_t *o, const d6fix_state_t *s) {
  for (int i = 0; i < D6FIX_JOINTS; ++i)
    o = put16(o, (uint16_t)s->counts[i]);
  for (int i = 0; i < D6FIX_JOINTS; ++i)
    o = put32(o, (uint32_t)s->theta[i]);
  for (int i = 0; i < 3; ++i)
    o = put32(o, (uint32_t)s->pos_mm[i]);
  for (int i = 0; i < 3; ++i)
    o = put32(o, (uint32_t)s->rpy[i]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      o = put32(o, (uint32_t)s->R[i][j]);
  for (int i = 0; i < D6FIX_JOINTS; ++i)
    o = put32(o, (uint32_t)s->tau_nm[i]);
  for (int i = 0; i < 3; ++i)
    o = put32(o, (uint32_t)s->force_n[i]);
  for (int i = 0; i < 3; ++i)
    o = put32(o, (uint32_t)s->moment_nm[i]);
  return o;
}

static uint8_t *put_wire(uint8_t *o, const d6fix_wire_t *w) {
  for (int i = 0; i < 3; ++i)
    o = put16(o, (uint16_t)w->pos_lsb[i]);
  for (int i = 0; i < 3; ++i)
    o = put16(o, (uint16_t)w->rpy_lsb[i]);
  for (int i = 0; i < 3; ++i)
    o = put16(o, (uint16_t)w->force_lsb[i]);
  for (int i = 0; i < 3; ++i)
    o = put16(o, (uint16_t)w->moment_lsb[i]);
  return put16(o, w->sat_mask);
}

/// One pipeline vector.
static void run_pipeline(const d6fix_params_t params[3], const uint8_t *in, uint8_t *out) {
  uint16_t raw[D6FIX_JOINTS], zero[D6FIX_JOINTS];
  for (int i = 0; i < D6FIX_JOINTS; ++i) {
    raw[i] = get16(in + 2 * i);
    zero[i] = get16(in + 12 + 2 * i);
  }
  const d6fix_params_t *p = &params[get16(in + 24) % 3];
  d6fix_state_t s;
  d6fix_wire_t w;
  memset(&s, 0, sizeof s);
  memset(&w, 0, sizeof w);
  d6_insn_start();
  d6fix_status_t st = d6fix_update(p, raw, zero, &s);
  if (st == D6FIX_OK || st == D6FIX_ERR_SINGULAR)
    (void)d6fix_to_wire(&s, &w);
  d6_insn_stop();
  uint8_t *o = put32(out, (uint32_t)st);
  o = put_state(o, &s);
  (void)put_wire(o, &w);
}

/// One joint-angle vector (no range check): words 0..5 are signed counts
/// over the whole turn, so FK and wrench run outside the workspace too
/// (unreachable, singular, saturated).
static void run_theta(const d6fix_params_t params[3], const uint8_t *in, uint8_t *out) {
  d6q_bam_t th[D6FIX_JOINTS];
  for (int i = 0; i < D6FIX_JOINTS; ++i)
    th[i] = d6fix_bam_from_counts((int16_t)get16(in + 2 * i));
  d6fix_state_t s;
  d6fix_wire_t w;
  memset(&s, 0, sizeof s);
  memset(&w, 0, sizeof w);
  d6fix_status_t st = d6fix_from_theta(&params[get16(in + 24) % 3], th, &s);
  if (st == D6FIX_OK || st == D6FIX_ERR_SINGULAR)
    (void)d6fix_to_wire(&s, &w);
  uint8_t *o = put32(out, (uint32_t)st);
  o = put_state(o, &s);
  (void)put_wire(o, &w);
}

/// One primitives vector: operands a, b (i32), x (u64), n (i64), den (i32),
/// shift from the words; results of every primitive in the state slots.
static void run_primitives(const uint8_t *in, uint8_t *out) {
  int32_t a = (int32_t)get32(in);
  int32_t b = (int32_t)get32(in + 4);
  uint64_t x = (uint64_t)get32(in + 8) | ((uint64_t)get32(in + 12) << 32);
  int64_t n = (int64_t)((uint64_t)get32(in + 16) | ((uint64_t)get32(in + 20) << 32));
  int shift = get16(in + 24) % 63;
  int sat = 0;
  uint8_t *o = put32(out, 0);
  o = put32(o, (uint32_t)d6fix_sin(a));
  o = put32(o, (uint32_t)d6fix_cos(a));
  o = put32(o, (uint32_t)d6fix_atan2(a, b));
  o = put32(o, (uint32_t)d6fix_asin(a));
  o = put32(o, d6fix_isqrt64(x));
  o = put32(o, (uint32_t)d6fix_div_sat(n, b, shift, &sat));
  o = put32(o, (uint32_t)sat);
  (void)put32(o, (uint32_t)d6fix_bam_from_counts(a % 20000));
}

static int next_token(char **s, char **tok) {
  while (**s == ' ')
    ++*s;
  if (!**s)
    return 0;
  *tok = *s;
  while (**s && **s != ' ')
    ++*s;
  if (**s)
    *(*s)++ = '\0';
  return 1;
}

int fil_run(void) {
  char cmd[256];
  char *s = cmd, *prog = NULL, *inp = NULL, *outp = NULL;
  if (fil_cmdline(cmd, (int)sizeof cmd) < 0 || !next_token(&s, &prog) || !next_token(&s, &inp) ||
      !next_token(&s, &outp)) {
    fil_puts("d6fix-fil: usage: d6fix-fil IN OUT\n");
    return 2;
  }
  (void)prog;
  /* 0, 1: the published defaults, both variants; 2: short rods (60 mm), so
   * large crank angles have no FK solution */
  d6fix_params_t params[3];
  d6fix_params_default(&params[0], D6FIX_VARIANT_ORIGINAL);
  d6fix_params_default(&params[1], D6FIX_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH);
  params[2] = params[0];
  params[2].re_mm = 60 * D6Q_MM_ONE;
  if (d6fix_params_init(&params[2]) != D6FIX_OK)
    return 1;
  int fi = fil_open(inp, 0);
  if (fi < 0) {
    fil_puts("d6fix-fil: cannot open the vector file\n");
    return 1;
  }
  uint8_t hdr[FIL_HDR_SIZE];
  if (fil_read(fi, hdr, FIL_HDR_SIZE) != FIL_HDR_SIZE || memcmp(hdr, "D6FV", 4) != 0 ||
      get16(hdr + 4) != 1 || get16(hdr + 6) != FIL_IN_SIZE) {
    fil_puts("d6fix-fil: not a d6fix vector file\n");
    return 1;
  }
  uint32_t count = get32(hdr + 8);
  int fo = fil_open(outp, 1);
  if (fo < 0) {
    fil_puts("d6fix-fil: cannot open the output file\n");
    return 1;
  }
  memcpy(hdr, "D6FO", 4);
  (void)put16(hdr + 6, FIL_OUT_SIZE);
  if (fil_write(fo, hdr, FIL_HDR_SIZE) != 0)
    return 1;
  d6_insn_start(); /* empty region: marker overhead */
  d6_insn_stop();
  uint8_t in[FIL_CHUNK * FIL_IN_SIZE];
  uint8_t out[FIL_CHUNK * FIL_OUT_SIZE];
  for (uint32_t done = 0; done < count;) {
    int n = (int)(count - done < FIL_CHUNK ? count - done : FIL_CHUNK);
    if (fil_read(fi, in, n * FIL_IN_SIZE) != n * FIL_IN_SIZE) {
      fil_puts("d6fix-fil: short vector file\n");
      return 1;
    }
    memset(out, 0, sizeof out);
    for (int k = 0; k < n; ++k) {
      const uint8_t *v = in + k * FIL_IN_SIZE;
      if (get16(v + 26) == FIL_MODE_PRIMITIVES)
        run_primitives(v, out + k * FIL_OUT_SIZE);
      else if (get16(v + 26) == FIL_MODE_THETA)
        run_theta(params, v, out + k * FIL_OUT_SIZE);
      else
        run_pipeline(params, v, out + k * FIL_OUT_SIZE);
    }
    if (fil_write(fo, out, n * FIL_OUT_SIZE) != 0) {
      fil_puts("d6fix-fil: write failed\n");
      return 1;
    }
    done += (uint32_t)n;
  }
  fil_close(fo);
  fil_close(fi);
  return 0;
}
