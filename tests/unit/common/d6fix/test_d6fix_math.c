/// @file test_d6fix_math.c
/// Fixed-point primitives of d6fix against libm and exact integer references:
/// tables, sin/cos, atan2, asin (with saturation), isqrt64 (exact floor),
/// div_sat (rounding, saturation, division by zero), count conversion.
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "d6fix/d6fix.h"
#include "d6fix/d6fix_params.h"

/* the private tables, checked entry by entry (a stale generated file fails) */
#include "d6fix/d6fix_tables.h"
#include "d6_splitmix.h"

#define PI 3.14159265358979323846

static uint64_t rng = 12345;
static uint64_t next64(void) { return d6_splitmix64(&rng); }

static void test_tables(void **state) {
  (void)state;
  for (int i = 0; i <= D6FIX_SIN_STEPS; ++i)
    assert_int_equal(d6fix_sin_q30_tab[i], (int32_t)floor(sin(i * (PI / 2) / D6FIX_SIN_STEPS) * 1073741824.0 + 0.5));
  assert_int_equal(d6fix_sin_q30_tab[D6FIX_SIN_STEPS + 1], d6fix_sin_q30_tab[D6FIX_SIN_STEPS]);
  for (int i = 0; i <= D6FIX_ATAN_STEPS; ++i)
    assert_int_equal(d6fix_atan_bam_tab[i],
                     (int32_t)floor(atan((double)i / D6FIX_ATAN_STEPS) / (2 * PI) * 4294967296.0 + 0.5));
  for (int i = 0; i <= D6FIX_ASIN_STEPS; ++i)
    assert_int_equal(d6fix_asin_bam_tab[i],
                     (int32_t)floor(asin(i * 0.875 / D6FIX_ASIN_STEPS) / (2 * PI) * 4294967296.0 + 0.5));
  assert_int_equal(d6fix_asin_bam_tab[D6FIX_ASIN_STEPS + 1], d6fix_asin_bam_tab[D6FIX_ASIN_STEPS]);
  for (int i = 0; i < 192; ++i)
    assert_int_equal(d6fix_rsqrt_q15_tab[i], (uint16_t)floor(32768.0 / sqrt((i + 64.5) / 256) + 0.5));
}

static void test_sin_cos(void **state) {
  (void)state;
  double emax = 0;
  for (int k = 0; k < 200000; ++k) {
    d6q_bam_t a = (d6q_bam_t)(uint32_t)next64();
    if (k < 64) /* quadrant boundaries and their neighbours */
      a = (d6q_bam_t)(uint32_t)((uint32_t)(k / 3) * 0x20000000u + (uint32_t)(k % 3) - 1u);
    double r = d6fix_bam_to_rad(a);
    double es = fabs(d6fix_sin(a) / 1073741824.0 - sin(r));
    double ec = fabs(d6fix_cos(a) / 1073741824.0 - cos(r));
    emax = fmax(emax, fmax(es, ec));
    assert_true(d6fix_sin(a) <= D6Q_TRIG_ONE && d6fix_sin(a) >= -D6Q_TRIG_ONE);
  }
  printf("sin/cos max error %.3g\n", emax);
  assert_true(emax < 5e-7); /* header promises 5e-6; the quarter table gives 3e-7 */
  assert_int_equal(d6fix_sin(0), 0);
  assert_int_equal(d6fix_cos(0), D6Q_TRIG_ONE);
  assert_int_equal(d6fix_sin(D6Q_BAM_QUARTER_TURN), D6Q_TRIG_ONE);
  assert_int_equal(d6fix_sin(INT32_MIN), 0);
  assert_int_equal(d6fix_cos(INT32_MIN), -D6Q_TRIG_ONE);
}

static void test_atan2(void **state) {
  (void)state;
  double emax = 0;
  for (int k = 0; k < 200000; ++k) {
    int32_t y = (int32_t)(uint32_t)next64(), x = (int32_t)(uint32_t)next64();
    int sh = (int)(next64() % 31);
    if (k & 1) { /* all magnitudes */
      y >>= sh;
      x >>= (int)(next64() % 31);
    }
    if (x == 0 && y == 0)
      continue;
    double e = fabs(remainder(d6fix_bam_to_rad(d6fix_atan2(y, x)) - atan2((double)y, (double)x), 2 * PI));
    emax = fmax(emax, e);
  }
  printf("atan2 max error %.3g rad\n", emax);
  assert_true(emax < 2e-6);
  assert_int_equal(d6fix_atan2(0, 0), 0);
  assert_int_equal(d6fix_atan2(0, 5), 0);
  assert_int_equal(d6fix_atan2(7, 0), D6Q_BAM_QUARTER_TURN);
  assert_int_equal(d6fix_atan2(-7, 0), -D6Q_BAM_QUARTER_TURN);
  assert_int_equal(d6fix_atan2(0, -3), INT32_MIN); /* π, represented as −π */
  assert_int_equal(d6fix_atan2(1, 1), 1 << 29);
  /* extreme operands */
  assert_int_equal(d6fix_atan2(INT32_MIN, INT32_MIN), (d6q_bam_t)(uint32_t)0xA0000000u); /* −3π/4 */
  assert_int_equal(d6fix_atan2(INT32_MAX, INT32_MAX), 1 << 29);
  assert_true(fabs(d6fix_bam_to_rad(d6fix_atan2(INT32_MIN, 1)) + PI / 2) < 1e-6);
}

static void test_asin(void **state) {
  (void)state;
  double emax = 0;
  for (int k = -100000; k <= 100000; ++k) {
    d6q_trig_t s = (d6q_trig_t)((int64_t)k * D6Q_TRIG_ONE / 100000);
    emax = fmax(emax, fabs(d6fix_bam_to_rad(d6fix_asin(s)) - asin(s / 1073741824.0)));
  }
  printf("asin max error %.3g rad\n", emax);
  assert_true(emax < 2e-6);
  /* saturation beyond ±1 */
  assert_int_equal(d6fix_asin(D6Q_TRIG_ONE), D6Q_BAM_QUARTER_TURN);
  assert_int_equal(d6fix_asin(D6Q_TRIG_ONE + 1), D6Q_BAM_QUARTER_TURN);
  assert_int_equal(d6fix_asin(INT32_MAX), D6Q_BAM_QUARTER_TURN);
  assert_int_equal(d6fix_asin(INT32_MIN), -D6Q_BAM_QUARTER_TURN);
  assert_int_equal(d6fix_asin(0), 0);
  /* odd, and continuous at the end of the table (0.875) */
  for (int32_t k = -3; k <= 3; ++k) {
    d6q_trig_t s = (d6q_trig_t)939524096 + k;
    assert_int_equal(d6fix_asin(-s), -d6fix_asin(s));
    assert_true(fabs(d6fix_bam_to_rad(d6fix_asin(s)) - asin(s / 1073741824.0)) < 2e-6);
  }
}

static void check_isqrt(uint64_t x) {
  uint64_t r = d6fix_isqrt64(x);
  assert_true(r * r <= x);
  if (r < 0xFFFFFFFFu)
    assert_true((r + 1) * (r + 1) > x);
}

static void test_isqrt64(void **state) {
  (void)state;
  check_isqrt(0);
  check_isqrt(1);
  check_isqrt(UINT64_MAX);
  assert_int_equal(d6fix_isqrt64(UINT64_MAX), 0xFFFFFFFFu);
  for (uint64_t v = 0; v < 5000; ++v)
    check_isqrt(v);
  for (int b = 0; b < 64; ++b) { /* powers of two, squares and their neighbours */
    uint64_t p = (uint64_t)1 << b;
    check_isqrt(p - 1);
    check_isqrt(p);
    check_isqrt(p + 1);
    uint64_t q = (uint64_t)(p >> (b / 2)) * (p >> (b / 2));
    check_isqrt(q - 1);
    check_isqrt(q);
  }
  for (int k = 0; k < 300000; ++k) {
    uint64_t x = next64() >> (next64() % 64);
    check_isqrt(x);
    uint64_t r = x >> 32;
    check_isqrt(r * r);
    check_isqrt(r * r - 1);
  }
}

/// exact round(num·2^shift/den) with __int128 (host only).
static int64_t ref_div(int64_t num, int32_t den, int shift) {
  __int128 n = (__int128)num * ((__int128)1 << shift);
  __int128 q = n / den, r = n % den;
  if (2 * (r < 0 ? -r : r) >= (den < 0 ? -(__int128)den : den))
    q += ((n < 0) != (den < 0)) ? -1 : 1;
  if (q > INT32_MAX)
    return INT64_MAX;
  if (q < -INT32_MAX)
    return INT64_MIN;
  return (int64_t)q;
}

static void test_div_sat(void **state) {
  (void)state;
  int sat = 0;
  assert_int_equal(d6fix_div_sat(5, 0, 0, &sat), INT32_MAX);
  assert_int_equal(sat, 1);
  sat = 0;
  assert_int_equal(d6fix_div_sat(-5, 0, 0, &sat), -INT32_MAX);
  assert_int_equal(sat, 1);
  sat = 0;
  assert_int_equal(d6fix_div_sat(0, 0, 0, &sat), 0);
  assert_int_equal(d6fix_div_sat(0, 17, 30, &sat), 0);
  assert_int_equal(d6fix_div_sat(7, 2, 1, &sat), 7);
  assert_int_equal(d6fix_div_sat(-9, 3, 0, &sat), -3);
  assert_int_equal(d6fix_div_sat(9, -3, 4, &sat), -48);
  assert_true(labs(d6fix_div_sat(1, 3, 30, &sat) - 357913941L) <= 1);
  assert_int_equal(sat, 0);
  assert_int_equal(d6fix_div_sat(INT64_MIN, 1, 0, &sat), -INT32_MAX);
  assert_int_equal(sat, 1);
  sat = 0;
  assert_int_equal(d6fix_div_sat(1, INT32_MIN, 62, &sat), -INT32_MAX);
  assert_int_equal(d6fix_div_sat(1, 1, 31, NULL), INT32_MAX); /* 2^31 saturates; NULL flag ok */
  long n_sat = 0;
  for (int k = 0; k < 300000; ++k) {
    int64_t num = (int64_t)next64() >> (next64() % 64);
    int32_t den = (int32_t)(uint32_t)next64() >> (next64() % 32);
    int shift = (int)(next64() % 40);
    if (den == 0)
      continue;
    int s = 0;
    int32_t q = d6fix_div_sat(num, den, shift, &s);
    int64_t ref = ref_div(num, den, shift);
    if (ref == INT64_MAX || ref == INT64_MIN) {
      n_sat++;
      /* clamped and flagged, or (within the error bound) just at the limit */
      assert_int_equal(q, ref == INT64_MAX ? INT32_MAX : -INT32_MAX);
      if (!s) {
        __int128 exact = (__int128)num * ((__int128)1 << shift) / den;
        assert_true(exact <= (__int128)INT32_MAX + 1 && exact >= -(__int128)INT32_MAX - 1);
      }
      continue;
    }
    double tol = 1.0 + fabs((double)ref) * ldexp(1.0, -28);
    if (fabs((double)q - (double)ref) > tol) {
      printf("num %lld den %d shift %d: got %d want %lld\n", (long long)num, den, shift, q, (long long)ref);
      fail();
    }
    if (s) { /* flagged only when clamped, or within 1 LSB of the limit */
      assert_true(ref >= INT32_MAX - 1 || ref <= -INT32_MAX + 1);
    }
  }
  assert_true(n_sat > 1000); /* the saturating branch was exercised */
}

static void test_counts(void **state) {
  (void)state;
  for (int32_t d = -16383; d <= 16383; ++d) {
    double want = d * 4294967296.0 / 16383.0;
    double got = (double)d6fix_bam_from_counts(d);
    if (fabs(want) >= 2147483648.0) /* wraps modulo one turn */
      got += want > 0 ? 4294967296.0 : -4294967296.0;
    assert_true(fabs(got - want) <= 0.5 + 1.0 / 1024);
  }
  /* clamped beyond one turn */
  assert_int_equal(d6fix_bam_from_counts(100000), d6fix_bam_from_counts(16383));
  assert_int_equal(d6fix_bam_from_counts(-100000), d6fix_bam_from_counts(-16383));
  /* 16383 counts is one full turn in the SDK's convention */
  assert_int_equal(d6fix_bam_from_counts(16383), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tables),  cmocka_unit_test(test_sin_cos), cmocka_unit_test(test_atan2),
      cmocka_unit_test(test_asin),    cmocka_unit_test(test_isqrt64), cmocka_unit_test(test_div_sat),
      cmocka_unit_test(test_counts),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
