/// @file test_d6fix_wire_range.c
/// The wire scales (common/can/d6_can.h) cover the mechanism's whole joint
/// range: over the joint box of d6_params_default (|θ_i| ≤ 0.6 rad, in
/// counts) for both spring variants — a 7^6 grid (every corner, edge and face
/// point at 1/6 steps) and seeded uniform random count vectors — it
///  - measures max |value| of every wire field from the double model
///    (d6_wrench: pose and TCP wrench; z relative to the wire offset), prints
///    them and requires each to stay below WIRE_MARGIN × the int16 window;
///  - runs d6fix_update + d6fix_to_wire on the same counts and requires that
///    no field of any in-range sample is clamped (sat_mask == 0).
/// The printed maxima are the range analysis behind the scales (README).
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "can/d6_can_phys.h"
#include "d6fix/d6fix.h"
#include "d6fix/d6fix_params.h"
#include "delta6/delta6.h"

#define PI 3.14159265358979323846
/// Largest fraction of the int16 window a reachable value may use.
#define WIRE_MARGIN 0.8
#define GRID 7
#define N_RANDOM 60000L

static uint64_t next(uint64_t *s) { /* splitmix64 */
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/* Fields in the order of d6fix_wire_t / sat_mask: x y z, roll pitch yaw,
 * Fx Fy Fz, Mx My Mz. */
static const char *const name[12] = {"x",  "y",  "z-0.167", "roll", "pitch", "yaw",
                                     "Fx", "Fy", "Fz",      "Mx",   "My",    "Mz"};

typedef struct {
  double max_abs[12]; ///< SI
  long samples, saturated, failed;
  uint16_t sat_fields;
} range_t;

static void sample(const d6_params_t *dp, const d6fix_params_t *fp, const int16_t c[6],
                   const uint16_t zero[6], range_t *r) {
  double th[6], pose[6], w[6];
  for (int i = 0; i < 6; ++i)
    th[i] = c[i] * 2.0 * PI / D6FIX_COUNTS_SDK_DIVISOR;
  r->samples++;
  if (d6_check_range(dp, th) != D6_OK || d6_wrench(dp, th, w, pose) != D6_OK) {
    r->failed++;
    return;
  }
  const double v[12] = {pose[0], pose[1], pose[2] - D6_CAN_POSITION_Z_OFFSET_M,
                        pose[3], pose[4], pose[5],
                        w[0],    w[1],    w[2],
                        w[3],    w[4],    w[5]};
  for (int k = 0; k < 12; ++k)
    if (fabs(v[k]) > r->max_abs[k])
      r->max_abs[k] = fabs(v[k]);
  uint16_t raw[6];
  d6fix_raw_from_counts(fp, c, zero, raw);
  d6fix_state_t s;
  d6fix_wire_t wi;
  if (d6fix_update(fp, raw, zero, &s) != D6FIX_OK) {
    r->failed++;
    return;
  }
  const uint16_t m = d6fix_to_wire(&s, &wi);
  if (m) {
    r->saturated++;
    r->sat_fields |= m;
  }
}

static void check_variant(d6_variant_t variant, uint64_t seed) {
  d6_params_t dp;
  d6fix_params_t fp;
  d6_params_default(&dp);
  dp.variant = variant;
  assert_int_equal(d6fix_params_from_d6(&dp, &fp), D6FIX_OK);
  range_t r = {{0}, 0, 0, 0, 0};
  uint64_t st = seed;
  int16_t c[6];
  uint16_t zero[6];
  long n_grid = 1;
  for (int i = 0; i < 6; ++i)
    n_grid *= GRID;
  for (long k = 0; k < n_grid; ++k) {
    long code = k;
    for (int i = 0; i < 6; ++i, code /= GRID) {
      const int32_t span = fp.count_max[i] - fp.count_min[i];
      c[i] = (int16_t)(fp.count_min[i] + (int32_t)((code % GRID) * span / (GRID - 1)));
      zero[i] = (uint16_t)(next(&st) % 16384);
    }
    sample(&dp, &fp, c, zero, &r);
  }
  for (long n = 0; n < N_RANDOM; ++n) {
    for (int i = 0; i < 6; ++i) {
      const uint32_t span = (uint32_t)(fp.count_max[i] - fp.count_min[i] + 1);
      c[i] = (int16_t)(fp.count_min[i] + (int32_t)(next(&st) % span));
      zero[i] = (uint16_t)(next(&st) % 16384);
    }
    sample(&dp, &fp, c, zero, &r);
  }
  const double lsb[4] = {D6_CAN_POSITION_M_PER_LSB, D6_CAN_ORIENTATION_RAD_PER_LSB,
                         D6_CAN_FORCE_N_PER_LSB, D6_CAN_MOMENT_NM_PER_LSB};
  printf("%s: %ld samples (%d^6 grid + %ld random), %ld failed, %ld with a clamped wire field "
         "(mask 0x%03x)\n",
         d6_variant_name(variant), r.samples, GRID, N_RANDOM, r.failed, r.saturated, r.sat_fields);
  int over = 0;
  for (int k = 0; k < 12; ++k) {
    const double window = INT16_MAX * lsb[k / 3];
    printf("  %-8s max |v| %10.6f %-4s window %9.6f  used %5.1f %%\n", name[k],
           r.max_abs[k] * (k < 3 ? 1e3 : 1.0), k < 3 ? "mm" : k < 6 ? "rad" : k < 9 ? "N" : "N·m",
           window * (k < 3 ? 1e3 : 1.0), 100.0 * r.max_abs[k] / window);
    over += r.max_abs[k] > WIRE_MARGIN * window;
  }
  assert_int_equal(over, 0);
  assert_int_equal(r.failed, 0);
  assert_int_equal(r.saturated, 0);
}

static void test_original(void **state) {
  (void)state;
  check_variant(D6_VARIANT_ORIGINAL, 11);
}

static void test_double_springs(void **state) {
  (void)state;
  check_variant(D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH, 12);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_original),
      cmocka_unit_test(test_double_springs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
