/// @file errbudget.c
/// See errbudget.h.
#include "errbudget.h"
#include "d6_splitmix.h"

#include <math.h>
#include <string.h>

#include "can/d6_can_phys.h"
#include "d6fix/d6fix_params.h"

#define EB_PI 3.14159265358979323846

static uint64_t eb_next(uint64_t *s) { return d6_splitmix64(s); }

static double wrap_pi(double a) {
  while (a > EB_PI)
    a -= 2 * EB_PI;
  while (a < -EB_PI)
    a += 2 * EB_PI;
  return a;
}

static void upd(double *m, double v) {
  v = fabs(v);
  if (v > *m || isnan(v))
    *m = v;
}

static void compare(const d6_params_t *dp, const d6fix_params_t *fp, const int16_t c[D6_JOINTS],
                    const uint16_t zero[D6_JOINTS], d6fix_err_t *e) {
  double th[D6_JOINTS], pose[6], w[6];
  uint16_t raw[D6_JOINTS];
  for (int i = 0; i < D6_JOINTS; ++i)
    th[i] = c[i] * 2.0 * EB_PI / D6FIX_COUNTS_SDK_DIVISOR;
  d6fix_raw_from_counts(fp, c, zero, raw);
  d6fix_state_t s;
  d6fix_wire_t wi;
  d6fix_status_t fs = d6fix_update(fp, raw, zero, &s);
  d6_status_t ds = d6_check_range(dp, th);
  if (ds == D6_OK)
    ds = d6_wrench(dp, th, w, pose);
  e->samples++;
  if ((fs == D6FIX_OK) != (ds == D6_OK)) {
    e->mismatches++;
    return;
  }
  if (fs != D6FIX_OK)
    return;
  uint16_t sat = d6fix_to_wire(&s, &wi);
  if (sat)
    e->saturated++;
  e->sat_fields |= sat;
  for (int i = 0; i < 3; ++i) {
    double pz = d6fix_mm_to_m(s.pos_mm[i]);
    if (i == 2 && pz < e->z_min_m)
      e->z_min_m = pz;
    if (i == 2 && pz > e->z_max_m)
      e->z_max_m = pz;
    upd(&e->pos_um, (d6fix_mm_to_m(s.pos_mm[i]) - pose[i]) * 1e6);
    upd(&e->rot_mrad, wrap_pi(d6fix_bam_to_rad(s.rpy[i]) - pose[3 + i]) * 1e3);
    upd(&e->force_n, d6fix_n_to_n(s.force_n[i]) - w[i]);
    upd(&e->moment_mnm, (d6fix_nm_to_nm(s.moment_nm[i]) - w[3 + i]) * 1e3);
    double z_off = i == 2 ? D6_CAN_POSITION_Z_OFFSET_M : 0.0;
    /* wire fields that were clamped (flagged) carry no number to compare */
    if (!(sat & D6FIX_SAT_POS(i)))
      upd(&e->wpos_um, (wi.pos_lsb[i] * D6_CAN_POSITION_M_PER_LSB + z_off - pose[i]) * 1e6);
    if (!(sat & D6FIX_SAT_RPY(i)))
      upd(&e->wrot_mrad, (wi.rpy_lsb[i] * D6_CAN_ORIENTATION_RAD_PER_LSB - pose[3 + i]) * 1e3);
    if (!(sat & D6FIX_SAT_FORCE(i)))
      upd(&e->wforce_n, wi.force_lsb[i] * D6_CAN_FORCE_N_PER_LSB - w[i]);
    if (!(sat & D6FIX_SAT_MOMENT(i)))
      upd(&e->wmoment_mnm, (wi.moment_lsb[i] * D6_CAN_MOMENT_NM_PER_LSB - w[3 + i]) * 1e3);
    upd(&e->max_force_n, w[i]);
    upd(&e->max_moment_nm, w[3 + i]);
  }
}

int d6fix_errbudget(d6_variant_t variant, long n_random, uint64_t seed, d6fix_err_t *e) {
  d6_params_t dp;
  d6fix_params_t fp;
  d6_params_default(&dp);
  dp.variant = variant;
  if (d6fix_params_from_d6(&dp, &fp) != D6FIX_OK)
    return -1;
  memset(e, 0, sizeof *e);
  e->z_min_m = 1e9;
  e->z_max_m = -1e9;
  uint64_t st = seed;
  int16_t c[D6_JOINTS];
  uint16_t zero[D6_JOINTS];
  for (int k = 0; k < 729; ++k) { /* corners and mid-points of the range box */
    int code = k;
    for (int i = 0; i < D6_JOINTS; ++i, code /= 3) {
      c[i] = code % 3 == 0 ? fp.count_min[i] : code % 3 == 1 ? 0 : fp.count_max[i];
      zero[i] = (uint16_t)(eb_next(&st) % 16384);
    }
    compare(&dp, &fp, c, zero, e);
  }
  for (long n = 0; n < n_random; ++n) {
    for (int i = 0; i < D6_JOINTS; ++i) {
      uint32_t span = (uint32_t)(fp.count_max[i] - fp.count_min[i] + 1);
      c[i] = (int16_t)(fp.count_min[i] + (int32_t)(eb_next(&st) % span));
      zero[i] = (uint16_t)(eb_next(&st) % 16384);
    }
    compare(&dp, &fp, c, zero, e);
  }
  return 0;
}
