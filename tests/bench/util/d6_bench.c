#define _POSIX_C_SOURCE 200809L
#include "d6_bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static volatile double d6_bench_sink_value;

int64_t d6_bench_now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

double d6_bench_median(double *v, int n) {
  if (n <= 0) return 0.0;
  qsort(v, (size_t)n, sizeof *v, cmp_double);
  return (n % 2) ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double d6_bench_median_ns(d6_bench_fn fn, void *ctx, int batch, int repeats) {
  double *t = malloc(sizeof(double) * (size_t)repeats);
  if (!t) return -1.0;
  for (int i = 0; i < batch; ++i) fn(ctx); /* warm-up */
  for (int r = 0; r < repeats; ++r) {
    int64_t t0 = d6_bench_now_ns();
    for (int i = 0; i < batch; ++i) fn(ctx);
    t[r] = (double)(d6_bench_now_ns() - t0) / (double)batch;
  }
  double m = d6_bench_median(t, repeats);
  free(t);
  return m;
}

void d6_bench_report(const char *name, double value, const char *unit, int batch, int repeats) {
  printf("%s: %.6g %s (median of %d batches of %d)\n", name, value, unit, repeats, batch);
  fflush(stdout);
}

void d6_bench_sink(double v) { d6_bench_sink_value = v; }
