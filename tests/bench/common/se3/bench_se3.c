/// Benchmark of common/se3: full frame-state ⊕ and ⊖, pose-only compose, T(X),
/// vec_XYZ and the Euler rates from ω. Each figure is the median over 201
/// batches of 2000 calls on a fixed set of 64 random inputs (cycled, so branch
/// prediction and caches see realistic variety).
#include <stdint.h>
#include <string.h>

#include "d6_bench.h"
#include "se3/se3.h"

#define N_INPUTS 64
#define BATCH 2000
#define REPEATS 201

typedef struct {
  se3_state_t a[N_INPUTS], b[N_INPUTS], out;
  se3_tf_t T[N_INPUTS];
  double pose_out[6];
  unsigned i;
} ctx_t;

static double uniform(uint64_t *s, double lo, double hi) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return lo + (hi - lo) * ((double)(*s >> 11) * (1.0 / 9007199254740992.0));
}

static void fill(se3_state_t *x, uint64_t *s) {
  for (int k = 0; k < 3; ++k) x->pose[k] = uniform(s, -1, 1);
  x->pose[3] = uniform(s, -3.1, 3.1);
  x->pose[4] = uniform(s, -1.5, 1.5);
  x->pose[5] = uniform(s, -3.1, 3.1);
  for (int k = 0; k < 6; ++k) {
    x->twist[k] = uniform(s, -2, 2);
    x->accel[k] = uniform(s, -5, 5);
  }
}

static void run_compose(void *p) {
  ctx_t *c = p;
  unsigned k = c->i++ % N_INPUTS;
  se3_compose(&c->a[k], &c->b[k], &c->out);
  d6_bench_sink(c->out.accel[0]);
}

static void run_difference(void *p) {
  ctx_t *c = p;
  unsigned k = c->i++ % N_INPUTS;
  se3_difference(&c->a[k], &c->b[k], &c->out);
  d6_bench_sink(c->out.accel[0]);
}

static void run_pose_compose(void *p) {
  ctx_t *c = p;
  unsigned k = c->i++ % N_INPUTS;
  se3_pose_compose(c->a[k].pose, c->b[k].pose, c->pose_out);
  d6_bench_sink(c->pose_out[5]);
}

static void run_pose_from_tf(void *p) {
  ctx_t *c = p;
  unsigned k = c->i++ % N_INPUTS;
  se3_pose_from_tf(&c->T[k], c->pose_out);
  d6_bench_sink(c->pose_out[5]);
}

static void run_rates_from_omega(void *p) {
  ctx_t *c = p;
  unsigned k = c->i++ % N_INPUTS;
  se3_status_t st = se3_euler_rates_from_omega(&c->a[k].pose[3], &c->a[k].twist[3],
                                               SE3_GIMBAL_MIN_COS, c->pose_out);
  d6_bench_sink(c->pose_out[0] + (double)st);
}

static void run_tf_from_pose(void *p) {
  ctx_t *c = p;
  unsigned k = c->i++ % N_INPUTS;
  se3_tf_from_pose(c->a[k].pose, &c->T[k]);
  d6_bench_sink(c->T[k].R[0][0]);
}

int main(void) {
  static ctx_t ctx;  // large; kept off the stack
  uint64_t seed = 42;
  memset(&ctx, 0, sizeof ctx);
  for (int k = 0; k < N_INPUTS; ++k) {
    fill(&ctx.a[k], &seed);
    fill(&ctx.b[k], &seed);
    se3_tf_from_pose(ctx.a[k].pose, &ctx.T[k]);
  }
  struct {
    const char *name;
    d6_bench_fn fn;
  } cases[] = {
      {"se3_compose", run_compose},
      {"se3_difference", run_difference},
      {"se3_pose_compose", run_pose_compose},
      {"se3_tf_from_pose", run_tf_from_pose},
      {"se3_pose_from_tf", run_pose_from_tf},
      {"se3_euler_rates_from_omega", run_rates_from_omega},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    double ns = d6_bench_median_ns(cases[i].fn, &ctx, BATCH, REPEATS);
    d6_bench_report(cases[i].name, ns, "ns", BATCH, REPEATS);
  }
  return 0;
}
