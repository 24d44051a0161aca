/// @file d6fix_params.c
/// Host-only bridge between delta6 (double) and d6fix (integer) parameters.
/// This file uses double by design; it is built into d6fix_host, never into
/// the integer-only library d6fix or the firmware.
#include "d6fix/d6fix_params.h"

#include <math.h>

#define D6FIX_PI 3.14159265358979323846

static int to_q(double v, double scale, int32_t *out) {
  double q = floor(v * scale + 0.5);
  if (!isfinite(q) || q > 2147483647.0 || q < -2147483647.0)
    return 0;
  *out = (int32_t)q;
  return 1;
}

d6fix_status_t d6fix_params_from_d6(const d6_params_t *in, d6fix_params_t *out) {
  if (!in || !out || d6_params_validate(in) != D6_OK)
    return D6FIX_ERR_PARAM;
  const double mm = 65536.0;
  int ok = to_q(in->rf_mm, mm, &out->rf_mm) && to_q(in->re_mm, mm, &out->re_mm) &&
           to_q(in->f_mm, mm, &out->f_mm) && to_q(in->e_mm, mm, &out->e_mm) &&
           to_q(in->z_offset_mm, mm, &out->z_offset_mm);
  /* θ_offset: nearest BAM, wrapped into int32 */
  double turns = in->theta_offset_rad / (2.0 * D6FIX_PI);
  turns -= floor(turns + 0.5);
  ok = ok && to_q(turns, 4294967296.0, &out->theta_offset);
  for (int i = 0; i < D6FIX_JOINTS; ++i) {
    ok = ok && to_q(d6_joint_stiffness(in, i) * 2.0 * D6FIX_PI, 16777216.0, &out->k_turn[i]);
    out->joint_sign[i] = in->joint_sign[i];
    double cmin = ceil(in->theta_min_rad[i] * D6FIX_COUNTS_SDK_DIVISOR / (2.0 * D6FIX_PI) - 1e-9);
    double cmax = floor(in->theta_max_rad[i] * D6FIX_COUNTS_SDK_DIVISOR / (2.0 * D6FIX_PI) + 1e-9);
    if (cmin < -8191.0)
      cmin = -8191.0;
    if (cmax > 8191.0)
      cmax = 8191.0;
    if (!(cmin <= 0.0 && cmax >= 0.0))
      return D6FIX_ERR_PARAM;
    out->count_min[i] = (int16_t)cmin;
    out->count_max[i] = (int16_t)cmax;
  }
  if (!ok)
    return D6FIX_ERR_PARAM;
  return d6fix_params_init(out);
}

int d6fix_counts_from_theta(const double theta_rad[D6FIX_JOINTS], int16_t counts[D6FIX_JOINTS]) {
  int clamped = 0;
  for (int i = 0; i < D6FIX_JOINTS; ++i) {
    double c = floor(theta_rad[i] * D6FIX_COUNTS_SDK_DIVISOR / (2.0 * D6FIX_PI) + 0.5);
    if (!(c <= 8191.0)) { /* also NaN */
      c = 8191.0;
      clamped = 1;
    }
    if (c < -8192.0) {
      c = -8192.0;
      clamped = 1;
    }
    counts[i] = (int16_t)c;
  }
  return clamped;
}

void d6fix_raw_from_counts(const d6fix_params_t *p, const int16_t counts[D6FIX_JOINTS],
                           const uint16_t zero[D6FIX_JOINTS], uint16_t raw[D6FIX_JOINTS]) {
  for (int i = 0; i < D6FIX_JOINTS; ++i) {
    int32_t d = p->joint_sign[i] < 0 ? -(int32_t)counts[i] : (int32_t)counts[i];
    raw[i] = (uint16_t)(((int32_t)zero[i] + d) & 0x3FFF);
  }
}

double d6fix_bam_to_rad(d6q_bam_t a) { return (double)a * (2.0 * D6FIX_PI / 4294967296.0); }
double d6fix_mm_to_m(d6q_mm_t v) { return (double)v / 65536.0 / 1000.0; }
double d6fix_n_to_n(d6q_n_t v) { return (double)v / 65536.0; }
double d6fix_nm_to_nm(d6q_nm_t v) { return (double)v / 16777216.0; }
