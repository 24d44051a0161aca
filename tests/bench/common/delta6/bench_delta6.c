/// bench-delta6: per-call cost of the Delta6 model.
///   d6_forward_wrench       FK + M(τ) (d6_wrench with the pose), random θ in range
///   d6_inverse_wrench_cold  inverse wrench map from θ = 0, random wrenches in range
///   d6_inverse_wrench_warm  inverse wrench map along a smooth trajectory (a 150 Hz
///                           admittance loop), warm-started from the previous solution
/// Each figure is the median over batches (d6_bench.h); samples cycle through a
/// fixed, seeded set so every batch sees the same mix.
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "d6_bench.h"
#include "d6_splitmix.h"
#include "delta6/delta6.h"

#define NS 512

typedef struct {
  d6_params_t p;
  double theta[NS][6];
  double wrench[NS][6];
  double prev[6];
  int i;
  int failures;
} ctx_t;

static double rnd(uint64_t *s) { return d6_splitmix_unit(s); }

static void fwd(void *vc) {
  ctx_t *c = vc;
  double w[6], pose[6];
  c->failures += d6_wrench(&c->p, c->theta[c->i], w, pose) != D6_OK;
  d6_bench_sink(w[0] + pose[2]);
  c->i = (c->i + 1) % NS;
}

static void inv_cold(void *vc) {
  ctx_t *c = vc;
  double th[6], pose[6];
  c->failures += d6_inverse_wrench(&c->p, c->wrench[c->i], NULL, NULL, th, pose, NULL) != D6_OK;
  d6_bench_sink(th[0] + pose[2]);
  c->i = (c->i + 1) % NS;
}

static void inv_warm(void *vc) {
  ctx_t *c = vc;
  double th[6], pose[6];
  c->failures += d6_inverse_wrench(&c->p, c->wrench[c->i], c->prev, NULL, th, pose, NULL) != D6_OK;
  for (int k = 0; k < 6; ++k) {
    c->prev[k] = th[k];
  }
  d6_bench_sink(th[0] + pose[2]);
  c->i = (c->i + 1) % NS;
}

static void fill_wrenches(ctx_t *c) {
  for (int n = 0; n < NS; ++n) {
    if (d6_wrench(&c->p, c->theta[n], c->wrench[n], NULL) != D6_OK) {
      ++c->failures;
    }
  }
}

int main(void) {
  static ctx_t c;
  d6_params_default(&c.p);
  uint64_t seed = 42;
  for (int n = 0; n < NS; ++n) {
    for (int k = 0; k < 6; ++k) {
      c.theta[n][k] = (2.0 * rnd(&seed) - 1.0) * D6_THETA_LIMIT_RAD;
    }
  }
  fill_wrenches(&c);
  const int reps = 101;
  c.i = 0;
  d6_bench_report("d6_forward_wrench", d6_bench_median_ns(fwd, &c, 2000, reps), "ns", 2000, reps);
  c.i = 0;
  d6_bench_report("d6_inverse_wrench_cold", d6_bench_median_ns(inv_cold, &c, 200, reps), "ns", 200,
                  reps);
  // Smooth closed trajectory: each joint a sinusoid of amplitude 0.8·limit,
  // one lap per NS ticks (≈ 3.4 s at 150 Hz); θ changes ≤ 0.006 rad per tick.
  for (int n = 0; n < NS; ++n) {
    for (int k = 0; k < 6; ++k) {
      c.theta[n][k] = 0.8 * D6_THETA_LIMIT_RAD * sin(2.0 * 3.14159265358979323846 * n / NS + k);
    }
  }
  fill_wrenches(&c);
  c.i = 0;
  for (int k = 0; k < 6; ++k) {
    c.prev[k] = c.theta[NS - 1][k];
  }
  d6_bench_report("d6_inverse_wrench_warm", d6_bench_median_ns(inv_warm, &c, 200, reps), "ns", 200,
                  reps);
  if (c.failures != 0) {
    fprintf(stderr, "bench-delta6: %d calls failed\n", c.failures);
    return 1;
  }
  return 0;
}
