/// @file test_d6fix_pipeline.c
/// The d6fix pipeline: error budget against the double model over the whole
/// joint range (both spring variants), counts and wrap-around, out-of-range
/// and malformed input, parameter bounds, wire scaling with saturation flags,
/// and the unreachable / singular behaviour outside the range.
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "can/d6_can_phys.h"
#include "d6fix/d6fix.h"
#include "d6fix/d6fix_params.h"
#include "errbudget.h"

#define PI 3.14159265358979323846

static void budget(d6_variant_t v) {
  d6fix_err_t e;
  assert_int_equal(d6fix_errbudget(v, 100000, 42 + (uint64_t)v, &e), 0);
  printf("%s: %ld samples: pos %.4f um, rot %.5f mrad, force %.6f N, moment %.5f mN·m; "
         "wire: %.3f um, %.4f mrad, %.5f N, %.4f mN·m; %ld with a saturated wire field "
         "(mask 0x%03x; z %.4f..%.4f m, |F| <= %.2f N, |M| <= %.3f N·m)\n",
         d6_variant_name(v), e.samples, e.pos_um, e.rot_mrad, e.force_n, e.moment_mnm, e.wpos_um,
         e.wrot_mrad, e.wforce_n, e.wmoment_mnm, e.saturated, e.sat_fields, e.z_min_m, e.z_max_m, e.max_force_n,
         e.max_moment_nm);
  assert_int_equal(e.mismatches, 0);
  assert_true(e.samples == 100729);
  /* the budgets: the outer bound */
  assert_true(e.pos_um <= D6FIX_BUDGET_POS_UM);
  assert_true(e.rot_mrad <= D6FIX_BUDGET_ROT_MRAD);
  assert_true(e.force_n <= D6FIX_BUDGET_FORCE_N);
  assert_true(e.moment_mnm <= D6FIX_BUDGET_MOMENT_MNM);
  assert_true(e.wpos_um <= D6FIX_BUDGET_POS_UM);
  assert_true(e.wrot_mrad <= D6FIX_BUDGET_ROT_MRAD);
  assert_true(e.wforce_n <= D6FIX_BUDGET_FORCE_N);
  assert_true(e.wmoment_mnm <= D6FIX_BUDGET_MOMENT_MNM);
  /* regression bounds near the measured maxima (errbudget.h) */
  assert_true(e.pos_um <= D6FIX_REGRESS_POS_UM);
  assert_true(e.rot_mrad <= D6FIX_REGRESS_ROT_MRAD);
  assert_true(e.force_n <= D6FIX_REGRESS_FORCE_N);
  assert_true(e.moment_mnm <= D6FIX_REGRESS_MOMENT_MNM);
  /* the wire adds at most half an LSB */
  assert_true(e.wpos_um <= D6FIX_REGRESS_WPOS_UM);
  assert_true(e.wrot_mrad <= D6FIX_REGRESS_WROT_MRAD);
  assert_true(e.wforce_n <= D6FIX_REGRESS_WFORCE_N);
  assert_true(e.wmoment_mnm <= D6FIX_REGRESS_WMOMENT_MNM);
}

static void test_budget_original(void **state) {
  (void)state;
  budget(D6_VARIANT_ORIGINAL);
}

static void test_budget_double_springs(void **state) {
  (void)state;
  budget(D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH);
}

static void test_params_default_matches_d6(void **state) {
  (void)state;
  for (int v = 0; v < 2; ++v) {
    d6_params_t dp;
    d6fix_params_t a, b;
    d6_params_default(&dp);
    dp.variant = (d6_variant_t)v;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    d6fix_params_default(&a, (d6fix_variant_t)v);
    assert_int_equal(d6fix_params_from_d6(&dp, &b), D6FIX_OK);
    assert_memory_equal(&a, &b, sizeof a);
    assert_int_equal(d6fix_params_check(&a), D6FIX_OK);
  }
  d6fix_params_t p;
  d6fix_params_default(&p, D6FIX_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH);
  assert_int_equal(p.k_turn[3], 2 * p.k_turn[0]);
  assert_int_equal(p.k_turn[4], 2 * p.k_turn[0]);
  assert_int_equal(p.k_turn[5], p.k_turn[0]);
  /* range ±0.6 rad in counts, rounded inward */
  assert_int_equal(p.count_max[0], 1564);
  assert_int_equal(p.count_min[5], -1564);
}

static void test_params_bounds(void **state) {
  (void)state;
  d6fix_params_t ok, p;
  d6fix_params_default(&ok, D6FIX_VARIANT_ORIGINAL);
#define REJECT(stmt)                                         \
  do {                                                       \
    p = ok;                                                  \
    stmt;                                                    \
    assert_int_equal(d6fix_params_init(&p), D6FIX_ERR_PARAM); \
    assert_int_equal(d6fix_params_check(&p), D6FIX_ERR_PARAM); \
  } while (0)
  REJECT(p.rf_mm = 0);
  REJECT(p.rf_mm = 81 * D6Q_MM_ONE);
  REJECT(p.re_mm = p.rf_mm);
  REJECT(p.re_mm = 251 * D6Q_MM_ONE);
  REJECT(p.e_mm = p.f_mm + 1);
  REJECT(p.e_mm = p.f_mm - p.rf_mm - 4 * D6Q_MM_ONE); /* t < rf + 5 mm */
  REJECT(p.z_offset_mm = -1);
  REJECT(p.joint_sign[2] = 0);
  REJECT(p.k_turn[1] = -1);
  REJECT(p.count_min[0] = 1);
  REJECT(p.count_max[4] = -1);
  REJECT(p.count_max[4] = 8192);
  REJECT(p.count_min[3] = -8192);
  p = ok;
  p.d.re2_mm2_q32 += 1; /* derived field edited by hand */
  assert_int_equal(d6fix_params_check(&p), D6FIX_ERR_PARAM);
  assert_int_equal(d6fix_params_check(NULL), D6FIX_ERR_PARAM);
  assert_int_equal(d6fix_params_init(NULL), D6FIX_ERR_PARAM);
  /* a different but valid geometry converts and runs */
  d6_params_t dp;
  d6_params_default(&dp);
  dp.rf_mm = 30.0;
  dp.re_mm = 100.0;
  assert_int_equal(d6fix_params_from_d6(&dp, &p), D6FIX_OK);
  dp.rf_mm = 200.0; /* beyond the fixed-point bounds */
  assert_int_equal(d6fix_params_from_d6(&dp, &p), D6FIX_ERR_PARAM);
}

static void test_counts_wrap(void **state) {
  (void)state;
  d6fix_params_t p;
  d6fix_params_default(&p, D6FIX_VARIANT_ORIGINAL);
  uint16_t zero[6] = {16380, 3, 100, 16380, 3, 8192};
  uint16_t raw[6] = {5, 16383, 100, 5, 16383, 0};
  int16_t c[6];
  assert_int_equal(d6fix_counts(&p, raw, zero, c), D6FIX_OK);
  assert_int_equal(c[0], 9);     /* 5 − 16380 wraps to +9 */
  assert_int_equal(c[1], -4);    /* 16383 − 3 wraps to −4 */
  assert_int_equal(c[2], 0);
  assert_int_equal(c[3], -9);    /* sign −1 */
  assert_int_equal(c[4], 4);
  assert_int_equal(c[5], 8192);  /* −8192, sign −1 */
  /* d6fix_update gives the same counts and angles */
  d6fix_state_t s;
  raw[5] = 8192;
  assert_int_equal(d6fix_update(&p, raw, zero, &s), D6FIX_OK);
  assert_int_equal(s.counts[0], 9);
  assert_int_equal(s.counts[3], -9);
  assert_int_equal(s.theta[0], d6fix_bam_from_counts(9));
  assert_int_equal(s.theta[3], d6fix_bam_from_counts(-9));
  /* direction signs: joint 4 positive counts give a negative angle */
  assert_true(s.theta[3] < 0);
}

static void test_out_of_range(void **state) {
  (void)state;
  d6fix_params_t p;
  d6fix_params_default(&p, D6FIX_VARIANT_ORIGINAL);
  uint16_t zero[6] = {0, 1000, 8000, 16383, 5, 12000};
  for (int j = 0; j < 6; ++j) {
    for (int side = 0; side < 2; ++side) {
      for (int inside = 0; inside < 2; ++inside) {
        int16_t c[6] = {0, 0, 0, 0, 0, 0};
        c[j] = side ? (int16_t)(p.count_max[j] + !inside) : (int16_t)(p.count_min[j] - !inside);
        uint16_t raw[6];
        d6fix_raw_from_counts(&p, c, zero, raw);
        d6fix_state_t s;
        memset(&s, 0x5A, sizeof s);
        d6fix_status_t st = d6fix_update(&p, raw, zero, &s);
        if (inside) {
          assert_int_equal(st, D6FIX_OK);
          continue;
        }
        assert_int_equal(st, D6FIX_ERR_OUT_OF_RANGE);
        assert_int_equal(s.counts[j], c[j]);
        assert_int_equal(s.theta[j], d6fix_bam_from_counts(c[j]));
        assert_int_equal(s.pos_mm[0], 0x5A5A5A5A); /* not a number: left untouched */
        assert_int_equal(s.force_n[2], 0x5A5A5A5A);
        /* the double model agrees at the boundary */
        double th[6];
        for (int i = 0; i < 6; ++i)
          th[i] = c[i] * 2 * PI / 16383;
        d6_params_t dp;
        d6_params_default(&dp);
        assert_int_equal(d6_check_range(&dp, th), D6_ERR_OUT_OF_RANGE);
      }
    }
  }
  /* far away (half a turn) as well */
  int16_t c[6] = {8191, 0, 0, 0, 0, -8192};
  uint16_t raw[6];
  d6fix_raw_from_counts(&p, c, zero, raw);
  d6fix_state_t s;
  assert_int_equal(d6fix_update(&p, raw, zero, &s), D6FIX_ERR_OUT_OF_RANGE);
}

static void test_input_errors(void **state) {
  (void)state;
  d6fix_params_t p;
  d6fix_params_default(&p, D6FIX_VARIANT_ORIGINAL);
  uint16_t zero[6] = {0}, raw[6] = {0};
  d6fix_state_t s;
  memset(&s, 0x33, sizeof s);
  raw[2] = 16384;
  assert_int_equal(d6fix_update(&p, raw, zero, &s), D6FIX_ERR_INPUT);
  assert_int_equal(s.counts[0], 0x3333); /* untouched */
  raw[2] = 0;
  zero[5] = 0xFFFF;
  assert_int_equal(d6fix_update(&p, raw, zero, &s), D6FIX_ERR_INPUT);
  int16_t c[6];
  assert_int_equal(d6fix_counts(&p, raw, zero, c), D6FIX_ERR_INPUT);
  zero[5] = 0;
  assert_int_equal(d6fix_update(NULL, raw, zero, &s), D6FIX_ERR_INPUT);
  assert_int_equal(d6fix_update(&p, NULL, zero, &s), D6FIX_ERR_INPUT);
  assert_int_equal(d6fix_update(&p, raw, NULL, &s), D6FIX_ERR_INPUT);
  assert_int_equal(d6fix_update(&p, raw, zero, NULL), D6FIX_ERR_INPUT);
  d6q_bam_t th[6] = {0};
  d6q_mm_t pos[3];
  d6q_bam_t rpy[3];
  d6q_trig_t R[3][3];
  assert_int_equal(d6fix_fk(&p, th, NULL, rpy, R), D6FIX_ERR_INPUT);
  assert_int_equal(d6fix_from_theta(&p, NULL, &s), D6FIX_ERR_INPUT);
  /* neutral pose: z = 167.301 mm, zero wrench, identity rotation */
  assert_int_equal(d6fix_fk(&p, th, pos, rpy, R), D6FIX_OK);
  assert_true(fabs(d6fix_mm_to_m(pos[2]) - 0.167301) < 1e-6);
  assert_int_equal(R[0][0], D6Q_TRIG_ONE);
  assert_int_equal(rpy[0], 0);
  assert_int_equal(d6fix_update(&p, raw, zero, &s), D6FIX_OK);
  for (int i = 0; i < 3; ++i) {
    assert_int_equal(s.force_n[i], 0);
    assert_int_equal(s.moment_nm[i], 0);
  }
  for (int k = 0; k <= D6FIX_ERR_PARAM + 1; ++k)
    assert_non_null(d6fix_status_str((d6fix_status_t)k));
}

static double round_half_up(double v) { return floor(v + 0.5); }

static void test_wire(void **state) {
  (void)state;
  d6fix_state_t s;
  d6fix_wire_t w;
  memset(&s, 0, sizeof s);
  /* every field against a double reference of the scale, on random values
   * inside the int16 window; exact ties do not occur for these scales except
   * by construction, so compare within 1e-6 LSB of the rounding point */
  uint64_t st = 99;
  for (int n = 0; n < 100000; ++n) {
    for (int i = 0; i < 3; ++i) {
      st = st * 6364136223846793005ull + 1442695040888963407ull;
      int32_t r = (int32_t)(st >> 32);
      /* inside 0.98 × the int16 window of each scale */
      s.pos_mm[i] = (i == 2 ? 167 * D6Q_MM_ONE : 0) +
                    r % (d6q_mm_t)(0.98 * 32767 * D6_CAN_POSITION_M_PER_LSB * 1e3 * D6Q_MM_ONE);
      s.rpy[i] = r % (d6q_bam_t)(0.98 * 32767 * D6_CAN_ORIENTATION_RAD_PER_LSB / (2 * PI) * 4294967296.0);
      s.force_n[i] = r % (d6q_n_t)(0.98 * 32767 * D6_CAN_FORCE_N_PER_LSB * D6Q_N_ONE);
      s.moment_nm[i] = r % (d6q_nm_t)(0.98 * 32767 * D6_CAN_MOMENT_NM_PER_LSB * D6Q_NM_ONE);
    }
    assert_int_equal(d6fix_to_wire(&s, &w), 0);
    assert_int_equal(w.sat_mask, 0);
    for (int i = 0; i < 3; ++i) {
      /* exact in double: integer ratios times a power of two */
      double lsb = s.pos_mm[i] * (1e6 / D6_CAN_POSITION_LSB_NM) / 65536.0 -
                   (i == 2 ? (double)D6_CAN_POSITION_Z_OFFSET_UM * 1000 / D6_CAN_POSITION_LSB_NM : 0);
      assert_true(fabs(w.pos_lsb[i] - round_half_up(lsb)) < 1e-9);
      double rr = d6fix_bam_to_rad(s.rpy[i]) / D6_CAN_ORIENTATION_RAD_PER_LSB;
      assert_true(fabs(w.rpy_lsb[i] - rr) <= 0.5 + 1e-5); /* scale rounded to 2^-31 */
      assert_true(fabs(w.force_lsb[i] - round_half_up(s.force_n[i] * (1e6 / D6_CAN_FORCE_LSB_UN) / 65536.0)) < 1e-9);
      double mm = s.moment_nm[i] * (1e9 / D6_CAN_MOMENT_LSB_NNM) / 16777216.0;
      assert_true(fabs(w.moment_lsb[i] - round_half_up(mm)) < 1e-9);
    }
  }
  /* ties round half up (125 µm and 500 mN are ties or exact for 1 and 2 µm / mN) */
  s.pos_mm[0] = 8192;  /* 125 µm */
  s.pos_mm[1] = -8192; /* −125 µm */
  s.pos_mm[2] = 167 * D6Q_MM_ONE;
  s.force_n[0] = 32768; /* 500 mN exactly */
  (void)d6fix_to_wire(&s, &w);
  assert_int_equal(w.pos_lsb[0], (int)floor(125000.0 / D6_CAN_POSITION_LSB_NM + 0.5));
  assert_int_equal(w.pos_lsb[1], (int)floor(-125000.0 / D6_CAN_POSITION_LSB_NM + 0.5));
  assert_int_equal(w.pos_lsb[2], 0);
  assert_int_equal(w.force_lsb[0], (int)floor(500000.0 / D6_CAN_FORCE_LSB_UN + 0.5));
  /* saturation: clamped and flagged per field (values 1.1 × the window) */
  memset(&s, 0, sizeof s);
  s.pos_mm[2] = 167 * D6Q_MM_ONE;
  s.rpy[2] = (d6q_bam_t)(1.1 * 32767 * D6_CAN_ORIENTATION_RAD_PER_LSB / (2 * PI) * 4294967296.0);
  s.force_n[1] = -(d6q_n_t)(1.1 * 32767 * D6_CAN_FORCE_N_PER_LSB * D6Q_N_ONE);
  s.moment_nm[2] = INT32_MAX;
  uint16_t m = d6fix_to_wire(&s, &w);
  assert_int_equal(m, w.sat_mask);
  assert_int_equal(m, D6FIX_SAT_RPY(2) | D6FIX_SAT_FORCE(1) | D6FIX_SAT_MOMENT(2));
  assert_int_equal(w.rpy_lsb[2], INT16_MAX);
  assert_int_equal(w.force_lsb[1], INT16_MIN);
  assert_int_equal(w.moment_lsb[2], INT16_MAX);
  assert_int_equal(w.pos_lsb[2], 0);
  /* z below the wire window (167 mm − 32767 LSB) */
  s.pos_mm[2] = (d6q_mm_t)((167 - 1.1 * 32767 * D6_CAN_POSITION_M_PER_LSB * 1e3) * D6Q_MM_ONE);
  assert_int_equal(d6fix_to_wire(&s, &w) & D6FIX_SAT_POS(2), D6FIX_SAT_POS(2));
  assert_int_equal(w.pos_lsb[2], INT16_MIN);
  /* every int32 input converts without overflow (UBSan checks in the ASan build) */
  for (int k = 0; k < 3; ++k) {
    s.pos_mm[k] = k ? INT32_MIN : INT32_MAX;
    s.rpy[k] = k ? INT32_MIN : INT32_MAX;
    s.force_n[k] = k ? INT32_MIN : INT32_MAX;
    s.moment_nm[k] = k ? INT32_MIN : INT32_MAX;
  }
  assert_int_equal(d6fix_to_wire(&s, &w), 0x0FFF);
}

/// Outside the range: sweep crank 1 over a full turn (others 0). Every status
/// is OK, UNREACHABLE or SINGULAR; UNREACHABLE where the double model says
/// so too; saturation of the wrench near the rod–crank singularity is
/// flagged, not wrapped; where both succeed with moderate forces they agree.
static void test_sweep_outside_range(void **state) {
  (void)state;
  d6fix_params_t p;
  d6_params_t dp;
  d6_params_default(&dp);
  d6fix_params_default(&p, D6FIX_VARIANT_ORIGINAL);
  int n_ok = 0, n_unr = 0, n_sing = 0, n_agree = 0;
  for (int k = -8191; k < 8192; k += 4) { /* (−π, π): the BAM range */
    d6q_bam_t th[6] = {d6fix_bam_from_counts(k), 0, 0, 0, 0, d6fix_bam_from_counts(k / 8)};
    double thd[6] = {k * 2 * PI / 16383, 0, 0, 0, 0, (k / 8) * 2 * PI / 16383};
    d6fix_state_t s;
    d6fix_status_t st = d6fix_from_theta(&p, th, &s);
    double pose[6], w[6];
    d6_status_t ds = d6_wrench(&dp, thd, w, pose);
    assert_true(st == D6FIX_OK || st == D6FIX_ERR_UNREACHABLE || st == D6FIX_ERR_SINGULAR);
    if (st == D6FIX_ERR_UNREACHABLE) {
      n_unr++;
      assert_int_not_equal(ds, D6_OK == ds && 0); /* reported, not a number */
      continue;
    }
    if (st == D6FIX_ERR_SINGULAR) {
      n_sing++;
      /* the wrench is clamped, never wrapped: it points the same way as the double one */
      if (ds == D6_OK && isfinite(w[2]) && fabs(w[2]) > 1000)
        assert_true((s.force_n[2] > 0) == (w[2] > 0));
      continue;
    }
    n_ok++;
    if (ds == D6_OK && fabs(w[0]) + fabs(w[1]) + fabs(w[2]) < 100) {
      n_agree++;
      for (int i = 0; i < 3; ++i) {
        double ep = fabs(d6fix_mm_to_m(s.pos_mm[i]) - pose[i]), ef = fabs(d6fix_n_to_n(s.force_n[i]) - w[i]);
        if (ep > 5e-6 || ef > 0.02)
          printf("k %d: pos err %.3g m, force err %.3g N (F %g %g %g)\n", k, ep, ef, w[0], w[1], w[2]);
        assert_true(ep < 5e-6);
        assert_true(ef < 0.02);
      }
    }
  }
  printf("sweep: %d ok (%d compared), %d unreachable, %d singular\n", n_ok, n_agree, n_unr, n_sing);
  assert_true(n_ok > 0);
  assert_true(n_unr + n_sing > 0); /* the sweep reaches beyond the workspace */
}

/// A geometry with short rods: the FK has no solution for large crank angles;
/// both models say unreachable there.
static void test_unreachable(void **state) {
  (void)state;
  d6_params_t dp;
  d6fix_params_t p;
  d6_params_default(&dp);
  dp.re_mm = 60.0;
  assert_int_equal(d6fix_params_from_d6(&dp, &p), D6FIX_OK);
  int both = 0, disagree = 0;
  for (int k = -4000; k <= 4000; k += 8) {
    d6q_bam_t th[6] = {d6fix_bam_from_counts(k), d6fix_bam_from_counts(-k / 2), 0, 0, 0, 0};
    double thd[6] = {k * 2 * PI / 16383, (-k / 2) * 2 * PI / 16383, 0, 0, 0, 0};
    d6q_mm_t pos[3];
    d6q_bam_t rpy[3];
    d6q_trig_t R[3][3];
    d6fix_status_t st = d6fix_fk(&p, th, pos, rpy, R);
    double pose[6];
    d6_status_t ds = d6_fk(&dp, thd, pose);
    if (st == D6FIX_ERR_UNREACHABLE && ds == D6_ERR_UNREACHABLE)
      both++;
    else if ((st == D6FIX_OK) != (ds == D6_OK))
      disagree++; /* only right at the boundary of the workspace */
  }
  printf("unreachable: %d agree, %d differ at the boundary\n", both, disagree);
  assert_true(both > 10);
  assert_true(disagree <= 2);
}

/// Configurable geometry: random geometries inside the fixed-point bounds,
/// random joint angles in ±0.6 rad: where the double model has a solution
/// with moderate forces, the budgets hold; every status is a defined one;
/// angles over the whole turn never trip UBSan (ASan build).
static void test_random_geometry(void **state) {
  (void)state;
  uint64_t st = 777;
#define U01() ((double)((st = st * 6364136223846793005ull + 1442695040888963407ull) >> 11) / 9007199254740992.0)
  int compared = 0;
  double ep = 0, er = 0, ef = 0, em = 0;
  for (int g = 0; g < 300; ++g) {
    d6_params_t dp;
    d6_params_default(&dp);
    dp.rf_mm = 20 + 40 * U01();
    dp.re_mm = dp.rf_mm + 40 + 120 * U01();
    dp.f_mm = 50 + 70 * U01();
    dp.e_mm = 5 + (dp.f_mm - dp.rf_mm - 15) * U01();
    dp.z_offset_mm = 100 * U01();
    dp.k_s_nm_per_rad = 0.2 + 2 * U01();
    dp.variant = (d6_variant_t)(g & 1);
    d6fix_params_t fp;
    if (d6fix_params_from_d6(&dp, &fp) != D6FIX_OK)
      continue; /* e.g. t − rf < 5 mm */
    for (int n = 0; n < 100; ++n) {
      double th[6];
      d6q_bam_t tb[6];
      int whole = n % 4 == 3;
      for (int i = 0; i < 6; ++i) {
        int c = whole ? (int)(U01() * 16382) - 8191 : (int)(U01() * 3128) - 1564;
        th[i] = c * 2 * PI / 16383;
        tb[i] = d6fix_bam_from_counts(c);
      }
      d6fix_state_t s;
      d6fix_status_t fs = d6fix_from_theta(&fp, tb, &s);
      assert_true(fs == D6FIX_OK || fs == D6FIX_ERR_UNREACHABLE || fs == D6FIX_ERR_SINGULAR);
      double pose[6], w[6];
      if (whole || fs != D6FIX_OK || d6_wrench(&dp, th, w, pose) != D6_OK)
        continue;
      if (fabs(w[0]) + fabs(w[1]) + fabs(w[2]) > 200)
        continue; /* near the rod–crank singularity: not a sensor reading */
      compared++;
      for (int i = 0; i < 3; ++i) {
        ep = fmax(ep, fabs(d6fix_mm_to_m(s.pos_mm[i]) - pose[i]) * 1e6);
        er = fmax(er, fabs(remainder(d6fix_bam_to_rad(s.rpy[i]) - pose[3 + i], 2 * PI)) * 1e3);
        ef = fmax(ef, fabs(d6fix_n_to_n(s.force_n[i]) - w[i]));
        em = fmax(em, fabs(d6fix_nm_to_nm(s.moment_nm[i]) - w[3 + i]) * 1e3);
      }
    }
  }
#undef U01
  printf("random geometry: %d compared: pos %.3f um, rot %.4f mrad, force %.5f N, moment %.4f mN·m\n",
         compared, ep, er, ef, em);
  assert_true(compared > 10000);
  assert_true(ep <= D6FIX_BUDGET_POS_UM);
  assert_true(er <= D6FIX_BUDGET_ROT_MRAD);
  assert_true(ef <= D6FIX_BUDGET_FORCE_N);
  assert_true(em <= D6FIX_BUDGET_MOMENT_MNM);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_budget_original),
      cmocka_unit_test(test_budget_double_springs),
      cmocka_unit_test(test_params_default_matches_d6),
      cmocka_unit_test(test_params_bounds),
      cmocka_unit_test(test_counts_wrap),
      cmocka_unit_test(test_out_of_range),
      cmocka_unit_test(test_input_errors),
      cmocka_unit_test(test_wire),
      cmocka_unit_test(test_sweep_outside_range),
      cmocka_unit_test(test_unreachable),
      cmocka_unit_test(test_random_geometry),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
