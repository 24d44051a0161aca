/// @file bench_d6fix.c
/// Host time of one d6fix pipeline update (d6fix_update + d6fix_to_wire) on
/// in-range raw counts, median of 31 batches of 20000 calls.
#include <stdint.h>

#include "d6_bench.h"
#include "d6fix/d6fix.h"

#define NV 256

typedef struct {
  d6fix_params_t p;
  uint16_t raw[NV][D6FIX_JOINTS];
  uint16_t zero[D6FIX_JOINTS];
  int k;
} ctx_t;

static void one(void *c) {
  ctx_t *x = c;
  d6fix_state_t s;
  d6fix_wire_t w;
  int k = x->k++ & (NV - 1);
  if (d6fix_update(&x->p, x->raw[k], x->zero, &s) == D6FIX_OK)
    (void)d6fix_to_wire(&s, &w);
  d6_bench_sink((double)w.force_lsb[0]);
}

int main(void) {
  static ctx_t x;
  d6fix_params_default(&x.p, D6FIX_VARIANT_ORIGINAL);
  uint32_t st = 1;
  for (int i = 0; i < D6FIX_JOINTS; ++i)
    x.zero[i] = (uint16_t)(1000 * i + 77);
  for (int k = 0; k < NV; ++k)
    for (int i = 0; i < D6FIX_JOINTS; ++i) {
      st = st * 1664525u + 1013904223u;
      int32_t d = (int32_t)(st >> 8) % 1500; /* inside ±1564 counts */
      x.raw[k][i] = (uint16_t)((x.zero[i] + (x.p.joint_sign[i] < 0 ? -d : d)) & 0x3FFF);
    }
  double ns = d6_bench_median_ns(one, &x, 20000, 31);
  d6_bench_report("d6fix_update_host_ns", ns, "ns", 20000, 31);
  return 0;
}
