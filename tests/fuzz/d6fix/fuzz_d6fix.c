/// @file fuzz_d6fix.c
/// Fuzz target: the fixed-point pipeline (common/d6fix) with any parameters
/// and any counts. Byte 0 bit 0 picks where the parameters come from: the
/// defaults of either variant with fuzzed joint signs, ranges and stiffness,
/// or every base field from the input (d6fix_params_init decides). Then any
/// number of (raw, zero) count sets. Invariants: init accepts only what
/// check accepts; counts beyond 14 bits are refused; OK means the counts are
/// inside the range and the wire values round-trip the saturation flags.
#include "d6fix/d6fix.h"
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  d6_fuzz_in_t in = {data, size};
  const uint8_t mode = d6_fuzz_u8(&in);
  d6fix_params_t p;
  d6fix_params_default(&p, (mode & 2u) ? D6FIX_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH
                                      : D6FIX_VARIANT_ORIGINAL);
  D6_FUZZ_CHECK(d6fix_params_check(&p) == D6FIX_OK);
  if (mode & 1u) {
    p.rf_mm = (d6q_mm_t)d6_fuzz_u32(&in);
    p.re_mm = (d6q_mm_t)d6_fuzz_u32(&in);
    p.f_mm = (d6q_mm_t)d6_fuzz_u32(&in);
    p.e_mm = (d6q_mm_t)d6_fuzz_u32(&in);
    p.theta_offset = (d6q_bam_t)d6_fuzz_u32(&in);
    p.z_offset_mm = (d6q_mm_t)d6_fuzz_u32(&in);
  }
  if (mode & 4u) {
    for (int i = 0; i < D6FIX_JOINTS; ++i) {
      p.k_turn[i] = (d6q_kturn_t)d6_fuzz_u32(&in);
      p.joint_sign[i] = (int8_t)d6_fuzz_u8(&in);
      p.count_min[i] = (int16_t)d6_fuzz_u16(&in);
      p.count_max[i] = (int16_t)d6_fuzz_u16(&in);
    }
  }
  const d6fix_status_t pi = d6fix_params_init(&p);
  if (pi != D6FIX_OK) {
    D6_FUZZ_CHECK(pi == D6FIX_ERR_PARAM);
    return 0;
  }
  D6_FUZZ_CHECK(d6fix_params_check(&p) == D6FIX_OK);
  while (in.n > 0) {
    uint16_t raw[D6FIX_JOINTS], zero[D6FIX_JOINTS];
    int big = 0;
    for (int i = 0; i < D6FIX_JOINTS; ++i) {
      raw[i] = d6_fuzz_u16(&in);
      zero[i] = d6_fuzz_u16(&in);
      if (!(mode & 8u)) {
        raw[i] &= 0x3FFFu;
        zero[i] &= 0x3FFFu;
      }
      if (raw[i] > 16383u || zero[i] > 16383u) big = 1;
    }
    d6fix_state_t st;
    const d6fix_status_t s = d6fix_update(&p, raw, zero, &st);
    D6_FUZZ_CHECK(d6fix_status_str(s) != NULL);
    if (big) {
      D6_FUZZ_CHECK(s != D6FIX_OK);
      continue;
    }
    int16_t counts[D6FIX_JOINTS];
    D6_FUZZ_CHECK(d6fix_counts(&p, raw, zero, counts) == D6FIX_OK);
    const d6fix_status_t r = d6fix_check_range(&p, counts);
    if (r != D6FIX_OK) {
      D6_FUZZ_CHECK(s == D6FIX_ERR_OUT_OF_RANGE);
      continue;
    }
    if (s != D6FIX_OK && s != D6FIX_ERR_SINGULAR) continue;
    for (int i = 0; i < D6FIX_JOINTS; ++i) D6_FUZZ_CHECK(st.counts[i] == counts[i]);
    d6fix_wire_t w;
    const uint16_t sat = d6fix_to_wire(&st, &w);
    D6_FUZZ_CHECK(sat == w.sat_mask && (sat & ~0x0FFFu) == 0);
    const int16_t *f[4] = {w.pos_lsb, w.rpy_lsb, w.force_lsb, w.moment_lsb};
    for (int q = 0; q < 4; ++q)
      for (int i = 0; i < 3; ++i)
        if ((sat >> (3 * q + i)) & 1u) D6_FUZZ_CHECK(f[q][i] == INT16_MAX || f[q][i] == INT16_MIN);
  }
  return 0;
}

void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  /* Defaults, neutral pose and a deflection, both variants. */
  for (uint8_t mode = 0; mode < 4; mode = (uint8_t)(mode + 2)) {
    uint8_t b[1 + 2 * 24];
    b[0] = mode;
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < 6; ++i) {
        const uint16_t raw = (uint16_t)(8000 + (k ? 300 * (i - 2) : 0)), zero = 8000;
        uint8_t *q = b + 1 + 24 * k + 4 * i;
        q[0] = (uint8_t)raw;
        q[1] = (uint8_t)(raw >> 8);
        q[2] = (uint8_t)zero;
        q[3] = (uint8_t)(zero >> 8);
      }
    d6_fuzz_emit(sd, b, sizeof b);
  }
  /* Base fields given (the defaults in mm Q-format come from the library). */
  d6fix_params_t p;
  d6fix_params_default(&p, D6FIX_VARIANT_ORIGINAL);
  uint8_t b[1 + 24 + 24];
  b[0] = 1;
  const int32_t v[6] = {p.rf_mm, p.re_mm, p.f_mm, p.e_mm, p.theta_offset, p.z_offset_mm};
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 4; ++k) b[1 + 4 * i + k] = (uint8_t)((uint32_t)v[i] >> (8 * k));
  for (int i = 0; i < 24; ++i) b[25 + i] = (uint8_t)(i * 29u);
  d6_fuzz_emit(sd, b, sizeof b);
}
